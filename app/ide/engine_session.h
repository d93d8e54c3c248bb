// The one place where the IDE meets the engine (core/sim): compile a model, advance it row by
// row, and expose its trace to the views. The run controller drives it on its worker thread.
#pragma once

#include <functional>

#include <QString>
#include <QVector>
#include <atomic>
#include <memory>
#include <mutex>

#include "app/ide/run_controller.h"
#include "app/ide/run_data.h"

namespace acumen::ide {

class EngineSession {
 public:
  virtual ~EngineSession() = default;

  // Front end + compiler. False: static errors in `diagnostics`.
  // `initialValues`: NAME=VALUE replacing values the model sets at creation (a run of a sweep
  // opened again; RunRequest::initialValues).
  static std::unique_ptr<EngineSession> create(const QString& text, const QString& fileName,
                                               const QString& semanticsId,
                                               QVector<RunDiagnostic>& diagnostics,
                                               const QStringList& initialValues = {},
                                               std::function<void(const QString&)> print = {});

  // Computes up to the next output row and appends it to the trace; `tracing` is the lock
  // the views take to read. Returns false when the run ended (completed or failed);
  // `cancel` is polled inside long discrete phases so Stop works there too.
  virtual bool advance(std::mutex& tracing, const std::atomic<bool>& cancel) = 0;
  virtual double time() const = 0;
  virtual double endTime() const = 0;
  virtual bool completed() const = 0;
  virtual bool failed() const = 0;
  virtual QVector<RunDiagnostic> diagnostics() const = 0;  // run-time errors and warnings
  virtual const TraceAccess& access() const = 0;
};

}  // namespace acumen::ide
