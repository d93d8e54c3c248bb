// The Plot tab (spec 11.8), drawn with QPainter: a variable tree with check boxes (objects ->
// fields -> vector elements) beside a canvas of strips stacked on a shared time axis (as in
// 2013) or overlaid in one frame. By default it plots the state variables (the fields the model
// integrates), then the other fields that change, or what a 2015 `_plot` names. Each strip has
// its title above it and at least three labelled y ticks (the canvas scrolls rather than
// squeezing strips); hover shows `name @ time = value`; a click zooms into one strip, left drag
// zooms to a rectangle, right drag pans, the wheel zooms about the mouse; every view change
// can be undone. Export as PNG, SVG or PDF at a chosen size. The plotted columns are cached as
// doubles and reduced to a min/max envelope per pixel column when drawn, so a million samples
// stay responsive (data is never decimated).
#pragma once

#include <QHash>
#include <QPointer>
#include <QStandardItemModel>
#include <QVector>
#include <QWidget>
#include <climits>
#include <cmath>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
class QScrollArea;
class QSpinBox;
class QTreeView;

namespace acumen::ide {

class RunController;
class PlotCanvas;
class TraceAccess;

class PlotView : public QWidget {
  Q_OBJECT
 public:
  explicit PlotView(RunController* runner, QWidget* parent = nullptr);

  void reset();    // a new run: forget columns and cache
  void refresh();  // pick up new rows and columns; update the default choice while it stands
  void runFinished();
  void setTimeCursor(double t);

  QStandardItemModel* variableModel() const { return m_model; }
  QTreeView* variableTree() const { return m_tree; }
  PlotCanvas* canvas() const { return m_canvas; }
  QLabel* readout() const { return m_readout; }
  int seriesCount() const;  // checked, plotted columns
  QStringList seriesNames() const;
  bool savePng(const QString& path, QSize size);
  // PNG, SVG (Qt's SVG generator) or PDF (QPdfWriter), by the file's suffix; `size` in pixels
  // (points for PDF). False with *error set when the file cannot be written.
  bool exportTo(const QString& path, QSize size, QString* error = nullptr);
  // The Save button's menu entry: asks for the size, then the file name.
  void exportInteractive(const QString& suffix);
  void setChecked(int column, bool on);
  // True while the checks are the automatic default (the user has not changed one).
  bool isDefaultChoice() const { return m_autoChecks; }

  // Compare with... (issue 14 item 4): other runs of the same model under other semantics,
  // drawn in each strip over the main run, one colour per run (runColour), matched by column
  // name, each on its own time grid; the strip's band shows the legend. `primaryLabel` names the
  // main run. An empty list ends the comparison. The controllers must outlive the comparison.
  void setComparison(const QString& primaryLabel,
                     const QVector<QPair<QString, const RunController*>>& others);
  bool comparing() const { return !m_others.empty(); }
  QStringList runLabels() const;  // the main run first
  static QColor runColour(int run);
  // A difference strip under each strip: (run k) - (main run) at the main run's times, the
  // other run interpolated linearly between its rows.
  void setDifferences(bool on);
  bool differences() const;
  QCheckBox* differencesBox() const { return m_diffBox; }
  // The plotted curve of column `name` in run k (0: the main run), for tests: false when that
  // run has no such column.
  bool curve(const QString& name, int run, std::vector<double>& times,
             std::vector<double>& values) const;

 private:
  friend class PlotCanvas;
  struct Series {
    int column = -1;
    QString name;
    bool state = false;          // a state variable: drawn before the others
    std::vector<double> values;  // one per row; NaN where the object does not exist
    // Comparing: the same column in each other run (values on that run's times) ...
    std::vector<std::vector<double>> other;
    std::vector<int> otherColumn;  // its column there, -1 while it has none
    // ... and for a difference strip, the run it is the difference of (1 ...), else 0.
    int diffOf = 0;
    // The key of its strip (zoom, fixed y range): the column, or a negative number of its own.
    int key() const { return diffOf == 0 ? column : -2 - (column * 16 + diffOf); }
  };
  struct OtherRun {
    QString label;
    const RunController* runner = nullptr;
    std::vector<double> times;
    QHash<QString, int> columnByName;
    int columns = 0;
  };
  struct Range {  // of a column's values so far, to tell the fields that change
    double lo = qInf(), hi = -qInf();
  };
  void clearAll();
  bool trackRanges(const TraceAccess& t, int fromRow, int toRow);
  void applyDefaultChoice(const TraceAccess& t);
  void addColumns(const TraceAccess& t, int from, int to);
  void syncSeries(const TraceAccess& t);
  void fillSeries(const TraceAccess& t, Series& s, int fromRow, int toRow);
  void onItemChanged(QStandardItem* item);
  void describeUserChoice();
  void propagateDown(QStandardItem* item, Qt::CheckState state);
  void propagateUp(QStandardItem* item);
  void refreshOthers();
  void fillOther(Series& s, size_t k, const TraceAccess& t);
  void rebuildDifferences();
  // The curves of a strip: (times, values, run) for every run that has the column.
  struct Curve {
    const std::vector<double>* times;
    const std::vector<double>* values;
    int run;
  };
  QVector<Curve> curvesOf(const Series& s) const;

  RunController* m_runner;
  QStandardItemModel* m_model;
  QTreeView* m_tree;
  PlotCanvas* m_canvas;
  QLabel* m_readout;
  QString m_choiceText;  // what the readout says about the choice when nobody hovers
  QCheckBox* m_overlay;
  QCheckBox* m_enabled;
  QCheckBox* m_diffBox;
  QComboBox* m_style;
  QScrollArea* m_scroll;
  int m_columns = 0;
  int m_rows = 0;
  bool m_updatingChecks = false;
  bool m_autoChecks = true;     // the checks are the automatic default, untouched by the user
  std::vector<Range> m_ranges;  // per column
  int m_columnsChosen = 0;      // columns the default choice last looked at
  QHash<QString, QStandardItem*> m_objectItems;
  QHash<QString, QStandardItem*> m_fieldItems;
  QHash<int, QStandardItem*> m_columnItems;
  std::vector<double> m_times;
  std::vector<Series> m_series;  // in column order; difference strips after their series
  QString m_primaryLabel;
  std::vector<OtherRun> m_others;
};

class PlotCanvas : public QWidget {
  Q_OBJECT
 public:
  enum class Style { Lines, Dots, Both };
  struct View {
    double x0 = 0, x1 = 1;
    bool autoX = true;
    QHash<int, QPair<double, double>> y;  // fixed y range per strip column (-1: overlay)
    int focus = INT_MIN;                  // the column of the one strip zoomed into, if any
  };
  static constexpr int kMinStripHeight = 84;  // title band + three labelled ticks

  explicit PlotCanvas(PlotView* owner);
  void setOverlay(bool on);
  bool overlay() const { return m_overlay; }
  void setStyle(Style s);
  void setTimeCursor(double t);
  double timeCursor() const { return m_cursorTime; }  // NaN when none is drawn
  void resetView();
  void undo();
  void zoomBy(double factor);
  const View& view() const { return m_view; }
  void render(QPainter& p, QSize size);  // also for export
  // The one strip zoomed into by a click (its column), or INT_MIN when all are shown.
  int focusedColumn() const { return m_view.focus; }
  void focusColumn(int column);
  void updateMinimumHeight();
  // What the last render drew, for tests: each strip's title and y tick labels.
  struct DrawnStrip {
    QString title;
    QRect rect;
    QStringList tickLabels;
    QStringList legend;       // comparing: the run of each curve, in drawing order
    QVector<QColor> colours;  // ... and its colour
  };
  const QVector<DrawnStrip>& drawnStrips() const { return m_drawn; }

 signals:
  void hoverText(const QString& text);

 protected:
  void paintEvent(QPaintEvent*) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseReleaseEvent(QMouseEvent* e) override;
  void wheelEvent(QWheelEvent* e) override;
  void leaveEvent(QEvent*) override;
  void keyPressEvent(QKeyEvent* e) override;

 private:
  struct Strip {
    QRect rect;
    int series = -1;  // index into PlotView::m_series (-1: the overlay frame)
    double y0 = 0, y1 = 1;
  };
  void layoutStrips(QSize size, int leftMargin, int titleHeight);
  void xRange(double& x0, double& x1) const;
  void yRange(int series, double x0, double x1, double& y0, double& y1) const;
  int stripAt(QPoint p) const;
  void pushView();
  double toTime(int px, const QRect& r, double x0, double x1) const;

  PlotView* m_owner;
  bool m_overlay = false;
  Style m_style = Style::Lines;
  View m_view;
  QVector<View> m_undo;
  QVector<Strip> m_strips;
  QVector<DrawnStrip> m_drawn;
  double m_cursorTime = qQNaN();
  QPoint m_hover{-1, -1};
  QPoint m_dragStart;
  QPoint m_dragNow;
  Qt::MouseButton m_dragButton = Qt::NoButton;
  View m_dragView;
};

}  // namespace acumen::ide
