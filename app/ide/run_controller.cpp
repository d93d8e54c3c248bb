#include "app/ide/run_controller.h"

#include <QElapsedTimer>
#include <QMetaObject>
#include <chrono>

#include "app/ide/engine_session.h"

namespace acumen::ide {
namespace {

constexpr int kChunkRows = 200;   // 11.4: results stream in chunks of up to 200 rows
constexpr int kChunkMillis = 50;  // ... or whatever accumulated within 50 ms

}  // namespace

// The worker thread: advances the session row by row; pauses, steps and stops on request.
class RunWorker {
 public:
  RunWorker(RunController* owner, std::unique_ptr<EngineSession> session,
            std::shared_ptr<RunData> data, bool stepOnly)
      : m_owner(owner), m_session(std::move(session)), m_data(std::move(data)) {
    m_paused = stepOnly;
    m_stepsLeft = stepOnly ? 1 : 0;
    {
      std::lock_guard<std::mutex> g(m_data->mutex());
      m_data->setAccess(&m_session->access());
    }
    m_thread = std::thread([this] { run(); });
  }

  ~RunWorker() {
    requestStop();
    if (m_thread.joinable()) m_thread.join();
  }

  void requestStop() {
    m_cancel = true;
    m_wake.notify_all();
  }
  void setPaused(bool p) {
    {
      std::lock_guard<std::mutex> g(m_control);
      m_paused = p;
      m_stepsLeft = 0;
    }
    m_wake.notify_all();
  }
  void stepOnce() {
    {
      std::lock_guard<std::mutex> g(m_control);
      m_paused = true;
      m_stepsLeft = 1;
    }
    m_wake.notify_all();
  }
  void join() {
    if (m_thread.joinable()) m_thread.join();
  }
  EngineSession& session() { return *m_session; }
  double seconds() const { return m_seconds; }
  // The session outlives the worker's thread, because the views still read its trace.
  std::unique_ptr<EngineSession> takeSession() { return std::move(m_session); }

 private:
  void run() {
    QElapsedTimer chunkClock;
    chunkClock.start();
    QElapsedTimer runClock;
    runClock.start();
    int pending = 0;
    int total = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_control);
        bool wasPaused = false;
        while (m_paused && m_stepsLeft == 0 && !m_cancel) {
          if (!wasPaused && pending > 0) {  // show what we have before waiting
            lock.unlock();
            notify(total);
            pending = 0;
            lock.lock();
          }
          wasPaused = true;
          m_wake.wait(lock);
        }
        if (m_cancel) break;
        if (m_stepsLeft > 0) --m_stepsLeft;
      }
      bool more = false;
      try {
        more = m_session->advance(m_data->mutex(), m_cancel);
      } catch (...) {  // no exception may reach the event loop
        more = false;
      }
      ++pending;
      ++total;
      if (!more) break;
      bool stepDone = false;
      {
        std::lock_guard<std::mutex> g(m_control);
        stepDone = m_paused && m_stepsLeft == 0;
      }
      if (pending >= kChunkRows || chunkClock.elapsed() >= kChunkMillis || stepDone) {
        notify(total);
        pending = 0;
        chunkClock.restart();
      }
    }
    m_seconds = runClock.nsecsElapsed() / 1e9;
    notify(total);
    QMetaObject::invokeMethod(
        m_owner, [o = m_owner, w = this] { o->onWorkerDone(w); }, Qt::QueuedConnection);
  }

  void notify(int total) {
    double t = m_session->time(), end = m_session->endTime();
    QMetaObject::invokeMethod(
        m_owner,
        [o = m_owner, total, t, end] {
          emit o->rowsAppended(total);
          emit o->progress(t, end);
        },
        Qt::QueuedConnection);
  }

  RunController* m_owner;
  std::unique_ptr<EngineSession> m_session;
  std::shared_ptr<RunData> m_data;
  std::thread m_thread;
  std::mutex m_control;
  std::condition_variable m_wake;
  bool m_paused = false;
  int m_stepsLeft = 0;
  std::atomic<bool> m_cancel{false};
  double m_seconds = 0;
};

RunController::RunController(QObject* parent)
    : QObject(parent), m_data(std::make_shared<RunData>()) {}

RunController::~RunController() {
  stopAndWait();
}

bool RunController::start(const QString& text, const QString& fileName, const QString& semanticsId,
                          bool stepOnly, const QStringList& initialValues) {
  stopAndWait();
  clearResults();
  m_outcome = RunOutcome{};
  std::unique_ptr<EngineSession> session;
  try {
    // print output reaches the console through `message`, queued from the worker; at most
    // kMaxPrints lines per run, so a print in every step cannot flood it.
    auto printed = std::make_shared<std::atomic<int>>(0);
    auto print = [this, printed](const QString& t) {
      int n = ++*printed;
      if (n > kMaxPrints) return;
      QString line = n < kMaxPrints ? t
                                    : tr("(print: %1 lines shown; the rest of this run's print "
                                         "output is not)")
                                          .arg(kMaxPrints - 1);
      QMetaObject::invokeMethod(
          this, [this, line] { emit message(line); }, Qt::QueuedConnection);
    };
    session = EngineSession::create(text, fileName, semanticsId, m_outcome.diagnostics,
                                    initialValues, print);
  } catch (const std::exception& e) {
    m_outcome.diagnostics.push_back({true, false, 0, 0, QString::fromUtf8(e.what()),
                                     QStringLiteral("internal error: %1").arg(e.what())});
  }
  if (!session) return false;
  m_outcome.ran = true;
  m_worker = std::make_unique<RunWorker>(this, std::move(session), m_data, stepOnly);
  setState(stepOnly ? State::Paused : State::Running);
  return true;
}

void RunController::pause() {
  if (m_state != State::Running) return;
  m_worker->setPaused(true);
  setState(State::Paused);
}

void RunController::resume() {
  if (m_state != State::Paused) return;
  m_worker->setPaused(false);
  setState(State::Running);
}

void RunController::stepOnce() {
  if (!m_worker) return;
  m_worker->stepOnce();
  setState(State::Paused);
}

void RunController::stop() {
  if (m_worker) m_worker->requestStop();
}

void RunController::stopAndWait() {
  if (!m_worker) return;
  m_worker->requestStop();
  m_worker->join();
  onWorkerDone(m_worker.get());
}

void RunController::clearResults() {
  if (m_worker) return;  // only between runs
  std::lock_guard<std::mutex> g(m_data->mutex());
  m_data->setAccess(nullptr);
  m_session.reset();
}

void RunController::onWorkerDone(const RunWorker* worker) {
  // Already handled (stopAndWait, then the queued call), or a call from an earlier run.
  if (!m_worker || m_worker.get() != worker) return;
  m_worker->join();
  EngineSession& s = m_worker->session();
  m_outcome.completed = s.completed();
  m_outcome.failed = s.failed();
  m_outcome.seconds = m_worker->seconds();
  m_outcome.diagnostics += s.diagnostics();
  m_session = m_worker->takeSession();
  m_worker.reset();
  setState(State::Idle);
  emit finished();
}

void RunController::setState(State s) {
  if (s == m_state) return;
  m_state = s;
  emit stateChanged();
}

}  // namespace acumen::ide
