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
