// The registry and the comparison semantics of spec 9.
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

TEST(Semantics, RegistryIdsAliasesAndDefault) {
  auto& reg = sim::registry();
  ASSERT_NE(reg.find("traditional"), nullptr);
  EXPECT_EQ(reg.find("reference"), reg.find("traditional"));
  EXPECT_EQ(reg.find("experimental"), reg.find("forward-euler"));
  EXPECT_EQ(reg.find("original"), reg.find("sequential-2012"));
  EXPECT_EQ(&reg.defaultSemantics(), reg.find("traditional"));
  EXPECT_EQ(reg.find("nope"), nullptr);
  for (const auto& s : reg.all()) {
    EXPECT_FALSE(s->info().displayName.empty());
    EXPECT_FALSE(s->info().description.empty());
  }
}

TEST(Semantics, ForwardEulerUsesStartOfStepValues) {
  sim::SimulationOptions o;
  o.endTime = 0.015;  // two continuous steps
  auto r = run("class Main(simulator)\n  private x := 1; x' := 2; x'' := 0 end\n  x'' = -x\nend\n",
               "forward-euler", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double h = 0.01, x = 1, xd = 2, xdd = 0;
  for (int i = 0; i < 2; ++i) {
    double nxdd = -x, nxd = xd + xdd * h, nx = x + xd * h;
    x = nx, xd = nxd, xdd = nxdd;
  }
  expectBits(r->num("#0", "x"), x, "x");
  expectBits(r->num("#0", "x'"), xd, "x'");
  expectBits(r->num("#0", "x''"), xdd, "x''");
}

TEST(Semantics, ForwardEulerReportsEquationOnIntegratedVariable) {
  auto r = run("class Main(simulator)\n  private x := 0; x' := 0; x'' := 1 end\n  x' = 0\nend\n",
               "forward-euler");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("repeated continuous assignment to x'"), std::string::npos)
      << r->errorText();
}

TEST(Semantics, Sequential2012LocalExpansion) {
  // The variable is integrated only while its equation is active.
  auto r =
      run("class Main(simulator)\n  private on := false; x := 0; x' := 1; t := 0; t' := 1 end\n"
          "  t' = 1;\n  if on  x' = 1  end;\n  if t > 1  on := true  end\nend\n",
          "sequential-2012");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_NEAR(r->num("#0", "x"), 9.0, 0.03);  // integrated from t ~ 1 only
  auto top =
      run("class Main(simulator)\n  private on := false; x := 0; x' := 1; t := 0; t' := 1 end\n"
          "  t' = 1;\n  if on  x' = 1  end;\n  if t > 1  on := true  end\nend\n");
  EXPECT_NEAR(top->num("#0", "x"), 10.01, 1e-9);  // Traditional: always integrated
}

TEST(Semantics, Sequential2012DiscreteWritesAtOnce) {
  // x := y; y := x does not swap: the second sees the first. No conflict checks either.
  auto r = start(
      "class Main(simulator)\n  private x := 1; y := 2; d := false end\n"
      "  if not(d)  x := y; y := x; d := true  end\nend\n",
      "sequential-2012");
  ASSERT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  EXPECT_EQ(r->field("#0", "x").asInt(), 2);
  EXPECT_EQ(r->field("#0", "y").asInt(), 2);
  auto c =
      run("class Main(simulator)\n  private m := 0 end\n  m := 1;  m := 2;  simulator.endTime := "
          "0\nend\n",
          "sequential-2012");
  EXPECT_EQ(c->status, sim::RunStatus::Finished)
      << c->errorText();  // the step ends with m = 2 every time
  EXPECT_EQ(c->field("#0", "m").asInt(), 2);
}

TEST(Semantics, AllSemanticsAgreeOnAPureDiscreteModel) {
  for (const char* id : {"traditional", "forward-euler", "sequential-2012"}) {
    auto r =
        run("class Main(simulator)\n  private n := 0 end\n  if n < 5  n := n + 1  end;\n"
            "  simulator.endTime := 0.1\nend\n",
            id);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << id << r->errorText();
    EXPECT_EQ(r->field("#0", "n").asInt(), 5) << id;
  }
}

TEST(Semantics, EngineHooksForOtherSemantics) {
  auto r = start(
      "class Main(simulator)\n  private x := 1; x' := 0; x'' := 0; v := [1, 2]; v' := [3, 4] end\n"
      "  x'' = -x;\n  if x < 0.5  x' := 0  end\nend\n");
  ASSERT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);  // initial fixed point
  sim::State& s = r->sim->state();
  std::vector<sim::ContinuousVar> vars;
  sim::continuousState(*r->model, s, vars);
  ASSERT_EQ(vars.size(), 4u);  // x, x', v[0], v[1]
  std::vector<double> y(vars.size()), dy(vars.size());
  sim::readContinuous(s, vars, y.data());
  EXPECT_EQ(y, (std::vector<double>{1, 0, 1, 2}));
  y[0] = 0.25;  // a stage state
  ASSERT_EQ(sim::evalDerivatives(*r->model, s, vars, 0.5, y.data(), dy.data()),
            sim::StepStatus::Ok);
  EXPECT_EQ(dy, (std::vector<double>{0, -0.25, 3, 4}));
  EXPECT_EQ(s.time(), 0.5);
  std::vector<GuardSample> g;
  ASSERT_EQ(sim::evalGuards(*r->model, s, vars, 0.5, y.data(), g), sim::StepStatus::Ok);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].value, 0.25 - 0.5);
}
