// The 3D view as the user sees it (issue 14 items 1 and 4): the scene graph drawn with the
// desktop's OpenGL in a QOpenGLWidget (llvmpipe under Xvfb), the software path (OSMesa in the
// helper process) when it is forced, both showing the same scene, and the runs of "Compare
// with..." drawn as ghosted copies in the run's colour beside the solid main run.
#include <QCheckBox>
#include <QLabel>
#include <QOpenGLWidget>
#include <QSettings>
#include <QTemporaryDir>
#include <QToolButton>
#include <QtTest>
#include <algorithm>
#include <cmath>

#include "app/ide/console_widget.h"
#include "app/ide/icons.h"
#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"
#include "render/scene_graph.h"
#include "tests/app/app_test_support.h"

using namespace acumen;
using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

// The yellow ball of bouncing_ball.acm: colour [m/3, 2+sin(m), 2-m/2] clamped = [1, 1, 0].
bool yellow(QColor c) {
  return c.red() > 170 && c.green() > 150 && c.blue() < 100;
}

// Centroid of the yellow pixels; false when there are fewer than `min`.
bool yellowCentroid(const QImage& img, QPointF& at, int min = 20) {
  double sx = 0, sy = 0;
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (yellow(img.pixelColor(x, y))) {
        sx += x;
        sy += y;
        ++n;
      }
  if (n < min) return false;
  at = QPointF(sx / n, sy / n);
  return true;
}

// The sphere of a run's frame nearest t (its centre in model coordinates).
bool sphereAt(const RunController* r, double t, scene::Vec3& centre, double* frameTime = nullptr) {
  RunData::Reader d(r->data());
  if (!d || d->rowCount() == 0) return false;
  int best = 0;
  for (int k = 0; k < d->rowCount(); ++k)
    if (std::abs(d->time(k) - t) < std::abs(d->time(best) - t)) best = k;
  scene::Scene s;
  std::string error;
  if (!d->sceneAt(best, s, &error)) return false;
  if (frameTime) *frameTime = d->time(best);
  for (const scene::Shape& sh : s.shapes)
    if (sh.kind == scene::ShapeKind::Sphere) {
      centre = sh.position;
      return true;
    }
  return false;
}

// Where the view draws a model point (default camera framed by the view's fit, no orbit).
QPointF project(const SceneView* v, const scene::Vec3& p, QSize px) {
  const double aspect = double(px.width()) / px.height();
  const osg::Matrixd m =
      render::viewMatrix(scene::Camera{}, &v->framing(), aspect) * render::projectionMatrix(aspect);
  const osg::Vec3d ndc = osg::Vec3d(p[0], p[1], p[2]) * m;
  return QPointF((ndc.x() + 1) / 2 * px.width(), (1 - ndc.y()) / 2 * px.height());
}

// A model of one Thing whose `_3D` is `scene` (the Thing has a clock t for its time).
QString writeModel(const QTemporaryDir& dir, const QString& name, const QString& scene) {
  const QString path = dir.filePath(name);
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write(QStringLiteral("class Thing()\n"
                         "  private t := 0; t' := 1; _3D := [] end\n"
                         "  t' = 1;\n"
                         "  _3D = %1\n"
                         "end\n"
                         "class Main(simulator)\n"
                         "  private a := create Thing() end\n"
                         "  simulator.endTime := 1\n"
                         "end\n")
              .arg(scene)
              .toUtf8());
  return path;
}

void runBall(MainWindow& w) {
  w.resize(1400, 950);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QVERIFY(w.loadFile(example("bouncing_ball.acm")));
  QVERIFY(runAll(w));
  QVERIFY(w.sceneView()->hasFrames());
  w.resultTabs()->setCurrentWidget(w.sceneView());
  w.sceneView()->pause();
  QTest::qWait(50);
}

}  // namespace

class SceneViewTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    QSettings().clear();
    SceneView::setDefaultRenderer(Renderer::Auto);
  }

  // Under Xvfb the system's GL is Mesa's llvmpipe: the view is a QOpenGLWidget and what it
  // draws (read back from its framebuffer) shows the ball where the camera puts it.
  void theViewDrawsWithTheDesktopsOpenGL() {
    MainWindow w;
    runBall(w);
    SceneView* v = w.sceneView();
    QVERIFY2(v->usesOpenGL(), qPrintable(v->rendererDescription()));
    QVERIFY(qobject_cast<QOpenGLWidget*>(v->canvas()));
    QVERIFY2(v->rendererDescription().startsWith(QStringLiteral("OpenGL")),
             qPrintable(v->rendererDescription()));
    v->seekTime(1.0);
    QImage img = v->currentImage();
    QVERIFY(!img.isNull());
    QCOMPARE(img.size(), v->canvas()->size() * v->canvas()->devicePixelRatioF());
    QPointF seen, expected;
    QVERIFY2(yellowCentroid(img, seen), "no yellow ball in the OpenGL frame");
    scene::Vec3 c;
    QVERIFY(sphereAt(w.runner(), v->currentTime(), c));
    expected = project(v, c, img.size());
    QVERIFY2(std::hypot(seen.x() - expected.x(), seen.y() - expected.y()) < 4,
             qPrintable(QStringLiteral("ball at %1,%2, expected %3,%4")
                            .arg(seen.x())
                            .arg(seen.y())
                            .arg(expected.x())
                            .arg(expected.y())));
    // Multisampled: the widget's framebuffer has samples (as GL reports it), and the ball's
    // rim has pixels blended between its yellow and the grey behind it (r = g, blue between
    // the two; the red and blue bars beside it blend to other colours).
    QVERIFY2(v->rendererDescription().contains(QStringLiteral("x multisampled")),
             qPrintable(v->rendererDescription()));
    const int cy = int(seen.y()), cx = int(seen.x());
    const int ballBlue = img.pixelColor(cx, cy).blue();
    int mixed = 0;
    for (int y = std::max(0, cy - 20); y < std::min(img.height(), cy + 20); ++y)
      for (int x = std::max(0, cx - 20); x < std::min(img.width(), cx + 20); ++x) {
        const QColor p = img.pixelColor(x, y);
        mixed += std::abs(p.red() - p.green()) < 12 && p.blue() > ballBlue + 30 &&
                 p.blue() < p.red() - 15;
      }
    QVERIFY2(mixed >= 4, qPrintable(QStringLiteral("%1 blended rim pixels").arg(mixed)));
    // Orbit (a drag) moves the picture; Fit (Home) brings back the same frame.
    QTest::mousePress(v->canvas(), Qt::LeftButton, {}, QPoint(100, 100));
    QTest::mouseMove(v->canvas(), QPoint(160, 110));
    QTest::mouseRelease(v->canvas(), Qt::LeftButton, {}, QPoint(160, 110));
    QPointF moved;
    QVERIFY(yellowCentroid(v->currentImage(), moved, 5));
    QVERIFY(std::hypot(moved.x() - seen.x(), moved.y() - seen.y()) > 5);
    v->resetCamera();
    QPointF back;
    QVERIFY(yellowCentroid(v->currentImage(), back));
    QVERIFY(std::hypot(back.x() - seen.x(), back.y() - seen.y()) < 1.5);
    saveShot(&w, QStringLiteral("scene_view_opengl"));
  }

  // No GL (forced here, as --software-3d does): the software path draws the same scene with
  // OSMesa in acumen-cli-render; the ball is where the OpenGL view draws it.
  void theSoftwarePathDrawsTheSameScene() {
    QPointF gl;
    {
      MainWindow w;
      runBall(w);
      w.sceneView()->seekTime(1.0);
      QVERIFY(yellowCentroid(w.sceneView()->currentImage(), gl));
    }
    SceneView::setDefaultRenderer(Renderer::Software);
    MainWindow w;
    runBall(w);
    SceneView* v = w.sceneView();
    QVERIFY(!v->usesOpenGL());
    QVERIFY(!qobject_cast<QOpenGLWidget*>(v->canvas()));
    QVERIFY2(v->rendererDescription().contains(QStringLiteral("software")),
             qPrintable(v->rendererDescription()));
    v->seekTime(1.0);
    QImage img = v->currentImage();
    QVERIFY2(!img.isNull(), qPrintable(v->lastError()));
    QCOMPARE(v->shapeCount(), size_t(4));  // the ball and three bars
    QPointF sw;
    QVERIFY2(yellowCentroid(img, sw), "no yellow ball in the software frame");
    QVERIFY2(std::hypot(sw.x() - gl.x(), sw.y() - gl.y()) < 2,
             qPrintable(QStringLiteral("software ball at %1,%2, OpenGL at %3,%4")
                            .arg(sw.x())
                            .arg(sw.y())
                            .arg(gl.x())
                            .arg(gl.y())));
    // Frame export works on this path too.
    QTemporaryDir dir;
    QString error;
    QCOMPARE(v->exportFrames(dir.path(), 2, false, &error), 21);
    QVERIFY(QImage(dir.filePath(QStringLiteral("frame_00002.png"))).size() == img.size());
    saveShot(&w, QStringLiteral("scene_view_software"));
  }

  // Fit, as the user reaches it: after an orbit, the Fit button and the Home key (with the
  // view focused) each bring the ball back to where the framed camera draws it; the Fit
  // button's icon is not the plot's Reset Zoom icon (they looked alike).
  void theFitButtonAndTheHomeKeyFrameTheRunAgain() {
    MainWindow w;
    runBall(w);
    SceneView* v = w.sceneView();
    v->seekTime(1.0);
    QPointF framed;
    QVERIFY(yellowCentroid(v->currentImage(), framed));
    auto orbit = [&] {
      QTest::mousePress(v->canvas(), Qt::LeftButton, {}, QPoint(100, 100));
      QTest::mouseMove(v->canvas(), QPoint(180, 140));
      QTest::mouseRelease(v->canvas(), Qt::LeftButton, {}, QPoint(180, 140));
      QPointF moved;
      QVERIFY(yellowCentroid(v->currentImage(), moved, 5));
      QVERIFY(std::hypot(moved.x() - framed.x(), moved.y() - framed.y()) > 5);
    };
    auto backToFramed = [&](const char* how) {
      QPointF back;
      QVERIFY2(yellowCentroid(v->currentImage(), back), how);
      QVERIFY2(std::hypot(back.x() - framed.x(), back.y() - framed.y()) < 1.5, how);
    };
    auto* fit = v->findChild<QToolButton*>(QStringLiteral("fitButton"));
    QVERIFY(fit && fit->isVisible());
    orbit();
    QTest::mouseClick(fit, Qt::LeftButton);
    backToFramed("the Fit button");
    orbit();
    // The key works in the active window with the view focused (as after a click into it).
    w.activateWindow();
    QVERIFY(QTest::qWaitForWindowActive(&w));
    v->canvas()->setFocus();
    QTest::keyClick(v->canvas(), Qt::Key_Home);
    backToFramed("the Home key");
    auto* reset = w.plotView()->findChild<QToolButton*>(QStringLiteral("resetZoomButton"));
    QVERIFY(reset);
    const QImage a = fit->icon().pixmap(24, 24).toImage(),
                 b = reset->icon().pixmap(24, 24).toImage();
    QVERIFY(!a.isNull() && !b.isNull());
    QVERIFY2(a != b, "Fit and Reset Zoom have the same icon");
  }

  // The grid: ticking it draws lines on the ground plane, below the scene (pixels change in
  // the lower half of the view, where the floor is, and nothing on the ball).
  void theGridIsDrawnUnderTheScene() {
    MainWindow w;
    runBall(w);
    SceneView* v = w.sceneView();
    v->seekTime(1.0);
    const QImage without = v->currentImage();
    QVERIFY(!v->gridVisible());
    QCheckBox* grid = nullptr;
    for (QCheckBox* c : v->findChildren<QCheckBox*>())
      if (c->text() == QStringLiteral("Grid")) grid = c;
    QVERIFY(grid && grid->isVisible());
    QTest::mouseClick(grid, Qt::LeftButton);
    QVERIFY(v->gridVisible());
    const QImage with = v->currentImage();
    QCOMPARE(with.size(), without.size());
    int changed = 0;
    for (int y = 0; y < with.height(); ++y)
      for (int x = 0; x < with.width(); ++x) changed += with.pixel(x, y) != without.pixel(x, y);
    QVERIFY2(changed > with.width(), qPrintable(QString::number(changed)));
    QPointF a, b;
    QVERIFY(yellowCentroid(without, a));
    QVERIFY(yellowCentroid(with, b));
    QVERIFY(std::hypot(a.x() - b.x(), a.y() - b.y()) < 0.5);  // the same camera
    saveShot(v, QStringLiteral("scene_view_grid"));
  }

  // Bad input: a run that shows no shapes, or a scene too large to frame, keeps the default
  // camera and says why under the view (and still draws); a NaN position is the positioned
  // error of the `_3D` line in the console and in place of the view, and the run stops.
  void unframableScenesUseTheDefaultCameraAndSayWhy() {
    QTemporaryDir dir;
    MainWindow w;
    w.resize(1200, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    SceneView* v = w.sceneView();
    struct Case {
      const char* file;
      const char* scene;
      const char* why;
    };
    for (const Case& c : {Case{"empty.acm", "[]", "Default camera: the run shows no shapes"},
                          Case{"huge.acm", "[\"Sphere\", [0,0,0], 10^12, [1,1,0], [0,0,0]]",
                               "Default camera: the scene is too large to frame"}}) {
      const QString path =
          writeModel(dir, QString::fromLatin1(c.file), QString::fromLatin1(c.scene));
      QVERIFY(w.loadFile(path));
      QVERIFY(runAll(w));
      w.resultTabs()->setCurrentWidget(v);
      v->pause();
      QVERIFY2(v->hasFrames(), c.file);
      QVERIFY(!v->framing().ok);
      QVERIFY2(v->info()->text().contains(QString::fromLatin1(c.why)),
               qPrintable(v->info()->text()));
      QVERIFY(v->info()->isVisible());
      QVERIFY2(!v->currentImage().isNull(), c.file);  // the default camera still draws
      QVERIFY(v->canvas()->isVisible());
    }
    const QString nan =
        writeModel(dir, QStringLiteral("nan.acm"),
                   QStringLiteral("[\"Sphere\", [0/0,0,0], 0.1, [1,0,0], [0,0,0]]"));
    QVERIFY(w.loadFile(nan));
    QVERIFY(runAll(w));
    QVERIFY(w.runner()->outcome().failed);
    bool positioned = false;
    for (int i = 0; i < w.console()->count(); ++i) {
      const QListWidgetItem* item = w.console()->item(i);
      positioned |= item->text().contains(QStringLiteral("nan.acm:4:3")) &&
                    item->text().contains(QStringLiteral("the position must be finite")) &&
                    item->data(ConsoleWidget::kBeginRole).toInt() >= 0;
    }
    QVERIFY2(positioned, "no positioned _3D error in the console");
    saveShot(&w, QStringLiteral("scene_view_nan_error"));
    // A run whose first frame shows nothing yet (2013: the _3D fields start as []): one step
    // gives the default camera and its reason; once the run goes on to its end the fit
    // succeeds and the reason goes (it stayed under the view, stale).
    QVERIFY(w.loadFile(example("bouncing_ball.acm")));
    QSignalSpy rows(w.runner(), &RunController::rowsAppended);
    w.step();
    QVERIFY(rows.wait(10000));
    QTest::qWait(50);
    QCOMPARE(v->frameCount(), 1);
    QVERIFY2(v->info()->text().contains(QStringLiteral("Default camera: the run shows no shapes")),
             qPrintable(v->info()->text()));
    QVERIFY(runAll(w));  // resumes
    QVERIFY(v->frameCount() > 1000);
    QVERIFY(v->framing().ok);
    QCOMPARE(v->info()->text(), QStringLiteral("%1 frames").arg(v->frameCount()));
  }

  // Compare with...: at a time where traditional's and dopri45's balls are at different
  // heights, the solid (main run) and the ghosted ball (blue-tinted) are drawn each where its
  // run puts it, and the legend says which is which.
  void comparedRunsAreGhostsInTheSameScene() {
    MainWindow w;
    w.resize(1400, 950);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(example("bouncing_ball.acm")));
    QVERIFY(w.compareWith({QStringLiteral("traditional"), QStringLiteral("dopri45")}));
    QVERIFY(runAll(w));
    SceneView* v = w.sceneView();
    w.resultTabs()->setCurrentWidget(v);
    v->pause();
    QCOMPARE(v->ghostCount(), 1);
    QVERIFY(v->legend()->isVisible());
    QVERIFY(v->legend()->text().contains(QStringLiteral("traditional")));
    QVERIFY(v->legend()->text().contains(QStringLiteral("dopri45")));
    QVERIFY(v->legend()->text().contains(PlotView::runColour(1).name()));
    // The time in the second half where the two heights differ most.
    const RunController* other = w.compareRunners().front();
    double bestT = -1, bestGap = 0;
    for (double t = 5; t <= 9.5; t += 0.05) {
      scene::Vec3 a, b;
      QVERIFY(sphereAt(w.runner(), t, a));
      QVERIFY(sphereAt(other, t, b));
      if (std::abs(a[2] - b[2]) > bestGap) bestGap = std::abs(a[2] - b[2]), bestT = t;
    }
    QVERIFY2(bestGap > 0.5, qPrintable(QString::number(bestGap)));
    v->seekTime(bestT);
    const QImage img = v->currentImage();
    QVERIFY(!img.isNull());
    QCOMPARE(v->shapeCount(), size_t(8));  // 4 shapes, twice
    scene::Vec3 solid, ghost;
    QVERIFY(sphereAt(w.runner(), v->currentTime(), solid));
    QVERIFY(sphereAt(other, v->currentTime(), ghost));
    const QPointF ps = project(v, solid, img.size()), pg = project(v, ghost, img.size());
    QVERIFY(std::abs(ps.y() - pg.y()) > 30);  // far apart on the screen
    const QColor atSolid = img.pixelColor(ps.toPoint()), atGhost = img.pixelColor(pg.toPoint());
    QVERIFY2(yellow(atSolid), qPrintable(atSolid.name()));
    // The ghost: translucent (not the solid yellow), tinted toward dopri45's blue, and not
    // the background beside it.
    const QColor beside = img.pixelColor((pg + QPointF(60, 0)).toPoint());
    QVERIFY2(!yellow(atGhost) && atGhost.blue() > atGhost.red() + 15,
             qPrintable(atGhost.name() + " beside " + beside.name()));
    QVERIFY2(std::abs(atGhost.blue() - beside.blue()) + std::abs(atGhost.red() - beside.red()) > 30,
             qPrintable(atGhost.name() + " beside " + beside.name()));
    saveShot(&w, QStringLiteral("scene_view_compare_ghosts"));
    // Ending the comparison removes the ghosts and the legend.
    QVERIFY(w.selectSemantics(QStringLiteral("traditional")));
    QCOMPARE(v->ghostCount(), 0);
    QVERIFY(!v->legend()->isVisible());
    v->seekTime(bestT);
    QCOMPARE(v->shapeCount(), size_t(4));
  }
};

QTEST_MAIN(SceneViewTest)
#include "scene_view_test.moc"
