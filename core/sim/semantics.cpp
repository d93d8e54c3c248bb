// The registry and the three 2013 semantics: Traditional (spec 8), Traditional (Exp.) as
// forward Euler, and Traditional 2012 (spec 9).
#include "core/sim/semantics.h"

#include <mutex>

#include "core/sim/engine.h"

#include "core/sim/semantics_bdf.h"
#include "core/sim/semantics_dopri45.h"
#include "core/sim/semantics_reference.h"
#include "core/sim/semantics_rk4.h"

namespace acumen::sim {

double State::time() const {
  const Value& v = store().slot(Store::kSimulator, kSimTime);
  return v.isNumber() ? v.asDouble() : 0.0;
}
double State::timeStep() const {
  const Value& v = store().slot(Store::kSimulator, kSimTimeStep);
  return v.isNumber() ? v.asDouble() : 0.0;
}
double State::endTime() const {
  const Value& v = store().slot(Store::kSimulator, kSimEndTime);
  return v.isNumber() ? v.asDouble() : 0.0;
}
void State::setTime(double t) {
  store().slot(Store::kSimulator, kSimTime) = Value::real(t);
}
void State::setResultType(ResultType r) {
  resultType = r;
  store().slot(Store::kSimulator, kSimResultType) = Value::resultType(r);
}

namespace {

StepStatus stepTraditional(const CompiledModel& m, State& s) {
  return s.resultType == ResultType::FixedPoint ? continuousStep(m, s) : discreteStep(m, s);
}

class Traditional : public Semantics {
 public:
  const SemanticsInfo& info() const override {
    static const SemanticsInfo i{
        "traditional",
        {"reference"},
        "Traditional (2013)",
        "Acumen 2013 reference semantics: discrete fixed points, in-place continuous "
        "writes, semi-implicit Euler"};
    return i;
  }
  StepStatus step(const CompiledModel& m, State& s) const override { return stepTraditional(m, s); }
  bool symbolicDifWithoutBta() const override { return true; }  // HEAD's Reference 2013
  bool stallingSteps() const override { return true; }
};

class ForwardEuler : public Semantics {
 public:
  const SemanticsInfo& info() const override {
    static const SemanticsInfo i{
        "forward-euler",
        {"experimental"},
        "Forward Euler (2013 Exp.)",
        "Traditional discrete phase; continuous writes collected from the start state and "
        "applied together (textbook forward Euler)"};
    return i;
  }
  ExecConfig execConfig() const override {
    ExecConfig c;
    c.deferContinuous = true;
    return c;
  }
  StepStatus step(const CompiledModel& m, State& s) const override { return stepTraditional(m, s); }
};

class Sequential2012 : public Semantics {
 public:
  const SemanticsInfo& info() const override {
    static const SemanticsInfo i{
        "sequential-2012",
        {"original"},
        "Sequential discrete (2012)",
        "Acumen 2012: discrete assignments at once without conflict checks, derivatives "
        "integrated only where their equation is active"};
    return i;
  }
  ExecConfig execConfig() const override {
    ExecConfig c;
    c.body2012 = true;
    c.immediateDiscrete = true;
    return c;
  }
  StepStatus step(const CompiledModel& m, State& s) const override { return stepTraditional(m, s); }
};

}  // namespace

void SemanticsRegistry::add(std::unique_ptr<Semantics> s) {
  for (const auto& x : list_)
    if (x->info().id == s->info().id) return;
  list_.push_back(std::move(s));
}

const Semantics* SemanticsRegistry::find(std::string_view idOrAlias) const {
  for (const auto& s : list_) {
    if (s->info().id == idOrAlias) return s.get();
    for (const auto& a : s->info().aliases)
      if (a == idOrAlias) return s.get();
  }
  return nullptr;
}

const Semantics& SemanticsRegistry::defaultSemantics() const {
  return *find("traditional");
}

SemanticsRegistry& registry() {
  static SemanticsRegistry* r = [] {
    auto* reg = new SemanticsRegistry;
    reg->add(std::make_unique<Traditional>());
    reg->add(std::make_unique<ForwardEuler>());
    reg->add(std::make_unique<Sequential2012>());
    registerReferenceSemantics(*reg);
    registerRk4Semantics(*reg);
    registerDopri45Semantics(*reg);
    registerBdfSemantics(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace acumen::sim
