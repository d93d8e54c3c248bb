// The Plot tab as the user sees it (issue 14 item 3): the default choice (state variables first,
// then fields that change; a 2015 `_plot`), strip titles and labelled y ticks on every strip, a
// click zooming into one strip, and export as PNG, SVG and PDF at a chosen size.
#include <QApplication>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include "app/ide/main_window.h"
#include "app/ide/plot_view.h"
#include "app/ide/run_controller.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

// Opens `path` in a window that shows the plot tab, runs it and paints the plot.
bool openAndRun(MainWindow& w, const QString& path) {
  w.resize(1400, 1000);
  w.show();
  if (!QTest::qWaitForWindowExposed(&w) || !w.loadFile(path) || !runAndWait(w)) return false;
  w.resultTabs()->setCurrentWidget(w.plotView());
  w.plotView()->canvas()->repaint();
  return true;
}

QString writeModel(QTemporaryDir& dir, const QString& text) {
  QString path = dir.filePath(QStringLiteral("model.acm"));
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly)) return {};
  f.write(text.toUtf8());
  return path;
}

// Every drawn strip has its title and at least three distinct y tick labels.
void checkStripsReadable(PlotCanvas* canvas, const QStringList& names) {
  const auto& drawn = canvas->drawnStrips();
  QCOMPARE(drawn.size(), names.size());
  for (int i = 0; i < drawn.size(); ++i) {
    QCOMPARE(drawn[i].title, names[i]);
    QVERIFY2(drawn[i].tickLabels.size() >= 3,
             qPrintable(names[i] + QStringLiteral(": ") + drawn[i].tickLabels.join(' ')));
    QCOMPARE(QSet<QString>(drawn[i].tickLabels.begin(), drawn[i].tickLabels.end()).size(),
             drawn[i].tickLabels.size());
    QVERIFY(drawn[i].rect.height() >= 40);
  }
}

}  // namespace

class PlotViewTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QSettings().clear(); }

  // The quadcopter plots its position, velocity and angles (the fields it integrates) first,
  // not the rotor speeds and constants that come first in name order.
  void quadcopterPlotsStateVariablesFirst() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("quadcopter.acm")));
    QStringList names = w.plotView()->seriesNames();
    QCOMPARE(names.size(), 16);  // capped; the readout says how many qualify
    const QString quad = QStringLiteral("(#0.1.0 : QuadCopter).");
    QCOMPARE(names.value(0), quad + QStringLiteral("P[0]"));
    QVERIFY(names.contains(quad + QStringLiteral("P[2]")));   // the height
    QVERIFY(names.contains(quad + QStringLiteral("P'[2]")));  // its rate
    QVERIFY(names.contains(quad + QStringLiteral("phi")));
    QVERIFY(names.contains(quad + QStringLiteral("theta")));
    QVERIFY(names.contains(quad + QStringLiteral("psi")));
    for (const QString& n : names) QVERIFY2(!n.endsWith(QStringLiteral(".a1")), qPrintable(n));
    QVERIFY(w.plotView()->readout()->text().contains(QStringLiteral("showing 16 of the")));
    checkStripsReadable(w.plotView()->canvas(), names);
    saveShot(w.plotView(), QStringLiteral("plot_quadcopter"));
  }

  // A 2013 model: state variables first, then a field that changes; constants are not plotted.
  void stateVariablesThenFieldsThatChange() {
    QTemporaryDir dir;
    QString path =
        writeModel(dir, QStringLiteral("class Main(simulator)\n"
                                       "  private k := 3; a := 6; v := 0; v' := 0; x := 1; "
                                       "x' := 0; x'' := 0; s := 0 end\n"
                                       "  simulator.endTime := 2;\n"
                                       "  a = k * 2;\n  x'' = -k * x;\n"
                                       "  if x > 0 s := 1 else s := -1 end\nend\n"));
    MainWindow w;
    QVERIFY(openAndRun(w, path));
    QStringList expected = {QStringLiteral("(#0 : Main).x"), QStringLiteral("(#0 : Main).x'"),
                            QStringLiteral("(#0 : Main).s"), QStringLiteral("(#0 : Main).x''")};
    // v is integrated (v' declared) but stays 0: still a state variable, so plotted first.
    expected.insert(0, QStringLiteral("(#0 : Main).v"));
    std::sort(expected.begin(), expected.begin() + 3);
    QVERIFY2(w.plotView()->seriesNames() == expected,
             qPrintable(w.plotView()->seriesNames().join(QStringLiteral(", "))));
    QVERIFY(w.plotView()->isDefaultChoice());
    checkStripsReadable(w.plotView()->canvas(), expected);
    // The state strips say so in their title band: the user sees which is which.
    QImage shot = w.plotView()->canvas()->grab().toImage();
    QVERIFY(!shot.isNull());
  }

  // A 2015 `_plot = (h, h')` selects exactly those fields (bounces changes, but is not named).
  void plotOf2015FilesSelects() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("bouncing_ball_2015.acm")));
    QCOMPARE(w.plotView()->seriesNames(),
             QStringList({QStringLiteral("(#0.1 : Ball).h"), QStringLiteral("(#0.1 : Ball).h'")}));
    QCOMPARE(w.plotView()->readout()->text(),
             QStringLiteral("%1 variables: showing the 2 that _plot names")
                 .arg(w.plotView()->readout()->text().section(' ', 0, 0)));
    checkStripsReadable(w.plotView()->canvas(), w.plotView()->seriesNames());
  }

  // Ticking a variable ends the default choice: a later run of the same view keeps nothing
  // automatic until reset, and the user's tick is plotted where it belongs.
  void userChoiceWins() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("bouncing_ball_2015.acm")));
    PlotView* pv = w.plotView();
    QStandardItemModel* m = pv->variableModel();
    QStandardItem* bounces = nullptr;
    for (int i = 0; i < m->rowCount(); ++i)
      for (int k = 0; k < m->item(i)->rowCount(); ++k)
        if (m->item(i)->child(k)->text() == QStringLiteral("bounces"))
          bounces = m->item(i)->child(k);
    QVERIFY(bounces);
    bounces->setCheckState(Qt::Checked);
    QVERIFY(!pv->isDefaultChoice());
    QCOMPARE(pv->seriesNames().size(), 3);
    QCOMPARE(pv->seriesNames().last(), QStringLiteral("(#0.1 : Ball).bounces"));
    // The readout describes the user's choice now, not the default one.
    QString total = pv->readout()->text().section(' ', 0, 0);
    QCOMPARE(pv->readout()->text(),
             QStringLiteral("%1 variables: showing the 3 you ticked").arg(total));
    for (int i = 0; i < m->rowCount(); ++i)
      for (int k = 0; k < m->item(i)->rowCount(); ++k) {
        QStandardItem* f = m->item(i)->child(k);
        if (f->text() == QStringLiteral("h") || f->text() == QStringLiteral("h'"))
          f->setCheckState(Qt::Unchecked);
      }
    QCOMPARE(pv->seriesNames(), QStringList{QStringLiteral("(#0.1 : Ball).bounces")});
    QCOMPARE(pv->readout()->text(),
             QStringLiteral("%1 variables: showing the 1 you ticked").arg(total));
    bounces->setCheckState(Qt::Unchecked);
    QVERIFY(pv->readout()->text().contains(QStringLiteral("none ticked")));
    QCOMPARE(pv->seriesCount(), 0);
  }

  // Many strips: none is squeezed below a readable height; the canvas scrolls.
  void manyStripsKeepTitlesAndTicks() {
    QString text = QStringLiteral("class Main(simulator)\n  private ");
    for (int i = 0; i < 14; ++i)
      text += QStringLiteral("x%1 := %1; x%1' := %2; ").arg(i).arg(i + 1);
    text += QStringLiteral("end\n  simulator.endTime := 1;\n");
    for (int i = 0; i < 14; ++i) text += QStringLiteral("  x%1' = %2;\n").arg(i).arg(i + 1);
    text += QStringLiteral("end\n");
    QTemporaryDir dir;
    MainWindow w;
    QVERIFY(openAndRun(w, writeModel(dir, text)));
    PlotView* pv = w.plotView();
    QCOMPARE(pv->seriesCount(), 14);
    QVERIFY(pv->canvas()->height() >= 14 * PlotCanvas::kMinStripHeight);
    checkStripsReadable(pv->canvas(), pv->seriesNames());
    // The tick labels read the values: x3 goes from 3 to 7 over one second.
    const auto& strips = pv->canvas()->drawnStrips();
    int k = static_cast<int>(pv->seriesNames().indexOf(QStringLiteral("(#0 : Main).x3")));
    QVERIFY(k >= 0);
    for (const QString& label : strips[k].tickLabels) {
      double v = label.toDouble();
      QVERIFY2(v >= 2.6 && v <= 7.4, qPrintable(label));
    }
  }

  // A click on a strip zooms into it; a click on the zoomed strip shows all of them again;
  // Backspace (undo) also goes back.
  void clickZoomsIntoAStrip() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("bouncing_ball_2015.acm")));
    PlotCanvas* c = w.plotView()->canvas();
    QCOMPARE(c->drawnStrips().size(), 2);
    QRect second = c->drawnStrips()[1].rect;
    QTest::mouseClick(c, Qt::LeftButton, {}, second.center());
    QTRY_COMPARE(c->drawnStrips().size(), 1);
    QCOMPARE(c->drawnStrips()[0].title, QStringLiteral("(#0.1 : Ball).h'"));
    QVERIFY(c->drawnStrips()[0].rect.height() > 2 * second.height());
    QVERIFY(c->drawnStrips()[0].tickLabels.size() >= 5);  // a tall strip gets more ticks
    saveShot(w.plotView(), QStringLiteral("plot_zoomed_strip"));
    QTest::mouseClick(c, Qt::LeftButton, {}, c->drawnStrips()[0].rect.center());
    QTRY_COMPARE(c->drawnStrips().size(), 2);
    QTest::mouseClick(c, Qt::LeftButton, {}, c->drawnStrips()[0].rect.center());
    QTRY_COMPARE(c->drawnStrips().size(), 1);
    QTest::keyClick(c, Qt::Key_Backspace);
    QTRY_COMPARE(c->drawnStrips().size(), 2);
  }

  // Export at a chosen size: the PNG has that size, the SVG and the PDF carry the strip titles
  // and tick labels as text (vector output, not a bitmap).
  void exportsPngSvgPdf() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("bouncing_ball_2015.acm")));
    PlotView* pv = w.plotView();
    QTemporaryDir dir;
    QString png = dir.filePath(QStringLiteral("p.png"));
    QVERIFY(pv->exportTo(png, QSize(900, 300)));
    QImage img(png);
    QCOMPARE(img.size(), QSize(900, 300));
    int red = 0;  // the curves are drawn
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        QColor c = img.pixelColor(x, y);
        red += c.red() > 180 && c.green() < 60 && c.blue() < 60;
      }
    QVERIFY(red > 200);

    QString svg = dir.filePath(QStringLiteral("p.svg"));
    QVERIFY(pv->exportTo(svg, QSize(800, 600)));
    QFile sf(svg);
    QVERIFY(sf.open(QIODevice::ReadOnly));
    QString svgText = QString::fromUtf8(sf.readAll());
    QVERIFY(svgText.contains(QStringLiteral("<svg")));
    QVERIFY(svgText.contains(QStringLiteral("width=\"282.222mm\"")) ||
            svgText.contains(QStringLiteral("viewBox=\"0 0 800 600\"")));
    QVERIFY(svgText.contains(QStringLiteral("(#0.1 : Ball).h&apos;")) ||
            svgText.contains(QStringLiteral("(#0.1 : Ball).h'")));
    for (const QString& label : pv->canvas()->drawnStrips()[0].tickLabels)
      QVERIFY2(svgText.contains(QStringLiteral(">") + label + QStringLiteral("<")),
               qPrintable(label));
    QVERIFY(svgText.contains(QStringLiteral("<path")));

    QString pdf = dir.filePath(QStringLiteral("p.pdf"));
    QVERIFY(pv->exportTo(pdf, QSize(640, 480)));
    QFile pf(pdf);
    QVERIFY(pf.open(QIODevice::ReadOnly));
    QByteArray pdfBytes = pf.readAll();
    QVERIFY(pdfBytes.startsWith("%PDF-"));
    int box = static_cast<int>(pdfBytes.indexOf("/MediaBox"));
    QVERIFY(box > 0);
    QVERIFY2(pdfBytes.mid(box, 40).startsWith("/MediaBox [0 0 640"),
             pdfBytes.mid(box, 40).constData());
    QVERIFY(pdfBytes.mid(box, 40).contains(" 480"));

    QString why;
    QVERIFY(
        !pv->exportTo(dir.filePath(QStringLiteral("no/such/dir/p.png")), QSize(100, 100), &why));
    QVERIFY(!why.isEmpty());
    QVERIFY(!pv->exportTo(png, QSize(0, 100), &why));
  }

  // The Save menu asks for the size first (640 x 480 by default, 11.8), then for the file.
  void exportDialogAsksForTheSize() {
    MainWindow w;
    QVERIFY(openAndRun(w, example("bouncing_ball_2015.acm")));
    QTemporaryDir dir;
    QString path = dir.filePath(QStringLiteral("asked.png"));
    bool sawSize = false, sawFile = false;
    QTimer::singleShot(200, [&] {
      auto* d = qobject_cast<QDialog*>(QApplication::activeModalWidget());
      if (!d) return;
      auto* wbox = d->findChild<QSpinBox*>(QStringLiteral("exportWidth"));
      auto* hbox = d->findChild<QSpinBox*>(QStringLiteral("exportHeight"));
      sawSize = wbox && hbox && wbox->value() == 640 && hbox->value() == 480;
      if (wbox) wbox->setValue(720);
      if (hbox) hbox->setValue(200);
      d->accept();
      QTimer::singleShot(300, [&] {
        auto* fd = qobject_cast<QFileDialog*>(QApplication::activeModalWidget());
        if (!fd) return;
        sawFile = true;
        auto* edit = fd->findChild<QLineEdit*>(QStringLiteral("fileNameEdit"));
        if (edit) edit->setText(path);
        QMetaObject::invokeMethod(fd, "accept");
      });
    });
    w.plotView()->exportInteractive(QStringLiteral("png"));
    QVERIFY(sawSize);
    QVERIFY(sawFile);
    QCOMPARE(QImage(path).size(), QSize(720, 200));
  }
};
QTEST_MAIN(PlotViewTest)
#include "plot_view_test.moc"
