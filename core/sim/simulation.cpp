// The simulation driver (spec 7.3, 8.7, 8.11, 8.12).
#include "core/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>

#include "core/sim/engine.h"
#include "core/support/limits.h"

namespace acumen::sim {

namespace {
enum OutputMode { kWhenChanged, kAll, kFinalWhenChanged, kContinuousOnly, kLast };

// The first statement assigning the field `field` of another object (`simulator.timeStep :=`
// or `=`), for errors about the simulator's parameters; null when the model has none.
const CStmt* assignmentTo(const CompiledModel& m, const char* field) {
  int32_t id = m.nameId(Name{field, 0});
  const CStmt* at = nullptr;
  if (id < 0) return nullptr;
  for (const ClassInfo& c : m.classes)
    forEachStmt(c.body, [&](const CStmt& st) {
      if (!at && st.op == StmtOp::AssignDyn && st.name == id) at = &st;
    });
  return at;
}
}  // namespace

Simulation::Simulation(const CompiledModel& model, const Semantics& semantics,
                       SimulationOptions options)
    : model_(semantics.specialized() && model.specialized ? *model.specialized : model),
      semantics_(semantics),
      options_(std::move(options)),
      state_(std::make_unique<State>(model_)) {
  state_->limits = options_.limits;
  state_->machine.config = semantics.execConfig();
  state_->machine.maxLiveObjects = options_.limits.maxLiveObjects;
  state_->machine.maxObjectDepth = options_.limits.maxObjectDepth;
  state_->machine.maxVectorLength = options_.limits.maxVectorLength;
  state_->machine.configure(options_.engine);
  if (!options_.initOverrides.empty()) state_->machine.initOverrides = &options_.initOverrides;
}

Simulation::~Simulation() = default;

void Simulation::setEventListener(EventListener* l) {
  state_->events = l;
}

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
  } catch (const std::bad_alloc&) {
    outOfMemory();
    return status_;
  } catch (const std::length_error&) {
    outOfMemory();
    return status_;
  }
  s.resultType = ResultType::Discrete;
  s.machine.ensureScratch();
  uint32_t simBase = s.store().objects[Store::kSimulator].base;
  if (options_.endTime) s.machine.pinned[simBase + kSimEndTime] = true;
  if (options_.timeStep) s.machine.pinned[simBase + kSimTimeStep] = true;
  applyOverrides();
  StepStatus st = semantics_.start(model_, s);
  if (st == StepStatus::Error) return end(RunStatus::Error);
  if (st == StepStatus::Cancelled) return end(RunStatus::Cancelled);
  return status_;
}

void Simulation::applyOverrides() {
  // Pinned slots ignore discrete writes (Machine::pinned); a continuous `=` to them is undone
  // here after every step, for every semantics.
  Store& st = state_->store();
  if (options_.endTime) st.slot(Store::kSimulator, kSimEndTime) = Value::real(*options_.endTime);
  if (options_.timeStep) st.slot(Store::kSimulator, kSimTimeStep) = Value::real(*options_.timeStep);
}

bool Simulation::timeError(const char* field, std::string message) {
  RuntimeError err;
  err.message = std::move(message);
  err.object = Store::kSimulator;
  err.field = field;
  bool overridden = (std::string_view(field) == "endTime" && options_.endTime) ||
                    (std::string_view(field) == "timeStep" && options_.timeStep);
  if (!overridden)
    if (const CStmt* at = assignmentTo(model_, field)) err.range = at->range;
  setError(*state_, err);
  end(RunStatus::Error);
  return false;
}

// Before every continuous step, whatever the semantics: simulator.timeStep must move time
// forward, simulator.time must not have moved backwards, and endTime must be reachable within
// the step limit (RunLimits::maxTimeSteps) -- a run that cannot end says so instead of
// running forever.
bool Simulation::checkTime() {
  const State& s = *state_;
  const Value& hv = s.store().slot(Store::kSimulator, kSimTimeStep);
  double t = s.time(), e = s.endTime();
  if (!hv.isNumber())
    return timeError("timeStep", "simulator.timeStep must be a number, not " + formatValue(hv));
  double h = hv.asDouble();
  const bool stall = semantics_.stallingSteps();
  if (!(std::isfinite(h) && (h > 0 || (stall && h == 0))))
    return timeError("timeStep", "simulator.timeStep is " + formatDouble(h) +
                                     (stall ? "; it must be a finite number >= 0"
                                            : "; it must be a positive finite number"));
  if (std::isnan(e)) return timeError("endTime", "simulator.endTime is nan");
  if (std::isnan(t)) return timeError("time", "simulator.time is nan");
  if (t < lastTime_)
    return timeError("time", "simulator.time moved backwards, from " + formatDouble(lastTime_) +
                                 " to " + formatDouble(t));
  const bool stalled = !(t + h > t);
  if (!stalled) {
    stalledSteps_ = 0;
  } else if (!stall || ++stalledSteps_ > kMaxStalledSteps) {
    return timeError("timeStep", "simulator.timeStep = " + formatDouble(h) +
                                     " does not advance simulator.time = " + formatDouble(t) +
                                     " (time + timeStep == time in double precision)" +
                                     (stall ? " for " + std::to_string(kMaxStalledSteps) +
                                                  " continuous steps in a row"
                                            : std::string()));
  }
  uint64_t limit = s.limits.maxTimeSteps;
  double left = limit > timeSteps_ ? static_cast<double>(limit - timeSteps_) : 0.0;
  double needed = (e - t) / h;
  // The projection is judged once, before the first continuous step: a model that shrinks its
  // time step as it goes (Achilles and the tortoise) would otherwise be refused mid-run for steps
  // it never takes. After that only the steps actually taken count against the limit.
  // A step that leaves time unchanged projects nothing (the stall count bounds those).
  bool refuse = timeSteps_ == 0 && !stalled ? needed > left : left <= 0.0;
  if (refuse) {
    // Blame what was set on the command line, else an absurd end time, else the time step.
    bool blameEnd = options_.endTime && !options_.timeStep   ? true
                    : options_.timeStep && !options_.endTime ? false
                                                             : !(std::fabs(e) < 1e15);
    std::string count = std::isfinite(needed) ? "about " + formatDouble(std::ceil(needed))
                                              : std::string("more than 1.0E308");
    return timeError(blameEnd ? "endTime" : "timeStep",
                     "reaching simulator.endTime = " + formatDouble(e) + " from time " +
                         formatDouble(t) + " with simulator.timeStep = " + formatDouble(h) +
                         " needs " + count + " more steps, beyond the limit of " +
                         std::to_string(limit) + " continuous steps per run (" +
                         limitSetting("max-time-steps") + ")");
  }
  return true;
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
      if (const CStmt* at = assignmentTo(model_, field)) {  // `simulator.observes := ...` (8.12)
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
  bool continuous = s.resultType == ResultType::FixedPoint;
  double before = t.asDouble();
  if (continuous && !checkTime()) return false;
  StepStatus st = semantics_.step(model_, s);
  ++steps_;
  if (options_.endTime || options_.timeStep) applyOverrides();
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
  if (continuous && rt == ResultType::Continuous) {
    ++timeSteps_;
    double now = s.time();
    if (!(now >= before))  // a semantics' step may stop at its start (an event), never before
      return timeError("time", "a continuous step of " + semantics_.info().id +
                                   " moved simulator.time from " + formatDouble(before) + " to " +
                                   formatDouble(now));
    lastTime_ = now;
  }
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

// Memory exhaustion anywhere in a step (a vector that doubles, objects without end) ends the
// run with an error instead of an abort. What the step had half done is abandoned with it.
bool Simulation::guardedStep(bool& producedRow) {
  try {
    return stepOnce(producedRow);
  } catch (const std::bad_alloc&) {
  } catch (const std::length_error&) {
  }
  outOfMemory();
  return false;
}

void Simulation::outOfMemory() {
  RuntimeError err;
  err.message =
      "out of memory: the model needs more memory than this machine has (a vector or a "
      "number of objects growing without bound? see the limits max-objects and "
      "max-vector-length: --max-objects, --max-vector-length, or Model > Limits... in the IDE)";
  setError(*state_, err);
  end(RunStatus::Error);
}

RunStatus Simulation::stepToNextRow() {
  if (!initialised_ && init() != RunStatus::Running) return status_;
  if (status_ != RunStatus::Running) return status_;
  bool row = false;
  while (guardedStep(row))
    if (row) return status_;
  return status_;
}

RunStatus Simulation::run() {
  if (!initialised_ && init() != RunStatus::Running) return status_;
  bool row = false;
  while (status_ == RunStatus::Running && guardedStep(row)) {
  }
  return status_;
}

}  // namespace acumen::sim
