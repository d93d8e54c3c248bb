#include "app/ide/autosave.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QDir>
#include <QFile>
#include <QSaveFile>

namespace acumen::ide {
namespace {

bool writeText(const QString& path, const QString& text) {
  QSaveFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return false;
  f.write(text.toUtf8());
  return f.commit();
}

QString mirrorPath(qint64 pid) {
  return Autosave::folder() + QStringLiteral("/session-%1.acm").arg(pid);
}

bool processAlive(qint64 pid) {
#ifdef Q_OS_LINUX
  return QFileInfo::exists(QStringLiteral("/proc/%1").arg(pid));
#else
  return pid == QCoreApplication::applicationPid();
#endif
}

}  // namespace

QString Autosave::folder() {
  QString dir = qEnvironmentVariable("ACUMEN_AUTOSAVE_DIR");
  if (dir.isEmpty()) dir = QDir::homePath() + QStringLiteral("/.acumen/autoSaved");
  QDir().mkpath(dir);
  return dir;
}

QString Autosave::writeBackup(const QString& text) {
  if (m_hasBackup && text == m_lastBackupText) return {};
  QString stamp = QDateTime::currentDateTime().toString(QStringLiteral("yyyy_MM_dd_HH_mm_ss"));
  QString path = folder() + QLatin1Char('/') + stamp + QStringLiteral(".acm");
  if (!writeText(path, text)) return {};
  m_lastBackupText = text;
  m_hasBackup = true;
  return path;
}

bool Autosave::mirror(const QString& text, const QString& originalPath) {
  qint64 pid = QCoreApplication::applicationPid();
  return writeText(mirrorPath(pid), text) &&
         writeText(mirrorPath(pid) + QStringLiteral(".origin"), originalPath);
}

void Autosave::clearMirror() {
  qint64 pid = QCoreApplication::applicationPid();
  QFile::remove(mirrorPath(pid));
  QFile::remove(mirrorPath(pid) + QStringLiteral(".origin"));
}

QList<OrphanSession> Autosave::orphans() {
  QList<OrphanSession> out;
  QDir dir(folder());
  for (const QString& name : dir.entryList({QStringLiteral("session-*.acm")}, QDir::Files)) {
    bool ok = false;
    qint64 pid = name.mid(8, name.size() - 12).toLongLong(&ok);
    if (!ok || pid == QCoreApplication::applicationPid() || processAlive(pid)) continue;
    OrphanSession s;
    s.backupPath = dir.filePath(name);
    QFile origin(s.backupPath + QStringLiteral(".origin"));
    if (origin.open(QIODevice::ReadOnly)) s.originalPath = QString::fromUtf8(origin.readAll());
    out << s;
  }
  return out;
}

void Autosave::discard(const OrphanSession& orphan) {
  QFile::remove(orphan.backupPath);
  QFile::remove(orphan.backupPath + QStringLiteral(".origin"));
}

}  // namespace acumen::ide
