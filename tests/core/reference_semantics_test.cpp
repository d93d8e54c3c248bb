// Reference 2014 and Reference 2015 (DIALECT-2015 section 3, 4.1): each expected value is
// computed here from the step rules (the RK4 formula of 3.5 with the inline expansion of 2.4,
// the end rules, the equations' lag or substitution), operation for operation, so the engine
// must agree to the last bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/sim/hypotheses.h"
#include "core/sim/semantics_reference.h"
#include "core/sim/snapshots.h"
#include "tests/core/sim_helpers.h"

namespace acumen {
namespace {

using testing::compileOnly;
using testing::run;
using testing::start;

bool sameDouble(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// x'' = g by RK4 (3.5) on the ODEs x' =[i] g, x =[i] x' (2.4): one step from (x, v).
void rk4Fall(double g, double h, double& x, double& v) {
  const double h2 = h / 2, h6 = h / 6;
  const double k1v = g, k1x = v;
  const double v2 = v + k1v * h2;
  const double k2v = g, k2x = v2;
  const double v3 = v + k2v * h2;
  const double k3v = g, k3x = v3;
  const double v4 = v + k3v * h;
  const double k4v = g, k4x = v4;
  const double nv = v + (((k1v + k2v * 2.0) + k3v * 2.0) + k4v) * h6;
  const double nx = x + (((k1x + k2x * 2.0) + k3x * 2.0) + k4x) * h6;
  x = nx;
  v = nv;
}

constexpr const char* kFall =
    "class Main(simulator)\n"
    "  private x := 10.0; x' := 0.0; x'' := 0.0 end\n"
    "  x'' = -9.81\n"
    "end\n";

TEST(Reference, RegistryOffersBoth) {
  ASSERT_NE(sim::registry().find("reference-2014"), nullptr);
  ASSERT_NE(sim::registry().find("reference-2015"), nullptr);
  EXPECT_TRUE(sim::registry().find("reference-2014")->legacySnapshots());
  EXPECT_FALSE(sim::registry().find("reference-2015")->legacySnapshots());
  EXPECT_TRUE(sim::registry().find("reference-2015")->typeField());
}

// 3.2: RK4 with h = 0.01; the run stops before the first step with time >= endTime.
TEST(Reference, Fall2014IsRk4AndStopsAtEndTime) {
  sim::SimulationOptions o;
  o.endTime = 1.0;
  auto r = run(kFall, "reference-2014", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double x = 10.0, v = 0.0, t = 0.0;
  int steps = 0;
  while (!(t >= 1.0)) {
    rk4Fall(-9.81, 0.01, x, v);
    t = t + 0.01;
    ++steps;
  }
  EXPECT_EQ(steps, 100);
  EXPECT_TRUE(sameDouble(r->time(), t)) << r->time() << " vs " << t;
  EXPECT_TRUE(sameDouble(r->num("#0", "x"), x)) << r->num("#0", "x") << " vs " << x;
  EXPECT_TRUE(sameDouble(r->num("#0", "x'"), v));
  EXPECT_EQ(r->num("#0", "x''"), -9.81);
}

// 3.2: an equation's value is computed on the store at the start of the step.
TEST(Reference, Equations2014LagOneStep) {
  auto r =
      run("class Main(simulator)\n"
          "  private x1 := 0.0; x1' := 0.0; x2 := 0.0 end\n"
          "  x1' = 1; x2 = x1\n"
          "end\n",
          "reference-2014");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double x1 = 0.0, prev = 0.0, t = 0.0;
  while (!(t >= 10.0)) {
    prev = x1;
    x1 = x1 + (((1.0 + 1.0 * 2.0) + 1.0 * 2.0) + 1.0) * (0.01 / 6);  // RK4 of x1' = 1
    t = t + 0.01;
  }
  EXPECT_TRUE(sameDouble(r->num("#0", "x1"), x1));
  EXPECT_TRUE(sameDouble(r->num("#0", "x2"), prev));
  EXPECT_TRUE(sameDouble(r->time(), t));
}

// 3.3: the 2015 defaults (h = 2^-6, @Initial) and end rule: exactly 640 steps to 10.0; the
// equation holds in every store, also the first fixed point (4.1: step 0).
TEST(Reference, Fall2015EndsAtEndTimeExactly) {
  auto r = start(kFall, "reference-2015");
  sim::SnapshotRecorder rec(*r->model, false, true);
  r->sim->setStepObserver([&](const sim::State& s) { rec.onStep(s); });
  r->status = r->sim->run();
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double x = 10.0, v = 0.0;
  for (int i = 0; i < 640; ++i) rk4Fall(-9.81, 0.015625, x, v);
  EXPECT_EQ(r->time(), 10.0);
  EXPECT_TRUE(sameDouble(r->num("#0", "x"), x));
  EXPECT_TRUE(sameDouble(r->num("#0", "x'"), v));
  // Initial step: x'' changes from 0 to -9.81 (@Discrete); then the first fixed point.
  ASSERT_EQ(rec.snapshots().size(), 1u);
  EXPECT_EQ(rec.snapshots()[0].first, 0);
  auto first = nlohmann::json::parse(rec.snapshots()[0].second);
  EXPECT_EQ(first["time"].get<double>(), 0.0);
  EXPECT_EQ(first["objects"][0]["fields"]["x''"].get<double>(), -9.81) << first.dump();
  EXPECT_EQ(first["objects"][0]["fields"]["type"]["class"], "Main") << first.dump();
  EXPECT_EQ(rec.step(), 640);  // 640 continuous steps + 1 transition - 1
}

// A bouncing ball under reference-2015: the bounce happens in the discrete step after the
// first continuous step that leaves the ball below the floor with a falling speed, and the
// reset's new speed is also what the equation-free store shows at that fixed point.
TEST(Reference, BouncingBall2015EventTiming) {
  auto r = start(
      "class Main(simulator)\n"
      "  private x := 1.0; x' := 0.0; x'' := 0.0 end\n"
      "  x'' = -9.81;\n"
      "  if x < 0 && x' < 0  x' := -0.5 * x'  end\n"
      "end\n",
      "reference-2015", [] {
        sim::SimulationOptions o;
        o.endTime = 2.0;
        return o;
      }());
  sim::SnapshotRecorder rec(*r->model, false, false);
  r->sim->setStepObserver([&](const sim::State& s) { rec.onStep(s); });
  r->status = r->sim->run();
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double x = 1.0, v = 0.0, t = 0.0, bounceT = -1, bounceV = 0;
  int64_t counter = 0, bounceStep = -1;  // step 0: the fixed point at t = 0
  int bounces = 0;
  while (!(t >= 2.0)) {
    rk4Fall(-9.81, 0.015625, x, v);
    t = t + 0.015625;
    ++counter;
    if (x < 0 && v < 0) {
      v = -0.5 * v;
      ++counter;  // the @Discrete -> @FixedPoint transition
      if (bounces++ == 0) {
        bounceT = t;
        bounceV = v;
        bounceStep = counter;
      }
    }
  }
  ASSERT_GE(rec.snapshots().size(), 2u);
  EXPECT_EQ(rec.snapshots()[1].first, bounceStep);
  auto snap = nlohmann::json::parse(rec.snapshots()[1].second);
  EXPECT_TRUE(sameDouble(snap["time"].get<double>(), bounceT)) << snap.dump();
  const auto& fields = snap["objects"][0]["fields"];
  EXPECT_TRUE(sameDouble(fields["x'"].get<double>(), bounceV)) << snap.dump();
  EXPECT_EQ(fields["x''"].get<double>(), -9.81);
  EXPECT_TRUE(sameDouble(r->num("#0", "x"), x));
  EXPECT_TRUE(sameDouble(r->num("#0", "x'"), v));
  EXPECT_EQ(rec.step(), counter);
}

// 3.4: an equation reading a bound field sees that field's equation on the same store, so
// algebraic values are never one step old under 2015 (they are under 2014).
TEST(Reference, Bindings2015SubstituteEquations) {
  const char* model =
      "class Main(simulator)\n"
      "  private a := 0.0; b := 0.0; c := 0.0; c' := 0.0 end\n"
      "  a = b + 1; b = 2 * c; c' = 1\n"
      "end\n";
  auto r = run(model, "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->num("#0", "b"), 2 * r->num("#0", "c"));
  EXPECT_EQ(r->num("#0", "a"), 2 * r->num("#0", "c") + 1);
  auto q = run(model, "reference-2014");
  ASSERT_EQ(q->status, sim::RunStatus::Finished) << q->errorText();
  EXPECT_NE(q->num("#0", "b"), 2 * q->num("#0", "c"));  // b lags c by one step
}

// DIALECT-2015 6.2 (BTA before Reference 2015): `n = 5` is static, so `0:(n-1)` and
// `i/(n-1)` are evaluated at load time with n = 5 although the store still holds the initial
// n = 2 when the objects are created; `create Seg(n)` (a name alone) reads the store. Reference
// 2014 (no BTA) creates from n = 2.
TEST(Reference, StaticEquationsAreSpecializedBeforeReference2015) {
  const char* model =
      "model Seg(a) =\n"
      "initially b = 0\n"
      "always b = a\n"
      "model Main(simulator) =\n"
      "initially n = 2, mode = \"init\"\n"
      "always\n"
      "  n = 5,\n"
      "  match mode with [\n"
      "    \"init\" ->\n"
      "      foreach i in 0:(n-1) do create Seg(i/(n-1)),\n"
      "      create Seg(n),\n"
      "      mode += \"rest\"\n"
      "  | \"rest\" -> ],\n"
      "  simulator.endTime += 0.1\n";
  auto r = run(model, "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  ASSERT_NE(r->model->specialized, nullptr);
  EXPECT_EQ(&r->sim->model(), r->model->specialized.get());
  for (int k = 0; k < 5; ++k) EXPECT_EQ(r->num("#0." + std::to_string(k + 1), "a"), k / 4.0) << k;
  EXPECT_EQ(r->field("#0.6", "a").asInt(), 2);  // the store's n at the creating step
  EXPECT_EQ(r->object("#0.7"), kNoObject);
  auto q = run(model, "reference-2014");
  ASSERT_EQ(q->status, sim::RunStatus::Finished) << q->errorText();
  EXPECT_EQ(&q->sim->model(), &*q->model);
  EXPECT_EQ(q->num("#0.1", "a"), 0.0);
  EXPECT_EQ(q->num("#0.2", "a"), 1.0);
  EXPECT_EQ(q->field("#0.3", "a").asInt(), 2);
  EXPECT_EQ(q->object("#0.4"), kNoObject);
  // No static field, nothing to specialize: Reference 2015 runs the model as compiled.
  auto plain = compileOnly(
      "model Main(simulator) =\ninitially x = 0\nalways x = 2 * pi, simulator.endTime += 0.1\n");
  ASSERT_TRUE(plain->model) << plain->diagText();
  EXPECT_EQ(plain->model->specialized, nullptr);
}

TEST(Reference, AlgebraicLoop2015IsAnError) {
  auto r =
      run("class Main(simulator)\n"
          "  private a := 0.0; b := 0.0 end\n"
          "  a = b; b = a\n"
          "end\n",
          "reference-2015");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("Algebraic loop detected while retrieving (#0 : Main)."),
            std::string::npos)
      << r->errorText();
}

// 3.6: a declared derivative needs an active equation; 2013 integrated it anyway.
TEST(Reference, DynamicsMustBeDefined) {
  const char* model =
      "class Main(simulator)\n"
      "  private t := 0.0; t' := 1.0 end\n"
      "  if t > 5  t := 0  end\n"
      "end\n";
  for (const char* sem : {"reference-2014", "reference-2015"}) {
    auto r = run(model, sem);
    EXPECT_EQ(r->status, sim::RunStatus::Error) << sem;
    EXPECT_NE(r->errorText().find("No equation was specified for (#0 : Main).t at time 0"),
              std::string::npos)
        << sem << ": " << r->errorText();
  }
  EXPECT_EQ(run(model)->status, sim::RunStatus::Finished);
}

// 3.6: two discrete assignments to one field conflict even with equal values.
TEST(Reference, EqualDiscreteAssignmentsConflict) {
  const char* model =
      "class Main(simulator)\n"
      "  private n := 0 end\n"
      "  if n == 0  n := 1; n := 1  end\n"
      "end\n";
  auto r = run(model, "reference-2014");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("Repeated discrete assignment to variable (n) is not allowed."),
            std::string::npos)
      << r->errorText();
  EXPECT_EQ(r->sim->error()->range.begin, std::string(model).find("n := 1; n") + 8);
  EXPECT_EQ(run(model)->status, sim::RunStatus::Finished);  // traditional: one value, no conflict
}

// 2.7 item 4: a write that changes the number of plots a field needs is an error.
TEST(Reference, TypeChangeIsAnError) {
  auto r =
      run("class Main(simulator)\n"
          "  private c := [] end\n"
          "  c := [1, 2, 3]\n"
          "end\n",
          "reference-2014");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("Can not change value of (#0:Main).c from [] of type VVector to"),
            std::string::npos)
      << r->errorText();
}

// 3.3, QUIRK-21: no active assignment since the last fixed point: time jumps to endTime.
TEST(Reference, StaticModel2015JumpsToEndTime) {
  auto r = start(
      "class Main(simulator)\n"
      "  private x := 0 end\n"
      "  if x > 1  x := 0  end\n"
      "end\n",
      "reference-2015");
  sim::SnapshotRecorder rec(*r->model, false, false);
  r->sim->setStepObserver([&](const sim::State& s) { rec.onStep(s); });
  r->status = r->sim->run();
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(r->time(), 10.0);
  EXPECT_TRUE(rec.snapshots().empty());  // no change at t = 0: @Initial -> @FixedPoint
  EXPECT_EQ(rec.step(), 0);              // one continuous step, then the jump
}

// 3.5: simulator.method selects the integrator; EulerForward is y + f(y) h.
TEST(Reference, EulerForwardMethod) {
  auto r =
      run("class Main(simulator)\n"
          "  private x := 1.0; x' := 0.0 end\n"
          "  x' = -x;\n"
          "  simulator.method := \"EulerForward\"\n"
          "end\n",
          "reference-2014", [] {
            sim::SimulationOptions o;
            o.endTime = 0.5;
            return o;
          }());
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double x = 1.0, t = 0.0;
  while (!(t >= 0.5)) {
    x = x + (-x) * 0.01;
    t = t + 0.01;
  }
  EXPECT_TRUE(sameDouble(r->num("#0", "x"), x)) << r->num("#0", "x") << " vs " << x;
  auto bad =
      run("class Main(simulator)\n"
          "  private x := 1.0; x' := 0.0 end\n"
          "  x' = -x;\n"
          "  simulator.method := \"Magic\"\n"
          "end\n",
          "reference-2015");
  EXPECT_NE(bad->errorText().find("Invalid integration method \"Magic\""), std::string::npos)
      << bad->errorText();
}

}  // namespace
}  // namespace acumen

namespace acumen {
namespace {

// 5.1 on a hand-made hypothesis `x > 0` (the node of the model's guard; the 2015 parser's
// hypothesis statements compile to the same ClassInfo::hypotheses).
TEST(Reference, HypothesisReport2015) {
  auto r = testing::compileOnly(
      "class Main(simulator)\n"
      "  private x := 1.0; x' := 0.0; x'' := 0.0; n := 0 end\n"
      "  x'' = -9.81;\n"
      "  if x > 0  n := 0  end\n"
      "end\n");
  ASSERT_TRUE(r->model);
  ClassInfo& main = r->model->classes[static_cast<size_t>(r->model->mainClass)];
  const CStmt* guard = nullptr;
  forEachStmt(main.body, [&](const CStmt& s) {
    if (s.op == StmtOp::If) guard = &s;
  });
  ASSERT_NE(guard, nullptr);
  HypothesisInfo h;
  h.node = guard->expr;
  h.range = guard->range;
  h.dots = {r->model->nodes[static_cast<size_t>(guard->expr)].a};
  h.dotText = {"x"};
  main.hypotheses.push_back(h);
  sim::SimulationOptions o;
  o.endTime = 1.0;
  r->sim = std::make_unique<sim::Simulation>(*r->model, *sim::registry().find("reference-2015"), o);
  ASSERT_EQ(r->sim->run(), sim::RunStatus::Finished) << r->errorText();
  const sim::HypothesisLog* log = sim::hypothesisLog(r->sim->state());
  ASSERT_NE(log, nullptr);
  double x = 1.0, v = 0.0, t = 0.0;
  while (x > 0) {
    rk4Fall(-9.81, 0.015625, x, v);
    t = t + 0.015625;
  }
  std::string expected =
      "SOME HYPOTHESES FALSIFIED OVER [0.0..1.0]\n0 TRUE, 1 FALSE, 0 INCONCLUSIVE\n"
      "- (#0:Main)    Falsified at " +
      formatDouble(t) + ", where x = " + formatDouble(x) + "\n\n";
  EXPECT_EQ(log->reportText(), expected);
  auto j = nlohmann::json::parse(log->reportJson());
  EXPECT_EQ(j["results"][0]["verdict"], "FALSE");
  EXPECT_TRUE(j["results"][0]["name"].is_null());
}

// --- implicit and lagrange (L 14.3) under Reference 2014 and 2015 ---------------------------
// A SolveLinear is one equation per unknown (3.1), each with the inline ODEs of 2.4.

// 2 x'' + 2 x = 0 with x(0) = 1: the solution of the 1x1 system is x'' = -(2x)/2 = -x exactly,
// so the run is RK4 (3.5) on x' =[i] -x, x =[i] x', operation for operation: x = cos(t) up to
// RK4's error. 2014 writes x'' from the store before the step (3.2), 2015 on the new state.
TEST(Reference, ImplicitOscillatorIsRk4OnCosine) {
  const char* model =
      "model Main(simulator) =\n"
      "initially x = 1, x' = 0, x'' = 0\n"
      "always\n"
      "  simulator.timeStep+ = 0.01, simulator.endTime+ = 3,\n"
      "  implicit x''\n"
      "    2*x'' + 2*x = 0\n"
      "  end\n";
  for (const char* sem : {"reference-2014", "reference-2015"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << r->errorText() << r->diagText();
    const bool y2015 = std::strcmp(sem, "reference-2015") == 0;
    const double h = 0.01, h2 = h / 2, h6 = h / 6;
    double x = 1, v = 0, t = 0, before = 1;
    // 2014: every continuous step until time >= 3; 2015: the steps until a fixed point at
    // time >= 3 (the same count: no discrete change after time 0).
    while (!(t >= 3)) {
      const double k1x = v, k1v = -x;
      const double x2 = x + k1x * h2, v2 = v + k1v * h2;
      const double k2x = v2, k2v = -x2;
      const double x3 = x + k2x * h2, v3 = v + k2v * h2;
      const double k3x = v3, k3v = -x3;
      const double x4 = x + k3x * h, v4 = v + k3v * h;
      const double k4x = v4, k4v = -x4;
      before = x;
      v = v + (((k1v + k2v * 2.0) + k3v * 2.0) + k4v) * h6;
      x = x + (((k1x + k2x * 2.0) + k3x * 2.0) + k4x) * h6;
      t = t + h;
    }
    EXPECT_TRUE(sameDouble(r->time(), t)) << sem << " " << r->time() << " " << t;
    EXPECT_TRUE(sameDouble(r->num("#0", "x"), x)) << sem << " " << r->num("#0", "x") << " " << x;
    EXPECT_TRUE(sameDouble(r->num("#0", "x'"), v)) << sem;
    EXPECT_NEAR(x, std::cos(t), 1e-9);
    EXPECT_NEAR(v, -std::sin(t), 1e-9);
    // The equation for x'': on the new state in 2015, one step old in 2014.
    EXPECT_TRUE(sameDouble(r->num("#0", "x''"), y2015 ? -x : -before))
        << sem << " " << r->num("#0", "x''");
  }
}

// 3.3: the Initial step is a discrete step that applies the equations, so Reference 2015's
// first store already has the solved x'' (2014 and 2013 show the initial 0 there).
TEST(Reference, ImplicitHoldsInTheFirst2015Store) {
  auto r = start(
      "model Main(simulator) =\n"
      "initially x = 0.5, x' = 0, x'' = 0\n"
      "always implicit x'' 4*x'' + x = 0 end\n",
      "reference-2015");
  ASSERT_TRUE(r->sim);
  std::vector<std::pair<ResultType, double>> steps;
  testing::Run* raw = r.get();
  r->sim->setStepObserver([&](const sim::State& st) {
    if (steps.size() < 2) steps.push_back({st.resultType, raw->num("#0", "x''")});
  });
  ASSERT_EQ(r->sim->run(), sim::RunStatus::Finished) << r->errorText();
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0].first, ResultType::Discrete);  // the Initial step wrote x''
  EXPECT_EQ(steps[0].second, -0.125);
  EXPECT_EQ(steps[1].first, ResultType::FixedPoint);  // then nothing changes at time 0
  EXPECT_EQ(steps[1].second, -0.125);
}

// The times of the upward zero crossings of field `f` of `id`, interpolated between rows.
std::vector<double> upCrossings(const testing::Run& r, const std::string& id,
                                const std::string& f) {
  const sim::Trace& tr = r.trace;
  std::vector<double> ups;
  for (size_t c = 0; c < tr.columnCount(); ++c) {
    if (tr.objects()[tr.column(c).object].id != id || tr.column(c).field != f) continue;
    for (size_t row = 1; row < tr.rowCount(); ++row) {
      const Value* a = tr.value(row - 1, c);
      const Value* b = tr.value(row, c);
      if (!a || !b || !a->isNumber() || !b->isNumber()) continue;
      double ya = a->asDouble(), yb = b->asDouble();
      if (ya < 0 && yb >= 0 && tr.time(row) > tr.time(row - 1))
        ups.push_back(tr.time(row - 1) + (tr.time(row) - tr.time(row - 1)) * (-ya / (yb - ya)));
    }
  }
  return ups;
}

std::string readExample(const std::string& name) {
  std::ifstream in(std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// examples/lagrange_pendulum_2015.acm (l = 1 m, amplitude pi/3, h = 0.001) under its own
// default semantics and under Reference 2014: the period is 2 pi sqrt(l/g) K, K = 1.0731820
// (the elliptic-integral factor of pi/3), and RK4 keeps the energy E = -m g l cos(pi/3).
TEST(Reference, LagrangePendulumPeriodAndEnergy) {
  std::string text = readExample("lagrange_pendulum_2015.acm");
  ASSERT_FALSE(text.empty());
  auto probe = compileOnly(text);
  ASSERT_TRUE(probe->model) << probe->diagText();
  EXPECT_EQ(chooseSemantics(*probe->model, nullptr).info().id, "reference-2015");
  for (const char* sem : {"reference-2015", "reference-2014"}) {
    auto r = run(text, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << r->errorText() << r->diagText();
    std::vector<double> ups = upCrossings(*r, "#0.1", "a");
    ASSERT_GE(ups.size(), 4u) << sem;
    double period = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
    EXPECT_NEAR(period, 2 * M_PI * std::sqrt(1 / 9.81) * 1.0731820, 1e-5) << sem;
    const double e0 = -9.81 * std::cos(M_PI / 3);
    EXPECT_NEAR(r->num("#0.1", "E"), e0, 1e-10) << sem;
    EXPECT_GT(r->time(), 10.0) << sem;
  }
}

// examples/lagrange_cartesian_pendulum.acm (x, z subject to the circle of radius l = 1) under
// Reference 2015: the constraint holds, the energy is kept, and the multiplier, solved with
// the accelerations in every store, is the rod tension m (g cos a + l a'^2)
// = m (-g z + x'^2 + z'^2) / l.
TEST(Reference, ConstrainedLagrangeHoldsTheCircleAndGivesTheTension) {
  std::string text = readExample("lagrange_cartesian_pendulum.acm");
  ASSERT_FALSE(text.empty());
  auto r = run(text, "reference-2015");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  double x = r->num("#0.1", "x"), z = r->num("#0.1", "z");
  double xd = r->num("#0.1", "x'"), zd = r->num("#0.1", "z'");
  EXPECT_NEAR(x * x + z * z, 1.0, 1e-9);
  EXPECT_NEAR(x * xd + z * zd, 0.0, 1e-8);
  EXPECT_NEAR(r->num("#0.1", "E"), -9.81 * std::cos(M_PI / 3), 1e-8);
  EXPECT_NEAR(r->num("#0.1", "lambda1"), -9.81 * z + xd * xd + zd * zd, 1e-7);
  EXPECT_GT(r->num("#0.1", "lambda1"), 0.0);
}

// 3.4: a coefficient of the system that reads one of its unknowns (here through a child's
// field that the parent's equation sets to x'') is an algebraic loop under Reference 2015;
// 2014 reads stored values and runs.
TEST(Reference, ImplicitCoefficientReadingItsUnknownIsALoopIn2015) {
  const char* model =
      "model C() =\n"
      "initially f = 0\n"
      "model Main(simulator) =\n"
      "initially c = create C(), x = 1, x' = 0, x'' = 0\n"
      "always\n"
      "  c.f = x'',\n"
      "  implicit x'' (2 + c.f^2)*x'' + x = 0 end\n";
  auto r = run(model, "reference-2015");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("Algebraic loop detected"), std::string::npos) << r->errorText();
  auto r14 = run(model, "reference-2014");
  EXPECT_EQ(r14->status, sim::RunStatus::Finished) << r14->errorText();
}

// 3.6: the unknowns are equations like any other: an equation of its own for one of them
// conflicts with the system.
TEST(Reference, ImplicitUnknownWithAnotherEquationConflicts) {
  const char* model =
      "model Main(simulator) =\n"
      "initially x = 1, x' = 0, x'' = 0\n"
      "always\n"
      "  implicit x'' x'' + x = 0 end,\n"
      "  x'' = 1\n";
  for (const char* sem : {"reference-2014", "reference-2015"}) {
    auto r = run(model, sem);
    EXPECT_EQ(r->status, sim::RunStatus::Error) << sem;
    EXPECT_NE(r->errorText().find("Repeated continuous assignment to variable (x'')"),
              std::string::npos)
        << sem << ": " << r->errorText();
  }
}

}  // namespace
}  // namespace acumen
