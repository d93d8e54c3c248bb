// Frames per second of the IDE's 3D view on the quadcopter example (issue 14 item 1), under
// the display it runs on (xvfb-run -a -s "-screen 0 1600x1200x24" for llvmpipe): the OpenGL
// surface (an OSG viewer in a QOpenGLWidget) against the software image path (OSMesa frames
// from acumen-cli-render serve, the only path the IDE had before). Both draw the same frames
// at the same view size. Two numbers per path:
//  * "drawn": frames per second when every frame is drawn and shown as fast as possible
//    (seek to the next row, repaint the view synchronously);
//  * "playback": frames shown per second of wall time while the view plays the run at 10x
//    (the playback timer ticks at 30 Hz, so 30 is the ceiling).
// Usage: scene_view_fps_bench [FRAMES]
#include <QApplication>
#include <QElapsedTimer>
#include <QSettings>
#include <QTabWidget>
#include <QTimer>
#include <cstdio>
#include <cstdlib>

#include "app/ide/main_window.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"

using namespace acumen::ide;

namespace {

struct Rates {
  double drawn = 0, playback = 0;
  QString renderer;
};

void waitIdle(MainWindow& w) {
  while (w.runner()->isActive()) QApplication::processEvents(QEventLoop::AllEvents, 20);
  for (int i = 0; i < 10; ++i) QApplication::processEvents();
}

Rates measure(Renderer r, int frames) {
  SceneView::setDefaultRenderer(r);
  MainWindow w;
  w.resize(1400, 950);
  w.show();
  QApplication::processEvents();
  if (!w.loadFile(QStringLiteral(ACUMEN_SOURCE_DIR "/examples/quadcopter.acm"))) {
    std::fprintf(stderr, "cannot open the quadcopter example\n");
    std::exit(1);
  }
  w.runOrPause();
  waitIdle(w);
  SceneView* v = w.sceneView();
  v->pause();
  w.resultTabs()->setCurrentWidget(v);
  for (int i = 0; i < 10; ++i) QApplication::processEvents();
  Rates out;
  out.renderer = v->rendererDescription();
  const int n = std::min(frames, v->frameCount());
  v->seekFrame(0);
  v->canvas()->repaint();
  QElapsedTimer t;
  t.start();
  for (int k = 0; k < n; ++k) {
    v->seekFrame(k);
    v->canvas()->repaint();
  }
  out.drawn = n / (t.nsecsElapsed() * 1e-9);
  // Playback: count the frames the view moves to in 3 s of wall time at 10x.
  int shown = 0;
  QObject::connect(v, &SceneView::timeChanged, [&shown] { ++shown; });
  v->setSpeed(10);
  v->seekFrame(0);
  shown = 0;
  v->play();
  t.restart();
  while (t.elapsed() < 3000 && v->isPlaying()) QApplication::processEvents();
  out.playback = shown / (t.nsecsElapsed() * 1e-9);
  v->pause();
  w.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QCoreApplication::setApplicationName(QStringLiteral("acumen-bench"));
  qputenv("ACUMEN_NO_DIALOGS", "1");
  const int frames = argc > 1 ? std::atoi(argv[1]) : 200;
  const Rates gl = measure(Renderer::Auto, frames);
  const Rates sw = measure(Renderer::Software, frames);
  std::printf("quadcopter, 3D view of a 1400x950 window\n");
  std::printf("  %-40s drawn %7.1f fps  playback %5.1f fps\n", qPrintable(gl.renderer), gl.drawn,
              gl.playback);
  std::printf("  %-40s drawn %7.1f fps  playback %5.1f fps\n", qPrintable(sw.renderer), sw.drawn,
              sw.playback);
  std::printf("  ratio (OpenGL / software image path): drawn %.2f, playback %.2f\n",
              gl.drawn / sw.drawn, gl.playback / sw.playback);
  return 0;
}
