// The IDE never loses work (issue 17 item 6), seen as the user sees it:
// * an IDE killed with SIGKILL while its user types offers, at the next start, the text typed
//   up to the last autosave tick (and not what came after it);
// * a save to a read-only folder, to a full disk or over a file another program changed shows a
//   dialog saying so, and the text stays in the editor, still marked unsaved.
// Read-only and full file systems are small tmpfs mounts in a private mount namespace when the
// test runs as root (so nothing leaks to the machine); otherwise the read-only case uses a
// chmod 0555 folder and the full-disk case is skipped.
#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <QApplication>
#include <QDir>
#include <QFile>
#include <QMessageBox>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>
#include <cstdio>

#include "app/ide/autosave.h"
#include "app/ide/code_editor.h"
#include "app/ide/main_window.h"

using namespace acumen::ide;

namespace {

bool gPrivateMounts = false;  // root in a mount namespace of its own: tmpfs mounts allowed

const QString kTypedBeforeTick = QStringLiteral("class Main(simulator)\nprivate x := 0 end\n");
const QString kTypedAfterTick = QStringLiteral("x := x + 1\nend\n");

QString readAll(const QString& path) {
  QFile f(path);
  return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

bool writeAll(const QString& path, const QByteArray& bytes) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

// Types `text` key by key, Return for each newline (QTest knows no key for '\n').
void type(QWidget* w, const QString& text) {
  const QStringList lines = text.split(QLatin1Char('\n'));
  for (qsizetype i = 0; i < lines.size(); ++i) {
    if (i > 0) QTest::keyClick(w, Qt::Key_Return);
    QTest::keyClicks(w, lines[i]);
  }
}

// The crashing IDE: types, waits for the autosave tick to mirror the text, types more, says
// so on stdout and runs until the test kills it.
int crashingIde(int argc, char** argv) {
  QApplication app(argc, argv);
  MainWindow w;
  w.show();
  if (!QTest::qWaitForWindowExposed(&w)) return 3;
  w.editor()->setFocus();
  type(w.editor(), kTypedBeforeTick);
  const QString mirror = Autosave::folder() +
                         QStringLiteral("/session-%1.acm").arg(QCoreApplication::applicationPid());
  QElapsedTimer clock;
  clock.start();
  while (readAll(mirror) != kTypedBeforeTick) {  // the tick comes within 5 s of the first key
    if (clock.elapsed() > 30000) return 4;
    QTest::qWait(20);
  }
  std::printf("tick\n");
  type(w.editor(), kTypedAfterTick);
  std::printf("typed\n");
  std::fflush(stdout);
  return app.exec();
}

// Answers the next modal dialog: records its text and presses the button named `button`
// (or the first button whose role is `role` when the name is empty).
class DialogAnswer : public QObject {
 public:
  explicit DialogAnswer(QString button) : m_button(std::move(button)) {
    connect(&m_timer, &QTimer::timeout, this, [this] { poll(); });
    m_timer.start(30);
  }
  QString text;       // the message and the informative text
  bool seen = false;  // a dialog was answered

 private:
  void poll() {
    auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
    if (!box || seen) return;
    text = box->text() + QLatin1Char('\n') + box->informativeText();
    seen = true;
    for (QAbstractButton* b : box->buttons())
      if (b->text().remove(QLatin1Char('&')) == m_button) {
        b->click();
        return;
      }
    box->reject();
  }
  QString m_button;
  QTimer m_timer;
};

// File > Save, as the user chooses it (the action behind the menu entry and Ctrl+S; Xvfb has
// no window manager to make the window active for the shortcut).
void pressSave(MainWindow& w) {
  for (QAction* a : w.findChildren<QAction*>())
    if (a->shortcut() == QKeySequence(QKeySequence::Save)) {
      a->trigger();
      return;
    }
  QFAIL("no Save action");
}

bool mountTmpfs(const QString& dir, const char* options, unsigned long flags = 0) {
  return ::mount("tmpfs", QFile::encodeName(dir).constData(), "tmpfs", flags, options) == 0;
}

}  // namespace

class RecoveryTest : public QObject {
  Q_OBJECT

 private slots:
  void init() {
    QVERIFY(m_autosave.isValid());
    qputenv("ACUMEN_AUTOSAVE_DIR", QFile::encodeName(m_autosave.path()));
    qunsetenv("ACUMEN_NO_DIALOGS");  // these tests look at the dialogs themselves
    for (const OrphanSession& o : Autosave::orphans()) Autosave::discard(o);
  }

  void killedIdeOffersTheTextOfTheLastAutosaveTick() {
    QProcess ide;
    ide.setProcessChannelMode(QProcess::ForwardedErrorChannel);
    ide.start(QCoreApplication::applicationFilePath(), {QStringLiteral("--crashing-ide")});
    QVERIFY(ide.waitForStarted());
    QByteArray said;
    QElapsedTimer clock;
    clock.start();
    while (!said.contains("typed") && clock.elapsed() < 60000) {
      ide.waitForReadyRead(200);
      said += ide.readAllStandardOutput();
      QVERIFY2(ide.state() == QProcess::Running, said.constData());
    }
    QVERIFY2(said.contains("tick\ntyped"), said.constData());
    ::kill(static_cast<pid_t>(ide.processId()), SIGKILL);
    QVERIFY(ide.waitForFinished(10000));
    QCOMPARE(ide.exitStatus(), QProcess::CrashExit);
    QCOMPARE(Autosave::orphans().size(), 1);

    // The next start offers the text; Yes puts it in the editor, unsaved.
    DialogAnswer answer(QStringLiteral("Yes"));
    MainWindow w;
    w.show();
    QTRY_VERIFY_WITH_TIMEOUT(answer.seen, 10000);
    QVERIFY2(answer.text.contains(QStringLiteral("Acumen did not exit cleanly last time")),
             qPrintable(answer.text));
    QVERIFY(answer.text.contains(QStringLiteral("an untitled model")));
    QTRY_COMPARE(w.editor()->toPlainText(), kTypedBeforeTick);  // not the text after the tick
    QVERIFY(w.isModified());
    QVERIFY(w.windowTitle().contains(QLatin1Char('*')));
    QCOMPARE(Autosave::orphans().size(), 0);  // offered once
    w.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
  }

  void saveToAReadOnlyFolderSaysWhyAndKeepsTheText() {
    QTemporaryDir dir;
    const QString folder = dir.path() + QStringLiteral("/ro");
    QVERIFY(QDir().mkpath(folder));
    const QString file = folder + QStringLiteral("/model.acm");
    const QByteArray original = "class Main(simulator) private x := 0 end end\n";
    if (gPrivateMounts) {
      QVERIFY(mountTmpfs(folder, "size=64k"));
      QVERIFY(writeAll(file, original));
      QVERIFY(::mount("tmpfs", QFile::encodeName(folder).constData(), "tmpfs",
                      MS_REMOUNT | MS_RDONLY, "size=64k") == 0);
    } else {
      if (geteuid() == 0) QSKIP("root without a mount namespace: permissions cannot stop it");
      QVERIFY(writeAll(file, original));
      QVERIFY(QFile::setPermissions(folder, QFile::ReadOwner | QFile::ExeOwner));
      QVERIFY(QFile::setPermissions(file, QFile::ReadOwner));
    }
    expectFailedSave(file, original,
                     gPrivateMounts ? QStringLiteral("is on a read-only file system")
                                    : QStringLiteral("permission denied"));
    if (gPrivateMounts) QVERIFY(::umount(QFile::encodeName(folder).constData()) == 0);
    QFile::setPermissions(folder, QFile::ReadOwner | QFile::WriteOwner | QFile::ExeOwner);
  }

  void saveToAFullDiskSaysWhyAndKeepsTheText() {
    QTemporaryDir dir;
    const QString folder = dir.path() + QStringLiteral("/full");
    QVERIFY(QDir().mkpath(folder));
    const QString file = folder + QStringLiteral("/model.acm");
    const QByteArray original = "class Main(simulator) private x := 0 end end\n";
    if (gPrivateMounts) {
      QVERIFY(mountTmpfs(folder, "size=64k"));
      QVERIFY(writeAll(file, original));
      QFile filler(folder + QStringLiteral("/filler"));  // the rest of the disk
      QVERIFY(filler.open(QIODevice::WriteOnly));
      const QByteArray block(4096, 'x');
      while (filler.write(block) == block.size() && filler.flush()) {
      }
    } else {
      QSKIP("a full disk needs a small tmpfs, which needs root (a mount namespace of our own)");
    }
    expectFailedSave(file, original, QStringLiteral("the disk is full"),
                     QString(200000, QLatin1Char('y')));
    QVERIFY(::umount(QFile::encodeName(folder).constData()) == 0);
  }

  void saveOverAFileChangedByAnotherProgramAsks() {
    QTemporaryDir dir;
    const QString file = dir.path() + QStringLiteral("/model.acm");
    QVERIFY(writeAll(file, "class Main(simulator) private x := 0 end end\n"));
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(file));
    w.editor()->moveCursor(QTextCursor::End);
    w.editor()->setFocus();
    type(w.editor(), QStringLiteral("// mine\n"));
    const QString mine = w.editor()->toPlainText();
    // Another program writes the file (with a later time stamp, as editors do).
    const QByteArray theirs = "class Main(simulator) private y := 1 end end\n";
    QVERIFY(writeAll(file, theirs));
    {
      QFile f(file);
      QVERIFY(f.open(QIODevice::ReadWrite));
      QVERIFY(f.setFileTime(QDateTime::currentDateTime().addSecs(5),
                            QFileDevice::FileModificationTime));
    }

    {  // Cancel: both kept
      DialogAnswer answer(QStringLiteral("Cancel"));
      pressSave(w);
      QTRY_VERIFY(answer.seen);
      QVERIFY2(answer.text.contains(QStringLiteral("was changed on disk by another program")),
               qPrintable(answer.text));
      QCOMPARE(readAll(file).toUtf8(), theirs);
      QCOMPARE(w.editor()->toPlainText(), mine);
      QVERIFY(w.isModified());
    }
    {  // Overwrite: the editor's text wins, and is saved
      DialogAnswer answer(QStringLiteral("Overwrite"));
      pressSave(w);
      QTRY_VERIFY(answer.seen);
      QTRY_COMPARE(readAll(file), mine);
      QVERIFY(!w.isModified());
    }
    // Saved by us: the next save does not ask.
    type(w.editor(), QStringLiteral("// more\n"));
    DialogAnswer none(QStringLiteral("Cancel"));
    pressSave(w);
    QTest::qWait(300);
    QVERIFY(!none.seen);
    QCOMPARE(readAll(file), w.editor()->toPlainText());
  }

 private:
  // Opens `file`, types, saves with Ctrl+S and expects the failure dialog naming `reason`,
  // the text still in the editor and marked unsaved, and the file on disk as it was.
  void expectFailedSave(const QString& file, const QByteArray& original, const QString& reason,
                        const QString& extra = QString()) {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(file));
    w.editor()->moveCursor(QTextCursor::End);
    w.editor()->setFocus();
    type(w.editor(), QStringLiteral("// typed\n"));
    if (!extra.isEmpty()) w.editor()->insertPlainText(extra);
    const QString text = w.editor()->toPlainText();
    DialogAnswer answer(QStringLiteral("OK"));
    pressSave(w);
    QTRY_VERIFY(answer.seen);
    QVERIFY2(answer.text.contains(QStringLiteral("Cannot save ") + file), qPrintable(answer.text));
    if (!reason.isEmpty()) QVERIFY2(answer.text.contains(reason), qPrintable(answer.text));
    QVERIFY(answer.text.contains(QStringLiteral("Your text is still in the editor")));
    QCOMPARE(w.editor()->toPlainText(), text);
    QVERIFY(w.isModified());
    QCOMPARE(readAll(file).toUtf8(), original);
    w.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
  }

  QTemporaryDir m_autosave;
};

int main(int argc, char** argv) {
  if (argc > 1 && qstrcmp(argv[1], "--crashing-ide") == 0) return crashingIde(argc, argv);
  // Before any thread exists: a mount namespace of our own, where tmpfs mounts stay private.
  if (geteuid() == 0 && !qEnvironmentVariableIsSet("RECOVERY_TEST_NO_MOUNTS") &&
      unshare(CLONE_NEWNS) == 0 && ::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) == 0)
    gPrivateMounts = true;
  QApplication app(argc, argv);
  RecoveryTest test;
  return QTest::qExec(&test, argc, argv);
}

#include "recovery_test.moc"
