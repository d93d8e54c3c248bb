// The simulation driver: output rows (8.11), stepping, progress, cancellation, overrides.
#include <thread>

#include "tests/core/sim_helpers.h"
#include "tests/sanitizers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {
const char* kBounce =
    "class Main(simulator)\n  private x := 0.05; x' := 0; x'' := 0 end\n  x'' = -9.81;\n"
    "  if x < 0 && x' < 0  x' := -0.5*x'  end;\n  simulator.endTime := 0.3;\n  "
    "simulator.outputRows := \"%s\";\n"
    "  simulator.continuousSkip := %d\nend\n";
std::string bounce(const char* mode, int skip = 0) {
  char buf[512];
  std::snprintf(buf, sizeof buf, kBounce, mode, skip);
  return buf;
}
std::vector<ResultType> kinds(const sim::Trace& t) {
  std::vector<ResultType> k;
  for (size_t i = 0; i < t.rowCount(); ++i) k.push_back(t.resultType(i));
  return k;
}
size_t count(const std::vector<ResultType>& k, ResultType r) {
  return static_cast<size_t>(std::count(k.begin(), k.end(), r));
}
}  // namespace

TEST(Simulation, OutputRowsWhenChanged) {
  auto r = run(bounce("WhenChanged"));
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  auto k = kinds(r->trace);
  EXPECT_EQ(k.front(), ResultType::FixedPoint);  // the first row
  EXPECT_EQ(count(k, ResultType::FixedPoint), 1u);
  EXPECT_EQ(count(k, ResultType::Continuous), 30u);  // 0.01 .. 0.30000000000000004 > 0.3
  EXPECT_GE(count(k, ResultType::Discrete), 1u);     // the bounce
  EXPECT_EQ(k.back(), ResultType::Continuous);
}

TEST(Simulation, OutputRowsAllFinalContinuousLast) {
  auto all = run(bounce("All"));
  auto ka = kinds(all->trace);
  EXPECT_EQ(count(ka, ResultType::FixedPoint), 30u);  // one per instant before each continuous step
  auto fin = run(bounce("FinalWhenChanged"));
  auto kf = kinds(fin->trace);
  EXPECT_EQ(count(kf, ResultType::Discrete), 0u);
  EXPECT_EQ(count(kf, ResultType::FixedPoint), 1u + count(kinds(all->trace), ResultType::Discrete));
  auto co = run(bounce("ContinuousOnly"));
  auto kc = kinds(co->trace);
  EXPECT_EQ(kc.size(), 31u);
  EXPECT_EQ(count(kc, ResultType::Discrete), 0u);
  auto last = run(bounce("Last"));
  ASSERT_EQ(last->trace.rowCount(), 2u);
  EXPECT_EQ(last->trace.time(0), 0.0);
  EXPECT_EQ(last->trace.time(1), last->time());
  auto unknown = run(bounce("Whatever"));
  EXPECT_EQ(kinds(unknown->trace), kinds(run(bounce("WhenChanged"))->trace));
}

TEST(Simulation, ContinuousSkip) {
  auto r = run(bounce("ContinuousOnly", 2));
  // Rows 1, n+2, 2n+3 ... of the 30 continuous rows: 1, 4, 7, ..., 28 -> 10 rows, plus the first.
  EXPECT_EQ(r->trace.rowCount(), 11u);
  EXPECT_NEAR(r->trace.time(1), 0.01, 1e-12);
  EXPECT_NEAR(r->trace.time(2), 0.04, 1e-12);
}

TEST(Simulation, StepToNextRowAndProgress) {
  auto r = start("class Main(simulator)\n  simulator.endTime := 1\nend\n");
  EXPECT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  EXPECT_EQ(r->trace.rowCount(), 1u);
  EXPECT_EQ(r->sim->stepToNextRow(), sim::RunStatus::Running);
  EXPECT_EQ(r->trace.rowCount(), 2u);
  EXPECT_NEAR(r->sim->progress(), 0.01, 1e-12);
  EXPECT_EQ(r->sim->run(), sim::RunStatus::Finished);
  EXPECT_EQ(r->sim->progress(), 1.0);
}

TEST(Simulation, CancelInsideANeverSettlingDiscretePhase) {
  ACUMEN_SKIP_TIMED_UNDER_SANITIZERS();
  sim::SimulationOptions o;
  o.limits.maxDiscreteSteps = 1'000'000'000;
  auto r =
      start("class Main(simulator)\n  private n := 0 end\n  n := n + 1\nend\n", "traditional", o);
  std::atomic<bool> stop{false};
  r->sim->setCancelFlag(&stop);
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    stop = true;
  });
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(r->sim->run(), sim::RunStatus::Cancelled);
  auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  t.join();
  EXPECT_LT(ms, 50 + 100);
}

TEST(Simulation, CancelInsideALongForLoop) {
  ACUMEN_SKIP_TIMED_UNDER_SANITIZERS();
  auto r = start(
      "class Main(simulator)\n  private s := 0 end\n  for i = 0:3000  for j = 0:3000  s = j  end  "
      "end\nend\n");
  std::atomic<bool> stop{false};
  r->sim->setCancelFlag(&stop);
  std::thread t([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    stop = true;
  });
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(r->sim->run(), sim::RunStatus::Cancelled);
  auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0)
          .count();
  t.join();
  EXPECT_LT(ms, 30 + 100);
}

TEST(Simulation, OverridesWinOverTheModel) {
  sim::SimulationOptions o;
  o.endTime = 0.5;
  o.timeStep = 0.1;
  auto r =
      run("class Main(simulator)\n  simulator.endTime := 20;  simulator.timeStep := 0.001\nend\n",
          "traditional", o);
  ASSERT_EQ(r->status, sim::RunStatus::Finished);
  EXPECT_NEAR(r->time(), 0.6, 1e-12);
  EXPECT_EQ(r->trace.rowCount(), 7u);
}

TEST(Simulation, ErrorInMainsPrivateSection) {
  auto r = run("class Main(simulator)\n  private x := 1 / \"a\" end\nend\n");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("operator / is not defined"), std::string::npos) << r->errorText();
}

// HEAD's Reference interpreters (2013, 2014, 2015) take a continuous step whatever the time
// step: a step of 0 leaves time where it is and still runs the continuous phase (the recorded
// Achilles-and-the-tortoise results depend on it). The counter k = k + 1 counts the continuous
// steps: one of 0.25, three of 0, then 0.25 until the end rule (traditional: time > 1;
// reference-2014: time >= 1, the equation written after each step from the store before it).
TEST(Simulation, ReferenceSemanticsTakeZeroSteps) {
  const char* model =
      "model Main(simulator) =\n"
      "initially k = 0, x = 0, x' = 1\n"
      "always\n"
      "  k = k + 1, x' = 1, simulator.endTime+ = 1,\n"
      "  if k >= 1 && k < 4 then simulator.timeStep+ = 0 else simulator.timeStep+ = 0.25\n";
  struct Case {
    const char* sem;
    double time, k;
  };
  for (Case c : {Case{"traditional", 1.25, 8}, Case{"reference-2014", 1.0, 7}}) {
    auto r = run(model, c.sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << c.sem << ": " << r->errorText();
    EXPECT_EQ(r->time(), c.time) << c.sem;
    EXPECT_EQ(r->num("#0", "k"), c.k) << c.sem;
    EXPECT_EQ(r->num("#0", "x"), c.time) << c.sem;  // the zero steps integrate nothing
    EXPECT_EQ(r->sim->state().store().slot(Store::kSimulator, kSimTimeStep).asDouble(), 0.25);
  }
  // The solver semantics report a zero step at its assignment.
  const char* zero =
      "model Main(simulator) =\n"
      "initially x = 0, x' = 1\n"
      "always\n"
      "  x' = 1,\n"
      "  if x > 0.5 then simulator.timeStep+ = 0 noelse\n";
  for (const char* sem : {"rk4", "dopri45", "bdf"}) {
    auto r = run(zero, sem);
    EXPECT_EQ(r->status, sim::RunStatus::Error) << sem;
    EXPECT_NE(r->errorText().find("positive finite number"), std::string::npos)
        << sem << ": " << r->errorText();
    ASSERT_NE(r->sim->error(), nullptr) << sem;
    EXPECT_EQ(r->file->lineCol(r->sim->error()->range.begin).line, 5u) << sem;
  }
}

// A time step that stays 0 would make the Reference semantics loop for ever (HEAD does): after
// kMaxStalledSteps continuous steps in a row that leave time unchanged the run stops.
TEST(Simulation, ZeroStepsForeverAreAnError) {
  auto r =
      run("class Main(simulator)\n"
          "  private n := 0 end\n"
          "  n = n + 1;\n"
          "  if simulator.time > 0.5  simulator.timeStep := 0  end\n"
          "end\n");
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("does not advance simulator.time"), std::string::npos)
      << r->errorText();
  EXPECT_NE(r->errorText().find("for 10000 continuous steps in a row"), std::string::npos)
      << r->errorText();
  ASSERT_NE(r->sim->error(), nullptr);
  LineCol at = r->file->lineCol(r->sim->error()->range.begin);
  EXPECT_EQ(at.line, 4u);  // the assignment `simulator.timeStep := 0`
  EXPECT_EQ(at.column, 28u);
  // 50 steps of 0.01 (their sum is 0.5000000000000002 > 0.5), then the stalled ones.
  EXPECT_EQ(r->num("#0", "n"), 50.0 + static_cast<double>(sim::kMaxStalledSteps));
}
