#include "app/ide/plot_view.h"

#include "app/ide/icons.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QKeyEvent>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QSplitter>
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
constexpr int kAutoOffColumns = 24;  // 11.8: with this many columns plotting starts off
constexpr int kSampleColumns = 6;    // ... so we plot only this many to begin with
constexpr int kLeftMargin = 64;
constexpr int kRightMargin = 12;
constexpr int kBottomMargin = 22;
constexpr int kTopMargin = 4;

const QColor kOverlayColours[] = {QColor(0xd0, 0x20, 0x20), QColor(0x20, 0x50, 0xd0),
                                  QColor(0x10, 0x90, 0x30), QColor(0xc0, 0x70, 0x00),
                                  QColor(0x80, 0x20, 0xa0), QColor(0x00, 0x90, 0x90),
                                  QColor(0x60, 0x60, 0x60), QColor(0xd0, 0x40, 0x90)};

// Tick positions at 1, 2 or 5 times a power of ten, about `target` of them across [a, b].
QVector<double> ticks(double a, double b, int target) {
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
  for (double t = std::ceil(a / step) * step; t <= b + step * 1e-9; t += step)
    out << (std::abs(t) < step * 1e-9 ? 0.0 : t);
  return out;
}

QString tickLabel(double v) {
  return QString::number(v, 'g', 4);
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
      tool(tr("Save PNG"), tr("Save the plot as a PNG image"), QStyle::SP_DialogSaveButton);
  png->setToolButtonStyle(Qt::ToolButtonTextBesideIcon);

  auto* bar = new QHBoxLayout;
  bar->setContentsMargins(2, 2, 2, 2);
  bar->addWidget(m_enabled);
  bar->addWidget(m_overlay);
  bar->addWidget(m_style);
  bar->addWidget(home);
  bar->addWidget(back);
  bar->addWidget(zin);
  bar->addWidget(zout);
  bar->addStretch(1);
  bar->addWidget(png);
  auto* hint = new QLabel(tr("Left drag: zoom  Right drag: pan  Wheel: zoom"));
  hint->setStyleSheet(QStringLiteral("color: #808080"));

  auto* right = new QWidget;
  auto* rl = new QVBoxLayout(right);
  rl->setContentsMargins(0, 0, 0, 0);
  rl->setSpacing(2);
  rl->addLayout(bar);
  rl->addWidget(m_readout);
  rl->addWidget(m_canvas, 1);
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
  connect(png, &QToolButton::clicked, this, [this] {
    emit m_canvas->hoverText(QString());
    QString path =
        QStringLiteral("plot_%1.png")
            .arg(QDateTime::currentDateTime().toString(QStringLiteral("yyyyMMdd_HHmmss")));
    path = QFileDialog::getSaveFileName(this, tr("Save plot"), path, tr("PNG images (*.png)"));
    if (!path.isEmpty()) savePng(path, QSize(640, 480));
  });
  connect(m_canvas, &PlotCanvas::hoverText, m_readout, [this](const QString& t) {
    m_readout->setText(t.isEmpty() ? tr("Hover over the plot to read values") : t);
  });
}

void PlotView::runFinished() {
  refresh();
  if (!m_autoSample) return;
  m_autoSample = false;
  RunData::Reader r(m_runner->data());
  const TraceAccess* t = r.get();
  if (!t) return;
  // Scalars of the model's objects in column order, those that change over the run first.
  QList<int> cols = m_columnItems.keys();
  std::sort(cols.begin(), cols.end());
  std::vector<int> varying, constant;
  for (int c : cols) {
    const ColumnInfo& info = t->column(c);
    if (info.simulator || info.element >= 0) continue;
    double lo = qInf(), hi = -qInf();
    for (int i = 0; i < m_rows; ++i) {
      double v = t->number(i, c);
      if (v == v) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    (hi > lo ? varying : constant).push_back(c);
  }
  if (varying.empty()) return;  // nothing better than the first ones
  std::vector<int> chosen(varying.begin(),
                          varying.begin() + std::min<size_t>(varying.size(), kSampleColumns));
  for (size_t i = 0; chosen.size() < static_cast<size_t>(kSampleColumns) && i < constant.size();
       ++i)
    chosen.push_back(constant[i]);
  m_updatingChecks = true;
  for (int c : cols) {
    QStandardItem* leaf = m_columnItems[c];
    bool on = std::find(chosen.begin(), chosen.end(), c) != chosen.end();
    if ((leaf->checkState() == Qt::Checked) != on) {
      leaf->setCheckState(on ? Qt::Checked : Qt::Unchecked);
      propagateUp(leaf);
    }
  }
  m_updatingChecks = false;
  m_readout->setText(tr("%1 variables: showing %2 that change; tick others in the tree")
                         .arg(m_columnItems.size())
                         .arg(std::min<size_t>(varying.size(), kSampleColumns)));
  syncSeries(*t);
  m_canvas->update();
}

void PlotView::clearAll() {
  m_autoSample = false;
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
      for (Series& s : m_series) fillSeries(*t, s, m_rows, rows);
    }
    m_rows = rows;
  }
  m_canvas->update();
}

// The tree: object -> field -> element. Only numeric columns are offered (11.8); simulator
// columns too, but unchecked.
void PlotView::addColumns(const TraceAccess& t, int from, int to) {
  m_updatingChecks = true;
  int plottable = 0;
  for (int c = 0; c < to; ++c) {
    const ColumnInfo& info = t.column(c);
    plottable += info.numeric && !info.internal && !info.simulator;
  }
  bool autoCheck = plottable < kAutoOffColumns;
  // With many columns (11.8 switched plotting off) start with a few scalars instead, so the
  // plot is never empty after a run; the tree offers the rest.
  int sample = 0;
  if (!autoCheck && from == 0) m_autoSample = true;
  if (!autoCheck && from == 0)
    m_readout->setText(tr("%1 variables: showing the first %2 scalars; tick others in the tree")
                           .arg(plottable)
                           .arg(kSampleColumns));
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
    bool on = !info.simulator &&
              (autoCheck || (from == 0 && info.element < 0 && sample < kSampleColumns));
    sample += on && !autoCheck;
    leaf->setCheckState(on ? Qt::Checked : Qt::Unchecked);
    parent->appendRow(leaf);
    m_columnItems.insert(c, leaf);
    propagateUp(leaf);
  }
  m_updatingChecks = false;
  if (from == 0) m_tree->expandToDepth(0);
  syncSeries(t);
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
  m_autoSample = false;  // the user chose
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
  m_canvas->update();
}

void PlotView::setChecked(int column, bool on) {
  if (QStandardItem* item = m_columnItems.value(column))
    item->setCheckState(on ? Qt::Checked : Qt::Unchecked);
}

// Keeps one cached Series per checked column, in column order.
void PlotView::syncSeries(const TraceAccess& t) {
  std::vector<Series> next;
  if (m_enabled->isChecked()) {
    QList<int> cols = m_columnItems.keys();
    std::sort(cols.begin(), cols.end());
    for (int c : cols) {
      if (m_columnItems[c]->checkState() != Qt::Checked) continue;
      auto old = std::find_if(m_series.begin(), m_series.end(),
                              [c](const Series& s) { return s.column == c; });
      if (old != m_series.end()) {
        next.push_back(std::move(*old));
      } else {
        Series s;
        s.column = c;
        s.name = t.column(c).name;
        fillSeries(t, s, 0, m_rows);
        next.push_back(std::move(s));
      }
    }
  }
  m_series = std::move(next);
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
  return static_cast<int>(m_series.size());
}

QStringList PlotView::seriesNames() const {
  QStringList out;
  for (const Series& s : m_series) out << s.name;
  return out;
}

void PlotView::setTimeCursor(double t) {
  m_canvas->setTimeCursor(t);
}

bool PlotView::savePng(const QString& path, QSize size) {
  QImage img(size, QImage::Format_ARGB32);
  img.fill(Qt::white);
  {
    QPainter p(&img);
    m_canvas->render(p, size);
  }
  return img.save(path, "PNG");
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
  if (!m_view.autoX || !m_view.y.isEmpty()) pushView();
  m_view = View{};
  update();
}

void PlotCanvas::pushView() {
  m_undo.push_back(m_view);
  if (m_undo.size() > 100) m_undo.removeFirst();
}

void PlotCanvas::undo() {
  if (m_undo.isEmpty()) return;
  m_view = m_undo.takeLast();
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
  if (!(x1 > x0)) x1 = x0 + 1;
}

void PlotCanvas::yRange(int series, double x0, double x1, double& y0, double& y1) const {
  int key = series < 0 ? -1 : m_owner->m_series[series].column;
  if (m_view.y.contains(key)) {
    y0 = m_view.y[key].first;
    y1 = m_view.y[key].second;
    return;
  }
  const auto& t = m_owner->m_times;
  size_t b = std::lower_bound(t.begin(), t.end(), x0) - t.begin();
  size_t e = std::upper_bound(t.begin(), t.end(), x1) - t.begin();
  y0 = qInf();
  y1 = -qInf();
  auto scan = [&](const std::vector<double>& v) {
    for (size_t i = b; i < e && i < v.size(); ++i)
      if (std::isfinite(v[i])) {
        y0 = std::min(y0, v[i]);
        y1 = std::max(y1, v[i]);
      }
  };
  if (series >= 0)
    scan(m_owner->m_series[series].values);
  else
    for (const auto& s : m_owner->m_series) scan(s.values);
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

void PlotCanvas::layoutStrips(QSize size) {
  m_strips.clear();
  QRect area(kLeftMargin, kTopMargin, size.width() - kLeftMargin - kRightMargin,
             size.height() - kTopMargin - kBottomMargin);
  int n = static_cast<int>(m_owner->m_series.size());
  if (m_overlay || n == 0) {
    m_strips.push_back({area, -1, 0, 1});
    return;
  }
  int gap = 4;
  double h = (area.height() - gap * (n - 1)) / static_cast<double>(n);
  for (int i = 0; i < n; ++i) {
    int top = area.top() + static_cast<int>(i * (h + gap));
    int bottom = area.top() + static_cast<int>(i * (h + gap) + h);
    m_strips.push_back({QRect(area.left(), top, area.width(), std::max(1, bottom - top)), i, 0, 1});
  }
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
  layoutStrips(size);
  const auto& times = m_owner->m_times;
  const auto& series = m_owner->m_series;
  double x0, x1;
  xRange(x0, x1);
  QFont small = font();
  small.setPointSize(std::max(7, small.pointSize() - 1));
  p.setFont(small);
  QFontMetrics fm(small);

  if (series.empty()) {
    p.setPen(QColor(0x70, 0x70, 0x70));
    p.drawText(QRect(QPoint(0, 0), size), Qt::AlignCenter,
               times.empty() ? tr("No results yet: press Run (Ctrl+R)")
                             : tr("No variable selected: tick some in the tree"));
    return;
  }
  size_t b = std::lower_bound(times.begin(), times.end(), x0) - times.begin();
  size_t e = std::upper_bound(times.begin(), times.end(), x1) - times.begin();
  if (b > 0) --b;  // one sample beyond each edge, so lines reach the border
  if (e < times.size()) ++e;

  for (Strip& s : m_strips) {
    yRange(s.series, x0, x1, s.y0, s.y1);
    const QRect& r = s.rect;
    p.fillRect(r, Qt::white);
    auto mapX = [&](double t) { return r.left() + (t - x0) / (x1 - x0) * r.width(); };
    auto mapY = [&](double v) { return r.bottom() - (v - s.y0) / (s.y1 - s.y0) * r.height(); };
    // Grid and ticks.
    p.setPen(QColor(0xf0, 0xf0, 0xf0));
    int yTarget = std::max(3, r.height() / 30);
    for (double t : ticks(s.y0, s.y1, yTarget))
      p.drawLine(QPointF(r.left(), mapY(t)), QPointF(r.right(), mapY(t)));
    p.setPen(QColor(0x60, 0x60, 0x60));
    for (double t : ticks(s.y0, s.y1, yTarget)) {
      double y = mapY(t);
      p.drawLine(QPointF(r.left() - 4, y), QPointF(r.left(), y));
      // Labels at the very edge would run into the next strip's.
      if (y - r.top() < fm.height() / 2.0 - 3 || r.bottom() - y < fm.height() / 2.0 - 3) continue;
      p.drawText(QRectF(0, y - fm.height() / 2.0, r.left() - 6, fm.height()),
                 Qt::AlignRight | Qt::AlignVCenter, tickLabel(t));
    }
    if (s.y0 < 0 && s.y1 > 0) {  // the blue zero line of 2013
      p.setPen(QColor(0x40, 0x40, 0xff));
      p.drawLine(QPointF(r.left(), mapY(0)), QPointF(r.right(), mapY(0)));
    }
    p.save();
    p.setClipRect(r);
    auto drawSeries = [&](const PlotView::Series& ser, QColor colour) {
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
      for (size_t i = b; i < e && i < ser.values.size(); ++i) {
        double v = ser.values[i];
        if (!std::isfinite(v)) {
          flush();
          col = INT_MIN;
          pen = false;
          continue;
        }
        double x = mapX(times[i]);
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
    if (s.series >= 0) {
      drawSeries(series[s.series], QColor(0xd0, 0x00, 0x00));
    } else {
      for (size_t k = 0; k < series.size(); ++k)
        drawSeries(series[k], kOverlayColours[k % std::size(kOverlayColours)]);
    }
    // Time cursor (3D playback) and hover line.
    if (std::isfinite(m_cursorTime) && m_cursorTime >= x0 && m_cursorTime <= x1) {
      p.setPen(QPen(QColor(0x00, 0x80, 0xff), 1.5));
      p.drawLine(QPointF(mapX(m_cursorTime), r.top()), QPointF(mapX(m_cursorTime), r.bottom()));
    }
    p.restore();
    // Name of the strip (or a legend for the overlay).
    p.setPen(Qt::black);
    if (s.series >= 0) {
      QString name = series[s.series].name;
      QRect box = fm.boundingRect(name).adjusted(-3, -1, 3, 1);
      box.moveTopLeft(r.topLeft() + QPoint(4, 2));
      if (box.height() < r.height()) {
        p.fillRect(box, QColor(255, 255, 255, 200));
        p.drawText(box, Qt::AlignCenter, name);
      }
    } else {
      int y = r.top() + 4;
      for (size_t k = 0; k < series.size() && y + fm.height() < r.bottom(); ++k) {
        QColor c = kOverlayColours[k % std::size(kOverlayColours)];
        p.fillRect(r.right() - 14, y + 4, 10, 4, c);
        p.drawText(QRect(r.left(), y, r.width() - 20, fm.height()), Qt::AlignRight, series[k].name);
        y += fm.height();
      }
    }
    p.setPen(QColor(0xa0, 0xa0, 0xa0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(r.adjusted(0, 0, -1, -1));
  }

  // Time axis under the last strip.
  const QRect& last = m_strips.back().rect;
  p.setPen(QColor(0x60, 0x60, 0x60));
  for (double t : ticks(x0, x1, std::max(2, last.width() / 80))) {
    double x = last.left() + (t - x0) / (x1 - x0) * last.width();
    p.drawLine(QPointF(x, last.bottom()), QPointF(x, last.bottom() + 4));
    p.drawText(QRectF(x - 40, last.bottom() + 4, 80, fm.height()), Qt::AlignHCenter, tickLabel(t));
  }
  p.drawText(QRect(0, last.bottom() + 4, kLeftMargin - 6, fm.height()), Qt::AlignRight, tr("time"));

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
        emit hoverText(QStringLiteral("%1 @ %2 = %3")
                           .arg(series[k].name)
                           .arg(times[i], 0, 'g', 10)
                           .arg(std::isfinite(v) ? QString::number(v, 'g', 12) : tr("(none)")));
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
      int key = s.series < 0 ? -1 : m_owner->m_series[s.series].column;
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
    if (sel.width() > 4 && si >= 0) {
      const Strip& s = m_strips[si];
      double x0, x1;
      xRange(x0, x1);
      pushView();
      m_view.autoX = false;
      m_view.x0 = toTime(sel.left(), s.rect, x0, x1);
      m_view.x1 = toTime(sel.right(), s.rect, x0, x1);
      if (sel.height() > 4) {
        int key = s.series < 0 ? -1 : m_owner->m_series[s.series].column;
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
