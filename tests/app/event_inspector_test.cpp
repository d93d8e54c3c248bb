// The Events panel (issue 14 item 5) as the user sees it: the rows of the bouncing ball's
// impacts (time, object, guard with its line, h' before and after), the Zeno/chattering
// warning, the filter by object and class, a click selecting the guard in the editor and
// moving the time cursor, and a million events staying responsive.
#include <QComboBox>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QRegularExpression>
#include <QTableView>
#include <QTemporaryDir>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/event_inspector.h"
#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

QString cell(EventTableModel* m, int row, int col) {
  return m->data(m->index(row, col), Qt::DisplayRole).toString();
}

// The tooltip of a cell: for the assignments, every digit of the values.
QString tip(EventTableModel* m, int row, int col) {
  return m->data(m->index(row, col), Qt::ToolTipRole).toString();
}

// The values of "f = BEFORE -> AFTER" (one assignment).
QStringList values(const QString& assignment, const QString& field) {
  if (!assignment.startsWith(field + QStringLiteral(" = "))) return {};
  return assignment.mid(field.size() + 3).split(QStringLiteral(" \u2192 "));
}

QString writeModel(QTemporaryDir& dir, const QString& text) {
  QString path = dir.filePath(QStringLiteral("model.acm"));
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write(text.toUtf8());
  return path;
}

}  // namespace

class EventInspectorTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QSettings().clear(); }

  void bouncingBallImpactsAreListed() {
    MainWindow w;
    w.resize(1400, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(QStringLiteral(ACUMEN_TEST_DATA "/bouncing_ball.acm")));
    QVERIFY(w.selectSemantics(QStringLiteral("traditional")));
    QVERIFY(runAndWait(w));
    EventInspector* ins = w.eventInspector();
    EventTableModel* m = ins->model();
    QVERIFY(m->rowCount() > 5);
    // The first event: Main sets simulator.endTime (no guard) at time 0; the row names the
    // object written.
    QCOMPARE(cell(m, 0, EventTableModel::Object), QStringLiteral("#0.0 : Simulator"));
    QCOMPARE(cell(m, 0, EventTableModel::Guard), QStringLiteral("(no guard)"));
    QCOMPARE(cell(m, 0, EventTableModel::Assignments), QStringLiteral("endTime = 10.0 \u2192 5.0"));
    // The ball's events only.
    QComboBox* f = ins->filter();
    f->setCurrentIndex(f->findText(QStringLiteral("#0.1 : Ball")));
    // The first impact: a fall of 2 m takes sqrt(2 * 2 / 9.81) = 0.639 s; with the step 0.01
    // the guard h < 0 first holds at 0.64.
    QVERIFY2(std::abs(cell(m, 0, EventTableModel::Time).toDouble() - 0.64) < 0.011,
             qPrintable(cell(m, 0, EventTableModel::Time)));
    QCOMPARE(cell(m, 0, EventTableModel::Object), QStringLiteral("#0.1 : Ball"));
    QCOMPARE(cell(m, 0, EventTableModel::Guard), QStringLiteral("line 8: if h < 0 && h' < 0"));
    // h' before the impact is about -sqrt(2 g h0) = -6.26, after it 0.7 times that, positive.
    // The cell shows six significant digits; the tooltip every digit.
    QString a = cell(m, 0, EventTableModel::Assignments);
    QVERIFY2(a.startsWith(QStringLiteral("h' = -6.")), qPrintable(a));
    QStringList shown = values(a, QStringLiteral("h'"));
    QCOMPARE(shown.size(), 2);
    for (const QString& v : shown)
      QVERIFY2(v.count(QRegularExpression(QStringLiteral("[0-9]"))) <= 6, qPrintable(a));
    QStringList parts = values(tip(m, 0, EventTableModel::Assignments), QStringLiteral("h'"));
    QCOMPARE(parts.size(), 2);
    QVERIFY(std::abs(parts[1].toDouble() + 0.7 * parts[0].toDouble()) < 1e-9);
    QVERIFY(std::abs(shown[0].toDouble() - parts[0].toDouble()) <
            1e-5 * std::abs(parts[0].toDouble()));
    // The ball ends up chattering on the floor: the inspector says so.
    QVERIFY(ins->warnings()->isVisible());
    QVERIFY2(ins->warnings()->text().contains(QStringLiteral("Chattering")) ||
                 ins->warnings()->text().contains(QStringLiteral("Zeno")),
             qPrintable(ins->warnings()->text()));
    QVERIFY(ins->summary()->text().contains(QString::number(m->rowCount())));

    // A click on the third event selects the guard in the editor and moves the time cursor.
    QSignalSpy activated(ins, &EventInspector::eventActivated);
    QRect r = ins->table()->visualRect(m->index(2, EventTableModel::Guard));
    QTest::mouseClick(ins->table()->viewport(), Qt::LeftButton, {}, r.center());
    QVERIFY(!activated.isEmpty());
    double t = cell(m, 2, EventTableModel::Time).toDouble();
    QCOMPARE(w.editor()->textCursor().selectedText(), QStringLiteral("h < 0 && h' < 0"));
    QVERIFY(std::abs(w.sceneView()->currentTime() - t) < 0.011);
    QVERIFY2(std::abs(w.plotView()->canvas()->timeCursor() - t) < 0.011,
             qPrintable(QString::number(w.plotView()->canvas()->timeCursor())));
    QDir().mkpath(QStringLiteral(ACUMEN_SCREENSHOT_DIR));
    w.grab().save(QStringLiteral(ACUMEN_SCREENSHOT_DIR "/event_inspector.png"));

    // Filters: by class, by object, and back to all.
    int byClass = f->findText(QStringLiteral("class Ball"));
    int byObject = f->findText(QStringLiteral("#0.1 : Ball"));
    QVERIFY(byClass > 0 && byObject > 0);
    int ball = m->rowCount();
    f->setCurrentIndex(byClass);
    QCOMPARE(m->rowCount(), ball);
    f->setCurrentIndex(0);
    QCOMPARE(m->rowCount(), ball + 1);  // and Main's
  }

  // examples/bouncing_ball.acm: the impact is an assignment of the bouncing_ball to its
  // mass_1d's field (`m.p' := -0.9 * m.p'`). The row names the object written, and the guard
  // is found in the class that holds the assignment. First impact: a fall of 3 m takes
  // sqrt(2 * 3 / 9.81) = 0.782 s, so the guard first holds at 0.79 with the step 0.01.
  void aGuardOfAnotherClassIsFound() {
    MainWindow w;
    w.resize(1400, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(QStringLiteral(ACUMEN_SOURCE_DIR "/examples/bouncing_ball.acm")));
    QVERIFY(w.selectSemantics(QStringLiteral("traditional")));
    QVERIFY(runAndWait(w));
    EventTableModel* m = w.eventInspector()->model();
    QComboBox* f = w.eventInspector()->filter();
    f->setCurrentIndex(f->findText(QStringLiteral("#0.1.0 : mass_1d")));
    QVERIFY(m->rowCount() > 5);
    QVERIFY2(std::abs(cell(m, 0, EventTableModel::Time).toDouble() - 0.785) < 0.011,
             qPrintable(cell(m, 0, EventTableModel::Time)));
    for (int row = 0; row < m->rowCount(); ++row)
      QCOMPARE(cell(m, row, EventTableModel::Guard),
               QStringLiteral("line 38: if m.p < 0 && m.p' < 0"));
    QStringList hv = values(tip(m, 0, EventTableModel::Assignments), QStringLiteral("p'"));
    QCOMPARE(hv.size(), 2);
    QVERIFY(std::abs(hv[1].toDouble() + 0.9 * hv[0].toDouble()) < 1e-9);
    QVERIFY2(std::abs(hv[0].toDouble() + std::sqrt(2 * 9.81 * 3)) < 0.1, qPrintable(hv[0]));
  }

  // Reference 2014 and 2015 report their discrete steps too (a 2015 file's default): the
  // same impacts, each h' with its value before and after.
  void referenceSemanticsListTheirEvents() {
    for (const QString& sem :
         {QStringLiteral("reference-2015"), QStringLiteral("reference-2014")}) {
      MainWindow w;
      w.show();
      QVERIFY(w.loadFile(QStringLiteral(ACUMEN_TEST_DATA "/bouncing_ball.acm")));
      QVERIFY(w.selectSemantics(sem));
      QVERIFY(runAndWait(w));
      QVERIFY(w.runner()->outcome().completed);
      EventTableModel* m = w.eventInspector()->model();
      QComboBox* f = w.eventInspector()->filter();
      f->setCurrentIndex(f->findText(QStringLiteral("#0.1 : Ball")));
      QVERIFY2(m->rowCount() > 5, qPrintable(sem));
      QVERIFY2(std::abs(cell(m, 0, EventTableModel::Time).toDouble() - 0.64) < 0.011,
               qPrintable(sem + ": " + cell(m, 0, EventTableModel::Time)));
      QCOMPARE(cell(m, 0, EventTableModel::Guard), QStringLiteral("line 8: if h < 0 && h' < 0"));
      QString a = tip(m, 0, EventTableModel::Assignments);
      QVERIFY2(a.startsWith(QStringLiteral("h' = -6.")), qPrintable(sem + ": " + a));
      QStringList parts = values(a, QStringLiteral("h'"));
      QCOMPARE(parts.size(), 2);
      QVERIFY(std::abs(parts[1].toDouble() + 0.7 * parts[0].toDouble()) < 1e-9);
      f->setCurrentIndex(0);
      QCOMPARE(cell(m, 0, EventTableModel::Assignments),
               QStringLiteral("endTime = 10.0 \u2192 5.0"));
    }
  }

  // Two objects of two classes: the filter shows one of them only.
  void filterByObjectAndClass() {
    QTemporaryDir dir;
    QString path =
        writeModel(dir, QStringLiteral("class Tick(p)\n  private n := 0; t := 0; t' := 1 end\n"
                                       "  t' = 1;\n  if t > p  n := n + 1; t := 0 end\nend\n"
                                       "class Tock(p)\n  private m := 0; s := 0; s' := 1 end\n"
                                       "  s' = 1;\n  if s > p  m := m + 1; s := 0 end\nend\n"
                                       "class Main(simulator)\n  private a := create Tick(0.1); "
                                       "b := create Tock(0.25); c := create Tick(0.5) end\n"
                                       "  simulator.endTime := 2\nend\n"));
    MainWindow w;
    w.show();
    QVERIFY(w.loadFile(path));
    QVERIFY(w.selectSemantics(QStringLiteral("traditional")));
    QVERIFY(runAndWait(w));
    EventInspector* ins = w.eventInspector();
    EventTableModel* m = ins->model();
    int all = m->rowCount();
    QComboBox* f = ins->filter();
    f->setCurrentIndex(f->findText(QStringLiteral("class Tock")));
    int tock = m->rowCount();
    QVERIFY(tock > 3 && tock < all);
    for (int i = 0; i < tock; ++i)
      QVERIFY(cell(m, i, EventTableModel::Object).endsWith(QStringLiteral(": Tock")));
    f->setCurrentIndex(f->findText(QStringLiteral("class Simulator")));
    int main = m->rowCount();
    f->setCurrentIndex(f->findText(QStringLiteral("class Tick")));
    QCOMPARE(m->rowCount(), all - tock - main);
    f->setCurrentIndex(f->findText(QStringLiteral("#0.3 : Tick")));
    int c = m->rowCount();
    QVERIFY(c > 1 && c < all - tock - main);
    QCOMPARE(cell(m, 0, EventTableModel::Assignments),
             QStringLiteral("n = 0.0 \u2192 1.0; t = ") +
                 cell(m, 0, EventTableModel::Assignments).section(QStringLiteral("; t = "), 1));
  }

  // 10^6 events: the list stays responsive because it is virtual. Asserted as behaviour: rows
  // have one fixed height (no per-row sizing over a million rows), the view scrolls to the
  // last event and selects it, the filter maps rows without copying events. The timings live
  // in bench/ide_responsiveness_bench.
  void aMillionEventsStayResponsive() {
    QTemporaryDir dir;
    QString path =
        writeModel(dir, QStringLiteral("class Main(simulator)\n  private n := 0; t := 0; t' := 1; "
                                       "last := -1; c := create C() end\n  t' = 1;\n"
                                       "  if t > last  last := t; n := n + 1 end;\n"
                                       "  simulator.timeStep := 0.0001;\n"
                                       "  simulator.endTime := 100\nend\n"
                                       "class C()\n  private k := 0 end\n"
                                       "  if k < 3  k := k + 1 end\nend\n"));
    MainWindow w;
    w.resize(1200, 900);
    w.show();
    QVERIFY(w.loadFile(path));
    QVERIFY(w.selectSemantics(QStringLiteral("traditional")));
    QVERIFY(runAndWait(w));
    EventInspector* ins = w.eventInspector();
    EventTableModel* m = ins->model();
    QTableView* table = ins->table();
    // One event per step of Main (last and n under one guard), the simulator's settings at 0,
    // and the three of C.
    QCOMPARE(m->rowCount(), 1000001 + 3);
    QCOMPARE(table->verticalHeader()->sectionResizeMode(0), QHeaderView::Fixed);
    table->scrollToBottom();
    table->selectRow(m->rowCount() - 1);
    QCoreApplication::processEvents();
    // The last row is on screen and selected, and it is the event at t = 100.
    int lastShown = table->rowAt(table->viewport()->height() - 2);
    if (lastShown < 0) lastShown = m->rowCount() - 1;  // the last row ends above the bottom
    QCOMPARE(lastShown, m->rowCount() - 1);
    QCOMPARE(table->selectionModel()->selectedRows().size(), 1);
    int selected = table->selectionModel()->selectedRows().first().row();
    QCOMPARE(selected, m->rowCount() - 1);
    QVERIFY(std::abs(cell(m, selected, EventTableModel::Time).toDouble() - 100) < 0.01);
    // Filtering by object: C's three events, then Main's million.
    ins->filter()->setCurrentIndex(ins->filter()->findText(QStringLiteral("#0.1 : C")));
    QCOMPARE(m->rowCount(), 3);
    QCOMPARE(cell(m, 2, EventTableModel::Assignments), QStringLiteral("k = 2.0 \u2192 3.0"));
    // Main's own: one per step (the simulator's settings at 0 are the simulator's event).
    ins->filter()->setCurrentIndex(ins->filter()->findText(QStringLiteral("#0 : Main")));
    QCOMPARE(m->rowCount(), 1000000);
    QCOMPARE(cell(m, 1, EventTableModel::Assignments),
             QStringLiteral("last = 0.0 \u2192 1.0E-4; n = 1.0 \u2192 2.0"));
  }
};

QTEST_MAIN(EventInspectorTest)
#include "event_inspector_test.moc"
