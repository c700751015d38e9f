#include "dialogs/recovery.h"

#include <signal.h>
#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QStandardPaths>
#include <exception>
#include <nlohmann/json.hpp>

#include "common/eigen_qt.h"
#include "posemls/base/atomic_file.h"

namespace posemls::ui {

namespace {

using namespace std::chrono_literals;

bool processRunning(qint64 pid) {
  if (pid <= 0) return false;
  return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

}  // namespace

RecoveryStore::RecoveryStore(QString folder, qint64 pid)
    : folder_(folder.isEmpty()
                  ? QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) + QStringLiteral("/recovery")
                  : std::move(folder)),
      pid_(pid > 0 ? pid : QCoreApplication::applicationPid()) {}

QString RecoveryStore::recoveryPath() const { return folder_ + QStringLiteral("/recovery-%1.posemls").arg(pid_); }

QString RecoveryStore::sidecarPath(qint64 pid) const { return folder_ + QStringLiteral("/recovery-%1.json").arg(pid); }

void RecoveryStore::write(const Project& project, const QString& projectPath, const QString& meshPath) const {
  QDir().mkpath(folder_);
  Project copy = project;
  if (!copy.mesh.builtinFigure) {
    if (!meshPath.isEmpty()) {
      copy.mesh.path = toPath(QFileInfo(meshPath).absoluteFilePath()).string();
    } else if (!projectPath.isEmpty() && QFileInfo(QString::fromStdString(copy.mesh.path)).isRelative()) {
      copy.mesh.path =
          toPath(QFileInfo(projectPath).absoluteDir().absoluteFilePath(QString::fromStdString(copy.mesh.path))).string();
    }
  }
  saveProject(copy, toPath(recoveryPath()));
  const nlohmann::json sidecar = {{"project", projectPath.toStdString()},
                                  {"saved", QDateTime::currentDateTimeUtc().toString(Qt::ISODate).toStdString()},
                                  {"pid", pid_}};
  writeFileAtomically(toPath(sidecarPath(pid_)), sidecar.dump(1));
}

void RecoveryStore::discard() const {
  QFile::remove(recoveryPath());
  QFile::remove(sidecarPath(pid_));
}

std::vector<RecoveryCandidate> RecoveryStore::orphans() const {
  std::vector<RecoveryCandidate> found;
  const QDir dir(folder_);
  for (const QFileInfo& file : dir.entryInfoList({QStringLiteral("recovery-*.posemls")}, QDir::Files)) {
    bool ok = false;
    const qint64 pid = file.completeBaseName().mid(int(qstrlen("recovery-"))).toLongLong(&ok);
    if (!ok || pid == pid_ || processRunning(pid)) continue;
    RecoveryCandidate candidate;
    candidate.recoveryPath = file.absoluteFilePath();
    candidate.pid = pid;
    candidate.savedAt = file.lastModified();
    QFile sidecar(sidecarPath(pid));
    if (sidecar.open(QIODevice::ReadOnly)) {
      try {
        const auto json = nlohmann::json::parse(sidecar.readAll().toStdString());
        candidate.originalPath = QString::fromStdString(json.value("project", std::string()));
        const auto saved = QDateTime::fromString(QString::fromStdString(json.value("saved", std::string())), Qt::ISODate);
        if (saved.isValid()) candidate.savedAt = saved;
      } catch (const std::exception&) {
        // A broken sidecar still leaves the recovery file worth offering.
      }
    }
    found.push_back(candidate);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.savedAt > b.savedAt; });
  return found;
}

void RecoveryStore::remove(const RecoveryCandidate& candidate) {
  QFile::remove(candidate.recoveryPath);
  QString sidecar = candidate.recoveryPath;
  sidecar.replace(QStringLiteral(".posemls"), QStringLiteral(".json"));
  QFile::remove(sidecar);
}

Autosaver::Autosaver(std::function<void()> save, std::function<bool()> isModified, QObject* parent)
    : QObject(parent), save_(std::move(save)), isModified_(std::move(isModified)) {
  timer_.setInterval(3min);
  connect(&timer_, &QTimer::timeout, this, &Autosaver::tick);
  timer_.start();
}

void Autosaver::tick() {
  if (isModified_ && !isModified_()) return;
  saveNow();
}

void Autosaver::saveNow() {
  try {
    save_();
    ++saves_;
  } catch (const std::exception& e) {
    if (onError_) onError_(QString::fromStdString(e.what()));
  }
}

}  // namespace posemls::ui
