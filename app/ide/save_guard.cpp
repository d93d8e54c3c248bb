#include "app/ide/save_guard.h"

#include <QCryptographicHash>
#include <QFile>
#include <QFileInfo>
#include <QMessageBox>
#include <QPushButton>
#include <QStorageInfo>

namespace acumen::ide {

namespace {

bool hashOf(const QString& path, QByteArray& out) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return false;
  QCryptographicHash h(QCryptographicHash::Sha256);
  if (!h.addData(&f)) return false;
  out = h.result();
  return true;
}

}  // namespace

DiskStamp DiskStamp::of(const QString& path) {
  DiskStamp s;
  const QFileInfo info(path);
  if (path.isEmpty() || !info.isFile()) return s;
  s.m_size = info.size();
  s.m_modified = info.lastModified();
  s.m_known = hashOf(path, s.m_hash);
  return s;
}

bool DiskStamp::changedOnDisk(const QString& path) const {
  if (!m_known) return false;
  const QFileInfo info(path);
  if (!info.exists()) return false;
  if (info.size() == m_size && info.lastModified() == m_modified) return false;
  QByteArray now;
  return !hashOf(path, now) || now != m_hash;  // touched but the same bytes: not a change
}

ChangedOnDiskChoice askChangedOnDisk(QWidget* parent, const QString& path) {
  if (qEnvironmentVariableIsSet("ACUMEN_NO_DIALOGS")) return ChangedOnDiskChoice::Cancel;
  QMessageBox box(QMessageBox::Warning, QObject::tr("File changed on disk"),
                  QObject::tr("%1 was changed on disk by another program since Acumen opened or "
                              "saved it.")
                      .arg(path),
                  QMessageBox::NoButton, parent);
  box.setInformativeText(
      QObject::tr("Overwrite it with the text in the editor, or save the text under another "
                  "name? Cancel keeps both: the file on disk and your text in the editor."));
  QPushButton* overwrite = box.addButton(QObject::tr("Overwrite"), QMessageBox::DestructiveRole);
  QPushButton* saveAs = box.addButton(QObject::tr("Save As..."), QMessageBox::AcceptRole);
  QPushButton* cancel = box.addButton(QMessageBox::Cancel);
  box.setDefaultButton(cancel);
  box.exec();
  if (box.clickedButton() == overwrite) return ChangedOnDiskChoice::Overwrite;
  if (box.clickedButton() == saveAs) return ChangedOnDiskChoice::SaveAs;
  return ChangedOnDiskChoice::Cancel;
}

QString explainSaveError(const QString& path, qint64 bytes, const QString& qtError) {
  const QFileInfo info(path);
  const QString folder = info.absolutePath();
  const QStorageInfo disk(folder);
  if (disk.isValid() && disk.isReadOnly())
    return QObject::tr("the folder %1 is on a read-only file system").arg(folder);
  if (!QFileInfo(folder).isWritable() || (info.exists() && !info.isWritable()))
    return QObject::tr("permission denied: %1 is not writable")
        .arg(info.exists() && QFileInfo(folder).isWritable() ? path : folder);
  // QSaveFile writes a new file beside the old one, so the whole text must fit.
  if (disk.isValid() && disk.bytesAvailable() < bytes + 4096)
    return QObject::tr("the disk is full (%1 bytes free, %2 needed)")
        .arg(disk.bytesAvailable())
        .arg(bytes);
  return qtError;
}

QString saveFailureText(const QString& path, const QString& error) {
  return QObject::tr(
             "Cannot save %1:\n%2.\n\nYour text is still in the editor, unchanged, and "
             "the file on disk was not touched. Free some space or choose File > Save "
             "As to save it somewhere else.")
      .arg(path, error);
}

}  // namespace acumen::ide
