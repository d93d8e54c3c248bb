#include "app/ide/plot_view.h"

#include "app/ide/icons.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QKeyEvent>
#include <QLabel>
#include <QMenu>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPdfWriter>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTimer>
#include <QToolButton>
#include <QTreeView>
#include <QVBoxLayout>
#include <algorithm>
#include <climits>
#include <cmath>

#include "app/ide/run_controller.h"

namespace acumen::ide {
namespace {

constexpr int kColumnRole = Qt::UserRole + 1;
constexpr int kDefaultMax = 16;     // the default choice plots at most this many strips
constexpr int kSampleColumns = 6;   // ... and, when nothing changes, the first few scalars
constexpr int kMinLeftMargin = 48;  // room for the y tick labels (wider labels widen it)
constexpr int kRightMargin = 12;
constexpr int kBottomMargin = 22;
constexpr int kTopMargin = 4;
constexpr int kStripGap = 4;
constexpr int kMinTicks = 3;  // labelled y ticks per strip, at least

const QColor kOverlayColours[] = {QColor(0xd0, 0x20, 0x20), QColor(0x20, 0x50, 0xd0),
                                  QColor(0x10, 0x90, 0x30), QColor(0xc0, 0x70, 0x00),
                                  QColor(0x80, 0x20, 0xa0), QColor(0x00, 0x90, 0x90),
                                  QColor(0x60, 0x60, 0x60), QColor(0xd0, 0x40, 0x90)};

// The number of multiples of `step` in [a, b].
int tickCount(double a, double b, double step) {
  return static_cast<int>(std::floor(b / step + 1e-9) - std::ceil(a / step - 1e-9)) + 1;
}

// Tick positions at 1, 2 or 5 times a power of ten: about `target` of them across [a, b], and
// never fewer than `atLeast` (the step shrinks until that many fit). *stepOut gets the step.
QVector<double> ticks(double a, double b, int target, int atLeast = 0, double* stepOut = nullptr) {
  QVector<double> out;
  if (!(b > a) || !std::isfinite(a) || !std::isfinite(b)) return out;
  double raw = (b - a) / std::max(1, target);
  double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  // Smaller nice steps: 5 -> 2 -> 1 -> 0.5 ... times the power of ten.
  for (int guard = 0; guard < 12 && tickCount(a, b, step) < atLeast; ++guard) {
    double lead = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    step *= lead > 4.5 ? 0.4 : 0.5;
  }
  if (stepOut) *stepOut = step;
  for (double t = std::ceil(a / step - 1e-9) * step; t <= b + step * 1e-9; t += step)
    out << (std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

// A tick label with as many decimals as the step needs, so neighbours never read the same.
QString tickLabel(double v, double step) {
  if (v == 0) return QStringLiteral("0");
  double big = std::max(std::abs(v), step);
  if (big < 1e6 && step >= 1e-5) {
    int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    return QString::number(v, 'f', decimals);
  }
  int digits = static_cast<int>(std::floor(std::log10(big)) - std::floor(std::log10(step))) + 1;
  return QString::number(v, 'g', std::clamp(digits, 1, 15));
}

}  // namespace

// --- PlotView ----------------------------------------------------------------------------

PlotView::PlotView(RunController* runner, QWidget* parent) : QWidget(parent), m_runner(runner) {
  m_model = new QStandardItemModel(this);
  m_model->setHorizontalHeaderLabels({tr("Variables")});
  m_tree = new QTreeView;
  m_tree->setModel(m_model);
  m_tree->setHeaderHidden(true);
  m_tree->setUniformRowHeights(true);
  m_canvas = new PlotCanvas(this);
  m_readout = new QLabel(tr("Hover over the plot to read values"));
  m_readout->setTextInteractionFlags(Qt::TextSelectableByMouse);
  m_overlay = new QCheckBox(tr("Overlay"));
  m_overlay->setToolTip(tr("Draw all curves in one frame instead of stacked strips"));
  m_enabled = new QCheckBox(tr("Plot"));
  m_enabled->setChecked(true);
  m_diffBox = new QCheckBox(tr("Differences"));
  m_diffBox->setToolTip(tr("Under each strip, the other runs minus the main run"));
  m_diffBox->setVisible(false);
  m_style = new QComboBox;
  m_style->addItems({tr("Lines"), tr("Dots"), tr("Both")});
  auto tool = [this](const QString& text, const QString& tip, QStyle::StandardPixmap icon) {
    auto* b = new QToolButton;
    b->setText(text);
    b->setToolTip(tip);
    if (icon != QStyle::SP_CustomBase) b->setIcon(style()->standardIcon(icon));
    return b;
  };
  QToolButton* home = tool(tr("Reset"), tr("Reset zoom (Home)"), QStyle::SP_CustomBase);
  home->setIcon(drawnIcon(DrawnIcon::Home));
  home->setObjectName(QStringLiteral("resetZoomButton"));
  QToolButton* back =
      tool(tr("Undo"), tr("Back to the previous view (Backspace)"), QStyle::SP_ArrowBack);
  QToolButton* zin = tool(QStringLiteral("+"), tr("Zoom in"), QStyle::SP_CustomBase);
  QToolButton* zout = tool(QStringLiteral("\u2212"), tr("Zoom out"), QStyle::SP_CustomBase);
  QToolButton* png =
      tool(tr("Save"), tr("Save the plot as a PNG image, an SVG drawing or a PDF document"),
           QStyle::SP_DialogSaveButton);
  png->setObjectName(QStringLiteral("exportButton"));
  png->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  png->setPopupMode(QToolButton::InstantPopup);
  auto* exportMenu = new QMenu(png);
  exportMenu->addAction(tr("PNG image..."), this,
                        [this] { exportInteractive(QStringLiteral("png")); });
  exportMenu->addAction(tr("SVG drawing..."), this,
                        [this] { exportInteractive(QStringLiteral("svg")); });
  exportMenu->addAction(tr("PDF document..."), this,
                        [this] { exportInteractive(QStringLiteral("pdf")); });
  png->setMenu(exportMenu);

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(2, 2, 2, 2);
  bar->addWidget(m_enabled);
  bar->addWidget(m_overlay);
  bar->addWidget(m_diffBox);
  bar->addWidget(m_style);
  bar->addWidget(home);
  bar->addWidget(back);
  bar->addWidget(zin);
  bar->addWidget(zout);
  bar->addStretch(1);
  bar->addWidget(png);
  auto* hint =
      new QLabel(tr("Click a strip: zoom into it (again: all)  Left drag: zoom  Right drag: pan  "
                    "Wheel: zoom"));
  hint->setStyleSheet(QStringLiteral("color: #808080"));

  auto* right = new QWidget;
  auto* rl = new QVBoxLayout(right);
  rl->setContentsMargins(0, 0, 0, 0);
  rl->setSpacing(2);
  rl->addLayout(bar);
  rl->addWidget(m_readout);
  // Strips never shrink below a readable height: with many of them the canvas scrolls.
  m_scroll = new QScrollArea;
  m_scroll->setWidget(m_canvas);
  m_scroll->setWidgetResizable(true);
  m_scroll->setFrameShape(QFrame::NoFrame);
  m_scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  rl->addWidget(m_scroll, 1);
  rl->addWidget(hint);
  auto* split = new QSplitter(Qt::Horizontal);
  split->addWidget(m_tree);
  split->addWidget(right);
  split->setStretchFactor(0, 0);
  split->setStretchFactor(1, 1);
  split->setSizes({180, 450});
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(split);

  connect(m_model, &QStandardItemModel::itemChanged, this, &PlotView::onItemChanged);
  connect(m_overlay, &QCheckBox::toggled, m_canvas, &PlotCanvas::setOverlay);
  connect(m_diffBox, &QCheckBox::toggled, this, [this] {
    rebuildDifferences();
    m_canvas->updateMinimumHeight();
    m_canvas->update();
  });
  connect(m_enabled, &QCheckBox::toggled, this, [this] {
    RunData::Reader r(m_runner->data());
    if (r) syncSeries(*r.get());
    m_canvas->update();
  });
  connect(m_style, &QComboBox::currentIndexChanged, this,
          [this](int i) { m_canvas->setStyle(static_cast<PlotCanvas::Style>(i)); });
  connect(home, &QToolButton::clicked, m_canvas, &PlotCanvas::resetView);
  connect(back, &QToolButton::clicked, m_canvas, &PlotCanvas::undo);
  connect(zin, &QToolButton::clicked, this, [this] { m_canvas->zoomBy(1 / 1.5); });
  connect(zout, &QToolButton::clicked, this, [this] { m_canvas->zoomBy(1.5); });
  connect(m_canvas, &PlotCanvas::hoverText, m_readout, [this](const QString& t) {
    m_readout->setText(!t.isEmpty()              ? t
                       : !m_choiceText.isEmpty() ? m_choiceText
                                                 : tr("Hover over the plot to read values"));
  });
}

void PlotView::runFinished() {
  refresh();
  RunData::Reader r(m_runner->data());
  if (r && m_autoChecks) applyDefaultChoice(*r.get());  // a `_plot` may have changed
  m_canvas->update();
}

// Per column, the smallest and largest value so far (only while the default choice stands).
// True when a column is seen to change for the first time.
bool PlotView::trackRanges(const TraceAccess& t, int fromRow, int toRow) {
  m_ranges.resize(static_cast<size_t>(m_columns));
  bool news = false;
  for (auto it = m_columnItems.cbegin(); it != m_columnItems.cend(); ++it) {
    int c = it.key();
    Range& r = m_ranges[static_cast<size_t>(c)];
    if (r.hi > r.lo) continue;  // known to change
    for (int i = fromRow; i < toRow; ++i) {
      double v = t.number(i, c);
      if (v == v) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
    }
    news = news || r.hi > r.lo;
  }
  return news;
}

// The default choice (issue 14 item 3): the state variables (the fields the model integrates),
// then the other fields that change, at most kDefaultMax; simulator columns never. An object
// with a `_plot` (DIALECT-2015 5.2) shows exactly the fields it names instead. When nothing
// qualifies, the first few scalars, so the plot is never empty.
void PlotView::applyDefaultChoice(const TraceAccess& t) {
  QList<int> cols = m_columnItems.keys();
  std::sort(cols.begin(), cols.end());
  std::vector<int> state, changing, named, scalars;
  int listedObjects = 0;
  QHash<QString, int> listed;  // object name -> 1 when it has a _plot
  for (int c : cols) {
    const ColumnInfo& info = t.column(c);
    if (info.simulator) continue;
    QStringList fields;
    if (t.plotList(c, fields)) {
      if (!listed.contains(info.objectName)) ++listedObjects;
      listed.insert(info.objectName, 1);
      if (fields.contains(info.fieldName)) named.push_back(c);
      continue;
    }
    const Range& r = m_ranges[static_cast<size_t>(c)];
    if (info.state)
      state.push_back(c);
    else if (r.hi > r.lo)
      changing.push_back(c);
    else if (info.element < 0 && scalars.size() < static_cast<size_t>(kSampleColumns))
      scalars.push_back(c);
  }
  // The state variables even when they stay put (a quadcopter's angles staying 0 tell the
  // user something), then the other fields that change, at most kDefaultMax strips.
  std::vector<int> chosen = named;
  for (const std::vector<int>* group : {&state, &changing})
    for (int c : *group)
      if (chosen.size() < static_cast<size_t>(kDefaultMax)) chosen.push_back(c);
  size_t wanted = named.size() + state.size() + changing.size();
  bool fallback = chosen.empty();
  if (fallback) chosen = scalars;
  std::sort(chosen.begin(), chosen.end());
  m_updatingChecks = true;
  for (int c : cols) {
    QStandardItem* leaf = m_columnItems[c];
    bool on = std::binary_search(chosen.begin(), chosen.end(), c);
    if ((leaf->checkState() == Qt::Checked) != on) {
      leaf->setCheckState(on ? Qt::Checked : Qt::Unchecked);
      propagateUp(leaf);
    }
  }
  m_updatingChecks = false;
  QString text;
  if (fallback)
    text = tr("%1 variables, none that changes yet: showing the first %2")
               .arg(cols.size())
               .arg(chosen.size());
  else if (wanted > chosen.size())
    text = tr("%1 variables: showing %2 of the %3 state variables and fields that change; tick "
              "others in the tree")
               .arg(cols.size())
               .arg(chosen.size())
               .arg(wanted);
  else if (listedObjects && state.empty() && changing.empty())
    // Every plotted object has a `_plot`: its list is the whole choice ("0 state variables"
    // read as if the model had none).
    text = tr("%1 variables: showing the %2 that _plot names").arg(cols.size()).arg(named.size());
  else
    text =
        tr("%1 variables: showing %2 state variables and %3 other fields that change%4")
            .arg(cols.size())
            .arg(state.size())
            .arg(changing.size())
            .arg(listedObjects ? tr(", and the %1 that _plot names").arg(named.size()) : QString());
  m_choiceText = text;
  m_readout->setText(text);
  syncSeries(t);
}

void PlotView::clearAll() {
  m_autoChecks = true;
  m_choiceText.clear();
  m_columnsChosen = 0;
  m_ranges.clear();
  m_updatingChecks = true;
  m_model->removeRows(0, m_model->rowCount());
  m_updatingChecks = false;
  m_objectItems.clear();
  m_fieldItems.clear();
  m_columnItems.clear();
  m_columns = 0;
  m_rows = 0;
  m_times.clear();
  m_series.clear();
}

void PlotView::reset() {
  clearAll();
  m_canvas->resetView();
  refresh();
}

void PlotView::refresh() {
  {
    RunData::Reader r(m_runner->data());
    const TraceAccess* t = r.get();
    int rows = t ? t->rowCount() : 0;
    int cols = t ? t->columnCount() : 0;
    if (rows < m_rows || cols < m_columns) clearAll();  // results were cleared
    if (t && cols > m_columns) {
      int from = m_columns;
      m_columns = cols;
      addColumns(*t, from, cols);
    }
    if (t) {
      m_times.reserve(static_cast<size_t>(rows));
      for (int i = m_rows; i < rows; ++i) m_times.push_back(t->time(i));
      for (Series& s : m_series)
        if (s.diffOf == 0) fillSeries(*t, s, m_rows, rows);
    }
    int before = m_rows;
    bool newColumns = t && cols > m_columnsChosen;
    m_rows = rows;
    // The choice changes only when columns arrive or one starts to change: streaming rows
    // of an unchanged choice cost one pass over the columns still constant.
    if (t && m_autoChecks && (trackRanges(*t, before, rows) || newColumns)) {
      m_columnsChosen = cols;
      applyDefaultChoice(*t);
    }
  }
  refreshOthers();
  if (comparing()) rebuildDifferences();
  m_canvas->updateMinimumHeight();
  m_canvas->update();
}

// --- comparing runs ----------------------------------------------------------------------

QColor PlotView::runColour(int run) {
  return kOverlayColours[static_cast<size_t>(run) % std::size(kOverlayColours)];
}

QStringList PlotView::runLabels() const {
  QStringList out;
  if (!comparing()) return out;
  out << m_primaryLabel;
  for (const OtherRun& o : m_others) out << o.label;
  return out;
}

void PlotView::setComparison(const QString& primaryLabel,
                             const QVector<QPair<QString, const RunController*>>& others) {
  m_primaryLabel = primaryLabel;
  m_others.clear();
  for (const auto& [label, runner] : others) {
    OtherRun o;
    o.label = label;
    o.runner = runner;
    m_others.push_back(std::move(o));
  }
  for (Series& s : m_series) {
    s.other.assign(m_others.size(), {});
    s.otherColumn.assign(m_others.size(), -1);
  }
  m_diffBox->setVisible(comparing());
  refresh();
}

bool PlotView::differences() const {
  return m_diffBox->isChecked();
}

void PlotView::setDifferences(bool on) {
  m_diffBox->setChecked(on);
}

// New rows and columns of the other runs; each series picks up its column there by name.
void PlotView::refreshOthers() {
  for (size_t k = 0; k < m_others.size(); ++k) {
    OtherRun& o = m_others[k];
    RunData::Reader r(o.runner->data());
    const TraceAccess* t = r.get();
    int rows = t ? t->rowCount() : 0;
    if (static_cast<size_t>(rows) < o.times.size()) {  // cleared
      o.times.clear();
      o.columnByName.clear();
      o.columns = 0;
      for (Series& s : m_series) {
        if (k < s.other.size()) s.other[k].clear();
        if (k < s.otherColumn.size()) s.otherColumn[k] = -1;
      }
    }
    if (!t) continue;
    for (int c = o.columns; c < t->columnCount(); ++c) o.columnByName.insert(t->column(c).name, c);
    o.columns = t->columnCount();
    for (int i = static_cast<int>(o.times.size()); i < rows; ++i) o.times.push_back(t->time(i));
    for (Series& s : m_series)
      if (s.diffOf == 0) fillOther(s, k, *t);
  }
}

void PlotView::fillOther(Series& s, size_t k, const TraceAccess& t) {
  if (s.other.size() < m_others.size()) {
    s.other.resize(m_others.size());
    s.otherColumn.resize(m_others.size(), -1);
  }
  const OtherRun& o = m_others[k];
  std::vector<double>& v = s.other[k];
  if (s.otherColumn[k] < 0) {
    s.otherColumn[k] = o.columnByName.value(s.name, -1);
    if (s.otherColumn[k] < 0) return;
    v.clear();
  }
  int c = s.otherColumn[k], first = 0, last = 0;
  t.lifetime(c, first, last);
  for (int i = static_cast<int>(v.size()); i < static_cast<int>(o.times.size()); ++i)
    v.push_back(i >= first && i < last ? t.number(i, c) : qQNaN());
}

// The value of a curve at time t: the row at t (the first of several at one instant), else
// linear between the rows around t; NaN outside its rows or where it has no value.
static double valueAt(const std::vector<double>& times, const std::vector<double>& values,
                      double t) {
  size_t n = std::min(times.size(), values.size());
  size_t j =
      std::lower_bound(times.begin(), times.begin() + static_cast<long>(n), t) - times.begin();
  if (j < n && times[j] == t) return values[j];
  if (j == 0 || j >= n) return qQNaN();
  double t0 = times[j - 1], t1 = times[j];
  double a = (t - t0) / (t1 - t0);
  return values[j - 1] + a * (values[j] - values[j - 1]);
}

// Difference strips, rebuilt from the series they follow (after every refresh while comparing).
void PlotView::rebuildDifferences() {
  std::vector<Series> next;
  for (Series& s : m_series) {
    if (s.diffOf != 0) continue;
    next.push_back(std::move(s));
    if (!m_diffBox->isChecked()) continue;
    const Series& base = next.back();
    for (size_t k = 0; k < m_others.size(); ++k) {
      Series d;
      d.column = base.column;
      d.diffOf = static_cast<int>(k) + 1;
      d.name = QStringLiteral("\u0394 %1: %2 \u2212 %3")
                   .arg(base.name, m_others[k].label, m_primaryLabel);
      d.values.resize(base.values.size(), qQNaN());
      if (k < base.other.size() && !base.other[k].empty())
        for (size_t i = 0; i < base.values.size() && i < m_times.size(); ++i)
          d.values[i] = valueAt(m_others[k].times, base.other[k], m_times[i]) - base.values[i];
      next.push_back(std::move(d));
    }
  }
  m_series = std::move(next);
}

QVector<PlotView::Curve> PlotView::curvesOf(const Series& s) const {
  QVector<Curve> out;
  if (s.diffOf != 0) {
    out.push_back({&m_times, &s.values, s.diffOf});
    return out;
  }
  out.push_back({&m_times, &s.values, 0});
  for (size_t k = 0; k < m_others.size() && k < s.other.size(); ++k)
    if (k < s.otherColumn.size() && s.otherColumn[k] >= 0)
      out.push_back({&m_others[k].times, &s.other[k], static_cast<int>(k) + 1});
  return out;
}

bool PlotView::curve(const QString& name, int run, std::vector<double>& times,
                     std::vector<double>& values) const {
  for (const Series& s : m_series) {
    if (s.diffOf != 0 || s.name != name) continue;
    for (const Curve& c : curvesOf(s))
      if (c.run == run) {
        times = *c.times;
        values = *c.values;
        values.resize(std::min(values.size(), times.size()));
        times.resize(values.size());
        return true;
      }
  }
  return false;
}

// The tree: object -> field -> element. Only numeric columns are offered (11.8); simulator
// columns too, but unchecked.
void PlotView::addColumns(const TraceAccess& t, int from, int to) {
  m_updatingChecks = true;
  for (int c = from; c < to; ++c) {
    const ColumnInfo& info = t.column(c);
    if (!info.numeric || info.internal) continue;
    QStandardItem*& obj = m_objectItems[info.objectName];
    if (!obj) {
      obj = new QStandardItem(info.objectName);
      obj->setEditable(false);
      obj->setCheckable(true);
      obj->setUserTristate(true);
      obj->setData(-1, kColumnRole);
      m_model->appendRow(obj);
    }
    QStandardItem* parent = obj;
    QString leafText = info.fieldName;
    if (info.element >= 0) {
      QString key = info.objectName + QLatin1Char('.') + info.fieldName;
      QStandardItem*& field = m_fieldItems[key];
      if (!field) {
        field = new QStandardItem(info.fieldName);
        field->setEditable(false);
        field->setCheckable(true);
        field->setUserTristate(true);
        field->setData(-1, kColumnRole);
        obj->appendRow(field);
      }
      parent = field;
      leafText = QStringLiteral("[%1]").arg(info.element);
    }
    auto* leaf = new QStandardItem(leafText);
    leaf->setEditable(false);
    leaf->setCheckable(true);
    leaf->setData(c, kColumnRole);
    leaf->setToolTip(info.name);
    leaf->setCheckState(Qt::Unchecked);  // the default choice or the user checks it
    parent->appendRow(leaf);
    m_columnItems.insert(c, leaf);
    propagateUp(leaf);
  }
  m_updatingChecks = false;
  if (from == 0) m_tree->expandToDepth(0);
  if (!m_autoChecks) syncSeries(t);
}

void PlotView::propagateDown(QStandardItem* item, Qt::CheckState state) {
  for (int i = 0; i < item->rowCount(); ++i) {
    item->child(i)->setCheckState(state);
    propagateDown(item->child(i), state);
  }
}

void PlotView::propagateUp(QStandardItem* item) {
  for (QStandardItem* p = item->parent(); p; p = p->parent()) {
    int on = 0, partial = 0;
    for (int i = 0; i < p->rowCount(); ++i) {
      on += p->child(i)->checkState() == Qt::Checked;
      partial += p->child(i)->checkState() == Qt::PartiallyChecked;
    }
    p->setCheckState(on == p->rowCount()       ? Qt::Checked
                     : on == 0 && partial == 0 ? Qt::Unchecked
                                               : Qt::PartiallyChecked);
  }
}

void PlotView::onItemChanged(QStandardItem* item) {
  if (m_updatingChecks) return;
  m_autoChecks = false;  // the user chose
  m_updatingChecks = true;
  Qt::CheckState st = item->checkState();
  if (item->rowCount() > 0) {
    // A user click on a parent cycles through the partial state; treat that as "all on".
    if (st == Qt::PartiallyChecked) {
      st = Qt::Checked;
      item->setCheckState(st);
    }
    propagateDown(item, st);
  }
  propagateUp(item);
  m_updatingChecks = false;
  RunData::Reader r(m_runner->data());
  if (r) syncSeries(*r.get());
  describeUserChoice();
  m_canvas->update();
}

// Once the user ticks or unticks, the readout describes the user's choice, not the default.
void PlotView::describeUserChoice() {
  int ticked = 0;
  for (QStandardItem* leaf : std::as_const(m_columnItems))
    ticked += leaf->checkState() == Qt::Checked;
  m_choiceText =
      ticked == 0
          ? tr("%1 variables: none ticked; tick variables in the tree to plot "
               "them")
                .arg(m_columnItems.size())
          : tr("%1 variables: showing the %2 you ticked").arg(m_columnItems.size()).arg(ticked);
  m_readout->setText(m_choiceText);
}

void PlotView::setChecked(int column, bool on) {
  if (QStandardItem* item = m_columnItems.value(column))
    item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
}

// Keeps one cached Series per checked column, in column order.
void PlotView::syncSeries(const TraceAccess& t) {
  std::vector<Series> next;
  bool newOnes = false;
  if (m_enabled->isChecked()) {
    QList<int> cols = m_columnItems.keys();
    std::sort(cols.begin(), cols.end());
    for (int c : cols) {
      if (m_columnItems[c]->checkState() != Qt::Checked) continue;
      auto old = std::find_if(m_series.begin(), m_series.end(),
                              [c](const Series& s) { return s.column == c && s.diffOf == 0; });
      if (old != m_series.end()) {
        next.push_back(std::move(*old));
      } else {
        Series s;
        s.column = c;
        s.name = t.column(c).name;
        s.state = t.column(c).state;
        fillSeries(t, s, 0, m_rows);
        next.push_back(std::move(s));
        newOnes = true;
      }
    }
  }
  // State variables first, each group in column order.
  std::stable_sort(next.begin(), next.end(),
                   [](const Series& a, const Series& b) { return a.state && !b.state; });
  m_series = std::move(next);
  if (comparing()) {
    // The other runs' data is locked one run at a time, never while `t`'s lock is held by
    // the caller for the same run; a new series fetches its curves in the next refresh.
    if (newOnes)
      for (Series& s : m_series) {
        s.other.resize(m_others.size());
        s.otherColumn.resize(m_others.size(), -1);
      }
    if (newOnes) QTimer::singleShot(0, this, [this] { refresh(); });
  }
  m_canvas->updateMinimumHeight();
}

void PlotView::fillSeries(const TraceAccess& t, Series& s, int fromRow, int toRow) {
  s.values.reserve(static_cast<size_t>(toRow));
  s.values.resize(static_cast<size_t>(fromRow), qQNaN());
  int first = 0, last = 0;
  t.lifetime(s.column, first, last);
  for (int i = fromRow; i < toRow; ++i)
    s.values.push_back(i >= first && i < last ? t.number(i, s.column) : qQNaN());
}

int PlotView::seriesCount() const {
  return static_cast<int>(std::count_if(m_series.begin(), m_series.end(),
                                        [](const Series& s) { return s.diffOf == 0; }));
}

QStringList PlotView::seriesNames() const {
  QStringList out;
  for (const Series& s : m_series)
    if (s.diffOf == 0) out << s.name;
  return out;
}

void PlotView::setTimeCursor(double t) {
  m_canvas->setTimeCursor(t);
}

bool PlotView::savePng(const QString& path, QSize size) {
  return exportTo(path, size);
}

bool PlotView::exportTo(const QString& path, QSize size, QString* error) {
  QString suffix = QFileInfo(path).suffix().toLower();
  auto fail = [&](const QString& why) {
    if (error) *error = why;
    return false;
  };
  if (size.width() < 16 || size.height() < 16 || size.width() > 20000 || size.height() > 20000)
    return fail(tr("the size must be between 16 and 20000 pixels"));
  if (suffix == QLatin1String("svg")) {
    QSvgGenerator gen;
    gen.setFileName(path);
    gen.setSize(size);
    gen.setViewBox(QRect(QPoint(0, 0), size));
    gen.setTitle(tr("Acumen plot"));
    QPainter p;
    if (!p.begin(&gen)) return fail(tr("cannot write %1").arg(path));
    m_canvas->render(p, size);
    p.end();
    return QFileInfo(path).size() > 0 || fail(tr("cannot write %1").arg(path));
  }
  if (suffix == QLatin1String("pdf")) {
    QPdfWriter pdf(path);
    pdf.setResolution(72);  // one pixel of the plot is one point of the page
    pdf.setPageSize(QPageSize(size, QPageSize::Point, QString(), QPageSize::ExactMatch));
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setTitle(tr("Acumen plot"));
    pdf.setCreator(QStringLiteral("Acumen"));
    QPainter p;
    if (!p.begin(&pdf)) return fail(tr("cannot write %1").arg(path));
    m_canvas->render(p, size);
    p.end();
    return QFileInfo(path).size() > 0 || fail(tr("cannot write %1").arg(path));
  }
  QImage img(size, QImage::Format_ARGB32);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    p.setRenderHint(QPainter::TextAntialiasing);
    m_canvas->render(p, size);
  }
  return img.save(path, "PNG") || fail(tr("cannot write %1").arg(path));
}

// 11.8 "Save As": the size (640 x 480 by default, as in 2013), then a time-stamped file name.
void PlotView::exportInteractive(const QString& suffix) {
  emit m_canvas->hoverText(QString());
  QDialog dialog(this);
  dialog.setWindowTitle(tr("Export plot as %1").arg(suffix.toUpper()));
  auto* width = new QSpinBox;
  auto* height = new QSpinBox;
  for (QSpinBox* b : {width, height}) {
    b->setRange(16, 20000);
    b->setSuffix(suffix == QLatin1String("pdf") ? tr(" pt") : tr(" px"));
  }
  width->setObjectName(QStringLiteral("exportWidth"));
  height->setObjectName(QStringLiteral("exportHeight"));
  static QSize last(640, 480);
  width->setValue(last.width());
  height->setValue(last.height());
  auto* form = new QFormLayout(&dialog);
  form->addRow(tr("Width:"), width);
  form->addRow(tr("Height:"), height);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  last = QSize(width->value(), height->value());
  QString path =
      QStringLiteral("plot_%1.%2")
          .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd_HHmmss")), suffix);
  QString filter = suffix == QLatin1String("png")   ? tr("PNG images (*.png)")
                   : suffix == QLatin1String("svg") ? tr("SVG drawings (*.svg)")
                                                    : tr("PDF documents (*.pdf)");
  path = QFileDialog::getSaveFileName(this, tr("Export plot"), path, filter);
  if (path.isEmpty()) return;
  if (QFileInfo(path).suffix().isEmpty()) path += QLatin1Char('.') + suffix;
  QString why;
  if (!exportTo(path, last, &why)) QMessageBox::warning(this, tr("Export plot"), why);
}

// --- PlotCanvas ----------------------------------------------------------------------------

PlotCanvas::PlotCanvas(PlotView* owner) : QWidget(owner), m_owner(owner) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setMinimumSize(200, 150);
  setAttribute(Qt::WA_OpaquePaintEvent);
}

void PlotCanvas::setOverlay(bool on) {
  m_overlay = on;
  m_view.y.clear();
  updateMinimumHeight();
  update();
}

void PlotCanvas::setStyle(Style s) {
  m_style = s;
  update();
}

void PlotCanvas::setTimeCursor(double t) {
  m_cursorTime = t;
  update();
}

void PlotCanvas::resetView() {
  if (!m_view.autoX || !m_view.y.isEmpty() || m_view.focus != INT_MIN) pushView();
  m_view = View{};
  updateMinimumHeight();
  update();
}

void PlotCanvas::pushView() {
  m_undo.push_back(m_view);
  if (m_undo.size() > 100) m_undo.removeFirst();
}

void PlotCanvas::undo() {
  if (m_undo.isEmpty()) return;
  m_view = m_undo.takeLast();
  updateMinimumHeight();
  update();
}

void PlotCanvas::xRange(double& x0, double& x1) const {
  if (!m_view.autoX) {
    x0 = m_view.x0;
    x1 = m_view.x1;
    return;
  }
  const auto& t = m_owner->m_times;
  x0 = t.empty() ? 0 : t.front();
  x1 = t.empty() ? 1 : t.back();
  for (const PlotView::OtherRun& o : m_owner->m_others)  // the union of the runs' times
    if (!o.times.empty()) {
      x0 = t.empty() ? o.times.front() : std::min(x0, o.times.front());
      x1 = std::max(x1, o.times.back());
    }
  if (!(x1 > x0)) x1 = x0 + 1;
}

void PlotCanvas::yRange(int series, double x0, double x1, double& y0, double& y1) const {
  int key = series < 0 ? -1 : m_owner->m_series[series].key();
  if (m_view.y.contains(key)) {
    y0 = m_view.y[key].first;
    y1 = m_view.y[key].second;
    return;
  }
  y0 = qInf();
  y1 = -qInf();
  auto scan = [&](const std::vector<double>& t, const std::vector<double>& v) {
    size_t b = std::lower_bound(t.begin(), t.end(), x0) - t.begin();
    size_t e = std::upper_bound(t.begin(), t.end(), x1) - t.begin();
    for (size_t i = b; i < e && i < v.size(); ++i)
      if (std::isfinite(v[i])) {
        y0 = std::min(y0, v[i]);
        y1 = std::max(y1, v[i]);
      }
  };
  for (size_t k = 0; k < m_owner->m_series.size(); ++k)
    if (series < 0 || static_cast<size_t>(series) == k)
      for (const PlotView::Curve& c : m_owner->curvesOf(m_owner->m_series[k]))
        scan(*c.times, *c.values);
  if (!(y1 >= y0)) {
    y0 = -1;
    y1 = 1;
  }
  if (y1 - y0 < 1e-12 * std::max(1.0, std::abs(y0))) {  // a constant: centre it
    double pad = std::max(std::abs(y0) * 0.1, 0.5);
    y0 -= pad;
    y1 += pad;
  } else {
    double pad = (y1 - y0) * 0.08;
    y0 -= pad;
    y1 += pad;
  }
}

// Stacked strips each get a title band above their frame; the overlay frame has a legend.
// With a strip zoomed into (a click), that one strip fills the area.
void PlotCanvas::layoutStrips(QSize size, int leftMargin, int titleHeight) {
  m_strips.clear();
  QRect area(leftMargin, kTopMargin, size.width() - leftMargin - kRightMargin,
             size.height() - kTopMargin - kBottomMargin);
  const auto& series = m_owner->m_series;
  int n = static_cast<int>(series.size());
  if (m_overlay || n == 0) {
    m_strips.push_back({area, -1, 0, 1});
    return;
  }
  std::vector<int> shown;
  for (int i = 0; i < n; ++i)
    if (m_view.focus == INT_MIN || series[i].key() == m_view.focus) shown.push_back(i);
  if (shown.empty())
    for (int i = 0; i < n; ++i) shown.push_back(i);  // the zoomed strip was unticked
  int k = static_cast<int>(shown.size());
  double h = (area.height() - kStripGap * (k - 1)) / static_cast<double>(k);
  for (int i = 0; i < k; ++i) {
    int top = area.top() + static_cast<int>(i * (h + kStripGap)) + titleHeight;
    int bottom = area.top() + static_cast<int>(i * (h + kStripGap) + h);
    m_strips.push_back(
        {QRect(area.left(), top, area.width(), std::max(1, bottom - top)), shown[i], 0, 1});
  }
}

void PlotCanvas::focusColumn(int column) {
  pushView();
  m_view.focus = column;
  updateMinimumHeight();
  update();
}

// Stacked strips never get shorter than kMinStripHeight: the scroll area around the canvas
// scrolls instead (a zoomed-into strip or the overlay fill whatever height there is).
void PlotCanvas::updateMinimumHeight() {
  int n = static_cast<int>(m_owner->m_series.size());
  bool one = m_overlay || n <= 1 || m_view.focus != INT_MIN;
  setMinimumHeight(one ? 150 : kTopMargin + kBottomMargin + n * (kMinStripHeight + kStripGap));
}

double PlotCanvas::toTime(int px, const QRect& r, double x0, double x1) const {
  return x0 + (px - r.left()) * (x1 - x0) / std::max(1, r.width());
}

int PlotCanvas::stripAt(QPoint p) const {
  for (int i = 0; i < m_strips.size(); ++i)
    if (m_strips[i].rect.adjusted(0, -2, 0, 2).contains(p)) return i;
  return -1;
}

void PlotCanvas::paintEvent(QPaintEvent*) {
  QPainter p(this);
  render(p, size());
}

void PlotCanvas::render(QPainter& p, QSize size) {
  p.fillRect(QRect(QPoint(0, 0), size), QColor(0xe8, 0xe8, 0xe8));
  m_drawn.clear();
  const auto& times = m_owner->m_times;
  const auto& series = m_owner->m_series;
  double x0, x1;
  xRange(x0, x1);
  QFont small = font();
  small.setPointSize(std::max(7, small.pointSize() - 1));
  p.setFont(small);
  QFontMetrics fm(small);
  const int titleHeight = m_overlay ? 0 : fm.height() + 2;

  if (series.empty()) {
    layoutStrips(size, kMinLeftMargin, titleHeight);
    p.setPen(QColor(0x70, 0x70, 0x70));
    p.drawText(QRect(QPoint(0, 0), size), Qt::AlignCenter,
               times.empty() ? tr("No results yet: press Run (Ctrl+R)")
                             : tr("No variable selected: tick some in the tree"));
    return;
  }
  // The y ticks of every strip first: the widest label decides the left margin. Ticks lie
  // half a label height inside the frame, so no label runs into the next strip's.
  struct YTicks {
    QVector<double> at;
    QStringList labels;
  };
  QVector<YTicks> yticks;
  int labelWidth = 0;
  layoutStrips(size, kMinLeftMargin, titleHeight);
  for (Strip& s : m_strips) {
    yRange(s.series, x0, x1, s.y0, s.y1);
    double perPixel = (s.y1 - s.y0) / std::max(1, s.rect.height());
    double inset = (fm.height() / 2.0) * perPixel;
    double step = 1;
    YTicks yt;
    yt.at = ticks(s.y0 + inset, s.y1 - inset, std::max(kMinTicks, s.rect.height() / 30), kMinTicks,
                  &step);
    for (double t : yt.at) {
      yt.labels << tickLabel(t, step);
      labelWidth = std::max(labelWidth, fm.horizontalAdvance(yt.labels.back()));
    }
    yticks << yt;
  }
  int leftMargin = std::max(kMinLeftMargin, labelWidth + 12);
  if (leftMargin != kMinLeftMargin) {
    QVector<Strip> keep = m_strips;
    layoutStrips(size, leftMargin, titleHeight);
    for (int i = 0; i < m_strips.size(); ++i) {
      m_strips[i].y0 = keep[i].y0;
      m_strips[i].y1 = keep[i].y1;
    }
  }

  for (int si = 0; si < m_strips.size(); ++si) {
    Strip& s = m_strips[si];
    const YTicks& yt = yticks[si];
    const QRect& r = s.rect;
    p.fillRect(r, Qt::white);
    auto mapX = [&](double t) { return r.left() + (t - x0) / (x1 - x0) * r.width(); };
    auto mapY = [&](double v) { return r.bottom() - (v - s.y0) / (s.y1 - s.y0) * r.height(); };
    // Grid and labelled ticks.
    p.setPen(QColor(0xf0, 0xf0, 0xf0));
    for (double t : yt.at) p.drawLine(QPointF(r.left(), mapY(t)), QPointF(r.right(), mapY(t)));
    p.setPen(QColor(0x60, 0x60, 0x60));
    for (int k = 0; k < yt.at.size(); ++k) {
      double y = mapY(yt.at[k]);
      p.drawLine(QPointF(r.left() - 4, y), QPointF(r.left(), y));
      p.drawText(QRectF(0, y - fm.height() / 2.0, r.left() - 6, fm.height()),
                 Qt::AlignRight | Qt::AlignVCenter, yt.labels[k]);
    }
    if (s.y0 < 0 && s.y1 > 0) {  // the blue zero line of 2013 (grey when runs have colours)
      p.setPen(m_owner->comparing() ? QColor(0x90, 0x90, 0x90) : QColor(0x40, 0x40, 0xff));
      p.drawLine(QPointF(r.left(), mapY(0)), QPointF(r.right(), mapY(0)));
    }
    p.save();
    p.setClipRect(r);
    auto drawCurve = [&](const std::vector<double>& ts, const std::vector<double>& values,
                         QColor colour) {
      size_t b = std::lower_bound(ts.begin(), ts.end(), x0) - ts.begin();
      size_t e = std::upper_bound(ts.begin(), ts.end(), x1) - ts.begin();
      if (b > 0) --b;  // one sample beyond each edge, so lines reach the border
      if (e < ts.size()) ++e;
      // Envelope per pixel column: first, min, max and last value of the samples falling in
      // it, drawn as one vertical stroke plus the connection to the next column.
      QPainterPath path;
      QVector<QPointF> dots;
      bool pen = false;
      int col = INT_MIN;
      double vmin = 0, vmax = 0, vlast = 0;
      auto flush = [&]() {
        if (col == INT_MIN) return;
        path.lineTo(col, mapY(vmin));
        path.lineTo(col, mapY(vmax));
        path.lineTo(col, mapY(vlast));
      };
      bool dense = (e - b) > static_cast<size_t>(2 * r.width());
      for (size_t i = b; i < e && i < values.size(); ++i) {
        double v = values[i];
        if (!std::isfinite(v)) {
          flush();
          col = INT_MIN;
          pen = false;
          continue;
        }
        double x = mapX(ts[i]);
        if (m_style != Style::Lines && !dense) dots << QPointF(x, mapY(v));
        if (m_style == Style::Dots && !dense) continue;
        if (!dense) {
          if (pen)
            path.lineTo(x, mapY(v));
          else
            path.moveTo(x, mapY(v));
          pen = true;
          continue;
        }
        int c = static_cast<int>(x);
        if (c != col) {
          flush();
          if (!pen) path.moveTo(c, mapY(v));
          pen = true;
          col = c;
          vmin = vmax = v;
        }
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
        vlast = v;
      }
      flush();
      p.setRenderHint(QPainter::Antialiasing, !dense);
      p.setPen(QPen(colour, 1.3));
      p.setBrush(Qt::NoBrush);
      p.drawPath(path);
      p.setBrush(colour);
      p.setPen(Qt::NoPen);
      for (const QPointF& d : dots) p.drawEllipse(d, 2.0, 2.0);
    };
    // Comparing runs: one colour per run (the legend says which); else the 2013 red, and
    // one colour per curve in the overlay.
    const bool comparing = m_owner->comparing();
    const int runs = comparing ? static_cast<int>(m_owner->m_others.size()) + 1 : 1;
    QStringList legend;
    QVector<QColor> legendColours;
    if (s.series >= 0) {
      for (const PlotView::Curve& c : m_owner->curvesOf(series[s.series])) {
        QColor colour = comparing ? PlotView::runColour(c.run) : QColor(0xd0, 0x00, 0x00);
        drawCurve(*c.times, *c.values, colour);
        if (comparing && series[s.series].diffOf == 0) {
          legend << m_owner->runLabels().value(c.run);
          legendColours << colour;
        }
      }
    } else {
      for (size_t k = 0; k < series.size(); ++k)
        for (const PlotView::Curve& c : m_owner->curvesOf(series[k])) {
          QColor colour = kOverlayColours[(k * runs + c.run) % std::size(kOverlayColours)];
          drawCurve(*c.times, *c.values, colour);
          legend << (comparing ? QStringLiteral("%1 [%2]").arg(series[k].name,
                                                               m_owner->runLabels().value(c.run))
                               : series[k].name);
          legendColours << colour;
        }
    }
    // Time cursor (3D playback) and hover line.
    if (std::isfinite(m_cursorTime) && m_cursorTime >= x0 && m_cursorTime <= x1) {
      p.setPen(QPen(QColor(0x00, 0x80, 0xff), 1.5));
      p.drawLine(QPointF(mapX(m_cursorTime), r.top()), QPointF(mapX(m_cursorTime), r.bottom()));
    }
    p.restore();
    // The strip's title in its band above the frame (a state variable says so), or a legend
    // for the overlay.
    p.setPen(Qt::black);
    DrawnStrip drawn;
    drawn.rect = r;
    drawn.tickLabels = yt.labels;
    if (s.series >= 0) {
      const PlotView::Series& ser = series[s.series];
      drawn.title = ser.name;
      QRect band(r.left(), r.top() - titleHeight, r.width(), titleHeight);
      QString title = fm.elidedText(ser.name, Qt::ElideMiddle, band.width() - 90);
      p.drawText(band.adjusted(2, 0, 0, 0), Qt::AlignLeft | Qt::AlignVCenter, title);
      p.setPen(QColor(0x70, 0x70, 0x70));
      QString note = ser.state ? tr("state variable") : QString();
      if (m_view.focus != INT_MIN) note = tr("click: all strips");
      if (!legend.isEmpty()) {
        // The legend of the runs, right-aligned in the band: a colour bar, then the name.
        int x = band.right() - 2;
        for (int k = static_cast<int>(legend.size()) - 1; k >= 0; --k) {
          int w = fm.horizontalAdvance(legend[k]);
          x -= w;
          p.setPen(legendColours[k]);
          p.drawText(QRect(x, band.top(), w, band.height()), Qt::AlignVCenter, legend[k]);
          x -= 16;
          p.fillRect(x, band.center().y() - 1, 12, 3, legendColours[k]);
          x -= 10;
        }
      } else {
        p.drawText(band.adjusted(0, 0, -2, 0), Qt::AlignRight | Qt::AlignVCenter, note);
      }
    } else {
      int y = r.top() + 4;
      for (int k = 0; k < legend.size() && y + fm.height() < r.bottom(); ++k) {
        p.fillRect(r.right() - 14, y + 4, 10, 4, legendColours[k]);
        p.drawText(QRect(r.left(), y, r.width() - 20, fm.height()), Qt::AlignRight, legend[k]);
        y += fm.height();
      }
      drawn.title = tr("%n curve(s)", nullptr, static_cast<int>(legend.size()));
    }
    drawn.legend = legend;
    drawn.colours = legendColours;
    m_drawn << drawn;
    p.setPen(QColor(0xa0, 0xa0, 0xa0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(r.adjusted(0, 0, -1, -1));
  }

  // Time axis under the last strip.
  const QRect& last = m_strips.back().rect;
  p.setPen(QColor(0x60, 0x60, 0x60));
  double xstep = 1;
  for (double t : ticks(x0, x1, std::max(2, last.width() / 80), 2, &xstep)) {
    double x = last.left() + (t - x0) / (x1 - x0) * last.width();
    p.drawLine(QPointF(x, last.bottom()), QPointF(x, last.bottom() + 4));
    p.drawText(QRectF(x - 40, last.bottom() + 4, 80, fm.height()), Qt::AlignHCenter,
               tickLabel(t, xstep));
  }
  p.drawText(QRect(0, last.bottom() + 4, last.left() - 6, fm.height()), Qt::AlignRight, tr("time"));

  // Hover: vertical line at the nearest sample, outline and green dot on the strip under it.
  if (m_hover.x() >= 0 && !times.empty() && m_dragButton == Qt::NoButton) {
    int si = stripAt(m_hover);
    if (si >= 0) {
      const Strip& s = m_strips[si];
      double t = toTime(m_hover.x(), s.rect, x0, x1);
      size_t i = std::lower_bound(times.begin(), times.end(), t) - times.begin();
      if (i >= times.size() || (i > 0 && t - times[i - 1] < times[i] - t)) --i;
      double x = s.rect.left() + (times[i] - x0) / (x1 - x0) * s.rect.width();
      p.setPen(QPen(QColor(0x40, 0x40, 0x40), 1, Qt::DashLine));
      for (const Strip& o : m_strips)
        p.drawLine(QPointF(x, o.rect.top()), QPointF(x, o.rect.bottom()));
      p.setPen(QPen(QColor(0x20, 0x20, 0x20), 2));
      p.drawRect(s.rect.adjusted(0, 0, -1, -1));
      int k = s.series;
      if (k < 0) {  // overlay: the series nearest to the mouse
        double best = qInf();
        for (size_t j = 0; j < series.size(); ++j) {
          double v = i < series[j].values.size() ? series[j].values[i] : qQNaN();
          double y = s.rect.bottom() - (v - s.y0) / (s.y1 - s.y0) * s.rect.height();
          if (std::isfinite(v) && std::abs(y - m_hover.y()) < best) {
            best = std::abs(y - m_hover.y());
            k = static_cast<int>(j);
          }
        }
      }
      if (k >= 0 && i < series[k].values.size()) {
        double v = series[k].values[i];
        if (std::isfinite(v)) {
          double y = s.rect.bottom() - (v - s.y0) / (s.y1 - s.y0) * s.rect.height();
          p.setPen(Qt::NoPen);
          p.setBrush(QColor(0x00, 0xb0, 0x00));
          p.drawEllipse(QPointF(x, y), 4, 4);
        }
        QString text = QStringLiteral("%1 @ %2 = %3")
                           .arg(series[k].name)
                           .arg(times[i], 0, 'g', 10)
                           .arg(std::isfinite(v) ? QString::number(v, 'g', 12) : tr("(none)"));
        if (m_owner->comparing() && series[k].diffOf == 0) {
          // Every run's value at its row nearest to that time.
          QStringList parts;
          for (const PlotView::Curve& c : m_owner->curvesOf(series[k])) {
            const auto& ts = *c.times;
            size_t j = std::lower_bound(ts.begin(), ts.end(), times[i]) - ts.begin();
            if (j >= ts.size() || (j > 0 && times[i] - ts[j - 1] < ts[j] - times[i])) --j;
            double cv = j < c.values->size() ? (*c.values)[j] : qQNaN();
            parts << QStringLiteral("%1 = %2").arg(
                m_owner->runLabels().value(c.run),
                std::isfinite(cv) ? QString::number(cv, 'g', 12) : tr("(none)"));
          }
          text = QStringLiteral("%1 @ %2: %3")
                     .arg(series[k].name)
                     .arg(times[i], 0, 'g', 10)
                     .arg(parts.join(QStringLiteral(", ")));
        }
        emit hoverText(text);
      }
    }
  }
  // Zoom rectangle while dragging.
  if (m_dragButton == Qt::LeftButton) {
    p.setPen(QPen(QColor(0x20, 0x60, 0xd0), 1, Qt::DashLine));
    p.setBrush(QColor(0x20, 0x60, 0xd0, 40));
    p.drawRect(QRect(m_dragStart, m_dragNow).normalized());
  }
}

void PlotCanvas::mousePressEvent(QMouseEvent* e) {
  if (e->button() != Qt::LeftButton && e->button() != Qt::RightButton) return;
  m_dragButton = e->button();
  m_dragStart = m_dragNow = e->position().toPoint();
  m_dragView = m_view;
  double x0, x1;
  xRange(x0, x1);
  m_dragView.x0 = x0;
  m_dragView.x1 = x1;
  if (m_dragButton == Qt::RightButton) setCursor(Qt::ClosedHandCursor);
}

void PlotCanvas::mouseMoveEvent(QMouseEvent* e) {
  m_hover = e->position().toPoint();
  if (m_dragButton == Qt::RightButton && !m_strips.isEmpty()) {
    const QRect& r = m_strips.front().rect;
    double dx =
        (m_dragStart.x() - m_hover.x()) * (m_dragView.x1 - m_dragView.x0) / std::max(1, r.width());
    m_view = m_dragView;
    m_view.autoX = false;
    m_view.x0 = m_dragView.x0 + dx;
    m_view.x1 = m_dragView.x1 + dx;
    int si = stripAt(m_dragStart);
    if (si >= 0) {  // vertical pan of the strip that was grabbed
      const Strip& s = m_strips[si];
      int key = s.series < 0 ? -1 : m_owner->m_series[s.series].key();
      double y0 = s.y0, y1 = s.y1;
      if (m_dragView.y.contains(key)) {
        y0 = m_dragView.y[key].first;
        y1 = m_dragView.y[key].second;
      }
      double dy = (m_hover.y() - m_dragStart.y()) * (y1 - y0) / std::max(1, s.rect.height());
      m_view.y[key] = {y0 + dy, y1 + dy};
    }
  }
  if (m_dragButton == Qt::LeftButton) m_dragNow = m_hover;
  update();
}

void PlotCanvas::mouseReleaseEvent(QMouseEvent* e) {
  Qt::MouseButton b = m_dragButton;
  m_dragButton = Qt::NoButton;
  unsetCursor();
  if (b == Qt::RightButton) {
    if ((e->position().toPoint() - m_dragStart).manhattanLength() > 2) {
      View moved = m_view;
      m_view = m_dragView;
      pushView();
      m_view = moved;
    } else {
      m_view = m_dragView;
    }
  } else if (b == Qt::LeftButton) {
    QRect sel = QRect(m_dragStart, e->position().toPoint()).normalized();
    int si = stripAt(m_dragStart);
    if (sel.width() <= 4 && sel.height() <= 4 && si >= 0 && m_strips[si].series >= 0) {
      // A click zooms into that strip; a click on the zoomed strip shows all again.
      int column = m_owner->m_series[m_strips[si].series].key();
      focusColumn(m_view.focus == column ? INT_MIN : column);
      return;
    }
    if (sel.width() > 4 && si >= 0) {
      const Strip& s = m_strips[si];
      double x0, x1;
      xRange(x0, x1);
      pushView();
      m_view.autoX = false;
      m_view.x0 = toTime(sel.left(), s.rect, x0, x1);
      m_view.x1 = toTime(sel.right(), s.rect, x0, x1);
      if (sel.height() > 4) {
        int key = s.series < 0 ? -1 : m_owner->m_series[s.series].key();
        auto toY = [&](int py) {
          return s.y0 + (s.rect.bottom() - py) * (s.y1 - s.y0) / std::max(1, s.rect.height());
        };
        m_view.y[key] = {toY(sel.bottom()), toY(sel.top())};
      }
    }
  }
  update();
}

void PlotCanvas::wheelEvent(QWheelEvent* e) {
  if (m_strips.isEmpty()) return;
  double x0, x1;
  xRange(x0, x1);
  const QRect& r = m_strips.front().rect;
  double at = toTime(static_cast<int>(e->position().x()), r, x0, x1);
  double f = e->angleDelta().y() > 0 ? 1 / 1.25 : 1.25;
  pushView();
  m_view.autoX = false;
  m_view.x0 = at - (at - x0) * f;
  m_view.x1 = at + (x1 - at) * f;
  update();
}

void PlotCanvas::zoomBy(double factor) {
  double x0, x1;
  xRange(x0, x1);
  double c = (x0 + x1) / 2, h = (x1 - x0) / 2 * factor;
  pushView();
  m_view.autoX = false;
  m_view.x0 = c - h;
  m_view.x1 = c + h;
  update();
}

void PlotCanvas::leaveEvent(QEvent*) {
  m_hover = {-1, -1};
  emit hoverText(QString());
  update();
}

void PlotCanvas::keyPressEvent(QKeyEvent* e) {
  if (e->key() == Qt::Key_Backspace)
    undo();
  else if (e->key() == Qt::Key_Home)
    resetView();
  else if (e->key() == Qt::Key_Plus)
    zoomBy(1 / 1.5);
  else if (e->key() == Qt::Key_Minus)
    zoomBy(1.5);
  else
    QWidget::keyPressEvent(e);
}

}  // namespace acumen::ide
