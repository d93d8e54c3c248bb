// The simulation driver (spec 7.3, 8.7, 8.11, 8.12).
#include "core/sim/simulation.h"

#include <algorithm>
#include <cmath>

#include "core/sim/engine.h"

namespace acumen::sim {

namespace {
enum OutputMode { kWhenChanged, kAll, kFinalWhenChanged, kContinuousOnly, kLast };
}  // namespace

Simulation::Simulation(const CompiledModel& model, const Semantics& semantics,
                       SimulationOptions options)
    : model_(model),
      semantics_(semantics),
      options_(std::move(options)),
      state_(std::make_unique<State>(model)) {
  state_->limits = options_.limits;
  state_->machine.config = semantics.execConfig();
  state_->machine.maxLiveObjects = options_.limits.maxLiveObjects;
}

Simulation::~Simulation() = default;

void Simulation::setCancelFlag(const std::atomic<bool>* flag) {
  cancel_ = flag;
  state_->machine.cancel = flag;
}

double Simulation::time() const {
  return initialised_ ? state_->time() : 0.0;
}
double Simulation::endTime() const {
  return initialised_ ? state_->endTime() : options_.endTime.value_or(10.0);
}
double Simulation::progress() const {
  double e = endTime();
  if (!(e > 0)) return status_ == RunStatus::Running ? 0.0 : 1.0;
  return std::clamp(time() / e, 0.0, 1.0);
}

RunStatus Simulation::end(RunStatus s) {
  status_ = s;
  for (RowListener* l : listeners_) l->onEnd();
  return s;
}

RunStatus Simulation::init() {
  if (initialised_) return status_;
  initialised_ = true;
  State& s = *state_;
  try {
    s.machine.initialStore();
  } catch (RuntimeError& e) {
    setError(s, e);
    return end(RunStatus::Error);
  } catch (Cancelled&) {
    return end(RunStatus::Cancelled);
  }
  s.resultType = ResultType::Discrete;
  s.machine.ensureScratch();
  uint32_t simBase = s.store().objects[Store::kSimulator].base;
  if (options_.endTime) {
    s.store().slot(Store::kSimulator, kSimEndTime) = Value::real(*options_.endTime);
    s.machine.pinned[simBase + kSimEndTime] = true;
  }
  if (options_.timeStep) {
    s.store().slot(Store::kSimulator, kSimTimeStep) = Value::real(*options_.timeStep);
    s.machine.pinned[simBase + kSimTimeStep] = true;
  }
  StepStatus st = semantics_.start(model_, s);
  if (st == StepStatus::Error) return end(RunStatus::Error);
  if (st == StepStatus::Cancelled) return end(RunStatus::Cancelled);
  return status_;
}

void Simulation::emitRow() {
  const Store& st = state_->store();
  if (rowObjectsVersion_ != st.structureVersion) {
    st.liveInIdOrder(rowObjects_);
    rowObjectsVersion_ = st.structureVersion;
  }
  RowView row(model_, st, rowObjects_, rows_, state_->time(), state_->resultType);
  for (RowListener* l : listeners_) l->onRow(row);
  ++rows_;
  lastWasRow_ = true;
}

bool Simulation::wantsRow(ResultType rt) {
  bool show = false;
  switch (outputMode_) {
    case kAll:
      show = true;
      break;
    case kFinalWhenChanged:
      show = rt == ResultType::Continuous || (rt == ResultType::FixedPoint && phaseChanged_);
      break;
    case kContinuousOnly:
      show = rt == ResultType::Continuous;
      break;
    case kLast:
      show = false;
      break;
    default:
      show = rt == ResultType::Continuous || rt == ResultType::Discrete;
      break;
  }
  if (show && rt == ResultType::Continuous) show = continuousSeen_++ % (continuousSkip_ + 1) == 0;
  return show;
}

RunStatus Simulation::finish() {
  State& s = *state_;
  if (rows_ == 0 || (outputMode_ == kLast && !lastWasRow_)) emitRow();
  const Value& ex = s.store().slot(Store::kSimulator, kSimExpects);
  const Value& ob = s.store().slot(Store::kSimulator, kSimObserves);
  if (!ex.isNumber() || !ob.isNumber() || !(std::fabs(ex.asDouble() - ob.asDouble()) < 1e-15)) {
    RuntimeError e;
    e.message = "expected " + formatValue(ex) + " but observed " + formatValue(ob);
    e.object = Store::kSimulator;
    for (const char* field : {"observes", "expects"}) {
      int32_t id = model_.nameId(Name{field, 0});
      const CStmt* at = nullptr;  // the first `simulator.observes := ...` (8.12)
      for (const ClassInfo& c : model_.classes)
        forEachStmt(c.body, [&](const CStmt& st) {
          if (!at && id >= 0 && st.op == StmtOp::AssignDyn && st.name == id) at = &st;
        });
      if (at) {
        e.range = at->range;
        break;
      }
    }
    setError(s, e);
    return end(RunStatus::Error);
  }
  return end(RunStatus::Finished);
}

bool Simulation::stepOnce(bool& producedRow) {
  producedRow = false;
  State& s = *state_;
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) {
    end(RunStatus::Cancelled);
    return false;
  }
  const Value& t = s.store().slot(Store::kSimulator, kSimTime);
  const Value& e = s.store().slot(Store::kSimulator, kSimEndTime);
  if (!t.isNumber() || !e.isNumber()) {
    RuntimeError err;
    err.message = "simulator.time and simulator.endTime must be numbers";
    err.object = Store::kSimulator;
    setError(s, err);
    end(RunStatus::Error);
    return false;
  }
  if (semantics_.endReached(s, t.asDouble(), e.asDouble()) ||
      s.runEnded) {  // 8.7, before every step
    size_t before = rows_;
    finish();
    producedRow = rows_ > before;
    return false;
  }
  StepStatus st = semantics_.step(model_, s);
  ++steps_;
  if (st == StepStatus::Error) {
    end(RunStatus::Error);
    return false;
  }
  if (st == StepStatus::Cancelled) {
    end(RunStatus::Cancelled);
    return false;
  }
  lastWasRow_ = false;
  if (stepObserver_) stepObserver_(s);
  ResultType rt = s.resultType;
  if (!firstRowDone_) {
    if (rt != ResultType::FixedPoint) return true;
    emitRow();
    producedRow = true;
    firstRowDone_ = true;
    const Value& mode = s.store().slot(Store::kSimulator, kSimOutputRows);  // read once (8.11)
    std::string m = mode.isString() ? mode.str() : "";
    outputMode_ = m == "All"                ? kAll
                  : m == "FinalWhenChanged" ? kFinalWhenChanged
                  : m == "ContinuousOnly"   ? kContinuousOnly
                  : m == "Last"             ? kLast
                                            : kWhenChanged;
    const Value& skip = s.store().slot(Store::kSimulator, kSimContinuousSkip);
    continuousSkip_ =
        skip.isNumber() ? std::max<int64_t>(0, static_cast<int64_t>(skip.asDouble())) : 0;
    return true;
  }
  if (wantsRow(rt)) {
    emitRow();
    producedRow = true;
  }
  if (rt == ResultType::Discrete)
    phaseChanged_ = true;
  else
    phaseChanged_ = false;
  return true;
}

RunStatus Simulation::stepToNextRow() {
  if (!initialised_ && init() != RunStatus::Running) return status_;
  if (status_ != RunStatus::Running) return status_;
  bool row = false;
  while (stepOnce(row))
    if (row) return status_;
  return status_;
}

RunStatus Simulation::run() {
  if (!initialised_ && init() != RunStatus::Running) return status_;
  bool row = false;
  while (status_ == RunStatus::Running && stepOnce(row)) {
  }
  return status_;
}

}  // namespace acumen::sim
