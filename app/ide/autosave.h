// Backups and crash recovery (spec 11.11). Each Run/Step writes the editor text, if it changed
// since the last backup, to autoSaved/YYYY_MM_DD_HH_MM_SS.acm. Besides that, the buffer is
// mirrored every few seconds to autoSaved/session-<pid>.acm while it has unsaved changes;
// a clean exit deletes the mirror, so a mirror whose process is gone is a crashed session.
#pragma once

#include <QString>
#include <QStringList>

namespace acumen::ide {

struct OrphanSession {
  QString backupPath;    // the mirrored text
  QString originalPath;  // the file it belonged to (empty for an untitled buffer)
};

class Autosave {
 public:
  // ACUMEN_AUTOSAVE_DIR overrides the folder (tests); else ~/.acumen/autoSaved.
  static QString folder();

  // Returns the path written, or an empty string when nothing changed or writing failed.
  QString writeBackup(const QString& text);

  bool mirror(const QString& text, const QString& originalPath);
  void clearMirror();
  // Mirrors left by processes that no longer run.
  static QList<OrphanSession> orphans();
  static void discard(const OrphanSession& orphan);

 private:
  QString m_lastBackupText;
  bool m_hasBackup = false;
};

}  // namespace acumen::ide
