// The Sweep dialog (sweep_dialog.h). The core headers come before any Qt header: Qt's `slots`
// macro would otherwise rewrite Store::slots (core/eval/store.h).
#include "core/sim/pipeline.h"
#include "core/sim/sweep.h"
#include "core/support/source.h"

#include "app/ide/limits_dialog.h"
#include "app/ide/sweep_dialog.h"
#include "app/plot/sweep_charts.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QSpinBox>
#include <QSplitter>
#include <QStandardItemModel>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QtCharts/QChart>
#include <QtCharts/QChartView>
#include <QtCharts/QLineSeries>
#include <QtCharts/QValueAxis>
#include <QtConcurrent/QtConcurrent>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace acumen::ide {
namespace {

enum ParamColumn { kVary, kName, kDefault, kValues };

QString q(const std::string& s) {
  return QString::fromStdString(s);
}

QStringList nonEmptyLines(const QPlainTextEdit* e) {
  QStringList out;
  for (const QString& l : e->toPlainText().split(QLatin1Char('\n'))) {
    QString t = l.trimmed();
    if (!t.isEmpty() && !t.startsWith(QLatin1String("//"))) out << t;
  }
  return out;
}

// A value as a table cell: numbers as numbers, so that the column sorts by value.
QStandardItem* valueItem(const Value& v) {
  auto* item = new QStandardItem;
  if (v.isNumber())
    item->setData(v.asDouble(), Qt::DisplayRole);
  else
    item->setText(q(sim::rowValueText(v)));
  item->setEditable(false);
  return item;
}

bool passed(const sim::RunResult& r) {
  return r.status == sim::RunResult::Status::Pass;
}

QColor statusColour(const sim::RunResult& r) {
  return passed(r) ? plot::kPassColour : plot::kFailColour;
}

// "1 run", "5 runs" (no translations are loaded, so %n would show "run(s)").
QString count(qsizetype n, const char* one, const char* many) {
  return QString::number(n) + QLatin1Char(' ') + QLatin1String(n == 1 ? one : many);
}

// A fan plot draws every run; a few hundred points per run are plenty on screen.
constexpr size_t kFanPointsPerRun = 600;

}  // namespace

SweepDialog::SweepDialog(const QString& text, const QString& fileName, const QString& semanticsId,
                         QWidget* parent)
    : QDialog(parent), m_fileName(fileName), m_semanticsId(semanticsId) {
  setWindowTitle(tr("Sweep - %1").arg(QFileInfo(fileName).fileName()));
  setAttribute(Qt::WA_DeleteOnClose, false);
  buildUi();
  QByteArray utf8 = text.toUtf8();
  SourceFile source(fileName.toStdString(),
                    std::string(utf8.constData(), static_cast<size_t>(utf8.size())));
  Diagnostics diags;
  FrontEndOptions options;  // the limits of Model > Limits... (the runs take theirs in start)
  sim::RunLimits unusedRunLimits;
  applyLimitSettings(options, unusedRunLimits);
  std::optional<CompiledModel> model = compile(source, diags, options);
  if (!model) {
    setStatus(tr("The model has errors; fix them in the editor first.\n%1")
                  .arg(q(renderDiagnostics(source, diags.all()))),
              true);
    m_run->setEnabled(false);
    return;
  }
  m_model = std::make_unique<const CompiledModel>(std::move(*model));
  fillParameters();
}

SweepDialog::~SweepDialog() {
  m_cancel.store(true);
  m_future.waitForFinished();
}

void SweepDialog::buildUi() {
  resize(1100, 720);
  auto* top = new QVBoxLayout(this);
  auto* split = new QSplitter(Qt::Horizontal, this);
  top->addWidget(split, 1);

  // Left: what to vary, what to measure, how to run.
  auto* left = new QWidget(split);
  auto* form = new QVBoxLayout(left);
  form->setContentsMargins(0, 0, 0, 0);
  form->addWidget(new QLabel(tr("Values the model sets at creation (tick to vary):"), left));
  m_params = new QTableWidget(0, 4, left);
  m_params->setHorizontalHeaderLabels({tr("Vary"), tr("Name"), tr("Default"), tr("Values")});
  m_params->verticalHeader()->hide();
  m_params->horizontalHeader()->setSectionResizeMode(kValues, QHeaderView::Stretch);
  m_params->setToolTip(
      tr("Values: a value, a list a,b,c, a range a:step:b, uniform(a,b) or "
         "normal(mu,sigma) (with Samples)"));
  form->addWidget(m_params, 2);
  connect(m_params, &QTableWidget::itemChanged, this, [this](QTableWidgetItem* item) {
    // Writing values ticks the row: the user means to vary it.
    if (item->column() != kValues || item->text().trimmed().isEmpty()) return;
    if (QTableWidgetItem* vary = m_params->item(item->row(), kVary))
      if (vary->checkState() != Qt::Checked) vary->setCheckState(Qt::Checked);
  });

  form->addWidget(new QLabel(tr("Measures, one NAME=EXPR per line (max, min, final, at, count, "
                                "first, last over the run):"),
                             left));
  m_measures = new QPlainTextEdit(left);
  m_measures->setPlaceholderText(QStringLiteral("peak=max(b.h)\nbounces=count(b.h' > 0.5)"));
  form->addWidget(m_measures, 1);
  form->addWidget(new QLabel(tr("Requirements a passing run meets, one per line:"), left));
  m_requirements = new QPlainTextEdit(left);
  m_requirements->setPlaceholderText(QStringLiteral("max(b.h) <= 2"));
  form->addWidget(m_requirements, 1);

  auto* opts = new QFormLayout;
  m_fanExpr = new QLineEdit(left);
  m_fanExpr->setPlaceholderText(tr("an expression over one row, e.g. b.h"));
  opts->addRow(tr("Fan plot of:"), m_fanExpr);
  m_samples = new QSpinBox(left);
  m_samples->setRange(0, 1'000'000);
  m_samples->setToolTip(tr("Draws of the distributions (uniform, normal)"));
  opts->addRow(tr("Samples:"), m_samples);
  m_seed = new QSpinBox(left);
  m_seed->setRange(0, 1'000'000'000);
  m_seed->setValue(1);
  opts->addRow(tr("Seed:"), m_seed);
  m_zip = new QCheckBox(tr("Zip the lists (run i takes entry i of each) instead of crossing them"),
                        left);
  opts->addRow(QString(), m_zip);
  m_threads = new QSpinBox(left);
  m_threads->setRange(0, 1024);
  m_threads->setSpecialValueText(tr("every core"));
  opts->addRow(tr("Threads:"), m_threads);
  form->addLayout(opts);

  auto* buttons = new QHBoxLayout;
  m_run = new QPushButton(tr("&Run Sweep"), left);
  m_stop = new QPushButton(tr("&Stop"), left);
  m_stop->setEnabled(false);
  m_export = new QPushButton(tr("&Export CSV..."), left);
  m_export->setEnabled(false);
  buttons->addWidget(m_run);
  buttons->addWidget(m_stop);
  buttons->addStretch(1);
  buttons->addWidget(m_export);
  form->addLayout(buttons);
  m_progress = new QProgressBar(left);
  m_progress->setFormat(tr("%v of %m runs"));
  m_progress->setValue(0);
  form->addWidget(m_progress);
  m_status = new QLabel(left);
  m_status->setWordWrap(true);
  m_status->setTextInteractionFlags(Qt::TextSelectableByMouse);
  form->addWidget(m_status);
  connect(m_run, &QPushButton::clicked, this, [this] { start(); });
  connect(m_stop, &QPushButton::clicked, this, &SweepDialog::stop);
  connect(m_export, &QPushButton::clicked, this, [this] {
    QString path = QFileDialog::getSaveFileName(this, tr("Export Sweep Results"),
                                                QStringLiteral("runs.csv"), tr("CSV (*.csv)"));
    QString error;
    if (!path.isEmpty() && !exportCsv(path, &error))
      QMessageBox::warning(this, tr("Export Sweep Results"), error);
  });

  // Right: the results.
  m_tabs = new QTabWidget(split);
  m_results = new QStandardItemModel(this);
  m_sorted = new QSortFilterProxyModel(this);
  m_sorted->setSourceModel(m_results);
  m_resultsView = new QTableView(m_tabs);
  m_resultsView->setModel(m_sorted);
  m_resultsView->setSortingEnabled(true);
  m_resultsView->sortByColumn(0, Qt::AscendingOrder);
  m_resultsView->setSelectionBehavior(QAbstractItemView::SelectRows);
  m_resultsView->verticalHeader()->hide();
  m_resultsView->setToolTip(tr("Double-click a run to open it in the main window"));
  connect(m_resultsView, &QTableView::doubleClicked, this, &SweepDialog::onResultActivated);
  m_tabs->addTab(m_resultsView, tr("Runs"));

  auto* summary = new QWidget(m_tabs);
  auto* sl = new QVBoxLayout(summary);
  auto* pick = new QHBoxLayout;
  pick->addWidget(new QLabel(tr("Measure:"), summary));
  m_summaryMeasure = new QComboBox(summary);
  pick->addWidget(m_summaryMeasure, 1);
  sl->addLayout(pick);
  m_summaryView = new QChartView(new QChart, summary);
  m_summaryView->setRenderHint(QPainter::Antialiasing);
  sl->addWidget(m_summaryView, 3);
  m_summaryText = new QPlainTextEdit(summary);
  m_summaryText->setReadOnly(true);
  m_summaryText->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
  sl->addWidget(m_summaryText, 1);
  connect(m_summaryMeasure, &QComboBox::currentIndexChanged, this, &SweepDialog::updateSummary);
  m_tabs->addTab(summary, tr("Summary"));

  m_fanView = new QChartView(new QChart, m_tabs);
  m_fanView->setRenderHint(QPainter::Antialiasing);
  m_tabs->addTab(m_fanView, tr("Fan"));

  split->setStretchFactor(0, 2);
  split->setStretchFactor(1, 3);
  auto* close = new QDialogButtonBox(QDialogButtonBox::Close, this);
  connect(close, &QDialogButtonBox::rejected, this, &QDialog::reject);
  top->addWidget(close);
}

void SweepDialog::fillParameters() {
  std::string error;
  if (!sim::sweepParameters(*m_model, m_known, error)) {
    setStatus(tr("The model's initial store cannot be built: %1").arg(q(error)), true);
    m_run->setEnabled(false);
    return;
  }
  QSignalBlocker block(m_params);
  m_params->setRowCount(static_cast<int>(m_known.size()));
  for (int i = 0; i < static_cast<int>(m_known.size()); ++i) {
    const sim::SweepParam& p = m_known[static_cast<size_t>(i)];
    auto* vary = new QTableWidgetItem;
    vary->setFlags(Qt::ItemIsUserCheckable | Qt::ItemIsEnabled);
    vary->setCheckState(Qt::Unchecked);
    m_params->setItem(i, kVary, vary);
    auto* name = new QTableWidgetItem(q(p.name));
    name->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    name->setToolTip(p.isParameter ? tr("a create argument") : tr("a private initial value"));
    m_params->setItem(i, kName, name);
    auto* def = new QTableWidgetItem(q(sim::rowValueText(p.defaultValue)));
    def->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    m_params->setItem(i, kDefault, def);
    m_params->setItem(i, kValues, new QTableWidgetItem);
  }
  m_params->resizeColumnsToContents();
  setStatus(m_known.empty()
                ? tr("The model sets no value at creation that a sweep could vary.")
                : tr("%1 can be varied.")
                      .arg(count(static_cast<qsizetype>(m_known.size()), "value", "values")),
            m_known.empty());
  if (m_known.empty()) m_run->setEnabled(false);
}

bool SweepDialog::setValues(const QString& name, const QString& spec) {
  for (int r = 0; r < m_params->rowCount(); ++r)
    if (m_params->item(r, kName)->text() == name) {
      m_params->item(r, kValues)->setText(spec);
      m_params->item(r, kVary)->setCheckState(Qt::Checked);
      return true;
    }
  return false;
}

QString SweepDialog::statusText() const {
  return m_status->text();
}

void SweepDialog::setStatus(const QString& text, bool error) {
  m_status->setText(text);
  m_status->setStyleSheet(error ? QStringLiteral("color: #c62828;") : QString());
}

QString SweepDialog::defaultFanExpression() const {
  // The quantity the first measure aggregates (max(quad.P[2]) -> quad.P[2]) is the one the
  // user cares about over time.
  if (!m_sweep || m_sweep->measures().empty()) return {};
  const sim::Measure& m = m_sweep->measures().front();
  if (m.aggregates.empty()) return {};
  const SourceRange& r = m.aggregates.front().arg->range;
  return q(m.source->text().substr(r.begin, r.end - r.begin));
}

bool SweepDialog::start() {
  if (m_running || !m_model) return false;
  std::string error;
  auto fail = [&](const QString& why) {
    setStatus(why, true);
    return false;
  };
  std::vector<sim::ParamSpec> specs;
  for (int r = 0; r < m_params->rowCount(); ++r) {
    if (m_params->item(r, kVary)->checkState() != Qt::Checked) continue;
    QString values = m_params->item(r, kValues)->text().trimmed();
    QString name = m_params->item(r, kName)->text();
    if (values.isEmpty())
      return fail(tr("%1: write the values to try (e.g. 1,2,3 or 0:0.1:1)").arg(name));
    sim::ParamSpec p;
    if (!sim::parseParamSpec((name + QLatin1Char('=') + values).toStdString(), p, error))
      return fail(q(error));
    specs.push_back(std::move(p));
  }
  if (specs.empty()) return fail(tr("Tick at least one value to vary and write its values."));
  sim::PlanOptions po;
  po.zip = m_zip->isChecked();
  po.samples = static_cast<size_t>(m_samples->value());
  po.seed = static_cast<uint64_t>(m_seed->value());
  sim::SweepPlan plan;
  if (!sim::makePlan(m_known, specs, po, plan, error)) return fail(q(error));
  std::vector<sim::Measure> measures, requirements;
  for (const QString& line : nonEmptyLines(m_measures)) {
    sim::Measure m;
    if (!sim::parseMeasure(line.toStdString(), false, *m_model, m, error)) return fail(q(error));
    for (const sim::Measure& o : measures)
      if (o.name == m.name) return fail(tr("Two measures are named %1.").arg(q(m.name)));
    measures.push_back(std::move(m));
  }
  for (const QString& line : nonEmptyLines(m_requirements)) {
    sim::Measure m;
    if (!sim::parseMeasure(line.toStdString(), true, *m_model, m, error)) return fail(q(error));
    requirements.push_back(std::move(m));
  }
  m_sweep = std::make_unique<sim::Sweep>(*m_model, std::move(plan), std::move(measures),
                                         std::move(requirements));
  if (m_fanExpr->text().trimmed().isEmpty()) m_fanExpr->setText(defaultFanExpression());
  m_series.reset();
  if (QString fan = m_fanExpr->text().trimmed(); !fan.isEmpty()) {
    sim::Measure s;
    if (!sim::parseMeasure(fan.toStdString(), true, *m_model, s, error))
      return fail(tr("Fan plot: %1").arg(q(error)));
    if (!s.aggregates.empty())
      return fail(
          tr("Fan plot: '%1' must be an expression over one row (no max, min, ...)").arg(fan));
    m_series = std::make_unique<sim::Measure>(std::move(s));
  }

  // The results table: run, the parameters, the measures, status, message, wall time.
  m_done.clear();
  m_results->clear();
  QStringList header{tr("Run")};
  for (const sim::SweepParam& p : m_sweep->plan().params) header << q(p.name);
  for (const sim::Measure& m : m_sweep->measures()) header << q(m.name);
  header << tr("Status") << tr("Message") << tr("Wall (s)");
  m_results->setHorizontalHeaderLabels(header);
  {
    QSignalBlocker block(m_summaryMeasure);
    m_summaryMeasure->clear();
    for (const sim::Measure& m : m_sweep->measures()) m_summaryMeasure->addItem(q(m.name));
    m_summaryMeasure->addItem(tr("pass/fail"));
  }
  m_progress->setRange(0, static_cast<int>(m_sweep->runCount()));
  m_progress->setValue(0);
  m_cancel.store(false);
  m_running = true;
  m_stopped = false;
  m_run->setEnabled(false);
  m_stop->setEnabled(true);
  m_export->setEnabled(false);
  setStatus(
      tr("Running %1...").arg(count(static_cast<qsizetype>(m_sweep->runCount()), "run", "runs")),
      false);

  sim::SweepRunOptions ro;
  ro.semantics = sim::registry().find(m_semanticsId.toStdString());
  if (!ro.semantics) ro.semantics = &chooseSemantics(*m_model, nullptr);
  ro.threads = static_cast<unsigned>(m_threads->value());
  FrontEndOptions unusedFrontEnd;
  applyLimitSettings(unusedFrontEnd, ro.simulation.limits);  // Model > Limits...
  ro.cancel = &m_cancel;
  ro.series = m_series.get();
  ro.onResult = [this](const sim::RunResult& r) {
    QMetaObject::invokeMethod(
        this, [this, r] { addResult(r); }, Qt::QueuedConnection);
  };
  const sim::Sweep* sweep = m_sweep.get();
  m_future = QtConcurrent::run([this, sweep, ro] {
    sweep->run(ro);
    QMetaObject::invokeMethod(this, &SweepDialog::onFinished, Qt::QueuedConnection);
  });
  return true;
}

void SweepDialog::stop() {
  if (!m_running) return;
  m_stopped = true;
  m_cancel.store(true);
  setStatus(tr("Stopping..."), false);
}

void SweepDialog::addResult(const sim::RunResult& r) {
  QList<QStandardItem*> row;
  auto* run = new QStandardItem;
  run->setData(static_cast<qulonglong>(r.index), Qt::DisplayRole);
  run->setData(static_cast<qulonglong>(r.index), Qt::UserRole);
  run->setEditable(false);
  row << run;
  for (const Value& v : m_sweep->plan().runs[r.index]) row << valueItem(v);
  for (const std::optional<Value>& m : r.measures) {
    auto* item = m ? valueItem(*m) : new QStandardItem(tr("n/a"));
    item->setEditable(false);
    row << item;
  }
  auto* status = new QStandardItem(q(sim::statusName(r.status)));
  status->setForeground(statusColour(r));
  row << status << new QStandardItem(q(r.message));
  auto* wall = new QStandardItem;
  wall->setData(r.wallSeconds, Qt::DisplayRole);
  row << wall;
  for (QStandardItem* i : row) i->setEditable(false);
  m_results->appendRow(row);
  m_done.push_back(r);
  m_progress->setValue(static_cast<int>(m_done.size()));
}

void SweepDialog::onFinished() {
  m_running = false;
  m_run->setEnabled(true);
  m_stop->setEnabled(false);
  m_export->setEnabled(!m_done.empty());
  // Queued results arrive before this call (same queue, posted earlier).
  std::string summary = sim::summaryText(*m_sweep, m_done);
  m_summaryText->setPlainText(q(summary));
  size_t bad = static_cast<size_t>(std::count_if(
      m_done.begin(), m_done.end(), [](const sim::RunResult& r) { return !passed(r); }));
  QString text = tr("%1 of %2 runs done, %3 passed, %4 failed.")
                     .arg(m_done.size())
                     .arg(m_sweep->runCount())
                     .arg(m_done.size() - bad)
                     .arg(bad);
  if (m_stopped) text = tr("Stopped. ") + text;
  setStatus(text, bad > 0);
  m_resultsView->resizeColumnsToContents();
  updateSummary();
  updateFan();
  emit finished();
}

bool SweepDialog::exportCsv(const QString& path, QString* error) const {
  if (!m_sweep) return false;
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    if (error) *error = tr("Cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  std::string text = sim::csvHeader(*m_sweep);
  for (const sim::RunResult& r : m_done) text += sim::csvRow(*m_sweep, r);
  if (f.write(text.data(), static_cast<qint64>(text.size())) != static_cast<qint64>(text.size()) ||
      !f.flush()) {
    if (error) *error = tr("Cannot write %1: %2").arg(path, f.errorString());
    return false;
  }
  return true;
}

void SweepDialog::updateSummary() {
  if (!m_sweep) return;
  // The chart code `acumen-cli sweep --plot` uses too (app/plot/sweep_charts.h).
  plot::SweepChartData data;
  for (const sim::SweepParam& p : m_sweep->plan().params) data.params << q(p.name);
  for (const sim::Measure& m : m_sweep->measures()) data.measures << q(m.name);
  auto number = [](const Value& v) {
    return v.isNumber() ? v.asDouble() : std::numeric_limits<double>::quiet_NaN();
  };
  for (const sim::RunResult& r : m_done) {
    plot::SweepChartData::Run run;
    run.index = static_cast<int>(r.index);
    for (const Value& v : m_sweep->plan().runs[r.index]) run.params << number(v);
    for (const std::optional<Value>& m : r.measures)
      run.measures << (m ? number(*m) : std::numeric_limits<double>::quiet_NaN());
    run.passed = passed(r);
    data.runs << run;
  }
  int measure = m_summaryMeasure->currentIndex();
  plot::drawSummary(m_summaryView->chart(), data,
                    measure < static_cast<int>(data.measures.size()) ? measure : -1);
}

void SweepDialog::updateFan() {
  QChart* chart = m_fanView->chart();
  chart->removeAllSeries();
  for (QAbstractAxis* a : chart->axes()) chart->removeAxis(a);
  chart->legend()->hide();
  if (!m_series) {
    chart->setTitle(tr("No fan plot: write an expression under \"Fan plot of\""));
    return;
  }
  auto* ax = new QValueAxis;
  auto* ay = new QValueAxis;
  ax->setTitleText(tr("time"));
  ay->setTitleText(q(m_series->text));
  chart->addAxis(ax, Qt::AlignBottom);
  chart->addAxis(ay, Qt::AlignLeft);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  QStringList problems;
  for (const sim::RunResult& r : m_done) {
    if (!r.seriesError.empty()) problems << tr("run %1: %2").arg(r.index).arg(q(r.seriesError));
    if (r.series.empty()) continue;
    auto* s = new QLineSeries;
    QColor c = passed(r) ? plot::kLineColour : plot::kFailColour;
    c.setAlpha(m_done.size() > 20 ? 90 : 200);
    QPen pen(c);
    pen.setWidthF(1.2);
    s->setPen(pen);
    size_t stride = std::max<size_t>(1, r.series.size() / kFanPointsPerRun);
    QList<QPointF> pts;
    for (size_t i = 0; i < r.series.size(); i += stride) {
      auto [t, v] = r.series[i];
      pts << QPointF(t, v);
    }
    if ((r.series.size() - 1) % stride)
      pts << QPointF(r.series.back().first, r.series.back().second);
    for (const QPointF& p : pts) {
      if (!std::isfinite(p.y())) continue;
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
      y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
    }
    s->replace(pts);
    chart->addSeries(s);
    s->attachAxis(ax);
    s->attachAxis(ay);
  }
  if (x0 <= x1) {
    ax->setRange(x0, x1 > x0 ? x1 : x0 + 1);
    double dy = y1 > y0 ? (y1 - y0) * 0.05 : 0.5;
    ay->setRange(y0 - dy, y1 + dy);
    ay->applyNiceNumbers();
  }
  chart->setTitle(
      tr("%1 over %2")
          .arg(q(m_series->text), count(static_cast<qsizetype>(m_done.size()), "run", "runs")) +
      (problems.isEmpty() ? QString() : QStringLiteral("\n") + problems.first()));
}

void SweepDialog::onResultActivated(const QModelIndex& index) {
  if (!m_sweep || !index.isValid()) return;
  QModelIndex source = m_sorted->mapToSource(index);
  bool ok = false;
  size_t run = m_results->item(source.row(), 0)->data(Qt::UserRole).toULongLong(&ok);
  if (!ok || run >= m_sweep->runCount()) return;
  QStringList values;
  const auto& params = m_sweep->plan().params;
  for (size_t i = 0; i < params.size(); ++i)
    values << q(params[i].name + "=" + sim::rowValueText(m_sweep->plan().runs[run][i]));
  emit openRun(values, static_cast<int>(run));
}

}  // namespace acumen::ide
