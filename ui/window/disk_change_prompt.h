#pragma once
// What the window does when another program changes its project or mesh on disk: asks
// whether to reload from disk or keep its own version (nothing is lost without asking),
// and asks again before a save would overwrite a change it has not shown yet. The
// question can be replaced, so tests need no modal dialog.

#include <QObject>
#include <QString>
#include <functional>

#include "document/disk_watch.h"

class QWidget;

namespace posemls::ui {

class Document;
class ProjectActions;

enum class DiskChangeAnswer { Reload, KeepMine };
/// `text` says which file changed and what each answer does.
using DiskChangeQuestion = std::function<DiskChangeAnswer(const QString& text)>;

class DiskChangePrompt : public QObject {
  Q_OBJECT

 public:
  /// `reload` reopens the document's file from disk without asking about unsaved changes;
  /// true when it did.
  DiskChangePrompt(Document& document, ProjectActions& actions, QWidget* dialogParent, std::function<bool()> reload,
                   QObject* parent);

  void setQuestion(DiskChangeQuestion question) { question_ = std::move(question); }
  /// Takes the document's project and mesh files as they are now (after an open or a save).
  void trackDocument();
  const DiskWatch& watch() const { return watch_; }

 private:
  void onFileChanged(const QString& path);
  /// ProjectActions' check before writing `path`: false cancels the save.
  bool allowOverwrite(const QString& path);
  DiskChangeAnswer ask(const QString& text, const QString& keepLabel);

  Document& document_;
  QWidget* dialogParent_;
  std::function<bool()> reload_;
  DiskChangeQuestion question_;
  DiskWatch watch_;
  bool asking_ = false;
};

}  // namespace posemls::ui
