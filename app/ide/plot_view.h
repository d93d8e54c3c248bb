// The Plot tab (spec 11.8), drawn with QPainter: a variable tree with check boxes (objects ->
// fields -> vector elements) beside a canvas of strips stacked on a shared time axis (as in
// 2013) or overlaid in one frame. Axes have ticks; hover shows `name @ time = value`; left drag
// zooms to a rectangle, right drag pans, the wheel zooms about the mouse; every view change
// can be undone. The plotted columns are cached as doubles and reduced to a min/max envelope
// per pixel column when drawn, so a million samples stay responsive (data is never decimated).
#pragma once

#include <QHash>
#include <QPointer>
#include <QStandardItemModel>
#include <QVector>
#include <QWidget>
#include <vector>

class QCheckBox;
class QComboBox;
class QLabel;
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
  void refresh();  // pick up new rows and columns
  // The run ended: if the plot still shows the automatic sample of a model with many
  // variables, show the first scalars that change instead of constants.
  void runFinished();
  void setTimeCursor(double t);

  QStandardItemModel* variableModel() const { return m_model; }
  QTreeView* variableTree() const { return m_tree; }
  PlotCanvas* canvas() const { return m_canvas; }
  QLabel* readout() const { return m_readout; }
  int seriesCount() const;  // checked, plotted columns
  QStringList seriesNames() const;
  bool savePng(const QString& path, QSize size);
  void setChecked(int column, bool on);

 private:
  friend class PlotCanvas;
  struct Series {
    int column = -1;
    QString name;
    std::vector<double> values;  // one per row; NaN where the object does not exist
  };
  void clearAll();
  void addColumns(const TraceAccess& t, int from, int to);
  void syncSeries(const TraceAccess& t);
  void fillSeries(const TraceAccess& t, Series& s, int fromRow, int toRow);
  void onItemChanged(QStandardItem* item);
  void propagateDown(QStandardItem* item, Qt::CheckState state);
  void propagateUp(QStandardItem* item);

  RunController* m_runner;
  QStandardItemModel* m_model;
  QTreeView* m_tree;
  PlotCanvas* m_canvas;
  QLabel* m_readout;
  QCheckBox* m_overlay;
  QCheckBox* m_enabled;
  QComboBox* m_style;
  int m_columns = 0;
  int m_rows = 0;
  bool m_updatingChecks = false;
  bool m_autoSample = false;  // the checks are the automatic sample, untouched by the user
  QHash<QString, QStandardItem*> m_objectItems;
  QHash<QString, QStandardItem*> m_fieldItems;
  QHash<int, QStandardItem*> m_columnItems;
  std::vector<double> m_times;
  std::vector<Series> m_series;  // in column order
};

class PlotCanvas : public QWidget {
  Q_OBJECT
 public:
  enum class Style { Lines, Dots, Both };
  struct View {
    double x0 = 0, x1 = 1;
    bool autoX = true;
    QHash<int, QPair<double, double>> y;  // fixed y range per strip column (-1: overlay)
  };

  explicit PlotCanvas(PlotView* owner);
  void setOverlay(bool on);
  bool overlay() const { return m_overlay; }
  void setStyle(Style s);
  void setTimeCursor(double t);
  void resetView();
  void undo();
  void zoomBy(double factor);
  const View& view() const { return m_view; }
  void render(QPainter& p, QSize size);  // also for Save as PNG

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
  void layoutStrips(QSize size);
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
  double m_cursorTime = qQNaN();
  QPoint m_hover{-1, -1};
  QPoint m_dragStart;
  QPoint m_dragNow;
  Qt::MouseButton m_dragButton = Qt::NoButton;
  View m_dragView;
};

}  // namespace acumen::ide
