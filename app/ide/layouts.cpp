#include "app/ide/layouts.h"

#include <QDataStream>
#include <QIODevice>
#include <QMainWindow>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QUrl>

namespace acumen::ide {

namespace {
constexpr quint32 kMagic = 0x41434c59;  // "ACLY"
constexpr quint32 kVersion = 1;
const QString kGroup = QStringLiteral("layouts");

// A name as one QSettings key ('/' would open a group).
QString key(const QString& name) {
  return QString::fromLatin1(QUrl::toPercentEncoding(name));
}
}  // namespace

LayoutStore::LayoutStore(QMainWindow* window, QList<QSplitter*> splitters, QTabWidget* results)
    : m_window(window), m_splitters(std::move(splitters)), m_results(results) {}

QByteArray LayoutStore::capture() const {
  QByteArray blob;
  QDataStream out(&blob, QIODevice::WriteOnly);
  out << kMagic << kVersion << m_window->saveState() << qint32(m_splitters.size());
  for (QSplitter* s : m_splitters) out << s->saveState();
  out << qint32(m_results ? m_results->currentIndex() : -1);
  return blob;
}

bool LayoutStore::apply(const QByteArray& blob) {
  QDataStream in(blob);
  quint32 magic = 0, version = 0;
  QByteArray state;
  qint32 n = 0;
  in >> magic >> version >> state >> n;
  if (in.status() != QDataStream::Ok || magic != kMagic || version != kVersion ||
      n != m_splitters.size())
    return false;
  QList<QByteArray> splitters;
  for (qint32 k = 0; k < n; ++k) {
    QByteArray s;
    in >> s;
    splitters << s;
  }
  qint32 tab = -1;
  in >> tab;
  if (in.status() != QDataStream::Ok) return false;
  m_window->restoreState(state);
  for (qint32 k = 0; k < n; ++k) m_splitters[k]->restoreState(splitters[k]);
  if (m_results && tab >= 0 && tab < m_results->count()) m_results->setCurrentIndex(tab);
  return true;
}

QStringList LayoutStore::names() const {
  QSettings s;
  s.beginGroup(kGroup);
  QStringList out;
  for (const QString& k : s.childKeys()) out << QUrl::fromPercentEncoding(k.toLatin1());
  out.sort(Qt::CaseInsensitive);
  return out;
}

void LayoutStore::save(const QString& name) {
  QSettings s;
  s.beginGroup(kGroup);
  s.setValue(key(name), capture());
}

bool LayoutStore::restore(const QString& name) {
  QSettings s;
  s.beginGroup(kGroup);
  return apply(s.value(key(name)).toByteArray());
}

void LayoutStore::remove(const QString& name) {
  QSettings s;
  s.beginGroup(kGroup);
  s.remove(key(name));
}

}  // namespace acumen::ide
