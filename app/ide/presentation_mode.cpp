#include "app/ide/presentation_mode.h"

#include <QDockWidget>
#include <QMainWindow>
#include <QMenuBar>
#include <QPainter>
#include <QPainterPath>
#include <QScreen>
#include <QShortcut>
#include <QStatusBar>
#include <QTabBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <algorithm>

#include "app/ide/scene_view.h"

namespace acumen::ide {

namespace {

// The overlay's two fonts, from the view's height: the time readable from the back row.
QFont timeFont(const QWidget* scene) {
  QFont f = scene->font();
  f.setPixelSize(std::max(28, scene->height() / 12));
  f.setBold(true);
  f.setStyleHint(QFont::Monospace);
  f.setFamilies({QStringLiteral("DejaVu Sans Mono"), QStringLiteral("monospace")});
  return f;
}

QFont speedFont(const QWidget* scene) {
  QFont f = scene->font();
  f.setPixelSize(std::max(16, scene->height() / 26));
  return f;
}

constexpr int kPad = 18;

}  // namespace

PresentationOverlay::PresentationOverlay(SceneView* scene) : QWidget(scene), m_scene(scene) {
  setAttribute(Qt::WA_TransparentForMouseEvents);
  setAttribute(Qt::WA_TranslucentBackground);
  setObjectName(QStringLiteral("presentationOverlay"));
  refresh();
}

QString PresentationOverlay::timeText() const {
  return m_time;
}
QString PresentationOverlay::speedText() const {
  return m_speed;
}

void PresentationOverlay::refresh() {
  m_time = tr("t = %1 s").arg(m_scene->currentTime(), 0, 'f', 2);
  QString speed = QString::number(m_scene->speed(), 'g', 3);
  m_speed = m_scene->isPlaying() ? tr("%1\u00d7 speed  \u25b6 playing").arg(speed)
                                 : tr("%1\u00d7 speed  \u275a\u275a paused").arg(speed);
  QFontMetrics tm(timeFont(m_scene)), sm(speedFont(m_scene));
  // Wide enough for the longest time of the run's kind, so the box does not jitter.
  int w = std::max({tm.horizontalAdvance(m_time), tm.horizontalAdvance(tr("t = 000.00 s")),
                    sm.horizontalAdvance(m_speed)}) +
          2 * kPad;
  int h = tm.height() + sm.height() + 2 * kPad + 4;
  QWidget* canvas = m_scene->canvas();
  QPoint topRight =
      canvas ? canvas->mapTo(m_scene, QPoint(canvas->width(), 0)) : QPoint(m_scene->width(), 0);
  setGeometry(topRight.x() - w - 24, topRight.y() + 24, w, h);
  raise();
  update();
}

void PresentationOverlay::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  QPainterPath box;
  box.addRoundedRect(QRectF(rect()).adjusted(0.5, 0.5, -0.5, -0.5), 14, 14);
  p.fillPath(box, QColor(0, 0, 0, 170));
  QFont tf = timeFont(m_scene), sf = speedFont(m_scene);
  QFontMetrics tm(tf);
  p.setPen(Qt::white);
  p.setFont(tf);
  p.drawText(QRect(kPad, kPad, width() - 2 * kPad, tm.height()), Qt::AlignRight, m_time);
  p.setFont(sf);
  p.setPen(QColor(220, 220, 220));
  p.drawText(QRect(kPad, kPad + tm.height() + 4, width() - 2 * kPad, height()), Qt::AlignRight,
             m_speed);
}

PresentationMode::PresentationMode(QMainWindow* window, SceneView* scene, QTabWidget* results,
                                   QList<QWidget*> hide)
    : QObject(window), m_window(window), m_scene(scene), m_results(results), m_hide(hide) {
  m_escape = new QShortcut(QKeySequence(Qt::Key_Escape), window);
  m_escape->setEnabled(false);
  connect(m_escape, &QShortcut::activated, this, &PresentationMode::leave);
  m_tick = new QTimer(this);
  m_tick->setInterval(100);
  connect(m_tick, &QTimer::timeout, this, [this] {
    if (m_overlay) m_overlay->refresh();
  });
}

PresentationMode::~PresentationMode() = default;

void PresentationMode::enter() {
  if (m_active) return;
  m_active = true;
  m_state = m_window->saveState();
  m_geometry = m_window->saveGeometry();
  m_windowState = m_window->windowState();
  m_hidden.clear();
  QList<QWidget*> hide = m_hide;
  hide << m_window->menuBar() << m_window->statusBar();
  for (QToolBar* t : m_window->findChildren<QToolBar*>(Qt::FindDirectChildrenOnly)) hide << t;
  for (QDockWidget* d : m_window->findChildren<QDockWidget*>(Qt::FindDirectChildrenOnly)) hide << d;
  m_tab = -1;
  if (m_results && m_results->indexOf(m_scene) >= 0) {
    m_tab = m_results->currentIndex();
    m_results->setCurrentWidget(m_scene);
    m_tabBarVisible = !m_results->tabBar()->isHidden();
    m_results->tabBar()->hide();
  } else if (m_results) {
    hide << m_results;  // the scene sits beside the plot tabs
  }
  for (QWidget* w : hide) {
    if (w && !w->isHidden()) {
      m_hidden << w;
      w->hide();
    }
  }
  m_sceneFont = m_scene->font();
  QFont big = m_sceneFont;
  big.setPointSizeF(QFontInfo(m_sceneFont).pointSizeF() * kFontScale);
  m_scene->setFont(big);
  // Without a window manager (a bare X server, a kiosk) full screen is only a hint: cover the
  // screen ourselves first.
  if (QScreen* screen = m_window->screen()) m_window->setGeometry(screen->geometry());
  m_window->showFullScreen();
  m_overlay = new PresentationOverlay(m_scene);
  m_overlay->show();
  m_escape->setEnabled(true);
  m_tick->start();
  QTimer::singleShot(0, this, [this] {
    if (m_overlay) m_overlay->refresh();  // after the full-screen layout
  });
  emit changed(true);
}

void PresentationMode::leave() {
  if (!m_active) return;
  m_active = false;
  m_tick->stop();
  m_escape->setEnabled(false);
  delete m_overlay;
  m_scene->setFont(m_sceneFont);
  for (const QPointer<QWidget>& w : m_hidden)
    if (w) w->show();
  m_hidden.clear();
  if (m_tab >= 0) {
    m_results->tabBar()->setVisible(m_tabBarVisible);
    m_results->setCurrentIndex(m_tab);
  }
  m_window->setWindowState(m_windowState);
  if (!(m_windowState & (Qt::WindowFullScreen | Qt::WindowMaximized))) m_window->showNormal();
  m_window->restoreGeometry(m_geometry);
  m_window->restoreState(m_state);
  emit changed(false);
}

}  // namespace acumen::ide
