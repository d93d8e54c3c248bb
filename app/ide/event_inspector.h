// The Events panel (issue 14 item 5): every discrete event of the run in a virtual table
// (time, object, the guard or switch case that fired with its line, the assignments with their
// values before and after), a filter by object or class, the Zeno/chattering warnings, and a
// click that selects the guard's source and moves the time cursor of the plot and 3D view.
// The model only maps rows to log entries, so a million events stay responsive.
#pragma once

#include <QAbstractTableModel>
#include <QWidget>
#include <vector>

class QComboBox;
class QLabel;
class QTableView;

namespace acumen::ide {

class EventLog;
class RunController;

class EventTableModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { Time, Object, Guard, Assignments, ColumnCount };
  // Significant digits of the values in the Assignments cells (the tooltip has them all).
  static constexpr int kShownDigits = 6;
  explicit EventTableModel(RunController* runner, QObject* parent = nullptr);
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  QVariant headerData(int section, Qt::Orientation o, int role) const override;

  void refresh();  // new events of the running run, or a new run
  // Only events of this object ("#0.1 : Ball") or class ("Ball"); empty: all.
  void setFilter(const QString& object, const QString& cls);
  // The log entry behind a row, or -1.
  long long eventAt(int row) const;
  int rowOfEvent(size_t event) const;  // -1 when filtered out

 private:
  bool passes(const EventLog& log, size_t i) const;
  RunController* m_runner;
  size_t m_seen = 0;  // log entries looked at
  int m_rows = 0;     // rows shown
  bool m_filtered = false;
  QString m_object, m_class;
  std::vector<uint32_t> m_map;  // row -> entry, when filtered
};

class EventInspector : public QWidget {
  Q_OBJECT
 public:
  explicit EventInspector(RunController* runner, QWidget* parent = nullptr);
  void refresh();
  EventTableModel* model() const { return m_model; }
  QTableView* table() const { return m_table; }
  QComboBox* filter() const { return m_filter; }
  QLabel* warnings() const { return m_warnings; }
  QLabel* summary() const { return m_summary; }
  void activateRow(int row);  // as a click on it

 signals:
  // An event was chosen: its time, and the byte range of its guard (or first assignment).
  void eventActivated(double time, unsigned begin, unsigned end);

 private:
  void updateFilterChoices();
  RunController* m_runner;
  EventTableModel* m_model;
  QTableView* m_table;
  QComboBox* m_filter;
  QLabel* m_warnings;
  QLabel* m_summary;
  size_t m_objectsListed = 0;
  size_t m_warningsShown = 0;
};

}  // namespace acumen::ide
