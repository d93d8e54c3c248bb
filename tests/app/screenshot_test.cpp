// `acumen --screenshot` as a script or a teacher uses it (issue 14 item 8, and the pictures of
// the "Done when"): the real IDE binary, run on this display, writes a PNG of the
// window at the screen's size or --size WxH, the 3D frame of the row nearest --at (not the one
// before it), exit 1 with the positioned error of an invalid `_3D` on stderr, the user's recent
// files left as they were; --compare draws both semantics; with no OpenGL at all the 3D view
// falls back to the software renderer, says so, and still shows the scene.
#include <QGuiApplication>
#include <QProcess>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QScreen>
#include <QSettings>
#include <QTemporaryDir>
#include <QtTest>
#include <cmath>

#include "app/ide/plot_view.h"
#include "tests/app/app_test_support.h"

using acumen::ide::PlotView;
using acumen::ide::testing::example;

namespace {

const QString kIde = QStringLiteral(ACUMEN_BINARY_DIR "/app/ide/acumen");

struct Outcome {
  int code = -1;
  QProcess::ExitStatus status = QProcess::CrashExit;
  QString out, err;
};

Outcome runIde(const QStringList& args,
               const QProcessEnvironment& env = QProcessEnvironment::systemEnvironment()) {
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(kIde, args);
  Outcome o;
  if (!p.waitForFinished(180000)) {
    p.kill();
    p.waitForFinished();
    return o;
  }
  o.code = p.exitCode();
  o.status = p.exitStatus();
  o.out = QString::fromUtf8(p.readAllStandardOutput());
  o.err = QString::fromUtf8(p.readAllStandardError());
  return o;
}

// The time of the 3D frame the IDE says it grabbed ("..., 3D frame at t = 2").
double frameTime(const QString& out, bool* ok) {
  const QRegularExpressionMatch m =
      QRegularExpression(QStringLiteral("3D frame at t = ([-0-9.e+]+)")).match(out);
  *ok = m.hasMatch();
  return m.hasMatch() ? m.captured(1).toDouble() : 0;
}

// bouncing_ball.acm's ball: colour [m/3, 2+sin(m), 2-m/2] with m = 10, clamped: yellow.
int yellowPixels(const QImage& img) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      n += c.red() > 170 && c.green() > 150 && c.blue() < 100;
    }
  return n;
}

int pixelsNear(const QImage& img, const QColor& want) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      const QColor c = img.pixelColor(x, y);
      n += std::abs(c.red() - want.red()) + std::abs(c.green() - want.green()) +
               std::abs(c.blue() - want.blue()) <
           40;
    }
  return n;
}

}  // namespace

class ScreenshotTest : public QObject {
  Q_OBJECT

 private slots:
  void initTestCase() {
    // The IDE's own settings file (its organisation and application names).
    QCoreApplication::setOrganizationName(QStringLiteral("Acumen"));
    QCoreApplication::setApplicationName(QStringLiteral("acumen"));
  }

  // --size and --at: the picture has that size and the 3D frame is the row nearest 2 (the
  // ball model writes a row every 0.01 s: within half a step of 2, so not 1.99).
  void sizeAndTheFrameNearestAt() {
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("ball.png"));
    Outcome o = runIde({example("bouncing_ball.acm"), QStringLiteral("--screenshot"), png,
                        QStringLiteral("--at"), QStringLiteral("2"), QStringLiteral("--size"),
                        QStringLiteral("1000x760")});
    QCOMPARE(o.status, QProcess::NormalExit);
    QVERIFY2(o.code == 0, qPrintable(o.err));
    const QImage img(png);
    QCOMPARE(img.size(), QSize(1000, 760));
    bool ok = false;
    const double t = frameTime(o.out, &ok);
    QVERIFY2(ok, qPrintable(o.out));
    QVERIFY2(std::abs(t - 2) < 0.005, qPrintable(o.out));
    QVERIFY2(yellowPixels(img) > 50, "no ball in the picture");
  }

  // Without --size the window takes the screen (Xvfb's 1600x1200, less any panels).
  void theScreensSizeByDefault() {
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("plot.png"));
    Outcome o = runIde({example("example_1bb.acm"), QStringLiteral("--screenshot"), png});
    QVERIFY2(o.code == 0, qPrintable(o.err));
    QCOMPARE(QImage(png).size(), QGuiApplication::primaryScreen()->availableGeometry().size());
    QVERIFY2(!o.out.contains(QStringLiteral("3D frame")), qPrintable(o.out));  // no _3D
  }

  // An invalid _3D: exit 1 and the diagnostic with its position on stderr; the picture is
  // still written (it shows the error).
  void anInvalid3DIsAPositionedErrorAndExit1() {
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("bad.png"));
    Outcome o = runIde({QStringLiteral(ACUMEN_SOURCE_DIR "/tests/data/golden/models/fail_kind.acm"),
                        QStringLiteral("--screenshot"), png});
    QCOMPARE(o.status, QProcess::NormalExit);
    QCOMPARE(o.code, 1);
    QVERIFY2(o.err.contains(QStringLiteral("fail_kind.acm:8:3: error: ")), qPrintable(o.err));
    QVERIFY2(o.err.contains(QStringLiteral("\"Ball\" is not a shape kind")), qPrintable(o.err));
    QVERIFY(QFileInfo::exists(png));
  }

  // Screenshot mode leaves the user's recent files (and settings) as they were.
  void recentFilesAreLeftAlone() {
    const QStringList mine = {QStringLiteral("/home/someone/model.acm")};
    {
      QSettings s;
      s.setValue(QStringLiteral("recentFiles"), mine);
      s.sync();
    }
    QTemporaryDir dir;
    Outcome o = runIde({example("bouncing_ball.acm"), QStringLiteral("--screenshot"),
                        dir.filePath(QStringLiteral("a.png")), QStringLiteral("--size"),
                        QStringLiteral("800x600")});
    QVERIFY2(o.code == 0, qPrintable(o.err));
    QSettings s;
    s.sync();
    QCOMPARE(s.value(QStringLiteral("recentFiles")).toStringList(), mine);
  }

  // --compare traditional,dopri45: the plot shows both runs' curves in their colours and
  // the 3D view both balls (the solid yellow one and its ghost).
  void compareDrawsBothSemantics() {
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("compare.png"));
    Outcome o = runIde({example("bouncing_ball.acm"), QStringLiteral("--compare"),
                        QStringLiteral("traditional,dopri45"), QStringLiteral("--screenshot"), png,
                        QStringLiteral("--at"), QStringLiteral("7.5"), QStringLiteral("--size"),
                        QStringLiteral("1400x1000")});
    QVERIFY2(o.code == 0, qPrintable(o.err));
    const QImage img(png);
    QVERIFY(!img.isNull());
    QVERIFY2(pixelsNear(img, PlotView::runColour(0)) > 300, "no traditional curve");
    QVERIFY2(pixelsNear(img, PlotView::runColour(1)) > 300, "no dopri45 curve");
    QVERIFY(yellowPixels(img) > 50);
    // Bad lists are usage errors.
    for (const char* bad : {"traditional", "traditional,traditional", "traditional,nope"}) {
      Outcome b = runIde({example("bouncing_ball.acm"), QStringLiteral("--compare"),
                          QString::fromLatin1(bad), QStringLiteral("--screenshot"), png});
      QCOMPARE(b.code, 2);
      QVERIFY2(b.err.contains(QStringLiteral("--compare")), qPrintable(b.err));
    }
  }

  // A display without any OpenGL: the view falls back to OSMesa in the helper, the IDE says
  // why, and the ball is in the picture all the same.
  void noOpenGLFallsBackToTheSoftwareRenderer() {
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("QT_XCB_GL_INTEGRATION"), QStringLiteral("none"));
    QTemporaryDir dir;
    const QString png = dir.filePath(QStringLiteral("nogl.png"));
    Outcome o = runIde(
        {example("bouncing_ball.acm"), QStringLiteral("--screenshot"), png, QStringLiteral("--at"),
         QStringLiteral("1"), QStringLiteral("--size"), QStringLiteral("1000x760")},
        env);
    QVERIFY2(o.code == 0, qPrintable(o.err));
    QVERIFY2(o.err.contains(QStringLiteral("software (OSMesa")), qPrintable(o.err));
    QVERIFY2(o.err.contains(QStringLiteral("OpenGL")), qPrintable(o.err));
    QVERIFY2(yellowPixels(QImage(png)) > 50, "no ball in the software frame");
  }
};

QTEST_MAIN(ScreenshotTest)
#include "screenshot_test.moc"
