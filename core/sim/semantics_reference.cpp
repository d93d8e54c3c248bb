// Reference 2014 and Reference 2015 (DIALECT-2015 3.2 to 3.6): collect-then-apply steps over
// the interpreter's collect mode (core/eval/vm_collect.cpp), the separate integration step
// (EulerForward, RungeKutta, EulerCromer), the conflict and dynamics checks, and the 2015
// equations as bindings with the static-status rule (QUIRK-21).
#include "core/sim/semantics_reference.h"

#include <unordered_map>

#include "core/sim/engine.h"
#include "core/sim/events.h"
#include "core/sim/hypotheses.h"

namespace acumen::sim {

namespace {

enum class Year { R2014, R2015 };

struct ReferenceData : SemanticsData {
  bool reachFixPoint = true;  // QUIRK-21: no assignment active since the last fixed point
  std::vector<Value> y0, k1, k2, k3, k4, vals;
  HypothesisLog hypotheses;
};

template <class F>
StepStatus guardedRef(State& s, F&& f) {
  try {
    f();
  } catch (Located& l) {
    setError(s, l.e);
    return StepStatus::Error;
  } catch (RuntimeError& e) {
    setError(s, e);
    return StepStatus::Error;
  } catch (Cancelled&) {
    return StepStatus::Cancelled;
  }
  return StepStatus::Ok;
}

[[noreturn]] void fail(std::string msg, SourceRange r, uint32_t obj, std::string field = {}) {
  RuntimeError e;
  e.message = std::move(msg);
  e.range = r;
  e.object = obj;
  e.field = std::move(field);
  throw e;
}

// Integration arithmetic on state values; a matrix-valued state integrates element-wise
// (the 2015 rules), which no 2013 file can reach (its matrices are errors before).
Value arith(BinOp op, const Value& a, const Value& b, const Collected& at) {
  try {
    return binaryOp(op, a, b, OpRules::Acumen2015);
  } catch (EvalError& e) {
    fail(e.what(), at.range, at.self);
  }
}

uint32_t absOf(const Machine& M, uint32_t obj, int32_t slot) {
  return M.store.objects[obj].base + static_cast<uint32_t>(slot);
}

// 3.6: two collected entries for one target are an error whatever their values; reported at
// the later statement, the earlier one named.
void checkDuplicates(Machine& M, std::initializer_list<const std::vector<Collected>*> lists,
                     bool discrete) {
  std::unordered_map<uint32_t, const Collected*> seen;
  for (const std::vector<Collected>* l : lists)
    for (const Collected& c : *l) {
      auto [it, fresh] = seen.emplace(absOf(M, c.obj, c.slot), &c);
      if (fresh) continue;
      const Collected* a = it->second;
      const Collected* b = &c;
      if (b->range.begin < a->range.begin) std::swap(a, b);
      std::string other;
      if (const auto& src = M.model().source) {
        LineCol lc = src->lineCol(a->range.begin);
        other = " (the other assignment is at " + std::to_string(lc.line) + ":" +
                std::to_string(lc.column) + ")";
      }
      fail(std::string("Repeated ") + (discrete ? "discrete" : "continuous") +
               " assignment to variable (" + M.fieldName(c.obj, c.slot) + ") is not allowed." +
               other,
           b->range, c.obj, M.fieldName(c.obj, c.slot));
    }
}

// 3.6: every field declared with a prime needs an active equation for its identifier.
void checkDynamics(const CompiledModel& m, State& s) {
  Machine& M = s.machine;
  std::vector<uint32_t> objs;
  M.store.liveInIdOrder(objs);
  for (uint32_t o : objs) {
    const ClassInfo& c = m.classes[static_cast<size_t>(M.store.objects[o].cls)];
    if (c.isSimulator) continue;
    for (size_t k = 0; k < c.fields.size(); ++k) {
      if (c.fields[k].primes == 0) continue;
      bool found = false;
      for (const Collected& e : M.cEquations) {
        if (e.obj != o) continue;
        if (c.fields[static_cast<size_t>(e.slot)].id == c.fields[k].id) {
          found = true;
          break;
        }
      }
      if (!found)
        fail("No equation was specified for (" + M.describeObject(o) + ")." + c.fields[k].id +
                 " at time " + formatDouble(s.time()) + ".",
             c.fieldRanges[k], o, c.fields[k].id);
    }
  }
}

const std::string& methodOf(const State& s) {
  static const std::string kNotString = "?";
  const Value& v = s.store().slot(Store::kSimulator, kSimMethod);
  return v.isString() ? v.str() : kNotString;
}

// F(T): every ODE's right side on the current store (all evaluated, then the caller writes).
void evalField(Machine& M, std::vector<Value>& out) {
  out.resize(M.cOdes.size());
  if (M.bindingsOn) M.bindNewStore();
  for (size_t i = 0; i < M.cOdes.size(); ++i) out[i] = M.evalCollected(M.cOdes[i]);
}

// 3.5: INTEGRATE(method, O, S, h), with the equations substituted at every stage in 2015
// (bindingsOn). Writes the ODE targets; time is not advanced here (QUIRK-23).
void integrate(State& s, ReferenceData& d, double h) {
  Machine& M = s.machine;
  const auto& odes = M.cOdes;
  if (odes.empty()) return;
  const std::string& method = methodOf(s);
  auto& y0 = d.y0;
  y0.resize(odes.size());
  for (size_t i = 0; i < odes.size(); ++i) y0[i] = M.store.slot(odes[i].obj, odes[i].slot);
  auto writeAll = [&](const std::vector<Value>& v) {
    for (size_t i = 0; i < odes.size(); ++i)
      M.checkedWrite(odes[i].obj, odes[i].slot, v[i], odes[i].range);
  };
  auto shifted = [&](const std::vector<Value>& k, double c, std::vector<Value>& out) {
    out.resize(odes.size());
    for (size_t i = 0; i < odes.size(); ++i)
      out[i] = arith(BinOp::Add, y0[i], arith(BinOp::Mul, k[i], Value::real(c), odes[i]), odes[i]);
  };
  if (method == "RungeKutta") {
    const double h2 = h / 2, h6 = h / 6;
    evalField(M, d.k1);
    shifted(d.k1, h2, d.vals);
    writeAll(d.vals);
    evalField(M, d.k2);
    shifted(d.k2, h2, d.vals);
    writeAll(d.vals);
    evalField(M, d.k3);
    shifted(d.k3, h, d.vals);
    writeAll(d.vals);
    evalField(M, d.k4);
    const Value two = Value::real(2.0);
    d.vals.resize(odes.size());
    for (size_t i = 0; i < odes.size(); ++i) {
      const Collected& at = odes[i];
      Value sum = arith(BinOp::Add, d.k1[i], arith(BinOp::Mul, d.k2[i], two, at), at);
      sum = arith(BinOp::Add, sum, arith(BinOp::Mul, d.k3[i], two, at), at);
      sum = arith(BinOp::Add, sum, d.k4[i], at);
      d.vals[i] = arith(BinOp::Add, y0[i], arith(BinOp::Mul, sum, Value::real(h6), at), at);
    }
    writeAll(d.vals);
  } else if (method == "EulerForward") {
    evalField(M, d.k1);
    shifted(d.k1, h, d.vals);
    writeAll(d.vals);
  } else if (method == "EulerCromer") {
    // Families (collecting object, identifier) in order of appearance, each by primes; from
    // the last ODE back to the first, a right side sees its own object's updated fields.
    std::vector<size_t> order(odes.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    auto family = [&](size_t i) {
      const Collected& c = odes[i];
      const ClassInfo& cl = M.model().classes[static_cast<size_t>(M.store.objects[c.obj].cls)];
      return std::make_pair(c.self, &cl.fields[static_cast<size_t>(c.slot)]);
    };
    std::vector<size_t> firstOf(odes.size());
    for (size_t i = 0; i < odes.size(); ++i) {
      firstOf[i] = i;
      for (size_t j = 0; j < i; ++j)
        if (family(j).first == family(i).first && family(j).second->id == family(i).second->id) {
          firstOf[i] = firstOf[j];
          break;
        }
    }
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      if (firstOf[a] != firstOf[b]) return firstOf[a] < firstOf[b];
      return family(a).second->primes < family(b).second->primes;
    });
    std::vector<std::pair<size_t, Value>> done;
    const bool bound = M.bindingsOn;
    for (size_t n = order.size(); n-- > 0;) {
      const Collected& c = odes[order[n]];
      M.bindClear();
      if (bound)
        for (size_t e = 0; e < M.cEquations.size(); ++e)
          M.bindEquation(M.cEquations[e].obj, M.cEquations[e].slot, static_cast<uint32_t>(e));
      for (const auto& [i, v] : done)
        if (odes[i].obj == c.self) M.bindValue(odes[i].obj, odes[i].slot, v);
      M.bindingsOn = true;
      Value r = M.evalCollected(c);
      M.bindingsOn = bound;
      const Value& cur = y0[order[n]];
      Value v;
      if (cur.isNumber()) {
        if (!r.isNumber())
          fail("cannot integrate: the derivative is not a number", c.range, c.self);
        v = Value::real(cur.asDouble() + r.asDouble() * h);
      } else if (cur.isVector() && r.isVector()) {
        ValueVec out;
        for (size_t e = 0; e < std::min(cur.size(), r.size()); ++e) {
          if (!cur.elems()[e].isNumber() || !r.elems()[e].isNumber())
            fail("cannot integrate: the vectors must hold numbers", c.range, c.self);
          out.push_back(Value::real(cur.elems()[e].asDouble() + r.elems()[e].asDouble() * h));
        }
        v = Value::vector(std::move(out));
      } else {
        fail("The left-hand side of an assignment must be of the form 'e.x'.", c.range, c.self);
      }
      done.push_back({order[n], std::move(v)});
    }
    M.bindClear();
    if (bound)
      for (size_t e = 0; e < M.cEquations.size(); ++e)
        M.bindEquation(M.cEquations[e].obj, M.cEquations[e].slot, static_cast<uint32_t>(e));
    for (auto& [i, v] : done)
      M.checkedWrite(odes[i].obj, odes[i].slot, std::move(v), odes[i].range);
  } else if (method == "Taylor") {
    fail(
        "the Taylor integration method is not yet supported by this implementation (use "
        "RungeKutta)",
        odes.front().range, odes.front().self);
  } else {
    fail("Invalid integration method \"" + method +
             "\". Please select one of: EulerForward, RungeKutta, Taylor, EulerCromer",
         odes.front().range, Store::kSimulator);
  }
}

double timeStepOf(State& s) {
  const Value& h = s.store().slot(Store::kSimulator, kSimTimeStep);
  const Value& t = s.store().slot(Store::kSimulator, kSimTime);
  if (!h.isNumber() || !t.isNumber())
    fail("simulator.time and simulator.timeStep must be numbers", {}, Store::kSimulator);
  return h.asDouble();
}

void advanceTime(State& s) {
  double h = timeStepOf(s);
  s.setTime(s.time() + h);  // one IEEE addition
}

// FIX-13 for the Reference semantics: a bound on the discrete steps at one instant.
void countDiscreteStep(State& s) {
  if (++s.discreteStepsAtInstant <= s.limits.maxDiscreteSteps) return;
  const Machine& M = s.machine;
  SourceRange r = M.cAssigns.empty() ? SourceRange{} : M.cAssigns.front().range;
  fail("the discrete phase does not reach a fixed point at time " + formatDouble(s.time()) +
           " after " + std::to_string(s.limits.maxDiscreteSteps) + " discrete steps",
       r, M.cAssigns.empty() ? kNoObject : M.cAssigns.front().self);
}

bool isSpecialField(const Machine& M, uint32_t obj, int32_t slot);

// The discrete step's assignments that change their field, before they are written (events.h):
// `values[i]` is the new value of `assigns[i]`; pinned (command-line) and, in 2015, `_3D`,
// `_3DView` and `_plot` writes are no events. Called only when a listener is installed.
void reportEvent(State& s, const std::vector<Collected>& assigns, const std::vector<Value>& values,
                 bool created, bool skipSpecial) {
  const Machine& M = s.machine;
  DiscreteEvent e;
  e.time = s.time();
  e.stepAtInstant = s.discreteStepsAtInstant;
  e.created = created;
  e.terminated = M.terminated.size();
  e.machine = &M;
  for (size_t i = 0; i < assigns.size() && i < values.size(); ++i) {
    const Collected& a = assigns[i];
    uint32_t abs = absOf(M, a.obj, a.slot);
    if (M.pinned[abs] || (skipSpecial && isSpecialField(M, a.obj, a.slot))) continue;
    if (Value::sameBits(M.store.slots[abs], values[i])) continue;
    e.assignments.push_back({a.obj, a.slot, &M.store.slots[abs], &values[i], a.range});
  }
  if (!e.assignments.empty() || e.created || e.terminated) s.events->onEvent(e);
}

void applyStructure(Machine& M) {
  for (auto& [obj, parent] : M.reparent)
    if (M.store.objects[obj].alive && M.store.objects[parent].alive) M.store.setParent(obj, parent);
  for (uint32_t o : M.terminated)
    if (M.store.objects[o].alive) M.store.remove(o);
}

bool isSpecialField(const Machine& M, uint32_t obj, int32_t slot) {
  const ClassInfo& c = M.model().classes[static_cast<size_t>(M.store.objects[obj].cls)];
  const std::string& id = c.fields[static_cast<size_t>(slot)].id;
  return id == "_3D" || id == "_3DView" || id == "_plot";
}

// A value as HEAD's Pretty prints it in a hypothesis report (4.5): vectors in parentheses,
// doubles by Double.toString.
std::string reportValue(const Value& v, const Store& st) {
  switch (v.kind()) {
    case ValueKind::Double:
      return formatDouble(v.asDouble());
    case ValueKind::Vector:
    case ValueKind::List: {
      std::string out = "(";
      for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + reportValue(v.elems()[i], st);
      return out + ")";
    }
    default:
      return formatValue(v, [&](uint32_t o) { return st.idText(o); });
  }
}

// 5.1: evaluate each collected hypothesis (no substitution) on the current store.
void testHypotheses(State& s, ReferenceData& d,
                    const std::vector<Machine::CollectedHypothesis>& hyps, ResultType rt, double lo,
                    double hi) {
  if (hyps.empty()) return;
  Machine& M = s.machine;
  std::vector<HypothesisLog::Result> fresh;
  for (const Machine::CollectedHypothesis& h : hyps) {
    if (!M.store.objects[h.obj].alive) continue;
    const ClassInfo& c = M.model().classes[static_cast<size_t>(h.cls)];
    const HypothesisInfo& hi0 = c.hypotheses[h.index];
    Collected at{h.obj, h.cls, h.obj, -1, hi0.node, -1, 0, 0, hi0.range};
    Value v = M.evalCollected(at);
    if (!v.isBool())  // FIX-23
      fail("hypothesis " + (hi0.named ? "'" + hi0.name + "' " : std::string()) +
               "is not a boolean: " + reportValue(v, M.store),
           M.model().nodes[static_cast<size_t>(hi0.node)].range, h.obj);
    HypothesisLog::Result r;
    r.id = M.store.idPath(h.obj);
    r.idText = M.store.idText(h.obj);
    r.className = c.name;
    r.name = hi0.name;
    r.named = hi0.named;
    r.order = h.index;
    if (!v.asBool()) {
      HypothesisOutcome o;
      o.kind = rt == ResultType::Initial ? HypothesisOutcome::InitialFailure
                                         : HypothesisOutcome::Failure;
      o.time = s.time();
      for (size_t k = 0; k < hi0.dots.size(); ++k) {
        Collected dot = at;
        dot.expr = hi0.dots[k];
        o.counterexample.push_back({hi0.dotText[k], reportValue(M.evalCollected(dot), M.store)});
      }
      (rt == ResultType::Initial ? r.initial : r.overall) = std::move(o);
    }
    fresh.push_back(std::move(r));
  }
  d.hypotheses.combine(std::move(fresh), lo, hi);
}

// 3.2
void step2014(const CompiledModel& m, State& s, ReferenceData& d) {
  Machine& M = s.machine;
  const bool continuous = s.resultType == ResultType::FixedPoint;
  M.beginCollect();
  M.traverse(continuous ? Phase::Continuous : Phase::Discrete);
  // On the store before the step, over [time, time + timeStep] (5.1).
  testHypotheses(s, d, M.cHyps, s.resultType, s.time(), s.time() + timeStepOf(s));
  if (!continuous) {
    checkDuplicates(M, {&M.cAssigns}, true);
    d.vals.resize(M.cAssigns.size());
    bool changed = M.created || !M.terminated.empty() || !M.reparent.empty();
    for (size_t i = 0; i < M.cAssigns.size(); ++i) {
      const Collected& a = M.cAssigns[i];
      d.vals[i] = M.evalCollected(a);
      // A write the command line pinned (--end-time, --time-step) is dropped, so it is no change.
      if (!M.pinned[absOf(M, a.obj, a.slot)] && !(d.vals[i] == M.store.slot(a.obj, a.slot)))
        changed = true;
    }
    if (!changed) {
      s.setResultType(ResultType::FixedPoint);
      return;
    }
    countDiscreteStep(s);
    if (s.events) reportEvent(s, M.cAssigns, d.vals, M.created, false);
    for (size_t i = 0; i < M.cAssigns.size(); ++i) {
      const Collected& a = M.cAssigns[i];
      if (M.pinned[absOf(M, a.obj, a.slot)]) continue;
      M.checkedWrite(a.obj, a.slot, std::move(d.vals[i]), a.range);
    }
    applyStructure(M);
    s.setResultType(ResultType::Discrete);
    return;
  }
  checkDuplicates(M, {&M.cEquations, &M.cOdes}, false);
  checkDynamics(m, s);
  std::vector<Value> ev(M.cEquations.size());
  for (size_t i = 0; i < M.cEquations.size(); ++i) ev[i] = M.evalCollected(M.cEquations[i]);
  integrate(s, d, timeStepOf(s));
  for (size_t i = 0; i < M.cEquations.size(); ++i)
    M.checkedWrite(M.cEquations[i].obj, M.cEquations[i].slot, std::move(ev[i]),
                   M.cEquations[i].range);
  advanceTime(s);
  s.setResultType(ResultType::Continuous);
  s.discreteStepsAtInstant = 0;
}

void bindEquations(Machine& M) {
  M.bindClear();
  for (size_t e = 0; e < M.cEquations.size(); ++e)
    M.bindEquation(M.cEquations[e].obj, M.cEquations[e].slot, static_cast<uint32_t>(e));
}

// 3.3
void step2015(const CompiledModel& m, State& s, ReferenceData& d) {
  Machine& M = s.machine;
  const bool continuous = s.resultType == ResultType::FixedPoint;
  M.beginCollect();
  M.traverse(continuous ? Phase::Continuous : Phase::Discrete);
  const bool born = !M.cCreates.empty();
  for (const CollectedCreate& c : M.cCreates) M.performCreate(c);
  if (!M.cAssigns.empty() || !M.cEquations.empty() || !M.cOdes.empty()) d.reachFixPoint = false;
  bindEquations(M);
  struct Off {
    Machine& m;
    ~Off() { m.bindingsOn = false; }
  } off{M};
  if (!continuous) {
    checkDuplicates(M, {&M.cAssigns}, true);
    checkDuplicates(M, {&M.cEquations}, false);
    M.bindingsOn = true;
    M.bindNewStore();
    std::vector<Value> dv(M.cAssigns.size());
    for (size_t i = 0; i < M.cAssigns.size(); ++i) dv[i] = M.evalCollected(M.cAssigns[i]);
    // Discrete assignments win over the equations of their fields for this step.
    std::vector<uint32_t> dvTargets;
    for (size_t i = 0; i < M.cAssigns.size(); ++i) {
      M.bindValue(M.cAssigns[i].obj, M.cAssigns[i].slot, dv[i]);
      dvTargets.push_back(absOf(M, M.cAssigns[i].obj, M.cAssigns[i].slot));
    }
    std::sort(dvTargets.begin(), dvTargets.end());
    M.bindNewStore();
    std::vector<int32_t> eqs;  // E': the equations not overridden
    std::vector<Value> ev;
    for (size_t i = 0; i < M.cEquations.size(); ++i) {
      const Collected& e = M.cEquations[i];
      if (std::binary_search(dvTargets.begin(), dvTargets.end(), absOf(M, e.obj, e.slot))) continue;
      eqs.push_back(static_cast<int32_t>(i));
      ev.push_back(M.evalCollected(e));
    }
    M.bindingsOn = false;
    bool changed = born || !M.terminated.empty() || !M.reparent.empty();
    for (size_t i = 0; i < M.cAssigns.size() && !changed; ++i) {
      const Collected& a = M.cAssigns[i];
      if (!isSpecialField(M, a.obj, a.slot) && !M.pinned[absOf(M, a.obj, a.slot)] &&
          !(dv[i] == M.store.slot(a.obj, a.slot)))
        changed = true;
    }
    for (size_t j = 0; j < eqs.size() && !changed; ++j) {
      const Collected& e = M.cEquations[static_cast<size_t>(eqs[j])];
      if (!isSpecialField(M, e.obj, e.slot) && !(ev[j] == M.store.slot(e.obj, e.slot)))
        changed = true;
    }
    for (size_t i = 0; i < M.cAssigns.size(); ++i) {  // _3D, _3DView, _plot: applied anyway
      const Collected& a = M.cAssigns[i];
      if (isSpecialField(M, a.obj, a.slot) && !M.pinned[absOf(M, a.obj, a.slot)])
        M.checkedWrite(a.obj, a.slot, dv[i], a.range);
    }
    if (!changed) {
      s.setResultType(ResultType::FixedPoint);
      return;
    }
    countDiscreteStep(s);
    if (s.events) reportEvent(s, M.cAssigns, dv, born, true);
    for (size_t j = 0; j < eqs.size(); ++j) {
      const Collected& e = M.cEquations[static_cast<size_t>(eqs[j])];
      M.checkedWrite(e.obj, e.slot, std::move(ev[j]), e.range);
    }
    for (size_t i = 0; i < M.cAssigns.size(); ++i) {
      const Collected& a = M.cAssigns[i];
      if (M.pinned[absOf(M, a.obj, a.slot)] || isSpecialField(M, a.obj, a.slot)) continue;
      M.checkedWrite(a.obj, a.slot, std::move(dv[i]), a.range);
    }
    // Terminations (each object's children go to its parent), then the moves.
    for (uint32_t o : M.terminated)
      if (M.store.objects[o].alive) M.store.remove(o);
    for (auto& [obj, parent] : M.reparent)
      if (M.store.objects[obj].alive && M.store.objects[parent].alive)
        M.store.setParent(obj, parent);
    s.setResultType(ResultType::Discrete);
    return;
  }
  checkDuplicates(M, {&M.cEquations, &M.cOdes}, false);
  checkDynamics(m, s);
  M.bindingsOn = true;
  integrate(s, d, timeStepOf(s));
  advanceTime(s);
  M.bindNewStore();
  std::vector<Value> ev(M.cEquations.size());
  for (size_t i = 0; i < M.cEquations.size(); ++i) ev[i] = M.evalCollected(M.cEquations[i]);
  M.bindingsOn = false;
  for (size_t i = 0; i < M.cEquations.size(); ++i)
    M.checkedWrite(M.cEquations[i].obj, M.cEquations[i].slot, std::move(ev[i]),
                   M.cEquations[i].range);
  s.setResultType(ResultType::Continuous);
  s.discreteStepsAtInstant = 0;
}

class Reference : public Semantics {
 public:
  explicit Reference(Year y) : year_(y) {}
  const SemanticsInfo& info() const override {
    static const SemanticsInfo i2014{
        "reference-2014",
        {"2014 Reference"},
        "Reference 2014",
        "Acumen 2014: collected assignments, separate integration step (RK4 by default), "
        "equations written after the step"};
    static const SemanticsInfo i2015{
        "reference-2015",
        {"2015 Reference", "2015 Optimized"},
        "Reference 2015",
        "Acumen 2015: equations hold in every store (bindings), RK4 with the equations at "
        "every stage, ends at a fixed point at endTime"};
    return year_ == Year::R2014 ? i2014 : i2015;
  }
  ExecConfig execConfig() const override {
    ExecConfig c;
    c.collect = true;
    c.collectEquationsAlways = year_ == Year::R2015;
    c.deferCreate = year_ == Year::R2015;
    return c;
  }
  StepStatus start(const CompiledModel& m, State& s) const override {
    s.data = std::make_unique<ReferenceData>();
    s.machine.useKernels = false;
    if (year_ == Year::R2015) {
      uint32_t simBase = s.store().objects[Store::kSimulator].base;
      if (!s.machine.pinned[simBase + kSimTimeStep])
        s.store().slot(Store::kSimulator, kSimTimeStep) = Value::real(0.015625);
      s.setResultType(ResultType::Initial);
      // 5.1: every object's hypotheses on the initial store; failures are initial ones.
      std::vector<Machine::CollectedHypothesis> hyps;
      std::vector<uint32_t> objs;
      s.store().liveInIdOrder(objs);
      for (uint32_t o : objs) {
        int32_t cls = s.store().objects[o].cls;
        const ClassInfo& c = m.classes[static_cast<size_t>(cls)];
        for (uint32_t i = 0; i < c.hypotheses.size(); ++i) hyps.push_back({o, cls, i});
      }
      auto& d = static_cast<ReferenceData&>(*s.data);
      return guardedRef(s, [&] { testHypotheses(s, d, hyps, ResultType::Initial, 0.0, s.time()); });
    }
    return StepStatus::Ok;
  }
  StepStatus step(const CompiledModel& m, State& s) const override {
    auto& d = static_cast<ReferenceData&>(*s.data);
    const double before = s.time();
    StepStatus st = guardedRef(s, [&] {
      if (year_ == Year::R2014)
        step2014(m, s, d);
      else
        step2015(m, s, d);
    });
    if (st != StepStatus::Ok || year_ != Year::R2015) return st;
    if (s.resultType != ResultType::FixedPoint) {  // 5.1: on the store after the step
      st = guardedRef(
          s, [&] { testHypotheses(s, d, s.machine.cHyps, s.resultType, before, s.time()); });
      if (st != StepStatus::Ok) return st;
    }
    if (s.resultType == ResultType::FixedPoint) {  // QUIRK-21, the static-status rule
      if (s.time() > 0 && d.reachFixPoint)
        s.setTime(s.endTime());
      else
        d.reachFixPoint = true;
    }
    return st;
  }
  bool endReached(const State& s, double time, double endTime) const override {
    if (year_ == Year::R2014) return time >= endTime;
    return s.resultType == ResultType::FixedPoint && time >= endTime;
  }
  bool legacySnapshots() const override { return year_ == Year::R2014; }
  bool typeField() const override { return year_ == Year::R2015; }
  bool referenceRules() const override { return true; }
  // HEAD's recorder runs BTA before Reference 2015 only (DIALECT-2015 2.1).
  bool specialized() const override { return year_ == Year::R2015; }
  bool runs2015Only() const override { return year_ == Year::R2015; }
  bool symbolicDifWithoutBta() const override { return year_ == Year::R2014; }
  bool stallingSteps() const override { return true; }

 private:
  Year year_;
};

}  // namespace

const HypothesisLog* hypothesisLog(const State& s) {
  auto* d = dynamic_cast<const ReferenceData*>(s.data.get());
  return d && !d->hypotheses.empty() ? &d->hypotheses : nullptr;
}

void registerReferenceSemantics(SemanticsRegistry& registry) {
  registry.add(std::make_unique<Reference>(Year::R2014));
  registry.add(std::make_unique<Reference>(Year::R2015));
}

}  // namespace acumen::sim
