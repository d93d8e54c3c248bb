// Appendix C of the spec: reference results of Acumen 2013's Traditional semantics, bit for bit.
#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

TEST(ConformanceC, C1ConstantSecondDerivative) {
  auto r = run(R"(
class Main(simulator)
  private
    x'' := 1;  x' := 0;  x := -10
  end
end)");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->time(), 10.009999999999831, "time");
  expectBits(r->num("#0", "x"), 40.15009999999932, "x");
  expectBits(r->num("#0", "x'"), 10.009999999999831, "x'");
  Value x2 = r->field("#0", "x''");
  EXPECT_TRUE(x2.isInt());
  EXPECT_EQ(x2.asInt(), 1);
}

TEST(ConformanceC, C1ForwardEulerGivesTheExpValue) {
  auto r = run(R"(
class Main(simulator)
  private
    x'' := 1;  x' := 0;  x := -10
  end
end)",
               "experimental");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->num("#0", "x"), 40.04999999999932, "x");
}

TEST(ConformanceC, C2DampingOnly) {
  auto r = run(R"(
class Main(simulator)
  private x := 1; x' := 1; x'' := 0 end
  x'' = -x'
end)");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->num("#0", "x"), 1.9899576878604128, "x");
  expectBits(r->num("#0", "x'"), 4.273953493655171e-05, "x'");
  expectBits(r->num("#0", "x''"), -4.3171247410658296e-05, "x''");
}

TEST(ConformanceC, C3DampedOscillator) {
  auto r = run(R"(
class Main(simulator)
  private x := 1; x' := 0; x'' := 0 end
  x'' = -x'/2 - x/2
end)");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->num("#0", "x"), 0.08688478239756511, "x");
  expectBits(r->num("#0", "x'"), -0.020827968978509727, "x'");
  expectBits(r->num("#0", "x''"), -0.03329904176323642, "x''");
}

static const char* kC4 = R"(
class Main(simulator)
  private b := create Bouncer(1, 20) end
end
class Bouncer(x, y)
  private x' := 0; x'' := 0; y' := 0; y'' := 0 end
  x'' = -9.8;  y'' = -9.8;
  if x < 0 && x' < 0  x' := -0.5*x';  x := -x  end;
  if y < 0 && y' < 0  y' := -0.2*y';  y := -y  end
end)";

TEST(ConformanceC, C4TwoBouncingCoordinates) {
  auto r = start(kC4);
  ASSERT_TRUE(r->sim);
  // Collect the fixed points that end a discrete phase in which something changed.
  struct Row {
    double t, x, xd, y, yd;
  };
  std::vector<Row> rows;
  sim::State& s = r->sim->state();
  ASSERT_EQ(r->sim->init(), sim::RunStatus::Running);
  bool changed = false;
  for (;;) {
    if (s.time() > s.endTime()) break;
    ASSERT_EQ(r->sim->semantics().step(*r->model, s), sim::StepStatus::Ok);
    if (s.resultType == ResultType::Discrete) changed = true;
    if (s.resultType == ResultType::FixedPoint) {
      if (changed && s.time() > 0) {
        rows.push_back({s.time(), r->num("#0.1", "x"), r->num("#0.1", "x'"), r->num("#0.1", "y"),
                        r->num("#0.1", "y'")});
      }
      changed = false;
    }
  }
  ASSERT_GE(rows.size(), 3u);
  EXPECT_NEAR(rows[0].t, 0.45, 1e-9);
  expectBits(rows[0].x, 0.014299999999999716, "x@0.45");
  expectBits(rows[0].xd, 2.2049999999999987, "x'@0.45");
  expectBits(rows[0].y, 18.9857, "y@0.45");
  expectBits(rows[0].yd, -4.4099999999999975, "y'@0.45");
  EXPECT_NEAR(rows[1].t, 0.9, 1e-9);
  expectBits(rows[1].x, 0.0077500000000010096, "x@0.9");
  expectBits(rows[1].xd, 1.1025000000000011, "x'@0.9");
  expectBits(rows[1].y, 15.986900000000002, "y@0.9");
  expectBits(rows[1].yd, -8.819999999999999, "y'@0.9");
  EXPECT_NEAR(rows[2].t, 1.13, 1e-9);
  expectBits(rows[2].x, 0.009154999999998716, "x@1.13");
  expectBits(rows[2].xd, 0.5757499999999994, "x'@1.13");
  expectBits(rows[2].y, 13.68782, "y@1.13");
  expectBits(rows[2].yd, -11.074000000000016, "y'@1.13");
  expectBits(s.time(), 10.009999999999831, "final time");
  expectBits(r->num("#0.1", "x"), -3.884982639027406e-05, "final x");
  expectBits(r->num("#0.1", "x'"), -0.04666666666666667, "final x'");
  expectBits(r->num("#0.1", "y"), -0.0006288973332956947, "final y");
  expectBits(r->num("#0.1", "y'"), -0.08166666666666667, "final y'");
}

TEST(ConformanceC, C5IntegrationWithoutEquation) {
  auto r = run(R"(
class Main(simulator)
  private t := 0; t' := 0.5 end
end)");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->num("#0", "t"), 5.0049999999999155, "t");
}

static const char* kProbe = R"(
class Main(simulator)
  private x := 0; x' := 1; y := 0; p := create Probe() end
  y = x;
  p.v = x
end
class Probe()
  private v := 0; w := 0 end
  w = v
end)";

TEST(ConformanceC, C6EvaluationOrder) {
  sim::SimulationOptions o;
  o.endTime = 0.015;  // stops after the continuous step that passes 0.015, i.e. at 0.02
  auto r = run(kProbe, "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_DOUBLE_EQ(r->time(), 0.02);
  expectBits(r->num("#0", "x"), 0.01 + 0.01, "x");
  expectBits(r->num("#0", "y"), 0.01, "y");
  expectBits(r->num("#0.1", "v"), 0.01, "p.v");
  expectBits(r->num("#0.1", "w"), 0.01, "p.w");
}

TEST(ConformanceC, C6FirstStep) {
  sim::SimulationOptions o;
  o.endTime = 0.005;
  auto r = run(kProbe, "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  expectBits(r->num("#0", "x"), 0.01, "x");
  EXPECT_EQ(r->num("#0", "y"), 0.0);
  EXPECT_EQ(r->num("#0.1", "v"), 0.0);
  EXPECT_EQ(r->num("#0.1", "w"), 0.0);
}

TEST(ConformanceC, C7Conflict) {
  auto r = run(R"(
class Main(simulator)
  private t := 0; t' := 1; m := "a" end
  if t > 1  m := "b"  end;
  if t > 2  m := "c"  end
end)");
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("repeated discrete assignment to m"), std::string::npos)
      << r->errorText();
  EXPECT_GT(r->sim->state().errorTime, 2.0);
  EXPECT_LT(r->sim->state().errorTime, 2.02);
}

TEST(ConformanceC, C8FixedPointAndCreation) {
  auto r = start(R"(
class Main(simulator)
  private mode := "make"; n := 0 end
  switch mode
    case "make"
      if n < 3
        create Dot(n);  n := n + 1
      else
        mode := "run"
      end
    case "run"
  end
end
class Dot(k) private _3D := ["Sphere", [k, 0, 0], 0.1, red, [0, 0, 0]] end end)");
  ASSERT_TRUE(r->sim);
  sim::State& s = r->sim->state();
  ASSERT_EQ(r->sim->init(), sim::RunStatus::Running);
  std::vector<ResultType> kinds;
  while (kinds.empty() || kinds.back() != ResultType::Continuous) {
    ASSERT_EQ(r->sim->semantics().step(*r->model, s), sim::StepStatus::Ok);
    kinds.push_back(s.resultType);
  }
  ASSERT_EQ(kinds.size(), 6u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(kinds[static_cast<size_t>(i)], ResultType::Discrete) << i;
  EXPECT_EQ(kinds[4], ResultType::FixedPoint);
  EXPECT_EQ(kinds[5], ResultType::Continuous);
  // Through the driver: the first row is the fixed point at time 0 with all three objects.
  auto r2 = start(R"(
class Main(simulator)
  private mode := "make"; n := 0 end
  switch mode
    case "make"
      if n < 3  create Dot(n);  n := n + 1  else  mode := "run"  end
    case "run"
  end
end
class Dot(k) private _3D := [] end end)");
  ASSERT_EQ(r2->sim->stepToNextRow(), sim::RunStatus::Running);
  ASSERT_EQ(r2->trace.rowCount(), 1u);
  EXPECT_EQ(r2->trace.time(0), 0.0);
  EXPECT_EQ(r2->trace.resultType(0), ResultType::FixedPoint);
  std::vector<std::string> ids;
  for (const auto& o : r2->trace.objects()) ids.push_back(o.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"#0", "#0.0", "#0.1", "#0.2", "#0.3"}));
}
