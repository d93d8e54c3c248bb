// The Table tab (spec 11.9): a QAbstractTableModel that reads the trace in place (no copy of
// the rows) through RunData, with the 2013 column names; export as tab-separated text or CSV.
// Comparing semantics (issue 14 item 4), the table has a column group per run: each run's time
// and columns side by side under a header row that spans the group and names its semantics
// (grouped_header.h); row k is output row k of every run (each run keeps its own times).
#pragma once

#include <QAbstractTableModel>
#include <QPair>
#include <QVector>
#include <QWidget>

class QTableView;

namespace acumen::ide {

class GroupedHeader;
class RunController;

class TraceTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  explicit TraceTableModel(RunController* runner, QObject* parent = nullptr);

  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;

  void refresh();  // announce the rows and columns appended since the last call

  // Comparing: the main run labelled `mainLabel`, then `others`, a column group each. An empty
  // list ends the comparison (one run, the row header shows the time, as in 2013).
  void setComparison(const QString& mainLabel,
                     const QVector<QPair<QString, const RunController*>>& others);
  bool comparing() const { return m_runs.size() > 1; }
  // The group (run) of a section and the group's label; -1 / empty outside a comparison.
  int groupOf(int section) const;
  QString groupLabel(int group) const;

 private:
  struct Run {
    QString label;
    const RunController* runner = nullptr;
    int rows = 0, columns = 0;  // announced
  };
  // Section -> (run, trace column; -1 is the run's time column when comparing).
  bool locate(int section, int& run, int& column) const;

  RunController* m_runner;
  std::vector<Run> m_runs;  // the main run first
  int m_rows = 0;
  int m_columns = 0;  // sections: the trace columns, as in 2013 (plus a time column per run)
};

class TableView : public QWidget {
  Q_OBJECT
 public:
  explicit TableView(RunController* runner, QWidget* parent = nullptr);
  void refresh();
  TraceTableModel* model() const { return m_model; }
  GroupedHeader* groupedHeader() const { return m_header; }
  void setComparison(const QString& mainLabel,
                     const QVector<QPair<QString, const RunController*>>& others);
  QTableView* view() const { return m_view; }
  // sep '\t': the 2013 format (every cell followed by a tab); ',': CSV with quoting.
  bool exportTo(const QString& path, char sep, QString* error) const;

 private:
  RunController* m_runner;
  TraceTableModel* m_model;
  QTableView* m_view;
  GroupedHeader* m_header;
};

}  // namespace acumen::ide
