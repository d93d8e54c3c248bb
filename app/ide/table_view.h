// The Table tab (spec 11.9): a QAbstractTableModel that reads the trace in place (no copy of
// the rows) through RunData, with the 2013 column names; export as tab-separated text or CSV.
#pragma once

#include <QAbstractTableModel>
#include <QWidget>

class QTableView;

namespace acumen::ide {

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

 private:
  RunController* m_runner;
  int m_rows = 0;
  int m_columns = 0;  // the trace columns, as in 2013; the row header shows the time
};

class TableView : public QWidget {
  Q_OBJECT
 public:
  explicit TableView(RunController* runner, QWidget* parent = nullptr);
  void refresh();
  TraceTableModel* model() const { return m_model; }
  QTableView* view() const { return m_view; }
  // sep '\t': the 2013 format (every cell followed by a tab); ',': CSV with quoting.
  bool exportTo(const QString& path, char sep, QString* error) const;

 private:
  RunController* m_runner;
  TraceTableModel* m_model;
  QTableView* m_view;
};

}  // namespace acumen::ide
