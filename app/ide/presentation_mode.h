// Presentation mode (issue 14 item 7, for instructors): the window goes full screen with only
// the 3D view (and its playback bar, fonts enlarged), a large overlay in the view's corner reads
// the simulated time and the playback speed, and Esc (or the same action again) puts back
// everything as it was: window state, docks, menus, toolbars, splitters, tabs, fonts.
#pragma once

#include <QByteArray>
#include <QFont>
#include <QList>
#include <QObject>
#include <QPointer>
#include <QWidget>

class QLabel;
class QMainWindow;
class QShortcut;
class QTabWidget;
class QTimer;

namespace acumen::ide {

class SceneView;

// The big time/speed read-out drawn over the 3D view.
class PresentationOverlay : public QWidget {
  Q_OBJECT
 public:
  explicit PresentationOverlay(SceneView* scene);
  QString timeText() const;
  QString speedText() const;
  void refresh();  // re-read the view's time and speed, re-place in its corner

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  SceneView* m_scene;
  QString m_time, m_speed;
};

class PresentationMode : public QObject {
  Q_OBJECT
 public:
  // `hide`: the widgets beside the 3D view that the mode hides (the editor's side, the plot
  // tabs when the scene is beside them); `results`: the tab widget holding the scene, if any.
  PresentationMode(QMainWindow* window, SceneView* scene, QTabWidget* results,
                   QList<QWidget*> hide);
  ~PresentationMode() override;
  bool active() const { return m_active; }
  void enter();
  void leave();
  void toggle() { m_active ? leave() : enter(); }
  PresentationOverlay* overlay() const { return m_overlay; }
  static constexpr double kFontScale = 1.6;  // the playback bar's fonts while presenting

 signals:
  void changed(bool active);

 private:
  QMainWindow* m_window;
  SceneView* m_scene;
  QTabWidget* m_results;
  QList<QWidget*> m_hide;
  QShortcut* m_escape;
  QTimer* m_tick;
  QPointer<PresentationOverlay> m_overlay;
  bool m_active = false;
  // What enter() changed, for leave().
  QByteArray m_state, m_geometry;
  Qt::WindowStates m_windowState;
  QList<QPointer<QWidget>> m_hidden;  // the ones that were visible and are now hidden
  int m_tab = -1;
  bool m_tabBarVisible = true;
  QFont m_sceneFont;
};

}  // namespace acumen::ide
