// acumen-cli-plot: draws the summary chart of a sweep's rows into a PNG or PDF file, offscreen,
// with the chart code of the IDE's Sweep dialog (sweep_charts.h). `acumen-cli sweep --plot`
// runs it, so that acumen-cli itself never loads Qt.
//
//   acumen-cli-plot --rows F.jsonl --out F.png|F.pdf [--measure NAME|pass] [--size WxH]
#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QFile>
#include <QPainter>
#include <QPdfWriter>
#include <cstdio>

#include "app/plot/sweep_charts.h"

namespace {

int fail(const QString& message, int status = 1) {
  std::fprintf(stderr, "acumen-cli-plot: error: %s\n", qPrintable(message));
  return status;
}

// Qt's notes about the session (no XDG_RUNTIME_DIR in a batch job) are not the user's concern
// here; warnings about drawing still are.
void quietMessages(QtMsgType type, const QMessageLogContext&, const QString& text) {
  if (type == QtDebugMsg || type == QtInfoMsg || text.startsWith(QLatin1String("QStandardPaths:")))
    return;
  std::fprintf(stderr, "acumen-cli-plot: %s\n", qPrintable(text));
}

}  // namespace

int main(int argc, char** argv) {
  qInstallMessageHandler(quietMessages);
  // Never a window: the offscreen platform works with or without a display.
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  QString rows, out, measure;
  QSize size(1000, 700);
  const QStringList args = app.arguments();
  for (int i = 1; i < args.size(); ++i) {
    const QString& a = args[i];
    if (i + 1 >= args.size()) return fail(QStringLiteral("%1 needs a value").arg(a), 2);
    const QString v = args[++i];
    if (a == QLatin1String("--rows")) {
      rows = v;
    } else if (a == QLatin1String("--out")) {
      out = v;
    } else if (a == QLatin1String("--measure")) {
      measure = v;
    } else if (a == QLatin1String("--size")) {
      QStringList wh = v.split(QLatin1Char('x'));
      bool okW = false, okH = false;
      if (wh.size() == 2) size = QSize(wh[0].toInt(&okW), wh[1].toInt(&okH));
      if (!okW || !okH || size.width() < 100 || size.height() < 100)
        return fail(QStringLiteral("--size needs WxH, not %1").arg(v), 2);
    } else {
      return fail(QStringLiteral("unknown option %1").arg(a), 2);
    }
  }
  if (rows.isEmpty() || out.isEmpty())
    return fail(QStringLiteral("--rows and --out are needed"), 2);
  QFile in(rows);
  if (!in.open(QIODevice::ReadOnly))
    return fail(QStringLiteral("cannot read %1: %2").arg(rows, in.errorString()));
  acumen::plot::SweepChartData data;
  QString error;
  if (!acumen::plot::readJsonLines(in.readAll(), data, &error))
    return fail(QStringLiteral("%1: %2").arg(rows, error));
  int index = data.measures.isEmpty() ? -1 : 0;
  if (!measure.isEmpty()) {
    index =
        measure == QLatin1String("pass") ? -1 : static_cast<int>(data.measures.indexOf(measure));
    if (index < 0 && measure != QLatin1String("pass"))
      return fail(QStringLiteral("no measure is named %1").arg(measure), 2);
  }

  QChartView view(new QChart);
  view.setRenderHint(QPainter::Antialiasing);
  view.resize(size);
  acumen::plot::drawSummary(view.chart(), data, index);
  view.chart()->resize(size);
  QApplication::processEvents();  // lets the chart lay out its axes and legend
  if (out.endsWith(QLatin1String(".pdf"))) {
    QPdfWriter pdf(out);
    pdf.setPageSize(QPageSize(QSizeF(size) * 0.75, QPageSize::Point));  // 96 dpi pixels
    pdf.setPageMargins(QMarginsF());
    pdf.setResolution(96);
    QPainter p;
    if (!p.begin(&pdf)) return fail(QStringLiteral("cannot write %1").arg(out));
    view.render(&p);
    p.end();
  } else if (!view.grab().save(out, "PNG")) {
    return fail(QStringLiteral("cannot write %1").arg(out));
  }
  return 0;
}
