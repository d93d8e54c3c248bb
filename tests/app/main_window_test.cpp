// The IDE end to end (issue 6): open and run models, check the views, the unsaved-changes
// dialog, clickable diagnostics, bad input, stopping, and save screenshots of the window.
#include <QAbstractItemModelTester>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileSystemModel>
#include <QLabel>
#include <QListWidget>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QStandardItemModel>
#include <QStatusBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QTextLayout>
#include <QTreeView>
#include <QtTest>

#include "app/ide/autosave.h"
#include "app/ide/code_editor.h"
#include "app/ide/console_widget.h"
#include "app/ide/file_browser.h"
#include "app/ide/highlighter.h"
#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"
#include "app/ide/table_view.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

QString dataFile(const char* name) {
  return QStringLiteral(ACUMEN_TEST_DATA "/") + name;
}

QStringList examples() {
  QStringList out;
  QDir dir(QStringLiteral(ACUMEN_SOURCE_DIR "/examples"));
  QDirIterator it(dir.path(), {QStringLiteral("*.acm")}, QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) out << it.next();
  out.sort();
  return out;
}

}  // namespace

class MainWindowTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QSettings().clear(); }

  void runsBouncingBallAndFillsEveryView() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(dataFile("bouncing_ball.acm")));
    QVERIFY(runAndWait(w));
    const RunOutcome& out = w.runner()->outcome();
    QVERIFY(out.ran);
    QVERIFY(out.completed);
    QVERIFY2(out.diagnostics.isEmpty(), qPrintable(out.diagnostics.value(0).rendered));
    // Plot: the ball's h, h', h'' are plotted (numeric columns, not _3D).
    QVERIFY(w.plotView()->seriesCount() >= 3);
    QVERIFY(w.plotView()->seriesNames().contains(QStringLiteral("(#0.1 : Ball).h")));
    // Table: endTime 5 with the default step 0.01 gives about 500 continuous rows.
    TraceTableModel* table = w.tableView()->model();
    QVERIFY(table->rowCount() > 450);
    QVERIFY(table->columnCount() > 5);
    QStringList headers;
    for (int c = 0; c < table->columnCount(); ++c)
      headers << table->headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
    QVERIFY(headers.contains(QStringLiteral("(#0.1 : Ball).h'")));
    QVERIFY(headers.contains(QStringLiteral("(#0 : Main).className")));
    // The first row shows h = 2.0 in Java formatting (11.9).
    int hCol = static_cast<int>(headers.indexOf(QStringLiteral("(#0.1 : Ball).h")));
    QCOMPARE(table->data(table->index(0, hCol), Qt::DisplayRole).toString(), QStringLiteral("2.0"));
    // 3D: one frame per row; a completed run with _3D switches to the 3D tab (10.9).
    QCOMPARE(w.sceneView()->frameCount(), table->rowCount());
    QCOMPARE(w.resultTabs()->currentWidget(), static_cast<QWidget*>(w.sceneView()));
    w.sceneView()->pause();
    w.sceneView()->seekTime(1.0);
    QVERIFY(std::abs(w.sceneView()->currentTime() - 1.0) < 0.011);
    QCOMPARE(w.sceneView()->shapeCount(), size_t(1));
    QImage frame = w.sceneView()->currentImage();
    QVERIFY(!frame.isNull());
    // The orange ball is somewhere in the picture (colour [1, 0.5, 0], lit).
    int orange = 0;
    for (int y = 0; y < frame.height(); y += 2)
      for (int x = 0; x < frame.width(); x += 2) {
        QColor c = frame.pixelColor(x, y);
        orange += c.red() > 150 && c.green() > 50 && c.green() < 170 && c.blue() < 60;
      }
    QVERIFY2(orange > 5, "no orange pixels in the 3D frame");
    saveShot(&w, QStringLiteral("bouncing_ball_3d"));
    w.resultTabs()->setCurrentWidget(w.plotView());
    QTest::qWait(50);
    saveShot(&w, QStringLiteral("bouncing_ball_plot"));
    w.resultTabs()->setCurrentWidget(w.tableView());
    QTest::qWait(50);
    saveShot(&w, QStringLiteral("bouncing_ball_table"));
    // The console ends with the timing line (newest on top).
    QVERIFY(w.console()->item(0)->text().startsWith(QStringLiteral("Time to run simulation:")));
  }

  // With many variables the plot shows the state variables (x and y, integrated), then the
  // fields that change (z), not the constants that come first in name order.
  void manyVariablesPlotTheOnesThatChange() {
    QString text = QStringLiteral("class Main(simulator)\n  private ");
    for (int i = 0; i < 20; ++i)
      text += QStringLiteral("a%1 := %1; ").arg(i, 2, 10, QLatin1Char('0'));
    text += QStringLiteral(
        "x := 0; x' := 1; y := 0; y' := 2; z := 0 end\n"
        "  simulator.endTime := 0.5;\n  z = x + y\nend\n");
    QTemporaryDir tmp;
    QString path = tmp.filePath(QStringLiteral("many.acm"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(text.toUtf8());
    f.close();
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(path));
    QVERIFY(runAndWait(w));
    QStringList names = w.plotView()->seriesNames();
    QVERIFY2(names.contains(QStringLiteral("(#0 : Main).x")), qPrintable(names.join(", ")));
    QVERIFY(names.contains(QStringLiteral("(#0 : Main).y")));
    QVERIFY(names.contains(QStringLiteral("(#0 : Main).z")));
    QCOMPARE(names, QStringList({QStringLiteral("(#0 : Main).x"), QStringLiteral("(#0 : Main).y"),
                                 QStringLiteral("(#0 : Main).z")}));
    QVERIFY(w.plotView()->readout()->text().contains(QStringLiteral("that change")));
  }

  // The editor colours each file with its own dialect's reserved words, whichever was open
  // before (the dialect comes from the parser's readFileHeader()).
  void editorColoursEachFileInItsDialect() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    // The first `word` outside a comment line is drawn in the keyword format.
    auto keywordAt = [&](const QString& word) {
      QTextDocument* doc = w.editor()->document();
      QRegularExpression re(QStringLiteral("\\b") + word + QStringLiteral("\\b"));
      QTextCursor c = doc->find(re);
      while (!c.isNull() && c.block().text().trimmed().startsWith(QStringLiteral("//")))
        c = doc->find(re, c);
      if (c.isNull()) return false;
      QTextBlock b = c.block();
      int col = c.selectionStart() - b.position();
      for (const QTextLayout::FormatRange& r : b.layout()->formats())
        if (col >= r.start && col < r.start + r.length)
          return r.format.fontWeight() == QFont::Bold &&
                 r.format.foreground() ==
                     w.highlighter()->format(Highlighter::Keyword).foreground();
      return false;
    };
    const QString examplesDir = QStringLiteral(ACUMEN_SOURCE_DIR "/examples/");
    for (int round = 0; round < 2; ++round) {
      QVERIFY(w.loadFile(examplesDir + QStringLiteral("bouncing_ball_2015.acm")));
      QCoreApplication::processEvents();
      QVERIFY(keywordAt(QStringLiteral("model")));
      QVERIFY(keywordAt(QStringLiteral("initially")));
      QVERIFY(keywordAt(QStringLiteral("always")));
      QVERIFY(keywordAt(QStringLiteral("then")));
      QVERIFY(keywordAt(QStringLiteral("noelse")));
      saveShot(&w, QStringLiteral("editor_2015_dialect"));
      QVERIFY(w.loadFile(examplesDir + QStringLiteral("bouncing_ball.acm")));
      QCoreApplication::processEvents();
      QVERIFY(keywordAt(QStringLiteral("class")));
      QVERIFY(keywordAt(QStringLiteral("private")));
      QVERIFY(keywordAt(QStringLiteral("end")));
    }
  }

  void everyExampleOpensAndRuns_data() {
    QTest::addColumn<QString>("path");
    for (const QString& p : examples()) QTest::newRow(qPrintable(QFileInfo(p).fileName())) << p;
    QTest::newRow("bouncing_ball (test data)") << dataFile("bouncing_ball.acm");
  }
  void everyExampleOpensAndRuns() {
    QFETCH(QString, path);
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(path));
    QVERIFY2(runAndWait(w, 120000), "the run did not start or did not finish");
    const RunOutcome& out = w.runner()->outcome();
    QVERIFY2(out.ran && !out.failed, qPrintable(out.diagnostics.value(0).rendered));
    QVERIFY(w.tableView()->model()->rowCount() > 0);
    QVERIFY(w.plotView()->seriesCount() > 0 || w.plotView()->variableModel()->rowCount() > 0);
    {
      RunData::Reader r(w.runner()->data());
      if (r->hasScene()) QVERIFY(w.sceneView()->frameCount() > 0);
    }
    // A model with _3D ends on its 3D tab (10.9); one without (example_1bb) on the plot.
    QTabWidget* tabs = w.resultTabs();
    if (w.sceneView()->hasFrames()) {
      QCOMPARE(tabs->currentWidget(), static_cast<QWidget*>(w.sceneView()));
    } else {
      QCOMPARE(tabs->currentWidget(), static_cast<QWidget*>(w.plotView()));
      QVERIFY(w.plotView()->seriesCount() > 0);
    }
    saveShot(&w, QStringLiteral("example_") + QFileInfo(path).completeBaseName());
  }

  void unsavedChangesDialogOffersThreeChoices() {
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(dataFile("bouncing_ball.acm")));
    w.editor()->appendPlainText(QStringLiteral("// edited"));
    QVERIFY(w.isModified());
    QString text = w.editor()->toPlainText();
    // The real dialog: press Cancel; nothing changes.
    QStringList buttons;
    QTimer::singleShot(200, [&] {
      auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget());
      QVERIFY(box);
      for (QAbstractButton* b : box->buttons()) buttons << b->text();
      saveShot(box, QStringLiteral("unsaved_changes_dialog"));
      box->button(QMessageBox::Cancel)->click();
    });
    w.newFile();
    QVERIFY(buttons.contains(QStringLiteral("Save and continue")));
    QVERIFY(buttons.contains(QStringLiteral("Discard and continue")));
    QCOMPARE(w.editor()->toPlainText(), text);
    QVERIFY(w.isModified());
    // Discard: the buffer is replaced.
    w.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
    w.newFile();
    QVERIFY(w.editor()->toPlainText().isEmpty());
    QVERIFY(w.currentFile().isEmpty());
    // Save: the file on disk gets the edit.
    QTemporaryDir tmp;
    QString copy = tmp.filePath(QStringLiteral("ball.acm"));
    QVERIFY(QFile::copy(dataFile("bouncing_ball.acm"), copy));
    QVERIFY(w.loadFile(copy));
    w.editor()->appendPlainText(QStringLiteral("// saved edit"));
    w.setSaveChoiceForTests(MainWindow::SaveChoice::Save);
    w.newFile();
    QFile f(copy);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readAll().contains("// saved edit"));
  }

  void clickOnErrorSelectsItsRange() {
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(dataFile("fail_syntax.acm")));
    QVERIFY(!runAndWait(w));  // static errors: nothing runs
    ConsoleWidget* console = w.console();
    QListWidgetItem* error = nullptr;
    for (int i = 0; i < console->count() && !error; ++i)
      if (console->item(i)->data(ConsoleWidget::kKindRole).toInt() == ConsoleWidget::Error &&
          console->item(i)->data(ConsoleWidget::kBeginRole).toInt() >= 0)
        error = console->item(i);
    QVERIFY(error);
    QVERIFY(error->text().contains(QStringLiteral(":3:")));  // the error is on line 3
    w.editor()->moveCursor(QTextCursor::Start);
    QRect r = console->visualItemRect(error);
    QTest::mouseClick(console->viewport(), Qt::LeftButton, {}, r.center());
    QTextCursor c = w.editor()->textCursor();
    QCOMPARE(c.selectionStart(), error->data(ConsoleWidget::kBeginRole).toInt());
    QCOMPARE(c.blockNumber(), 2);  // line 3
    // The editor also marks it, and hovering shows the message.
    QVERIFY(!w.editor()->diagnostics().isEmpty());
    QVERIFY(!w.editor()->diagnosticAt(c.selectionStart()).isEmpty());
    saveShot(&w, QStringLiteral("syntax_error"));
  }

  void liveCheckMarksErrorsAfterTyping() {
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(dataFile("bouncing_ball.acm")));
    QTRY_VERIFY_WITH_TIMEOUT(w.editor()->diagnostics().isEmpty(), 5000);
    QTextCursor c(w.editor()->document());
    c.movePosition(QTextCursor::End);
    c.insertText(QStringLiteral("\nclass Broken( end"));
    // Re-checked about 500 ms after typing stops.
    QTRY_VERIFY_WITH_TIMEOUT(!w.editor()->diagnostics().isEmpty(), 5000);
    QVERIFY(w.editor()->diagnostics().first().error);
  }

  void failingRunKeepsRowsAndShowsError() {
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(dataFile("fail_runtime.acm")));
    QVERIFY(runAndWait(w));
    const RunOutcome& out = w.runner()->outcome();
    QVERIFY(out.ran);
    QVERIFY(out.failed);
    QVERIFY(!out.diagnostics.isEmpty());
    // x' = 1 from 0: the error comes when x > 1, after about 100 rows.
    QVERIFY(w.tableView()->model()->rowCount() > 90);
    QVERIFY(w.console()->errorCount() >= 1);
    QVERIFY(out.diagnostics.first().hasRange);
    saveShot(&w, QStringLiteral("runtime_error"));
  }

  void stopEndsTheRun_data() {
    QTest::addColumn<QString>("file");
    QTest::newRow("long continuous run") << dataFile("forever.acm");
    QTest::newRow("discrete phase that never settles") << dataFile("unsettled.acm");
  }
  void stopEndsTheRun() {
    QFETCH(QString, file);
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(file));
    QSignalSpy done(w.runner(), &RunController::finished);
    w.runOrPause();
    QCOMPARE(w.runner()->state(), RunController::State::Running);
    QVERIFY(w.editor()->isReadOnly());
    QVERIFY(!w.semanticsMenu()->isEnabled());
    QTest::qWait(300);
    if (!done.isEmpty()) return;  // the unsettled model may already have hit its bound
    // The latency itself (< 100 ms) is measured by bench/ide_responsiveness_bench: a timed
    // assertion here failed on a loaded machine. Here: Stop ends the run, and the IDE is back.
    w.stop();
    QVERIFY(done.wait(10000));
    QCOMPARE(w.runner()->state(), RunController::State::Idle);
    QVERIFY(!w.editor()->isReadOnly());
    QVERIFY(w.semanticsMenu()->isEnabled());
  }

  void pauseStepResume() {
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(dataFile("forever.acm")));
    w.step();  // starts a run paused after one row
    QCOMPARE(w.runner()->state(), RunController::State::Paused);
    QTRY_COMPARE_WITH_TIMEOUT(w.tableView()->model()->rowCount(), 1, 2000);
    w.step();
    QTRY_COMPARE_WITH_TIMEOUT(w.tableView()->model()->rowCount(), 2, 2000);
    QTest::qWait(100);
    QCOMPARE(w.tableView()->model()->rowCount(), 2);  // stays paused
    w.runOrPause();                                   // resume
    QCOMPARE(w.runner()->state(), RunController::State::Running);
    QTRY_VERIFY_WITH_TIMEOUT(w.tableView()->model()->rowCount() > 50, 5000);
    w.runOrPause();  // pause
    QCOMPARE(w.runner()->state(), RunController::State::Paused);
    w.stop();
    QTRY_COMPARE_WITH_TIMEOUT(w.runner()->state(), RunController::State::Idle, 2000);
  }

  void closingWhileRunningStopsCleanly() {
    auto* w = new MainWindow;
    w->show();
    QVERIFY(w->loadFile(dataFile("forever.acm")));
    w->runOrPause();
    QTest::qWait(100);
    QVERIFY(w->runner()->isActive());
    w->setSaveChoiceForTests(MainWindow::SaveChoice::Discard);  // answers "stop and exit" too
    QVERIFY(w->close());
    QCOMPARE(w->runner()->state(), RunController::State::Idle);
    delete w;
  }

  void badInputNeverCrashes() {
    MainWindow w;
    w.show();
    QVERIFY(!w.loadFile(QStringLiteral("/nonexistent/model.acm")));
    QVERIFY(w.console()->item(0)->text().contains(QStringLiteral("does not exist")));
    QVERIFY(!w.loadFile(QStringLiteral(ACUMEN_TEST_DATA)));  // a folder
    QTemporaryDir tmp;
    QString locked = tmp.filePath(QStringLiteral("locked.acm"));
    {
      QFile f(locked);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("class Main(simulator) end");
    }
    QFile::setPermissions(locked, QFileDevice::WriteOwner);
    if (QFileInfo(locked).isReadable()) QSKIP("running as root: cannot make a file unreadable");
    QVERIFY(!w.loadFile(locked));
  }

  void garbageModelsDoNotCrash() {
    MainWindow w;
    w.show();
    const QStringList inputs = {QString(),
                                QStringLiteral("class"),
                                QStringLiteral("((((((((((("),
                                QString(5000, QLatin1Char('[')),
                                QStringLiteral("class Main(s) x := \"unclosed"),
                                QStringLiteral("/* never closed"),
                                QStringLiteral("\u00e9\u00e9\u00e9 := #")};
    for (const QString& text : inputs) {
      w.setSaveChoiceForTests(MainWindow::SaveChoice::Discard);
      w.newFile();
      w.editor()->setPlainText(text);
      runAndWait(w, 10000);
      QCOMPARE(w.runner()->state(), RunController::State::Idle);
      w.checkNow();
    }
    QTest::qWait(200);
  }

  void tenMegabyteFileOpensColoured() {
    QTemporaryDir tmp;
    QString big = tmp.filePath(QStringLiteral("big.acm"));
    {
      QFile f(big);
      QVERIFY(f.open(QIODevice::WriteOnly));
      QByteArray chunk =
          "class C(a) private x := 1.5; x' := 0 end /* comment\n  still */ "
          "x' = -x + sin(pi * a); // line\nend\n";
      while (f.size() < 10 * 1024 * 1024) f.write(chunk);
    }
    MainWindow w;
    w.show();
    // How long it takes is bench/ide_responsiveness_bench's (3-4 s on a busy 2-core machine);
    // here: it opens, is coloured, and typing re-highlights only what changed.
    QVERIFY(w.loadFile(big));
    qApp->processEvents();
    // The lines on screen have their colours; the comment state is right far down the file.
    QTRY_VERIFY(!w.editor()->document()->firstBlock().layout()->formats().isEmpty());
    QTextBlock deep = w.editor()->document()->findBlockByNumber(100000);
    QVERIFY(deep.isValid());
    QVERIFY(Highlighter::endsInBlockComment(
        deep.previous()));  // "/* comment" is open at the end of that line
    QVERIFY(!Highlighter::endsInBlockComment(deep));
    // One keystroke: the text has it, and the far-down comment state is still right.
    QTest::keyClicks(w.editor(), QStringLiteral("x"));
    QVERIFY(w.editor()->document()->firstBlock().text().startsWith(QLatin1Char('x')));
    QVERIFY(Highlighter::endsInBlockComment(deep.previous()));
  }

  // print (DIALECT-2015 5.3) writes to the console, at most RunController::kMaxPrints lines.
  void printOutputReachesTheConsole() {
    QTemporaryDir tmp;
    QString path = tmp.filePath(QStringLiteral("p.acm"));
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(
          "model Main(simulator) =\ninitially x = 0\n"
          "always x = print(\"x is \", 42), simulator.endTime+ = 30\n");
    }
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(path));
    QVERIFY(runAndWait(w));
    QTest::qWait(100);  // the queued console lines
    int printed = 0;
    bool capped = false;
    for (int i = 0; i < w.console()->count(); ++i) {
      QString t = w.console()->item(i)->text();
      printed += t == QStringLiteral("x is 42");
      capped |= t.startsWith(QStringLiteral("(print: "));
    }
    // 30 s at the default step 0.01 prints about 3000 times: the console shows the first ones.
    QCOMPARE(printed, RunController::kMaxPrints - 1);
    QVERIFY(capped);
  }

  void semanticsMenuListsTheRegistry() {
    MainWindow w;
    QList<QAction*> items;
    for (QAction* a : w.semanticsMenu()->actions())
      if (a->isCheckable()) items << a;
    QVector<SemanticsEntry> reg = RunController::semanticsList();
    QCOMPARE(items.size(), reg.size() + 1);  // "From the File" first
    QVERIFY(reg.size() >= 3);
    int checked = 0;
    for (QAction* a : items) checked += a->isChecked();
    QCOMPARE(checked, 1);
    QVERIFY(items.front()->isChecked());
    QCOMPARE(w.semanticsId(), QString());  // the file decides
    QVERIFY(w.selectSemantics(reg.last().id));
    QCOMPARE(w.semanticsId(), reg.last().id);
    QVERIFY(w.statusBar()->findChildren<QLabel*>().size() > 0);
    bool shown = false;
    for (QLabel* l : w.statusBar()->findChildren<QLabel*>())
      shown |= l->text().contains(reg.last().name);
    QVERIFY(shown);
  }

  // Before a run, the status bar names the semantics the run will use: the file's
  // #semantics line, else its dialect's default.
  void statusBarNamesTheSemanticsTheRunWillUse() {
    MainWindow w;
    w.show();
    QTemporaryDir tmp;
    auto write = [&](const QString& name, const QByteArray& text) {
      QString path = tmp.filePath(name);
      QFile f(path);
      f.open(QIODevice::WriteOnly);
      f.write(text);
      return path;
    };
    QString m2015 = write(QStringLiteral("a.acm"),
                          "model Main(simulator) =\ninitially x = 0, x' = 1\nalways x' = 1\n");
    QString m2013 = write(QStringLiteral("b.acm"), "class Main(simulator)\nend\n");
    QString directive = write(QStringLiteral("c.acm"),
                              "#semantics \"2014 Reference\"\nmodel Main(simulator) =\n"
                              "initially x = 0, x' = 1\nalways x' = 1\n");
    QVERIFY(w.loadFile(m2015));
    QTRY_COMPARE(w.semanticsLabel()->text(),
                 QStringLiteral("Semantics: Reference 2015 (from the file)"));
    QCOMPARE(w.effectiveSemanticsId(), QStringLiteral("reference-2015"));
    QVERIFY(w.loadFile(m2013));
    QTRY_COMPARE(w.semanticsLabel()->text(),
                 QStringLiteral("Semantics: Traditional (2013) (from the file)"));
    QVERIFY(w.loadFile(directive));
    QTRY_COMPARE(w.semanticsLabel()->text(),
                 QStringLiteral("Semantics: Reference 2014 (from the file)"));
    // A choice in the menu wins over the file's.
    QVERIFY(w.selectSemantics(QStringLiteral("rk4")));
    QCOMPARE(w.semanticsLabel()->text(), QStringLiteral("Semantics: Runge-Kutta 4 (fixed step)"));
    QCOMPARE(w.effectiveSemanticsId(), QStringLiteral("rk4"));
  }

  void itemModelsPassTheTester() {
    MainWindow w;
    w.show();
    // A short run (about 100 rows): the tester re-checks the whole model at every insertion.
    QVERIFY(w.loadFile(dataFile("fail_runtime.acm")));
    QAbstractItemModelTester tableTester(w.tableView()->model(),
                                         QAbstractItemModelTester::FailureReportingMode::QtTest);
    QAbstractItemModelTester plotTester(w.plotView()->variableModel(),
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
    QVERIFY(runAndWait(w));  // rows and columns stream in while the testers watch
    QVERIFY(w.tableView()->model()->rowCount() > 90);
    QVERIFY(w.plotView()->variableModel()->rowCount() > 0);
    // Unticking an object removes all its series; ticking it again brings them back.
    QStandardItemModel* vars = w.plotView()->variableModel();
    QStandardItem* main = nullptr;
    for (int i = 0; i < vars->rowCount(); ++i)
      if (vars->item(i)->text().contains(QStringLiteral("Main"))) main = vars->item(i);
    QVERIFY(main);
    int before = w.plotView()->seriesCount();
    int mainBefore = 0;  // the default choice plots some of Main's fields
    for (const QString& n : w.plotView()->seriesNames())
      mainBefore += n.startsWith(QStringLiteral("(#0 : Main)"));
    QVERIFY(mainBefore > 0);
    main->setCheckState(Qt::Unchecked);
    std::function<int(QStandardItem*)> leaves = [&](QStandardItem* it) {
      if (it->rowCount() == 0) return 1;
      int n = 0;
      for (int i = 0; i < it->rowCount(); ++i) n += leaves(it->child(i));
      return n;
    };
    QVERIFY(leaves(main) >= 5);  // x, x', y and the two elements of v
    QCOMPARE(w.plotView()->seriesCount(), before - mainBefore);
    main->setCheckState(Qt::Checked);
    QCOMPARE(w.plotView()->seriesCount(), before - mainBefore + leaves(main));
    w.reset();
    QCOMPARE(w.tableView()->model()->rowCount(), 0);
  }

  void crashRecoveryFindsOrphans() {
    QDir dir(Autosave::folder());
    // A mirror left by a process that is gone (pid 999999999 does not exist).
    QString orphan = dir.filePath(QStringLiteral("session-999999999.acm"));
    {
      QFile f(orphan);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write("class Main(simulator) end");
      QFile o(orphan + QStringLiteral(".origin"));
      QVERIFY(o.open(QIODevice::WriteOnly));
      o.write("/tmp/lost.acm");
    }
    QList<OrphanSession> found = Autosave::orphans();
    bool seen = false;
    for (const OrphanSession& s : found)
      if (s.backupPath == orphan) {
        seen = true;
        QCOMPARE(s.originalPath, QStringLiteral("/tmp/lost.acm"));
        Autosave::discard(s);
      }
    QVERIFY(seen);
    QVERIFY(!QFile::exists(orphan));
    // This process's own mirror is never an orphan.
    Autosave a;
    QVERIFY(a.mirror(QStringLiteral("x"), QString()));
    for (const OrphanSession& s : Autosave::orphans())
      QVERIFY(!s.backupPath.endsWith(
          QStringLiteral("-%1.acm").arg(QCoreApplication::applicationPid())));
    a.clearMirror();
    // A run writes a time-stamped backup (11.11), only when the text changed.
    QVERIFY(!a.writeBackup(QStringLiteral("class Main(simulator) end")).isEmpty());
    QVERIFY(a.writeBackup(QStringLiteral("class Main(simulator) end")).isEmpty());
  }
};

QTEST_MAIN(MainWindowTest)
#include "main_window_test.moc"
