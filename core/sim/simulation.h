// The simulation driver: builds the initial store (7.3), runs steps of a semantics until the
// end rule of 8.7, decides which states become output rows (8.11: outputRows read once,
// continuousSkip), checks expects/observes at the end (8.12), and reports progress, errors
// (Diagnostics with simulated time, object id and class, field and source range) and
// cancellation (an atomic flag checked often, also inside a discrete phase that never settles).
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/sim/semantics.h"
#include "core/sim/trace.h"

namespace acumen::sim {

struct SimulationOptions {
  std::optional<double>
      endTime;  // overrides simulator.endTime (the model's writes to it are ignored)
  std::optional<double> timeStep;  // overrides simulator.timeStep
  RunLimits limits;
  EngineOptions engine;  // reference interpreter, kernels or native code; dumps
  // Values the initial store takes instead of the model's own (a sweep's run, or one run of it
  // opened again: sweep.h, overridesFor).
  std::vector<InitOverride> initOverrides;
};

enum class RunStatus {
  Running,    // more steps to go
  Finished,   // the end rule stopped the run normally
  Error,      // a run-time error; error() tells which
  Cancelled,  // the cancellation flag was set
};

class Simulation {
 public:
  Simulation(const CompiledModel& model, const Semantics& semantics,
             SimulationOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  void addListener(RowListener* l) { listeners_.push_back(l); }
  // Discrete events (events.h) go to `l` (null: nobody listens, the default).
  void setEventListener(EventListener* l);
  // Called after every step with the state it produced (snapshots.h records from it).
  void setStepObserver(std::function<void(const State&)> f) { stepObserver_ = std::move(f); }
  // Checked at every step and every 1024 object visits; may be set from another thread.
  void setCancelFlag(const std::atomic<bool>* flag);

  // Builds the initial store. Returns Error on a run-time error in Main's private section.
  RunStatus init();
  // Runs until the next output row was produced (or the run ended).
  RunStatus stepToNextRow();
  // Runs to the end (or error, or cancellation). Calls init() if needed.
  RunStatus run();
  RunStatus status() const { return status_; }

  double time() const;
  double endTime() const;
  double progress() const;  // time / endTime, clamped to [0, 1]
  size_t rowCount() const { return rows_; }
  uint64_t stepCount() const { return steps_; }
  // The run-time error, when status() is Error: "message (at time t, object #0.1 : Ball, field x)".
  const Diagnostic* error() const { return state_->error ? &*state_->error : nullptr; }
  const RuntimeError& errorInfo() const { return state_->errorInfo; }
  const State& state() const { return *state_; }
  State& state() { return *state_; }
  const CompiledModel& model() const { return model_; }
  const Semantics& semantics() const { return semantics_; }

 private:
  const CompiledModel& model_;
  const Semantics& semantics_;
  SimulationOptions options_;
  std::unique_ptr<State> state_;
  std::vector<RowListener*> listeners_;
  std::function<void(const State&)> stepObserver_;
  const std::atomic<bool>* cancel_ = nullptr;
  RunStatus status_ = RunStatus::Running;
  bool initialised_ = false;
  bool firstRowDone_ = false;
  int outputMode_ = 0;
  int64_t continuousSkip_ = 0;
  int64_t continuousSeen_ = 0;
  bool phaseChanged_ = false;
  size_t rows_ = 0;
  uint64_t steps_ = 0;
  std::vector<uint32_t> rowObjects_;
  uint64_t rowObjectsVersion_ = ~0ull;
  bool lastWasRow_ = false;

  double lastTime_ = -std::numeric_limits<double>::infinity();  // after the last continuous step
  uint64_t timeSteps_ = 0;                                      // continuous steps so far
  uint64_t stalledSteps_ = 0;  // continuous steps in a row that left time unchanged

  void emitRow();
  void applyOverrides();
  bool checkTime();
  bool timeError(const char* field, std::string message);
  bool wantsRow(ResultType rt);
  RunStatus finish();
  RunStatus end(RunStatus s);
  bool stepOnce(bool& producedRow);
  bool guardedStep(bool& producedRow);
  void outOfMemory();
};

}  // namespace acumen::sim
