// The sweep's summary chart (sweep_charts.h).
#include "app/plot/sweep_charts.h"

#include <QChart>
#include <QLineSeries>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

namespace acumen::plot {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number of a row ("nan", "inf" are written as strings); anything else is not plotted.
double number(const nlohmann::ordered_json& j) {
  if (j.is_number()) return j.get<double>();
  if (j.is_boolean()) return j.get<bool>() ? 1 : 0;
  if (j.is_string()) {
    const std::string& s = j.get_ref<const std::string&>();
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
  }
  return kNaN;
}

QScatterSeries* markers(const QString& name, const QColor& colour) {
  auto* s = new QScatterSeries;
  s->setName(name);
  s->setColor(colour);
  s->setBorderColor(colour.darker(130));
  s->setMarkerSize(9);
  return s;
}

}  // namespace

bool readJsonLines(const QByteArray& text, SweepChartData& out, QString* error) {
  out = SweepChartData{};
  int lineNo = 0;
  for (const QByteArray& line : text.split('\n')) {
    ++lineNo;
    if (line.trimmed().isEmpty()) continue;
    auto j = nlohmann::ordered_json::parse(line.constData(), line.constData() + line.size(),
                                           nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("run") || !j["run"].is_number() ||
        !j.contains("params") || !j["params"].is_object() || !j.contains("measures") ||
        !j["measures"].is_object() || !j.contains("status")) {
      if (error) *error = QStringLiteral("line %1: not a row of acumen-cli sweep").arg(lineNo);
      return false;
    }
    QStringList params, measures;
    for (auto it = j["params"].begin(); it != j["params"].end(); ++it)
      params << QString::fromStdString(it.key());
    for (auto it = j["measures"].begin(); it != j["measures"].end(); ++it)
      measures << QString::fromStdString(it.key());
    if (out.runs.isEmpty()) {
      out.params = params;
      out.measures = measures;
    } else if (params != out.params || measures != out.measures) {
      if (error) *error = QStringLiteral("line %1: another sweep's row").arg(lineNo);
      return false;
    }
    SweepChartData::Run r;
    r.index = j["run"].get<int>();
    for (auto& v : j["params"]) r.params << number(v);
    for (auto& v : j["measures"]) r.measures << number(v);
    r.passed = j["status"] == "pass";
    out.runs << r;
  }
  return true;
}

void drawSummary(QChart* chart, const SweepChartData& data, int measure) {
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) chart->removeAxis(a);
  const bool passFail = measure < 0 || measure >= data.measures.size();
  // Two or more parameters with pass/fail: the map over the first two. One parameter: the
  // measure against it. Otherwise the measure per run.
  const bool map = passFail && data.params.size() >= 2;
  const bool byParam = map || data.params.size() == 1;
  const QString xTitle = byParam ? data.params[0] : QStringLiteral("run");
  const QString yTitle = map        ? data.params[1]
                         : passFail ? QStringLiteral("passed (1) / failed (0)")
                                    : data.measures[measure];
  QScatterSeries* good = markers(QStringLiteral("passed"), kPassColour);
  QScatterSeries* bad = markers(QStringLiteral("failed"), kFailColour);
  std::vector<std::pair<double, double>> line;
  for (const SweepChartData::Run& r : data.runs) {
    double x = byParam ? r.params.value(0, kNaN) : r.index;
    double y = map ? r.params.value(1, kNaN) : passFail ? (r.passed ? 1 : 0) : r.measures[measure];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    (r.passed ? good : bad)->append(x, y);
    if (!map) line.emplace_back(x, y);
  }
  if (!map && !passFail && data.params.size() == 1) {
    std::sort(line.begin(), line.end());
    auto* l = new QLineSeries;
    l->setName(yTitle);
    l->setColor(kLineColour);
    for (auto [x, y] : line) l->append(x, y);
    chart->addSeries(l);
  }
  chart->addSeries(good);
  chart->addSeries(bad);
  auto* ax = new QValueAxis;
  auto* ay = new QValueAxis;
  ax->setTitleText(xTitle);
  ay->setTitleText(yTitle);
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  for (QAbstractSeries* s : chart->series()) {
    s->attachAxis(ax);
    s->attachAxis(ay);
  }
  // Room around the points, so markers at the ends are whole; ticks at round values.
  double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
  for (QScatterSeries* s : {good, bad})
    for (const QPointF& p : s->points()) {
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
  if (x0 <= x1) {
    double dx = x1 > x0 ? (x1 - x0) * 0.05 : 0.5, dy = y1 > y0 ? (y1 - y0) * 0.08 : 0.5;
    ax->setRange(x0 - dx, x1 + dx);
    ay->setRange(y0 - dy, y1 + dy);
    ax->applyNiceNumbers();
    ay->applyNiceNumbers();
  }
  chart->setTitle(map ? QStringLiteral("Pass/fail over %1 and %2").arg(xTitle, yTitle)
                      : QStringLiteral("%1 against %2").arg(yTitle, xTitle));
}

}  // namespace acumen::plot
