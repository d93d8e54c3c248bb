// Saving never loses work (issue 17 item 6): the editor remembers what the file on disk looked
// like when it was last read or written, so a save notices another program's change instead of
// overwriting it; and every failed save says why and that the text is still in the editor.
#pragma once

#include <QByteArray>
#include <QDateTime>
#include <QString>

class QWidget;

namespace acumen::ide {

// The file on disk behind the editor, as last read or written by the IDE.
class DiskStamp {
 public:
  static DiskStamp of(const QString& path);  // an unknown stamp when the file cannot be read
  bool known() const { return m_known; }
  // True when `path` now holds other bytes than when this stamp was taken. A file that is
  // gone is not "changed": saving writes it again.
  bool changedOnDisk(const QString& path) const;

 private:
  bool m_known = false;
  qint64 m_size = -1;
  QDateTime m_modified;
  QByteArray m_hash;
};

enum class ChangedOnDiskChoice { Overwrite, SaveAs, Cancel };

// Asks what to do with a file another program changed. Without dialogs (ACUMEN_NO_DIALOGS) the
// answer is Cancel: nothing is overwritten.
ChangedOnDiskChoice askChangedOnDisk(QWidget* parent, const QString& path);

// Why writing `bytes` bytes to `path` failed, in the user's words: QSaveFile says "Unknown
// error" for a full disk and "not writable" for a read-only file system, so the folder is
// looked at (read-only mount, permissions, free space); else Qt's own `qtError`.
QString explainSaveError(const QString& path, qint64 bytes, const QString& qtError);

// The text of the dialog shown when a save fails (read-only folder, full disk, ...).
QString saveFailureText(const QString& path, const QString& error);

}  // namespace acumen::ide
