// acumen (the IDE binary) from a terminal without a display (issue 17 item 3): --help and
// --version print and exit 0 before any display is opened (they aborted with exit 134); a
// start without a display says so and exits 2 instead of aborting in Qt's platform plugin.
#include <QProcess>
#include <QProcessEnvironment>
#include <QtTest>

namespace {

const QString kIde = QStringLiteral(ACUMEN_BINARY_DIR "/app/ide/acumen");

struct Outcome {
  int code = -1;
  QProcess::ExitStatus status = QProcess::CrashExit;
  QString out, err;
};

Outcome runHeadless(const QStringList& args) {
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"})
    env.remove(QString::fromLatin1(v));
  QProcess p;
  p.setProcessEnvironment(env);
  p.start(kIde, args);
  Outcome o;
  if (!p.waitForFinished(30000)) {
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

}  // namespace

class StartupTest : public QObject {
  Q_OBJECT

 private slots:
  void helpWorksWithoutADisplay() {
    for (const char* flag : {"--help", "-h"}) {
      Outcome o = runHeadless({QString::fromLatin1(flag)});
      QCOMPARE(o.status, QProcess::NormalExit);
      QCOMPARE(o.code, 0);
      QVERIFY2(o.out.contains(QStringLiteral("Usage:")), qPrintable(o.out + o.err));
      QVERIFY(o.out.contains(QStringLiteral("--screenshot <out.png>")));
      QVERIFY(o.out.contains(QStringLiteral("The model to open (.acm).")));
    }
  }

  void versionWorksWithoutADisplay() {
    for (const char* flag : {"--version", "-v"}) {
      Outcome o = runHeadless({QString::fromLatin1(flag)});
      QCOMPARE(o.status, QProcess::NormalExit);
      QCOMPARE(o.code, 0);
      QCOMPARE(o.out.trimmed(), QStringLiteral("acumen " ACUMEN_VERSION));
    }
  }

  void startingWithoutADisplayIsAClearError() {
    Outcome o = runHeadless({});
    QCOMPARE(o.status, QProcess::NormalExit);  // not SIGABRT
    QCOMPARE(o.code, 2);
    QVERIFY2(o.err.contains(QStringLiteral("acumen: no display to open the IDE on")),
             qPrintable(o.err));
  }
};

QTEST_GUILESS_MAIN(StartupTest)
#include "startup_test.moc"
