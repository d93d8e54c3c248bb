// Runs a model on a worker thread (spec 11.4): Run, Pause/Resume, Step (to the next output
// row), Stop. Rows stream into RunData; the GUI is told in chunks (at most every 50 ms or
// 200 rows) so the views refresh while the run proceeds. Diagnostics are plain data.
#pragma once

#include <QObject>
#include <QString>
#include <QVector>
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "app/ide/run_data.h"

namespace acumen::ide {

struct SemanticsEntry {
  QString id;
  QString name;
  QString description;
};

struct RunDiagnostic {
  bool error = true;
  bool hasRange = false;
  uint32_t begin = 0;  // byte offsets into the text that was run
  uint32_t end = 0;
  QString message;   // one line
  QString rendered;  // clang-style, with the source line and caret
};

struct RunOutcome {
  bool ran = false;        // the model passed the static checks and simulation started
  bool completed = false;  // reached endTime
  bool failed = false;     // a run-time error stopped it (rows so far are kept)
  double seconds = 0;      // wall-clock time of the simulation
  QVector<RunDiagnostic> diagnostics;
};

class RunWorker;      // run_controller.cpp
class EngineSession;  // engine_session.h

class RunController : public QObject {
  Q_OBJECT
 public:
  enum class State { Idle, Running, Paused };

  explicit RunController(QObject* parent = nullptr);
  ~RunController() override;

  static constexpr int kMaxPrints = 1000;  // print lines per run shown in the console
  static QVector<SemanticsEntry> semanticsList();
  static QString defaultSemantics();

  // Checks and compiles on the calling thread, then simulates on the worker. Returns false
  // when the model has static errors (outcome() holds them; finished is not emitted).
  // `initialValues`: NAME=VALUE replacing values the model sets at creation (EngineSession).
  bool start(const QString& text, const QString& fileName, const QString& semanticsId,
             bool stepOnly, const QStringList& initialValues = {});
  void pause();
  void resume();
  void stepOnce();  // run to the next output row, then pause
  void stop();      // asynchronous; finished() follows
  void stopAndWait();
  void clearResults();

  State state() const { return m_state; }
  bool isActive() const { return m_state != State::Idle; }
  const RunOutcome& outcome() const { return m_outcome; }
  const RunData& data() const { return *m_data; }
  std::shared_ptr<const RunData> sharedData() const { return m_data; }

 signals:
  void stateChanged();
  void rowsAppended(int rows);
  void progress(double time, double endTime);
  void finished();
  void message(const QString& text);

 public:
  void onWorkerDone(const RunWorker* worker);  // queued from the worker's thread at its end

 private:
  void setState(State s);

  State m_state = State::Idle;
  RunOutcome m_outcome;
  std::shared_ptr<RunData> m_data;
  std::unique_ptr<RunWorker> m_worker;
  std::unique_ptr<EngineSession> m_session;  // the last run, whose trace the views show
};

}  // namespace acumen::ide
