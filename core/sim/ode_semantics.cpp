#include "core/sim/ode_semantics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/sim/engine.h"
#include "core/sim/ode_driver.h"

namespace acumen::sim {
namespace {

constexpr double kDefaultRelTol = 1e-6, kDefaultAbsTol = 1e-9;

// A model's continuous state as an OdeSystem. Every evaluation writes (t, y) into the store
// and runs the continuous traversal there, so after advancing, the store is set once more from
// the driver's stop state (which also computes the algebraic variables of the row).
class ModelSystem final : public OdeSystem {
 public:
  ModelSystem(const CompiledModel& m, State& s) : m_(m), s_(s) {
    atomRanges_.assign(m.guardAtomCount, SourceRange{});
    for (const Node& n : m.nodes)
      if (n.guardAtom >= 0 && static_cast<uint32_t>(n.guardAtom) < m.guardAtomCount)
        atomRanges_[static_cast<std::size_t>(n.guardAtom)] = n.range;
  }

  // Takes the continuous state from the store and the set of guard atoms evaluated there.
  StepStatus bind(double t) {
    continuousState(m_, s_, vars_);
    y0_.resize(vars_.size());
    readContinuous(s_, vars_, y0_.data());
    status_ = countSweeps(t);
    rowSweeps_ = -1;
    if (status_ != StepStatus::Ok) return status_;
    status_ = guards(t, y0_.data());
    keys_.clear();
    for (const GuardSample& g : samples_) {
      bool seen = false;
      for (const Key& k : keys_) seen = seen || (k.object == g.object && k.atom == g.atom);
      if (!seen) keys_.push_back({g.object, g.atom});
    }
    last_.assign(keys_.size(), 0.0);
    return status_;
  }

  std::size_t size() const override { return vars_.size(); }
  bool derivative(double t, const double* y, double* dydt) override {
    if (solve_) return solveLoop(t, y, dydt);
    for (int k = 0; k < sweeps_; ++k) {
      status_ = evalDerivatives(m_, s_, vars_, t, y, dydt);
      if (status_ != StepStatus::Ok) return false;
    }
    return true;
  }
  std::size_t eventCount() const override { return keys_.size(); }
  // An atom not evaluated at this state (its branch or the rest of a short-circuit condition
  // is not taken) keeps its last value: it cannot cross before its parent condition does.
  bool events(double t, const double* y, double* g) override {
    status_ = guards(t, y);
    if (status_ != StepStatus::Ok) return false;
    for (std::size_t j = 0; j < keys_.size(); ++j) {
      const Key& k = keys_[j];
      if (j < samples_.size() && samples_[j].object == k.object && samples_[j].atom == k.atom) {
        last_[j] = samples_[j].value;
      } else {
        for (const GuardSample& sm : samples_)
          if (sm.object == k.object && sm.atom == k.atom) last_[j] = sm.value;
      }
      g[j] = last_[j];
    }
    return true;
  }

  std::string variableName(std::size_t i) const override {
    if (i >= vars_.size()) return "?";
    const ContinuousVar& v = vars_[i];
    std::string name =
        s_.machine.describeObject(v.object) + ", field " + s_.machine.fieldName(v.object, v.slot);
    if (v.element >= 0) name += "[" + std::to_string(v.element) + "]";
    return name;
  }
  std::string eventName(std::size_t j) const override {
    if (j >= keys_.size()) return "?";
    const SourceRange r = atomRange(j);
    std::string text = "`" + std::string(m_.source ? m_.source->slice(r) : "") + "`";
    if (m_.source)
      text += " in the guard at " + m_.source->name() + ":" +
              std::to_string(m_.source->lineCol(r.begin).line);
    return text + " (object " + s_.machine.describeObject(keys_[j].object) + ")";
  }

  // The row's state (rule 4 of core/sim/README.md, "Non-2013 semantics": the algebraic
  // variables recomputed at that state). `derivative` repeats the traversal until the
  // derivatives settle, but an algebraic field that reads one written later in the traversal
  // (examples/bouncing_ball's energy bars read their mass's e_k) would still hold a value made
  // from the solver's last stage, which may lie a whole step ahead of the row: under dopri45 its
  // kinetic-energy bar showed 3.0 at t = 0.12, where 0.07 is right. So the row repeats the
  // traversal until no field changes. The extra sweeps that takes at the first row after a
  // restart (at most kMaxSweeps; one traversal finds out that none are needed) are used at every
  // row until the next restart, as the derivative sweeps are. (Not in the solved-loop case: its
  // Newton solution is the row's state.)
  bool rowState(double t, const double* y, double* dydt) {
    if (!derivative(t, y, dydt)) return false;
    if (solve_ || rowSweeps_ == 0) return true;
    if (rowSweeps_ > 0) {
      for (int k = 0; k < rowSweeps_; ++k) {
        status_ = evalDerivatives(m_, s_, vars_, t, y, dydt);
        if (status_ != StepStatus::Ok) return false;
      }
      return true;
    }
    const GrowArray<Value>& slots = s_.store().slots;
    for (rowSweeps_ = 0; rowSweeps_ < kMaxSweeps; ++rowSweeps_) {
      before_.assign(slots.begin(), slots.end());
      status_ = evalDerivatives(m_, s_, vars_, t, y, dydt);
      if (status_ != StepStatus::Ok) return false;
      bool same = slots.size() == before_.size();
      for (std::size_t i = 0; i < before_.size() && same; ++i)
        same = Value::sameBits(before_[i], slots[i]);
      if (same) break;
    }
    return true;
  }

  int sweeps() const { return sweeps_; }

  SourceRange atomRange(std::size_t j) const {
    const auto a = static_cast<std::size_t>(keys_[j].atom);
    return a < atomRanges_.size() ? atomRanges_[a] : SourceRange{};
  }
  uint32_t eventObject(std::size_t j) const { return keys_[j].object; }
  const ContinuousVar& var(std::size_t i) const { return vars_[i]; }
  const std::vector<ContinuousVar>& vars() const { return vars_; }
  const double* y0() const { return y0_.data(); }
  StepStatus status() const { return status_; }

 private:
  struct Key {
    uint32_t object;
    int32_t atom;
  };

  // An equation that reads a value written later in the traversal (a parent reading its
  // child's output) sees the previous evaluation's value after one sweep, which would make f
  // depend on the order of the stage evaluations. So an evaluation repeats the traversal until
  // the derivatives stop changing; the number of sweeps that takes at the restart state (at
  // most kMaxSweeps) is used for every evaluation until the next restart.
  //
  // When they do not settle within kMaxSweeps (equations that read each other's derivatives,
  // as the paper's double pendulum: t_1'' reads t_2'', which reads t_1''), the sweeps are not a
  // solution and f would depend on the previous evaluation. Then the highest derivatives (the
  // fields an equation writes that are not themselves state variables) are the unknowns u of
  // u = F(u), F being one traversal: solved by Newton's method from u = 0 with a
  // difference-quotient Jacobian (exact for the linear loops of mechanics after one step, up
  // to rounding), so f is a function of (t, y) again. (Decided here, the spec is silent: a
  // loop through algebraic fields alone is still left to the sweeps.)
  static constexpr int kMaxSweeps = 6;
  StepStatus countSweeps(double t) {
    const std::size_t n = vars_.size();
    d0_.resize(n);
    d1_.resize(n);
    sweeps_ = 1;
    solve_ = false;
    bool same = false;
    StepStatus st = evalDerivatives(m_, s_, vars_, t, y0_.data(), d0_.data());
    while (st == StepStatus::Ok && sweeps_ < kMaxSweeps) {
      st = evalDerivatives(m_, s_, vars_, t, y0_.data(), d1_.data());
      same = true;
      for (std::size_t i = 0; i < n && same; ++i)
        same = d0_[i] == d1_[i] || (std::isnan(d0_[i]) && std::isnan(d1_[i]));
      if (same) break;
      ++sweeps_;
      d0_.swap(d1_);
    }
    if (st != StepStatus::Ok || n == 0) return st;
    findUnknowns();
    if (unknowns_.empty()) return st;
    // Settled or not, do the derivatives depend on the values the unknowns held before the
    // traversal? (Settling at the restart state proves nothing: the paper's double pendulum
    // released at rest settles there in one sweep and never again.) Perturb them by 1 and look:
    // an unknown that comes back exactly perturbed is written by no equation, and is dropped.
    const std::size_t k = unknowns_.size();
    std::vector<double> before(k), pert(k), after(k);
    readContinuous(s_, unknowns_, before.data());
    // (restored as the values they were, kinds included: an integer `t' := 1` stays one)
    std::vector<Value> saved;
    for (const ContinuousVar& u : unknowns_) saved.push_back(s_.store().slot(u.object, u.slot));
    auto restore = [&](bool all) {
      for (std::size_t i = 0; i < k; ++i)
        if (all || after[i] == pert[i])
          s_.store().slot(unknowns_[i].object, unknowns_[i].slot) = saved[i];
    };
    for (std::size_t i = 0; i < k; ++i) pert[i] = before[i] + 1;
    writeContinuous(s_, unknowns_, pert.data());
    st = evalDerivatives(m_, s_, vars_, t, y0_.data(), d1_.data());
    if (st != StepStatus::Ok) return st;
    readContinuous(s_, unknowns_, after.data());
    std::vector<ContinuousVar> written, unwritten;
    for (std::size_t i = 0; i < k; ++i)
      (after[i] == pert[i] ? unwritten : written).push_back(unknowns_[i]);
    // (the derivative of a variable whose derivative field no equation writes changed by the
    // perturbation itself: not compared)
    bool depends = !same;
    for (std::size_t i = 0; i < n && !depends; ++i) {
      bool skip = false;
      for (const ContinuousVar& u : unwritten)
        skip = skip || (u.object == vars_[i].object && u.slot == vars_[i].derivSlot);
      depends = !skip && !(d0_[i] == d1_[i] || (std::isnan(d0_[i]) && std::isnan(d1_[i])));
    }
    if (depends && !written.empty()) {
      restore(false);
      unknowns_ = std::move(written);
      solve_ = true;
      sweeps_ = 1;
      return solveLoop(t, y0_.data(), d0_.data()) ? StepStatus::Ok : status_;
    }
    // The sweeps stand: the unknowns back as the sweeps left them at the restart state.
    restore(true);
    unknowns_.clear();
    return st;
  }

  // The highest derivatives: fields x^(k) of the continuous state's derivatives that are not
  // themselves state variables (each object's variables are contiguous in vars_).
  void findUnknowns() {
    unknowns_.clear();
    for (std::size_t a = 0; a < vars_.size();) {
      std::size_t b = a;
      while (b < vars_.size() && vars_[b].object == vars_[a].object) ++b;
      for (std::size_t i = a; i < b; ++i) {
        const ContinuousVar& v = vars_[i];
        bool state = false;
        for (std::size_t j = a; j < b && !state; ++j) state = vars_[j].slot == v.derivSlot;
        if (!state && v.derivSlot >= 0)
          unknowns_.push_back({v.object, v.derivSlot, v.slot, v.element});
      }
      a = b;
    }
  }

  // u = F(u) for the unknowns (above); leaves the store and dydt at the solution's traversal:
  // for a linear loop k + 2 traversals (F(0), k columns of J, F(u) to confirm).
  static constexpr int kMaxNewton = 8;
  bool solveLoop(double t, const double* y, double* dydt) {
    const std::size_t k = unknowns_.size(), n = vars_.size();
    u_.assign(k, 0.0);
    f_.resize(k);
    fj_.resize(k);
    jac_.resize(k * k);
    d1_.resize(n);
    auto F = [&](const std::vector<double>& u, std::vector<double>& out, double* d) {
      writeContinuous(s_, unknowns_, u.data());
      status_ = evalDerivatives(m_, s_, vars_, t, y, d);
      if (status_ != StepStatus::Ok) return false;
      readContinuous(s_, unknowns_, out.data());
      return true;
    };
    for (int iter = 0; iter <= kMaxNewton; ++iter) {
      if (!F(u_, f_, dydt)) return false;
      double scale = 1, worst = 0;
      for (std::size_t i = 0; i < k; ++i) {
        scale = std::max(scale, std::fabs(u_[i]));
        worst = std::max(worst, std::fabs(f_[i] - u_[i]));
      }
      if (!std::isfinite(worst)) return true;  // (NaN: the caller's NaN policy reports it)
      if (iter > 0 && worst <= 1e-12 * scale) return true;
      if (iter == kMaxNewton) break;
      // J = dF/du by differences over a step of the size of u (exact for a linear loop, up to
      // rounding), kept for the next iterations (a chord method) and renewed every third.
      if (iter % 3 == 0) {
        for (std::size_t j = 0; j < k; ++j) {
          std::vector<double> uj = u_;
          const double h = std::max(1.0, std::fabs(u_[j]));
          uj[j] += h;
          if (!F(uj, fj_, d1_.data())) return false;
          for (std::size_t i = 0; i < k; ++i)
            jac_[i * k + j] = (i == j ? 1.0 : 0.0) - (fj_[i] - f_[i]) / h;
        }
      }
      std::vector<double> du(k);
      for (std::size_t i = 0; i < k; ++i) du[i] = f_[i] - u_[i];
      if (!solveLinear(jac_, du, k)) break;
      for (std::size_t i = 0; i < k; ++i) u_[i] += du[i];
    }
    RuntimeError e;
    e.message =
        "the equations that read each other's derivatives have no solution here (Newton's "
        "method on them did not converge)";
    const ContinuousVar& v = unknowns_.front();
    e.object = v.object;
    e.field = s_.machine.fieldName(v.object, v.slot);
    e.range = s_.machine.derivativeEquation(v.object, v.derivSlot);
    setError(s_, e);
    status_ = StepStatus::Error;
    return false;
  }
  // Gaussian elimination with partial pivoting on the k x k row-major `a`; b becomes x.
  static bool solveLinear(std::vector<double> a, std::vector<double>& b, std::size_t k) {
    for (std::size_t c = 0; c < k; ++c) {
      std::size_t p = c;
      for (std::size_t r = c + 1; r < k; ++r)
        if (std::fabs(a[r * k + c]) > std::fabs(a[p * k + c])) p = r;
      if (!(std::fabs(a[p * k + c]) > 0)) return false;
      if (p != c) {
        for (std::size_t j = 0; j < k; ++j) std::swap(a[c * k + j], a[p * k + j]);
        std::swap(b[c], b[p]);
      }
      for (std::size_t r = c + 1; r < k; ++r) {
        const double f = a[r * k + c] / a[c * k + c];
        for (std::size_t j = c; j < k; ++j) a[r * k + j] -= f * a[c * k + j];
        b[r] -= f * b[c];
      }
    }
    for (std::size_t c = k; c-- > 0;) {
      double x = b[c];
      for (std::size_t j = c + 1; j < k; ++j) x -= a[c * k + j] * b[j];
      b[c] = x / a[c * k + c];
    }
    return true;
  }

  StepStatus guards(double t, const double* y) {
    if (solve_) {
      d1_.resize(vars_.size());
      std::vector<double> d(vars_.size());
      if (!solveLoop(t, y, d.data())) return status_;
      return evalGuards(m_, s_, vars_, t, y, samples_);
    }
    for (int k = 1; k < sweeps_; ++k) {
      const StepStatus st = evalDerivatives(m_, s_, vars_, t, y, d1_.data());
      if (st != StepStatus::Ok) return st;
    }
    return evalGuards(m_, s_, vars_, t, y, samples_);
  }
  int sweeps_ = 1;
  int rowSweeps_ = -1;  // extra sweeps of a row's state (rowState); -1: measure at the next row
  std::vector<Value> before_;  // the store's slots before a measuring sweep
  bool solve_ = false;         // the algebraic loop is solved (countSweeps)
  std::vector<ContinuousVar>
      unknowns_;  // its unknowns x^(k): {object, slot, slot of x^(k-1), element}
  std::vector<double> u_, f_, fj_, jac_;  // Newton's iterate, F(u), F(u + h e_j), I - J
  std::vector<double> d0_, d1_;
  const CompiledModel& m_;
  State& s_;
  std::vector<ContinuousVar> vars_;
  std::vector<double> y0_;
  std::vector<GuardSample> samples_;
  std::vector<Key> keys_;
  std::vector<double> last_;
  std::vector<SourceRange> atomRanges_;
  StepStatus status_ = StepStatus::Ok;
};

struct OdeRun final : SemanticsData {
  OdeRun(const CompiledModel& m, State& s) : system(m, s) {}
  ModelSystem system;
  std::unique_ptr<OdeIntegrator> integrator;
  std::unique_ptr<OdeDriver> driver;
  std::vector<double> dydt;
  bool dirty = true;  // the discrete phase changed the store: restart the integrator
  double timeStep = 0;
};

double simulatorParameter(const CompiledModel& m, const State& s, const char* name,
                          double fallback) {
  if (m.simulatorClass < 0) return fallback;
  const ClassInfo& c = m.classes[static_cast<std::size_t>(m.simulatorClass)];
  for (std::size_t k = 0; k < c.fields.size(); ++k) {
    if (c.fields[k].id != name || c.fields[k].primes != 0) continue;
    const Value& v = s.store().slot(Store::kSimulator, static_cast<int32_t>(k));
    return v.isNumber() ? v.asDouble() : std::nan("");
  }
  return fallback;
}

class OdeSemantics final : public Semantics {
 public:
  explicit OdeSemantics(OdeSemanticsSpec spec) : spec_(std::move(spec)) {}
  const SemanticsInfo& info() const override { return spec_.info; }

  StepStatus start(const CompiledModel& m, State& s) const override {
    s.data = std::make_unique<OdeRun>(m, s);
    return StepStatus::Ok;
  }

  StepStatus step(const CompiledModel& m, State& s) const override {
    auto* run = dynamic_cast<OdeRun*>(s.data.get());
    if (!run) {
      if (start(m, s) != StepStatus::Ok) return StepStatus::Error;
      run = static_cast<OdeRun*>(s.data.get());
    }
    if (s.resultType != ResultType::FixedPoint) {
      const StepStatus st = discreteStep(m, s);
      if (s.resultType == ResultType::Discrete) run->dirty = true;
      return st;
    }
    return continuous(m, s, *run);
  }

 private:
  StepStatus continuous(const CompiledModel& m, State& s, OdeRun& run) const {
    const double t = s.time(), tEnd = s.endTime(), h = s.timeStep();
    if (!(std::isfinite(h) && h > 0))
      return fail(s, "simulator.timeStep must be a positive finite number, not " + formatDouble(h));
    if (!(t < tEnd)) return endRun(s);
    if (h != run.timeStep && !spec_.locateEvents) run.dirty = true;  // rk4's step changed
    run.timeStep = h;
    if (run.dirty || !run.driver) {
      const StepStatus st = restart(m, s, run, t, h);
      if (st != StepStatus::Ok) return st;
    }
    const Advance a = spec_.locateEvents ? run.driver->advance(tEnd, h, true, false)
                                         : run.driver->advance(tEnd, 0, false, true);
    if (a == Advance::Error) return driverError(s, run);
    // A fixed-step method (rk4) takes any step it computes: NaN or an infinity in the state is
    // an error at the equation that produced it (the NaN policy of core/eval/README.md).
    for (std::size_t i = 0; i < run.system.size(); ++i)
      if (!std::isfinite(run.driver->y()[i])) return nonFinite(s, run, i);
    // The row's state: the stop point with its algebraic variables, time set exactly.
    if (!run.system.rowState(run.driver->t(), run.driver->y(), run.dydt.data()))
      return run.system.status();
    finishContinuousStep(s, run.driver->t());
    if (a == Advance::Event) run.dirty = true;
    if (a == Advance::Reached) s.runEnded = true;  // no discrete phase at endTime
    return StepStatus::Ok;
  }

  StepStatus restart(const CompiledModel& m, State& s, OdeRun& run, double t, double h) const {
    OdeOptions o;
    o.fixedStep = h;
    o.relTol = simulatorParameter(m, s, "relTol", kDefaultRelTol);
    o.absTol = simulatorParameter(m, s, "absTol", kDefaultAbsTol);
    if (spec_.integrator != "rk4") {
      const std::string bad = checkTolerances(o.relTol, o.absTol);
      if (!bad.empty()) return fail(s, bad);
    }
    if (!run.integrator || run.integrator->options().fixedStep != h ||
        run.integrator->options().relTol != o.relTol ||
        run.integrator->options().absTol != o.absTol) {
      run.integrator = makeOdeIntegrator(spec_.integrator, o);
      run.driver = std::make_unique<OdeDriver>(*run.integrator);
    }
    StepStatus st = run.system.bind(t);
    if (st != StepStatus::Ok) return st;
    run.dydt.resize(run.system.size());
    if (!run.driver->start(run.system, t, run.system.y0())) return driverError(s, run);
    run.dirty = false;
    return StepStatus::Ok;
  }

  StepStatus endRun(State& s) const {
    // Reached with time == endTime at a continuous step (endTime = 0, or set by the model).
    finishContinuousStep(s, s.time());
    s.setResultType(ResultType::FixedPoint);
    s.runEnded = true;
    return StepStatus::Ok;
  }

  StepStatus nonFinite(State& s, OdeRun& run, std::size_t i) const {
    const ContinuousVar& v = run.system.var(i);
    const std::string name = s.machine.fieldName(v.object, v.slot) +
                             (v.element >= 0 ? "(" + std::to_string(v.element) + ")" : "");
    const SourceRange eq = s.machine.derivativeEquation(v.object, v.slot);
    RuntimeError e;
    e.message =
        spec_.info.id + ": NaN or infinity reached the state variable " + name + " of " +
        s.machine.describeObject(v.object) +
        (eq.empty() ? std::string() : ": this equation made its derivative NaN or infinite");
    e.range = eq;
    e.object = v.object;
    e.field = s.machine.fieldName(v.object, v.slot);
    s.setTime(run.driver->t());
    setError(s, e);
    return StepStatus::Error;
  }

  StepStatus driverError(State& s, OdeRun& run) const {
    if (run.driver->errorKind() == DriverError::System || !run.driver->error().size()) {
      if (run.system.status() != StepStatus::Ok) return run.system.status();
    }
    RuntimeError e;
    e.message = spec_.info.id + ": " + run.driver->error();
    OdeIntegrator& in = *run.integrator;
    double t = run.driver->t();
    if (run.driver->errorKind() == DriverError::Zeno) {
      const std::size_t j = run.driver->eventIndex();
      e.range = run.system.atomRange(j);
      e.object = run.system.eventObject(j);
    } else if (in.errorVariable() != OdeIntegrator::kNoVariable &&
               in.errorVariable() < run.system.size()) {
      const ContinuousVar& v = run.system.var(in.errorVariable());
      e.object = v.object;
      e.field = s.machine.fieldName(v.object, v.slot);
      e.range = s.machine.derivativeEquation(v.object, v.slot);  // not 1:1
      t = in.t();
    } else {
      t = in.t();
    }
    s.setTime(t);
    setError(s, e);
    return StepStatus::Error;
  }

  static StepStatus fail(State& s, std::string message) {
    RuntimeError e;
    e.message = std::move(message);
    e.object = Store::kSimulator;
    setError(s, e);
    return StepStatus::Error;
  }

  OdeSemanticsSpec spec_;
};

}  // namespace

std::unique_ptr<Semantics> makeOdeSemantics(OdeSemanticsSpec spec) {
  return std::make_unique<OdeSemantics>(std::move(spec));
}

}  // namespace acumen::sim
