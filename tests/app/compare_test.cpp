// Compare with... (issue 14 item 4) as the user sees it: the bouncing ball under traditional and
// dopri45 in one plot, one colour per run with a legend in each strip's band, the curves of both
// runs (traditional's ball sinks centimetres into the floor, dopri45's a fraction of a micrometre),
// an optional difference strip, and a run that fails ending its curves at the error while the
// other goes on.
#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QLabel>
#include <QMenu>
#include <QTabWidget>
#include <QTableView>
#include <QTemporaryDir>
#include <QtTest>
#include <algorithm>

#include "app/ide/console_widget.h"
#include "app/ide/grouped_header.h"
#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "app/ide/table_view.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

const QString kBallP = QStringLiteral("(#0.1.0 : mass_1d).p");

const PlotCanvas::DrawnStrip* strip(const PlotCanvas* c, const QString& title) {
  for (const auto& s : c->drawnStrips())
    if (s.title == title) return &s;
  return nullptr;
}

// Pixels in `r` within a small distance of `c` (curves are antialiased).
int pixelsOf(const QImage& img, const QRect& r, QColor c) {
  int n = 0;
  for (int y = r.top(); y <= r.bottom(); ++y)
    for (int x = r.left(); x <= r.right(); ++x) {
      QColor p = img.pixelColor(x, y);
      if (std::abs(p.red() - c.red()) + std::abs(p.green() - c.green()) +
              std::abs(p.blue() - c.blue()) <
          60)
        ++n;
    }
  return n;
}

double minOf(const std::vector<double>& v) {
  double m = qInf();
  for (double x : v)
    if (std::isfinite(x)) m = std::min(m, x);
  return m;
}

}  // namespace

class CompareTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QSettings().clear(); }

  void theMenuOffersCompareAndTheLabelSaysWhatRuns() {
    MainWindow w;
    QAction* compare = nullptr;
    for (QAction* a : w.semanticsMenu()->actions())
      if (a->text().remove('&') == QStringLiteral("Compare with...")) compare = a;
    QVERIFY(compare);
    QVERIFY(!w.compareWith({QStringLiteral("traditional")}));  // one is no comparison
    QVERIFY(!w.compareWith({QStringLiteral("traditional"), QStringLiteral("nosuch")}));
    QVERIFY(!w.compareWith({QStringLiteral("rk4"), QStringLiteral("rk4")}));
    QVERIFY(w.compareWith({QStringLiteral("traditional"), QStringLiteral("dopri45")}));
    QCOMPARE(w.semanticsLabel()->text(), QStringLiteral("Comparing: traditional \u2194 dopri45"));
    QCOMPARE(w.compareRunners().size(), 1);
    QVERIFY(w.plotView()->differencesBox()->isVisibleTo(w.plotView()));
    // Choosing one semantics in the menu ends the comparison.
    QVERIFY(w.selectSemantics(QStringLiteral("rk4")));
    QVERIFY(w.comparedSemantics().isEmpty());
    QVERIFY(w.compareRunners().isEmpty());
    QVERIFY(!w.plotView()->comparing());
    QVERIFY(w.semanticsLabel()->text().startsWith(QStringLiteral("Semantics: ")));
  }

  void bouncingBallUnderTraditionalAndDopri45() {
    MainWindow w;
    w.resize(1500, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(example("bouncing_ball.acm")));
    QVERIFY(w.compareWith({QStringLiteral("traditional"), QStringLiteral("dopri45")}));
    QVERIFY(runAll(w));
    PlotView* plot = w.plotView();
    w.resultTabs()->setCurrentWidget(plot);
    // The ball's height alone, so its strip is large.
    int column = -1, columns = 0;
    {
      RunData::Reader r(w.runner()->data());
      QVERIFY(r);
      columns = r->columnCount();
      for (int c = 0; c < columns; ++c)
        if (r->column(c).name == kBallP) column = c;
    }
    QVERIFY(column >= 0);
    for (int c = 0; c < columns; ++c) plot->setChecked(c, c == column);
    QTest::qWait(50);
    std::vector<double> t0, v0, t1, v1;
    QCOMPARE(plot->seriesNames(), QStringList{kBallP});
    plot->canvas()->repaint();
    QVERIFY(plot->curve(kBallP, 0, t0, v0));
    QVERIFY(plot->curve(kBallP, 1, t1, v1));
    // The numbers the user reads: traditional's ball goes centimetres below the floor,
    // dopri45's (event location) a fraction of a micrometre.
    QVERIFY2(minOf(v0) < -0.02 && minOf(v0) > -0.1, qPrintable(QString::number(minOf(v0))));
    QVERIFY2(minOf(v1) > -1e-6 && minOf(v1) < 0, qPrintable(QString::number(minOf(v1))));
    QVERIFY(t1.size() > t0.size());  // dopri45's located impacts are rows of its own
    QVERIFY(std::abs(t0.back() - 10) < 0.02 && std::abs(t1.back() - 10) < 1e-9);

    const PlotCanvas::DrawnStrip* s = strip(plot->canvas(), kBallP);
    QVERIFY(s);
    QCOMPARE(s->legend, (QStringList{QStringLiteral("traditional"), QStringLiteral("dopri45")}));
    QCOMPARE(s->colours, (QVector<QColor>{PlotView::runColour(0), PlotView::runColour(1)}));
    QVERIFY(PlotView::runColour(0) != PlotView::runColour(1));
    QImage img = plot->canvas()->grab().toImage();
    QVERIFY2(pixelsOf(img, s->rect, PlotView::runColour(0)) > 300, "no traditional curve");
    QVERIFY2(pixelsOf(img, s->rect, PlotView::runColour(1)) > 300, "no dopri45 curve");
    saveShot(&w, QStringLiteral("compare_bouncing_ball"));

    // The difference strip: dopri45 - traditional under the strip.
    plot->setDifferences(true);
    plot->canvas()->repaint();
    const QString diffTitle = QStringLiteral("\u0394 %1: dopri45 \u2212 traditional").arg(kBallP);
    const PlotCanvas::DrawnStrip* d = strip(plot->canvas(), diffTitle);
    QVERIFY(d);
    QCOMPARE(plot->canvas()->drawnStrips().size(), 2);
    QCOMPARE(plot->seriesCount(), 1);  // the difference is no variable of its own
    img = plot->canvas()->grab().toImage();
    QVERIFY(pixelsOf(img, d->rect, PlotView::runColour(1)) > 100);
    saveShot(plot, QStringLiteral("compare_bouncing_ball_differences"));
  }

  // The table: a column group per run, each with its own time column, under a header band
  // that spans the group, names its semantics and carries its plot colour.
  void theTableGetsAColumnGroupPerRun() {
    MainWindow w;
    w.resize(1500, 1000);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(example("bouncing_ball.acm")));
    QVERIFY(w.compareWith({QStringLiteral("traditional"), QStringLiteral("dopri45")}));
    QVERIFY(runAll(w));
    w.resultTabs()->setCurrentWidget(w.tableView());
    TraceTableModel* m = w.tableView()->model();
    int n0 = 0, n1 = 0, rows0 = 0, rows1 = 0;
    double last1 = 0;
    {
      RunData::Reader r(w.runner()->data());
      n0 = r->columnCount();
      rows0 = r->rowCount();
    }
    {
      RunData::Reader r(w.compareRunners()[0]->data());
      n1 = r->columnCount();
      rows1 = r->rowCount();
      last1 = r->time(rows1 - 1);
    }
    QCOMPARE(m->columnCount(), 1 + n0 + 1 + n1);
    QCOMPARE(m->rowCount(), std::max(rows0, rows1));
    QVERIFY(rows1 > rows0);  // dopri45's located impacts
    QCOMPARE(m->headerData(0, Qt::Horizontal, Qt::DisplayRole).toString(), QStringLiteral("time"));
    QCOMPARE(m->headerData(1 + n0, Qt::Horizontal, Qt::DisplayRole).toString(),
             QStringLiteral("time"));
    QCOMPARE(m->headerData(1 + n0 + 1, Qt::Horizontal, Qt::DisplayRole),
             m->headerData(1, Qt::Horizontal, Qt::DisplayRole));
    // Each run's own times and values; the shorter run's cells end with its rows.
    QCOMPARE(m->data(m->index(rows1 - 1, 1 + n0), Qt::DisplayRole).toString(),
             QString::number(last1, 'g', 10));
    QVERIFY(m->data(m->index(rows1 - 1, 0), Qt::DisplayRole).toString().isEmpty());
    QVERIFY(!m->data(m->index(rows0 - 1, 0), Qt::DisplayRole).toString().isEmpty());

    GroupedHeader* h = w.tableView()->groupedHeader();
    QVector<GroupedHeader::Group> groups = h->groups();
    QCOMPARE(groups.size(), 2);
    QCOMPARE(groups[0].label, QStringLiteral("traditional"));
    QCOMPARE(groups[1].label, QStringLiteral("dopri45"));
    QCOMPARE(groups[0].first, 0);
    QCOMPARE(groups[0].last, n0);
    QCOMPARE(groups[1].first, n0 + 1);
    QCOMPARE(groups[1].last, n0 + n1 + 1);
    QVERIFY(h->height() >= h->bandHeight() + h->fontMetrics().height());
    // What is drawn: the first group's band spans its sections with its colour and label.
    QTableView* view = w.tableView()->view();
    view->horizontalHeader()->resizeSection(0, 90);
    for (int c = 1; c < m->columnCount(); ++c) view->horizontalHeader()->resizeSection(c, 60);
    QCoreApplication::processEvents();
    groups = h->groups();
    QImage img = h->grab().toImage();
    QRect band0 = groups[0].band.intersected(img.rect());
    QVERIFY(band0.width() > 200);
    QVERIFY2(pixelsOf(img, band0, PlotView::runColour(0)) > band0.width(), "no colour band");
    int dark = 0;
    for (int y = band0.top(); y < band0.bottom(); ++y)
      for (int x = band0.left(); x < band0.right(); ++x) dark += qGray(img.pixel(x, y)) < 100;
    QVERIFY2(dark > 30, "no label in the band");
    if (groups[1].band.left() < img.width()) {
      QRect band1 = groups[1].band.intersected(img.rect());
      QVERIFY(pixelsOf(img, band1, PlotView::runColour(1)) > band1.width() / 2);
    }
    saveShot(&w, QStringLiteral("compare_table_groups"));
    // Ending the comparison: one run again, the row header shows the time.
    w.endComparison();
    QCOMPARE(m->columnCount(), n0);
    QVERIFY(h->groups().isEmpty());
  }

  void aFailingRunEndsItsCurvesAndTheOtherGoesOn() {
    QTemporaryDir dir;
    QString path = dir.filePath(QStringLiteral("sink.acm"));
    {
      QFile f(path);
      QVERIFY(f.open(QIODevice::WriteOnly));
      f.write(R"(class Main(simulator)
  private x := 1; x' := 0; x'' := 0; e := 0; e' := 0 end
  x'' = -9.81;
  e' = sqrt(x + 0.01);
  if (x < 0 && x' < 0) x' := -0.9 * x' end;
  simulator.endTime := 2
end
)");
    }
    MainWindow w;
    w.resize(1200, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    QVERIFY(w.loadFile(path));
    QVERIFY(w.compareWith({QStringLiteral("dopri45"), QStringLiteral("traditional")}));
    QVERIFY(runAll(w));
    QVERIFY(w.runner()->outcome().completed);
    QVERIFY(w.compareRunners()[0]->outcome().failed);
    QString console;
    for (int i = 0; i < w.console()->count(); ++i) console += w.console()->item(i)->text() + '\n';
    QVERIFY2(console.contains(QStringLiteral("[traditional] the run stopped at time 0.45")),
             qPrintable(console));
    QVERIFY(console.contains(QStringLiteral("field e")));
    std::vector<double> t0, v0, t1, v1;
    QVERIFY(w.plotView()->curve(QStringLiteral("(#0 : Main).x"), 0, t0, v0));
    QVERIFY(w.plotView()->curve(QStringLiteral("(#0 : Main).x"), 1, t1, v1));
    QCOMPARE(t0.back(), 2.0);
    QVERIFY(std::abs(t1.back() - 0.45) < 1e-9);
    w.resultTabs()->setCurrentWidget(w.plotView());
    w.plotView()->canvas()->repaint();
    saveShot(&w, QStringLiteral("compare_failing_run"));
  }
};

QTEST_MAIN(CompareTest)
#include "compare_test.moc"
