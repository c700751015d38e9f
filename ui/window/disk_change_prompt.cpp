#include "window/disk_change_prompt.h"

#include <QDir>
#include <QFileInfo>
#include <QMessageBox>
#include <QPushButton>

#include "actions/project_actions.h"
#include "document/document.h"

namespace posemls::ui {

DiskChangePrompt::DiskChangePrompt(Document& document, ProjectActions& actions, QWidget* dialogParent,
                                   std::function<bool()> reload, QObject* parent)
    : QObject(parent), document_(document), dialogParent_(dialogParent), reload_(std::move(reload)) {
  connect(&watch_, &DiskWatch::fileChanged, this, &DiskChangePrompt::onFileChanged);
  connect(&document_, &Document::meshFileOpened, this, &DiskChangePrompt::trackDocument);
  connect(&actions, &ProjectActions::saved, this, &DiskChangePrompt::trackDocument);
  actions.setOverwriteCheck([this](const QString& path) { return allowOverwrite(path); });
}

void DiskChangePrompt::trackDocument() { watch_.track(document_.filePath(), document_.meshPath()); }

DiskChangeAnswer DiskChangePrompt::ask(const QString& text, const QString& keepLabel) {
  if (question_) return question_(text);
  QMessageBox box(QMessageBox::Warning, tr("File changed on disk"), text, QMessageBox::NoButton, dialogParent_);
  QPushButton* reload = box.addButton(tr("&Reload from Disk"), QMessageBox::AcceptRole);
  box.addButton(keepLabel, QMessageBox::RejectRole);
  box.exec();
  return box.clickedButton() == reload ? DiskChangeAnswer::Reload : DiskChangeAnswer::KeepMine;
}

void DiskChangePrompt::onFileChanged(const QString& path) {
  if (asking_) return;  // one question at a time; the watch reports a later change again
  asking_ = true;
  const bool gone = !QFileInfo::exists(path);
  const bool unsaved = !document_.undoStack()->isClean();
  const QString text =
      tr("'%1' was %2 by another program.%3 Reload it from disk, or keep your version (your next save writes it)?")
          .arg(QDir::toNativeSeparators(path), gone ? tr("removed") : tr("changed"),
               unsaved ? tr(" You have unsaved changes, which a reload discards.") : QString());
  if (ask(text, tr("&Keep My Version")) == DiskChangeAnswer::Reload && !gone && reload_()) {
    trackDocument();
  } else {
    watch_.acknowledge(path);
    document_.undoStack()->resetClean();  // the window's version differs from the disk's: unsaved
  }
  asking_ = false;
}

bool DiskChangePrompt::allowOverwrite(const QString& path) {
  if (!watch_.changedOnDisk(path)) return true;
  const QString text = tr("'%1' changed on disk since you opened it (another program wrote it). Overwrite it with your "
                          "version, or reload it from disk?")
                           .arg(QDir::toNativeSeparators(path));
  if (ask(text, tr("&Overwrite")) == DiskChangeAnswer::KeepMine) return true;
  if (reload_()) trackDocument();
  return false;
}

}  // namespace posemls::ui
