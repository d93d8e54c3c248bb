// acumen: the IDE. `acumen [FILE] [--run] [--semantics ID] [--compare ID,ID...] [--screenshot
// OUT.png --at T --size WxH]`. With --screenshot it opens FILE, runs it (under every semantics
// of --compare at once, as Semantics > Compare with... does), seeks the 3D view to the frame
// nearest T (default: the last), grabs the whole window (the screen's size, or WxH) to
// OUT.png, says on stdout what it wrote (size, the time of the 3D frame) and quits (exit 0 on
// success, 1 when a run failed, including an invalid _3D, 2 on a usage error). It leaves
// recent files, settings and backups untouched.
#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QScreen>
#include <QTimer>
#include <algorithm>
#include <cstdio>

#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"

using acumen::ide::MainWindow;
using acumen::ide::Renderer;
using acumen::ide::SceneView;

namespace {

// The command line; main() parses it twice at most: under a QCoreApplication for the flags that
// only print (so `acumen --help` works without a display), then under the QApplication.
struct CommandLine {
  QCommandLineParser parser;
  QCommandLineOption run{QStringLiteral("run"), QStringLiteral("Run the model after opening it.")};
  QCommandLineOption semantics{QStringLiteral("semantics"),
                               QStringLiteral("Semantics to select (see the Semantics menu)."),
                               QStringLiteral("id")};
  QCommandLineOption shot{QStringLiteral("screenshot"),
                          QStringLiteral("Save a picture of the window to this PNG and quit."),
                          QStringLiteral("out.png")};
  QCommandLineOption at{QStringLiteral("at"),
                        QStringLiteral("Simulated time shown in the 3D view for --screenshot "
                                       "(default: the end of the run)."),
                        QStringLiteral("T")};
  QCommandLineOption size{QStringLiteral("size"),
                          QStringLiteral("Window size for --screenshot (default: the screen's)."),
                          QStringLiteral("WxH")};
  QCommandLineOption compare{
      QStringLiteral("compare"),
      QStringLiteral("Run under two or more semantics at once (Semantics > Compare with...), "
                     "the first the main run, e.g. traditional,dopri45."),
      QStringLiteral("ids")};
  QCommandLineOption software3d{
      QStringLiteral("software-3d"),
      QStringLiteral("Draw the 3D view with the software renderer (OSMesa, in the helper "
                     "acumen-cli-render) instead of the desktop's OpenGL.")};

  CommandLine() {
    parser.setApplicationDescription(QStringLiteral("Acumen: modelling and simulation IDE"));
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument(QStringLiteral("file"),
                                 QStringLiteral("The model to open (.acm)."));
    parser.addOptions({run, semantics, compare, shot, at, size, software3d});
  }
};

void nameApplication() {
  QCoreApplication::setApplicationName(QStringLiteral("acumen"));
  QCoreApplication::setOrganizationName(QStringLiteral("Acumen"));
  QCoreApplication::setApplicationVersion(QStringLiteral(ACUMEN_VERSION));
}

// --help, --help-all, -h, -?, --version, -v: answered before any display is opened.
bool onlyPrints(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    if (a == "--") break;
    if (a == "-h" || a == "-?" || a == "--help" || a == "--help-all" || a == "-v" ||
        a == "--version")
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  if (onlyPrints(argc, argv)) {
    QCoreApplication app(argc, argv);
    nameApplication();
    CommandLine cli;
    cli.parser.process(app);  // prints and exits
    return 0;
  }
#ifdef Q_OS_LINUX
  // Without a display Qt aborts with a plugin dump; say what is missing instead.
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM") && qEnvironmentVariableIsEmpty("DISPLAY") &&
      qEnvironmentVariableIsEmpty("WAYLAND_DISPLAY")) {
    std::fprintf(stderr,
                 "acumen: no display to open the IDE on (DISPLAY and WAYLAND_DISPLAY are not "
                 "set); acumen-cli checks, runs and renders models without one\n");
    return 2;
  }
#endif
  QApplication app(argc, argv);
  nameApplication();
  CommandLine line;
  QCommandLineParser& cli = line.parser;
  const QCommandLineOption &run = line.run, &semantics = line.semantics, &shot = line.shot,
                           &at = line.at, &size = line.size;
  cli.process(app);

  const QStringList files = cli.positionalArguments();
  const bool scripted = cli.isSet(shot);
  if ((cli.isSet(run) || scripted) && files.isEmpty()) {
    std::fprintf(stderr, "acumen: --run and --screenshot need a FILE\n");
    return 2;
  }
  bool atOk = true;
  double atTime = cli.isSet(at) ? cli.value(at).toDouble(&atOk) : -1;
  if (!atOk) {
    std::fprintf(stderr, "acumen: --at needs a number, not '%s'\n", qPrintable(cli.value(at)));
    return 2;
  }
  QSize windowSize;
  if (cli.isSet(size)) {
    const QStringList wh = cli.value(size).split(QLatin1Char('x'));
    bool okW = false, okH = false;
    if (wh.size() == 2) windowSize = QSize(wh[0].toInt(&okW), wh[1].toInt(&okH));
    if (!okW || !okH || windowSize.width() < 200 || windowSize.height() < 150 ||
        windowSize.width() > 8192 || windowSize.height() > 8192) {
      std::fprintf(stderr, "acumen: --size needs WxH between 200x150 and 8192x8192, not '%s'\n",
                   qPrintable(cli.value(size)));
      return 2;
    }
  }
  if (scripted) qputenv("ACUMEN_NO_DIALOGS", "1");
  if (cli.isSet(line.software3d))
    acumen::ide::SceneView::setDefaultRenderer(acumen::ide::Renderer::Software);

  MainWindow window;
  window.setScripted(scripted);
  if (scripted) {
    QScreen* screen = QGuiApplication::primaryScreen();
    window.resize(windowSize.isValid() ? windowSize
                  : screen             ? screen->availableGeometry().size()
                                       : QSize(1600, 1000));
  }
  if (cli.isSet(semantics) && cli.isSet(line.compare)) {
    std::fprintf(stderr, "acumen: --semantics and --compare exclude each other\n");
    return 2;
  }
  if (cli.isSet(semantics) && !window.selectSemantics(cli.value(semantics))) {
    std::fprintf(stderr, "acumen: unknown semantics '%s'\n", qPrintable(cli.value(semantics)));
    return 2;
  }
  if (cli.isSet(line.compare)) {
    const QStringList ids = cli.value(line.compare).split(QLatin1Char(','), Qt::SkipEmptyParts);
    if (!window.compareWith(ids)) {
      std::fprintf(stderr,
                   "acumen: --compare needs two or more distinct semantics ids (see the "
                   "Semantics menu), not '%s'\n",
                   qPrintable(cli.value(line.compare)));
      return 2;
    }
  }
  window.show();
  if (!files.isEmpty() && !window.loadFile(files.first())) {
    if (scripted) {
      std::fprintf(stderr, "acumen: cannot open %s\n", qPrintable(files.first()));
      return 1;
    }
  }
  if (!cli.isSet(run) && !scripted) return app.exec();

  int exitCode = 0;
  // The picture, once every run (the compared ones too) has ended.
  auto grabWhenIdle = [&] {
    auto* poll = new QTimer(&window);
    poll->setInterval(20);
    QObject::connect(poll, &QTimer::timeout, &window, [&, poll] {
      const QVector<acumen::ide::RunController*> others = window.compareRunners();
      if (std::any_of(others.begin(), others.end(),
                      [](const acumen::ide::RunController* r) { return r->isActive(); }))
        return;
      poll->stop();
      poll->deleteLater();
      const QStringList ids = window.comparedSemantics();
      for (int k = 0; k < others.size(); ++k) {
        const auto& out = others[k]->outcome();
        if (out.ran && !out.failed && out.diagnostics.isEmpty()) continue;
        exitCode = 1;
        for (const auto& d : out.diagnostics)
          std::fprintf(stderr, "[%s] %s\n", qPrintable(ids.value(k + 1)),
                       qPrintable(d.rendered.trimmed()));
      }
      acumen::ide::SceneView* scene = window.sceneView();
      // The picture shows editor, plot and 3D scene together when there is a scene.
      if (scene->hasFrames()) window.setSceneBesidePlot(true);
      // The frame nearest --at, else the last one (where playback ends; a 2013 model's
      // first frame is empty, its _3D fields still at their initial []).
      if (atTime >= 0)
        scene->seekTime(atTime);
      else if (scene->hasFrames())
        scene->seekFrame(scene->frameCount() - 1);
      const bool frames = scene->hasFrames();
      window.plotView()->setTimeCursor(frames ? scene->currentTime() : std::max(0.0, atTime));
      if (frames && !scene->usesOpenGL() && SceneView::defaultRenderer() != Renderer::Software)
        std::fprintf(stderr, "acumen: %s\n", qPrintable(scene->rendererDescription()));
      // Let the layout settle and the views repaint before grabbing.
      QTimer::singleShot(300, &window, [&] {
        QString out = cli.value(shot);
        QDir().mkpath(QFileInfo(out).absolutePath());
        const QPixmap picture = window.grab();
        if (!picture.save(out, "PNG")) {
          std::fprintf(stderr, "acumen: cannot write %s\n", qPrintable(out));
          exitCode = 1;
        } else {
          const QSize px = picture.size();
          std::printf("acumen: wrote %s (%dx%d)", qPrintable(out), px.width(), px.height());
          if (window.sceneView()->hasFrames())
            std::printf(", 3D frame at t = %.10g", window.sceneView()->currentTime());
          std::printf("\n");
          std::fflush(stdout);
        }
        window.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
        app.exit(exitCode);
      });
    });
    poll->start();
  };
  QTimer::singleShot(0, &window, [&] {
    window.runToEnd([&](bool ok) {
      if (!scripted) return;
      if (!ok) {
        exitCode = 1;
        for (const auto& d : window.runner()->outcome().diagnostics)
          std::fprintf(stderr, "%s\n", qPrintable(d.rendered.trimmed()));
      }
      grabWhenIdle();
    });
  });
  return app.exec();
}
