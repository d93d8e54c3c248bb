// Model > Sweep... (issue 13, item 4): the parameter sweep of `acumen-cli sweep` in a window.
// It lists every value the model sets at creation (core/sim/sweep.h, sweepParameters) with
// its default; the user ticks the ones to vary and writes their values (a list, a range
// a:step:b, uniform(a,b) or normal(mu,sigma)), the measures and requirements, and runs the
// sweep on every core (Sweep::run, oneTBB) with a progress bar and Stop. The results are a
// sortable table (CSV export in the CLI's format), a summary chart (a measure against the one
// parameter varied, or a pass/fail map over two) and a fan chart of one expression over all
// runs. Double-clicking a run asks the main window to open it as an ordinary run with those
// values (openRun), so its plots, table and 3D can be looked at.
//
// The compiled model, the sweep and the series measure live here while the runs use them; the
// runs report to the GUI thread through queued calls, and closing the dialog stops them.
#pragma once

// Only declarations of core types here, so that the Qt files including this header need not
// order their includes around Qt's `slots` macro (which would rewrite Store::slots).
#include <QDialog>
#include <QFuture>
#include <QStringList>
#include <atomic>
#include <memory>
#include <vector>

namespace acumen {
struct CompiledModel;
}
namespace acumen::sim {
struct Measure;
struct RunResult;
struct SweepParam;
class Sweep;
}  // namespace acumen::sim

class QCheckBox;
class QChart;
class QChartView;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSortFilterProxyModel;
class QSpinBox;
class QStandardItemModel;
class QTableView;
class QTableWidget;
class QTabWidget;

namespace acumen::ide {

class SweepDialog : public QDialog {
  Q_OBJECT
 public:
  // Compiles `text` (the editor's buffer) once; a model with errors shows them and cannot run.
  SweepDialog(const QString& text, const QString& fileName, const QString& semanticsId,
              QWidget* parent = nullptr);
  ~SweepDialog() override;

  // Starts the sweep described by the widgets. False (with the reason in statusText()) when
  // the choices do not make a sweep; nothing runs then.
  bool start();
  void stop();
  bool isRunning() const { return m_running; }
  // Writes the finished rows as `acumen-cli sweep --out F.csv` would. False with a message.
  bool exportCsv(const QString& path, QString* error = nullptr) const;

  // What the user sees, for tests.
  QTableWidget* parameterTable() const { return m_params; }
  QPlainTextEdit* measuresEdit() const { return m_measures; }
  QPlainTextEdit* requirementsEdit() const { return m_requirements; }
  QLineEdit* fanEdit() const { return m_fanExpr; }
  QStandardItemModel* resultsModel() const { return m_results; }
  QTableView* resultsView() const { return m_resultsView; }
  QChartView* summaryChart() const { return m_summaryView; }
  QChartView* fanChart() const { return m_fanView; }
  QComboBox* summaryMeasure() const { return m_summaryMeasure; }
  QPlainTextEdit* summaryText() const { return m_summaryText; }
  QProgressBar* progressBar() const { return m_progress; }
  QPushButton* runButton() const { return m_run; }
  QPushButton* stopButton() const { return m_stop; }
  QTabWidget* tabs() const { return m_tabs; }
  QString statusText() const;
  // Sets the Values cell of parameter `name` (and ticks it). False when there is no such row.
  bool setValues(const QString& name, const QString& spec);

 signals:
  void finished();  // the sweep ended (all runs, or stopped)
  // Double-click on a run: NAME=VALUE for each parameter varied (RunRequest::initialValues).
  void openRun(const QStringList& initialValues, int run);

 private:
  void buildUi();
  void fillParameters();
  void setStatus(const QString& text, bool error);
  void addResult(const sim::RunResult& r);
  void onFinished();
  void updateSummary();
  void updateFan();
  void onResultActivated(const QModelIndex& index);
  QString defaultFanExpression() const;

  QString m_fileName;
  QString m_semanticsId;
  std::unique_ptr<const CompiledModel> m_model;
  std::vector<sim::SweepParam> m_known;
  std::unique_ptr<sim::Sweep> m_sweep;
  std::unique_ptr<sim::Measure> m_series;
  std::vector<sim::RunResult> m_done;  // the finished runs, in run order
  std::atomic<bool> m_cancel{false};
  QFuture<void> m_future;
  bool m_running = false;
  bool m_stopped = false;

  QTableWidget* m_params = nullptr;
  QPlainTextEdit* m_measures = nullptr;
  QPlainTextEdit* m_requirements = nullptr;
  QLineEdit* m_fanExpr = nullptr;
  QSpinBox* m_samples = nullptr;
  QSpinBox* m_seed = nullptr;
  QSpinBox* m_threads = nullptr;
  QCheckBox* m_zip = nullptr;
  QPushButton* m_run = nullptr;
  QPushButton* m_stop = nullptr;
  QPushButton* m_export = nullptr;
  QProgressBar* m_progress = nullptr;
  QLabel* m_status = nullptr;
  QTabWidget* m_tabs = nullptr;
  QStandardItemModel* m_results = nullptr;
  QSortFilterProxyModel* m_sorted = nullptr;
  QTableView* m_resultsView = nullptr;
  QComboBox* m_summaryMeasure = nullptr;
  QChartView* m_summaryView = nullptr;
  QPlainTextEdit* m_summaryText = nullptr;
  QChartView* m_fanView = nullptr;
};

}  // namespace acumen::ide
