// Traditional's discrete and continuous steps (spec 8.4, 8.5) and the hooks other semantics
// are built from (engine.h).
#include "core/sim/engine.h"

#include <cmath>

#include "core/support/limits.h"

namespace acumen::sim {

void setError(State& s, const RuntimeError& e) {
  const Machine& M = s.machine;
  s.errorInfo = e;
  s.errorTime = s.time();
  std::string where = "at time " + formatDouble(s.errorTime);
  if (e.object != kNoObject && e.object < M.store.objects.size())
    where += ", object " + M.describeObject(e.object);
  if (!e.field.empty()) where += ", field " + e.field;
  Diagnostic d;
  d.severity = Severity::Error;
  d.kind = DiagKind::Runtime;
  d.range = e.range;
  d.message = e.message + " (" + where + ")";
  s.error = std::move(d);
}

static StepStatus guarded(State& s, const std::function<void()>& f) {
  try {
    f();
  } catch (RuntimeError& e) {
    setError(s, e);
    return StepStatus::Error;
  } catch (Cancelled&) {
    return StepStatus::Cancelled;
  }
  return StepStatus::Ok;
}

// The step's changes, before they are applied (the 2012 semantics wrote them already: its
// "before" is the value written, as the FIX-13 message has it).
static void reportEvent(State& s) {
  const Machine& M = s.machine;
  DiscreteEvent e;
  e.time = s.time();
  e.stepAtInstant = s.discreteStepsAtInstant;
  e.created = M.created;
  e.terminated = M.terminated.size();
  e.machine = &M;
  e.assignments.reserve(M.pending.size());
  for (const PendingWrite& w : M.pending)
    e.assignments.push_back({w.obj, w.slot, &M.store.slots[w.abs], &w.value, w.range});
  s.events->onEvent(e);
}

StepStatus discreteStep(const CompiledModel& m, State& s) {
  Machine& M = s.machine;
  StepStatus st = guarded(s, [&] {
    M.beginDiscrete();
    M.traverse(Phase::Discrete);
  });
  if (st != StepStatus::Ok) return st;
  bool changed = M.created || !M.terminated.empty() || !M.reparent.empty();
  if (M.config.immediateDiscrete) {  // 2012: writes are done; did the step change anything?
    size_t n = 0;
    for (PendingWrite& w : M.pending)
      if (!Value::sameBits(M.store.slots[w.abs], w.value)) M.pending[n++] = std::move(w);
    M.pending.resize(n);
    for (PendingWrite& w : M.pending) w.value = M.store.slots[w.abs];  // for the FIX-13 message
  }
  // A': the pending assignments that change their field (FIX-14: doubles by bit pattern).
  size_t changes = 0;
  for (PendingWrite& w : M.pending) {
    if (M.config.immediateDiscrete) {
      M.pending[changes++] = std::move(w);
      continue;
    }
    if (w.abs < M.pinned.size() && M.pinned[w.abs]) continue;
    if (Value::sameBits(M.store.slots[w.abs], w.value)) continue;
    M.pending[changes++] = std::move(w);
  }
  M.pending.resize(changes);
  if (!changed && changes == 0) {
    s.setResultType(ResultType::FixedPoint);
    return StepStatus::Ok;
  }
  if (++s.discreteStepsAtInstant > s.limits.maxDiscreteSteps) {
    std::string fields;
    size_t shown = 0;
    for (const PendingWrite& w : M.pending) {
      if (shown++ == 8) {
        fields += ", ...";
        break;
      }
      fields +=
          (fields.empty() ? "" : ", ") + M.store.idText(w.obj) + "." + M.fieldName(w.obj, w.slot);
    }
    if (M.created)
      fields += std::string(fields.empty() ? "" : "; ") + "objects are still being created";
    if (!M.terminated.empty())
      fields += std::string(fields.empty() ? "" : "; ") + "objects are still being terminated";
    RuntimeError e;
    e.message = "the discrete phase does not reach a fixed point at time " +
                formatDouble(s.time()) + " after " + std::to_string(s.limits.maxDiscreteSteps) +
                " discrete steps (" + limitSetting("max-discrete-steps") +
                "); still changing: " + fields;
    e.object = M.pending.empty() ? kNoObject : M.pending.front().obj;
    if (!M.pending.empty()) {
      e.range = M.pending.front().range;
      e.field = M.fieldName(M.pending.front().obj, M.pending.front().slot);
    }
    setError(s, e);
    return StepStatus::Error;
  }
  if (s.events) reportEvent(s);
  if (!M.config.immediateDiscrete)
    for (PendingWrite& w : M.pending) M.store.slots[w.abs] = std::move(w.value);
  for (auto& [obj, parent] : M.reparent)
    if (M.store.objects[obj].alive) M.store.setParent(obj, parent);
  for (uint32_t o : M.terminated) M.store.remove(o);
  M.pending.clear();
  s.setResultType(ResultType::Discrete);
  return StepStatus::Ok;
}

StepStatus continuousStep(const CompiledModel& m, State& s) {
  Machine& M = s.machine;
  StepStatus st = guarded(s, [&] {
    M.beginContinuous();
    M.traverse(Phase::Continuous);
    if (M.config.deferContinuous) M.applyDeferred();
    const Value& t = M.store.slot(Store::kSimulator, kSimTime);
    const Value& h = M.store.slot(Store::kSimulator, kSimTimeStep);
    if (!t.isNumber() || !h.isNumber()) {
      RuntimeError e;
      e.message = "simulator.time and simulator.timeStep must be numbers";
      e.object = Store::kSimulator;
      throw e;
    }
    double next = t.asDouble() + h.asDouble();  // one IEEE addition (8.7)
    M.store.slot(Store::kSimulator, kSimTime) = Value::real(next);
  });
  if (st != StepStatus::Ok) return st;
  s.setResultType(ResultType::Continuous);
  s.discreteStepsAtInstant = 0;
  return StepStatus::Ok;
}

void continuousState(const CompiledModel& m, const State& s, std::vector<ContinuousVar>& out) {
  out.clear();
  std::vector<uint32_t> objs;
  s.store().liveInIdOrder(objs);
  for (uint32_t o : objs) {
    const ClassInfo& c = m.classes[static_cast<size_t>(s.store().objects[o].cls)];
    if (c.isSimulator) continue;
    for (size_t k = 0; k < c.fields.size(); ++k) {
      if (!c.hasDerivative[k]) continue;
      Name up{c.fields[k].id, c.fields[k].primes + 1};
      int32_t d = -1;
      for (size_t j = 0; j < c.fields.size(); ++j)
        if (c.fields[j] == up) d = static_cast<int32_t>(j);
      const Value& v = s.store().slot(o, static_cast<int32_t>(k));
      if (v.isNumber()) {
        out.push_back({o, static_cast<int32_t>(k), d, -1});
      } else if (v.isVector()) {
        for (size_t e = 0; e < v.size(); ++e)
          if (v.elems()[e].isNumber())
            out.push_back({o, static_cast<int32_t>(k), d, static_cast<int32_t>(e)});
      }
    }
  }
}

static double scalarOf(const Value& v, int32_t element) {
  if (element < 0) return v.isNumber() ? v.asDouble() : std::nan("");
  if (!v.isVector() || static_cast<size_t>(element) >= v.size()) return std::nan("");
  const Value& e = v.elems()[static_cast<size_t>(element)];
  return e.isNumber() ? e.asDouble() : std::nan("");
}

void readContinuous(const State& s, const std::vector<ContinuousVar>& vars, double* y) {
  for (size_t i = 0; i < vars.size(); ++i)
    y[i] = scalarOf(s.store().slot(vars[i].object, vars[i].slot), vars[i].element);
}

void writeContinuous(State& s, const std::vector<ContinuousVar>& vars, const double* y) {
  for (size_t i = 0; i < vars.size(); ++i) {
    Value& v = s.store().slot(vars[i].object, vars[i].slot);
    if (vars[i].element < 0) {
      v = Value::real(y[i]);
    } else {
      // A vector field: rebuild it once from its consecutive elements.
      size_t j = i;
      ValueVec elems = v.elems();
      while (j < vars.size() && vars[j].object == vars[i].object && vars[j].slot == vars[i].slot) {
        if (static_cast<size_t>(vars[j].element) < elems.size())
          elems[static_cast<size_t>(vars[j].element)] = Value::real(y[j]);
        ++j;
      }
      v = Value::vector(std::move(elems));
      i = j - 1;
    }
  }
}

static StepStatus derivTraversal(State& s, const std::vector<ContinuousVar>& vars, double t,
                                 const double* y, std::vector<GuardSample>* guards) {
  Machine& M = s.machine;
  ExecConfig saved = M.config;
  M.config.skipIntegration = true;
  M.config.deferContinuous = false;
  M.guards = guards;
  s.setTime(t);
  writeContinuous(s, vars, y);
  StepStatus st = guarded(s, [&] {
    M.beginContinuous();
    M.traverse(Phase::Continuous);
  });
  M.config = saved;
  M.guards = nullptr;
  return st;
}

StepStatus evalDerivatives(const CompiledModel& m, State& s, const std::vector<ContinuousVar>& vars,
                           double t, const double* y, double* dydt) {
  StepStatus st = derivTraversal(s, vars, t, y, nullptr);
  if (st != StepStatus::Ok) return st;
  for (size_t i = 0; i < vars.size(); ++i) {
    const Value& d = s.store().slot(vars[i].object, vars[i].derivSlot);
    dydt[i] = scalarOf(d, vars[i].element);
    if (std::isnan(dydt[i]) && !(d.isNumber() || d.isVector())) {
      RuntimeError e;
      e.message = "the derivative " + s.machine.fieldName(vars[i].object, vars[i].derivSlot) +
                  " is not a number";
      e.object = vars[i].object;
      e.field = s.machine.fieldName(vars[i].object, vars[i].derivSlot);
      setError(s, e);
      return StepStatus::Error;
    }
  }
  return StepStatus::Ok;
}

StepStatus evalGuards(const CompiledModel& m, State& s, const std::vector<ContinuousVar>& vars,
                      double t, const double* y, std::vector<GuardSample>& out) {
  out.clear();
  return derivTraversal(s, vars, t, y, &out);
}

void finishContinuousStep(State& s, double t) {
  s.setTime(t);
  s.setResultType(ResultType::Continuous);
  s.discreteStepsAtInstant = 0;
}

}  // namespace acumen::sim
