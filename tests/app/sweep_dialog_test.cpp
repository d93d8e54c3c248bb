// Model > Sweep... (app/ide/sweep_dialog.h, issue 13 item 4): what the user sees. The
// parameters the model sets at creation with their defaults; a sweep of the bouncing ball's
// restitution whose rows, sorted table, summary chart and fan chart carry the values physics
// dictates; the CSV export identical to `acumen-cli sweep --out`; Stop; bad choices explained;
// a double-clicked run opened in the main window with its values.
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFile>
#include <QLineEdit>
#include <QLineSeries>
#include <QMenuBar>
#include <QPlainTextEdit>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QValueAxis>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/console_widget.h"
#include "app/ide/main_window.h"
#include "app/ide/run_controller.h"
#include "app/ide/run_data.h"
#include "app/ide/sweep_dialog.h"

using namespace acumen::ide;

namespace {

const QString kExample =
    QStringLiteral(ACUMEN_SOURCE_DIR "/examples/bouncing_ball_restitution.acm");

QString readAll(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QString::fromUtf8(f.readAll());
}

int column(const QStandardItemModel* m, const QString& header) {
  for (int c = 0; c < m->columnCount(); ++c)
    if (m->horizontalHeaderItem(c)->text() == header) return c;
  return -1;
}

bool runSweep(SweepDialog& d) {
  QSignalSpy done(&d, &SweepDialog::finished);
  if (!d.start()) return false;
  return done.wait(120000) || !done.isEmpty();
}

void shot(QWidget* w, const QString& name) {
  QDir().mkpath(QStringLiteral(ACUMEN_SCREENSHOT_DIR));
  QVERIFY(w->grab().save(QStringLiteral(ACUMEN_SCREENSHOT_DIR "/") + name + ".png"));
}

// The restitution sweep of README "Virtual testing": e from 0.5 to 0.9, the first apex.
void setUpRestitution(SweepDialog& d) {
  QVERIFY(d.setValues(QStringLiteral("b.e"), QStringLiteral("0.5:0.1:0.9")));
  d.measuresEdit()->setPlainText(QStringLiteral("apex=max(b.apex)\npeak=max(b.h)"));
  d.requirementsEdit()->setPlainText(QStringLiteral("max(b.h) <= 2"));
  d.fanEdit()->setText(QStringLiteral("b.h"));
}

}  // namespace

class SweepDialogTest : public QObject {
  Q_OBJECT

 private slots:
  void listsWhatTheModelSetsAtCreation() {
    SweepDialog d(readAll(kExample), kExample, QStringLiteral("traditional"));
    QTableWidget* t = d.parameterTable();
    QStringList rows;
    for (int r = 0; r < t->rowCount(); ++r)
      rows << t->item(r, 1)->text() + QStringLiteral(" = ") + t->item(r, 2)->text();
    QVERIFY2(rows.contains(QStringLiteral("b.h0 = 2")), qPrintable(rows.join(QLatin1Char(';'))));
    QVERIFY2(rows.contains(QStringLiteral("b.e = 0.8")), qPrintable(rows.join(QLatin1Char(';'))));
    QVERIFY(d.runButton()->isEnabled());
    QCOMPARE(t->horizontalHeaderItem(3)->text(), QStringLiteral("Values"));
  }

  void sweepShowsRowsChartsAndTheCliCsv() {
    SweepDialog d(readAll(kExample), kExample, QStringLiteral("traditional"));
    d.show();
    QVERIFY(QTest::qWaitForWindowExposed(&d));
    setUpRestitution(d);
    QVERIFY2(runSweep(d), qPrintable(d.statusText()));
    QStandardItemModel* m = d.resultsModel();
    QCOMPARE(m->rowCount(), 5);
    QCOMPARE(d.progressBar()->value(), 5);
    QCOMPARE(d.statusText(), QStringLiteral("5 of 5 runs done, 5 passed, 0 failed."));
    const int e = column(m, QStringLiteral("b.e")), apex = column(m, QStringLiteral("apex"));
    const int peak = column(m, QStringLiteral("peak")),
              status = column(m, QStringLiteral("Status"));
    QVERIFY(e > 0 && apex > 0 && peak > 0 && status > 0);
    for (int r = 0; r < 5; ++r) {
      double er = m->item(r, e)->data(Qt::DisplayRole).toDouble();
      QVERIFY(qAbs(er - (0.5 + 0.1 * r)) < 1e-12);
      // Dropped from 2 m, the ball never rises above its start; the first apex is e^2 h0, less
      // the depth the ball reaches below the floor before the bounce is seen: at most one
      // step (0.01 s) at the impact speed sqrt(2 g h0) = 6.26 m/s.
      QCOMPARE(m->item(r, peak)->data(Qt::DisplayRole).toDouble(), 2.0);
      double a = m->item(r, apex)->data(Qt::DisplayRole).toDouble();
      QVERIFY2(a < 2 * er * er && a > 2 * er * er - 0.0626, qPrintable(QString::number(a)));
      QCOMPARE(m->item(r, status)->text(), QStringLiteral("pass"));
    }

    // Sorting by the apex, largest first, puts e = 0.9 on top.
    d.resultsView()->sortByColumn(apex, Qt::DescendingOrder);
    QAbstractItemModel* shown = d.resultsView()->model();
    QCOMPARE(shown->index(0, e).data().toDouble(), 0.9);
    QCOMPARE(shown->index(4, e).data().toDouble(), 0.5);

    // Summary: apex against b.e, five passing points on a line through them.
    d.summaryMeasure()->setCurrentIndex(0);
    QChart* chart = d.summaryChart()->chart();
    QCOMPARE(chart->title(), QStringLiteral("apex against b.e"));
    int scatterPoints = 0, linePoints = 0;
    for (QAbstractSeries* s : chart->series()) {
      if (auto* sc = qobject_cast<QScatterSeries*>(s))
        scatterPoints += static_cast<int>(sc->points().size());
      else if (auto* l = qobject_cast<QLineSeries*>(s))
        linePoints += static_cast<int>(l->points().size());
    }
    QCOMPARE(scatterPoints, 5);
    QCOMPARE(linePoints, 5);
    auto axes = chart->axes(Qt::Horizontal);
    QCOMPARE(axes.size(), 1);
    QCOMPARE(axes[0]->titleText(), QStringLiteral("b.e"));
    QCOMPARE(chart->axes(Qt::Vertical)[0]->titleText(), QStringLiteral("apex"));
    QVERIFY(d.summaryText()->toPlainText().contains(QStringLiteral("runs: 5 of 5, passed 5")));

    // Fan: one curve of b.h per run, each starting at the drop height.
    QChart* fan = d.fanChart()->chart();
    QCOMPARE(fan->series().size(), 5);
    QVERIFY2(fan->title().startsWith(QStringLiteral("b.h over 5 runs")), qPrintable(fan->title()));
    for (QAbstractSeries* s : fan->series()) {
      auto* l = qobject_cast<QLineSeries*>(s);
      QVERIFY(l && l->points().size() > 100);
      QCOMPARE(l->points().first().y(), 2.0);
    }
    d.tabs()->setCurrentIndex(1);
    shot(&d, QStringLiteral("sweep_summary"));
    d.tabs()->setCurrentIndex(2);
    shot(&d, QStringLiteral("sweep_fan"));

    // The export is the CLI's CSV, but for the wall-clock column.
    QTemporaryDir tmp;
    QString csv = tmp.filePath(QStringLiteral("dialog.csv"));
    QVERIFY(d.exportCsv(csv));
    QString cliCsv = tmp.filePath(QStringLiteral("cli.csv"));
    QProcess cli;
    cli.start(QStringLiteral(ACUMEN_BINARY_DIR "/app/cli/acumen-cli"),
              {QStringLiteral("sweep"), kExample, QStringLiteral("--set"),
               QStringLiteral("b.e=0.5:0.1:0.9"), QStringLiteral("--measure"),
               QStringLiteral("apex=max(b.apex)"), QStringLiteral("--measure"),
               QStringLiteral("peak=max(b.h)"), QStringLiteral("--require"),
               QStringLiteral("max(b.h) <= 2"), QStringLiteral("--out"), cliCsv});
    QVERIFY(cli.waitForFinished(60000));
    QCOMPARE(cli.exitCode(), 0);
    auto withoutWall = [](const QString& text) {
      QStringList out;
      for (const QString& line : text.split(QLatin1Char('\n'), Qt::SkipEmptyParts))
        out << line.section(QLatin1Char(','), 0, -2);
      return out;
    };
    QStringList mine = withoutWall(readAll(csv)), theirs = withoutWall(readAll(cliCsv));
    QCOMPARE(mine.size(), 6);
    QCOMPARE(mine, theirs);
  }

  void badChoicesAreExplainedAndNothingRuns() {
    SweepDialog d(readAll(kExample), kExample, QStringLiteral("traditional"));
    QVERIFY(!d.start());
    QVERIFY2(d.statusText().contains(QStringLiteral("Tick at least one value")),
             qPrintable(d.statusText()));
    QVERIFY(d.setValues(QStringLiteral("b.e"), QStringLiteral("1:0:2")));
    QVERIFY(!d.start());
    QVERIFY2(d.statusText().contains(QStringLiteral("the step of '1:0:2' is zero")),
             qPrintable(d.statusText()));
    QVERIFY(d.setValues(QStringLiteral("b.e"), QStringLiteral("0.5,0.6")));
    d.measuresEdit()->setPlainText(QStringLiteral("p=max(b.hh)"));
    QVERIFY(!d.start());
    QVERIFY2(d.statusText().contains(QStringLiteral("has no field hh")),
             qPrintable(d.statusText()));
    d.measuresEdit()->clear();
    d.fanEdit()->setText(QStringLiteral("max(b.h)"));
    QVERIFY(!d.start());
    QVERIFY2(d.statusText().contains(QStringLiteral("must be an expression over one row")),
             qPrintable(d.statusText()));
    QCOMPARE(d.resultsModel()->rowCount(), 0);
    QVERIFY(!d.isRunning());
    QVERIFY(d.runButton()->isEnabled());

    SweepDialog broken(QStringLiteral("class Main(simulator) x = end"), QStringLiteral("b.acm"),
                       QStringLiteral("traditional"));
    QVERIFY(!broken.runButton()->isEnabled());
    QVERIFY2(broken.statusText().contains(QStringLiteral("b.acm:1:")),
             qPrintable(broken.statusText()));
  }

  void stopKeepsTheFinishedRuns() {
    SweepDialog d(readAll(kExample), kExample, QStringLiteral("traditional"));
    QVERIFY(d.setValues(QStringLiteral("b.e"), QStringLiteral("0.1:0.001:0.9")));  // 801 runs
    QSignalSpy done(&d, &SweepDialog::finished);
    QVERIFY(d.start());
    QTRY_VERIFY_WITH_TIMEOUT(d.resultsModel()->rowCount() > 0, 60000);
    QVERIFY(d.stopButton()->isEnabled());
    d.stop();
    QVERIFY(done.wait(60000) || !done.isEmpty());
    int rows = d.resultsModel()->rowCount();
    QVERIFY(rows > 0 && rows < 801);
    QVERIFY2(d.statusText().startsWith(QStringLiteral("Stopped. ")), qPrintable(d.statusText()));
    QVERIFY(!d.stopButton()->isEnabled());
    QVERIFY(d.runButton()->isEnabled());
  }

  // `acumen-cli sweep --plot` draws the dialog's summary chart offscreen: an image of the size
  // asked for with green markers for the passing runs and red ones for the failing runs.
  void cliPlotDrawsTheSummaryChart() {
    QTemporaryDir tmp;
    QString png = tmp.filePath(QStringLiteral("summary.png"));
    QString pdf = tmp.filePath(QStringLiteral("summary.pdf"));
    auto sweep = [&](const QString& out) {
      QProcess cli;
      cli.start(
          QStringLiteral(ACUMEN_BINARY_DIR "/app/cli/acumen-cli"),
          {QStringLiteral("sweep"), kExample, QStringLiteral("--set"),
           QStringLiteral("b.e=0.5:0.1:0.9"), QStringLiteral("--measure"),
           QStringLiteral("apex=max(b.apex)"), QStringLiteral("--require"),
           QStringLiteral("max(b.apex) < 1"), QStringLiteral("--plot"), out,
           QStringLiteral("--plot-size"), QStringLiteral("800x500"), QStringLiteral("--quiet")});
      cli.waitForFinished(60000);
      return cli.exitCode();
    };
    QCOMPARE(sweep(png), 64 + 2);  // e = 0.8 and 0.9 bounce above 1 m: two runs fail
    QImage img(png);
    QCOMPARE(img.size(), QSize(800, 500));
    int green = 0, red = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        QColor c = img.pixelColor(x, y);
        green += c.green() > 100 && c.red() < 80 && c.blue() < 80;
        red += c.red() > 160 && c.green() < 80 && c.blue() < 80;
      }
    QVERIFY2(green > 3 * 30, qPrintable(QString::number(green)));  // three passing markers
    QVERIFY2(red > 2 * 30, qPrintable(QString::number(red)));      // two failing markers
    QCOMPARE(sweep(pdf), 64 + 2);
    QFile f(pdf);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.read(5) == "%PDF-");
  }

  void doubleClickOpensTheRunInTheMainWindow() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(kExample));
    QAction* sweepAct = nullptr;
    for (QAction* menu : w.menuBar()->actions())
      if (menu->text() == QStringLiteral("&Model"))
        for (QAction* a : menu->menu()->actions())
          if (a->text() == QStringLiteral("S&weep...")) sweepAct = a;
    QVERIFY(sweepAct);
    SweepDialog* d = w.openSweep();
    QVERIFY(d && d->isVisible());
    QVERIFY(d->setValues(QStringLiteral("b.e"), QStringLiteral("0.5,0.7")));
    QVERIFY(runSweep(*d));
    QCOMPARE(d->resultsModel()->rowCount(), 2);

    QSignalSpy opened(d, &SweepDialog::openRun);
    QSignalSpy ran(w.runner(), &RunController::finished);
    QTableView* v = d->resultsView();
    v->sortByColumn(0, Qt::AscendingOrder);
    QTRY_VERIFY(v->isVisible());
    QRect cell = v->visualRect(v->model()->index(1, 0));
    QVERIFY2(cell.isValid(), "the row is on screen");
    // A double click as the user makes it: press, release, press with double-click, release.
    QTest::mouseClick(v->viewport(), Qt::LeftButton, {}, cell.center());
    QTest::mouseDClick(v->viewport(), Qt::LeftButton, {}, cell.center());
    QCOMPARE(opened.size(), 1);
    QCOMPARE(opened[0][0].toStringList(), QStringList{QStringLiteral("b.e=0.7")});
    QVERIFY(ran.wait(60000) || !ran.isEmpty());
    const RunOutcome& out = w.runner()->outcome();
    QVERIFY(out.ran && out.completed);
    bool logged = false;
    for (int i = 0; i < w.console()->count(); ++i)
      logged |=
          w.console()->item(i)->text() == QStringLiteral("Opening run 1 of the sweep: b.e=0.7");
    QVERIFY(logged);
    // The run in the main window has the restitution of run 1.
    RunData::Reader t(w.runner()->data());
    QVERIFY(t);
    int ec = -1;
    for (int c = 0; c < t->columnCount(); ++c)
      if (t->column(c).fieldName == QStringLiteral("e") && !t->column(c).simulator) ec = c;
    QVERIFY(ec >= 0);
    QCOMPARE(t->number(0, ec), 0.7);
  }
};

QTEST_MAIN(SweepDialogTest)
#include "sweep_dialog_test.moc"
