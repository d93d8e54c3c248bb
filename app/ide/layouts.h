// Remembered layouts (issue 14 item 7): the window's docks and toolbars (QMainWindow::saveState),
// its splitters and the result tab shown, as one blob in QSettings. The last layout is kept at
// exit and restored on start; named layouts (View > Layouts: "Lecture", "Lab") are saved and
// restored on demand, so an instructor switches between a teaching and a working arrangement.
#pragma once

#include <QByteArray>
#include <QList>
#include <QPointer>
#include <QStringList>

class QMainWindow;
class QSplitter;
class QTabWidget;

namespace acumen::ide {

class LayoutStore {
 public:
  LayoutStore(QMainWindow* window, QList<QSplitter*> splitters, QTabWidget* results);

  QByteArray capture() const;
  // False (nothing changed) when `blob` is not a layout of this window.
  bool apply(const QByteArray& blob);

  QStringList names() const;  // sorted
  void save(const QString& name);
  bool restore(const QString& name);
  void remove(const QString& name);

 private:
  QMainWindow* m_window;
  QList<QSplitter*> m_splitters;
  QTabWidget* m_results;
};

}  // namespace acumen::ide
