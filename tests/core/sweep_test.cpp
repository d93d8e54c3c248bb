// Parameter sweeps (core/sim/sweep.h): names, overrides, plans, measures, failing runs and
// bit-identical results whatever the thread count and start order.
#include "core/sim/sweep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <random>
#include <set>
#include <thread>

#include "tests/core/sim_helpers.h"

namespace acumen::sim {
namespace {

using acumen::testing::compileOnly;

// A ball dropped from h0 with restitution e (a private initial value), counting its bounces.
const std::string kBall = R"(
class Ball(h0)
  private h := h0; h' := 0; h'' := 0; e := 0.9; n := 0; top := h0 * 2 end
  h'' = -9.81;
  if h < 0 && h' < 0  h' := -e * h'; n := n + 1  end
end
class Main(simulator)
  private b := create Ball(2); k := 3; tag := "x"; v := [1, 2, 3] end
  simulator.endTime := 3
end
)";

struct Fixture {
  std::unique_ptr<acumen::testing::Run> run;
  std::vector<SweepParam> known;
  explicit Fixture(const std::string& text) : run(compileOnly(text)) {
    EXPECT_TRUE(run->model) << run->diagText();
    std::string err;
    EXPECT_TRUE(sweepParameters(*run->model, known, err)) << err;
  }
  const CompiledModel& model() const { return *run->model; }
  SweepPlan plan(const std::vector<std::string>& sets, PlanOptions o = {}) {
    std::vector<ParamSpec> specs;
    std::string err;
    for (const std::string& s : sets) {
      ParamSpec p;
      EXPECT_TRUE(parseParamSpec(s, p, err)) << err;
      specs.push_back(p);
    }
    SweepPlan plan;
    EXPECT_TRUE(makePlan(known, specs, o, plan, err)) << err;
    return plan;
  }
  std::string planError(const std::vector<std::string>& sets, PlanOptions o = {}) {
    std::vector<ParamSpec> specs;
    std::string err;
    for (const std::string& s : sets) {
      ParamSpec p;
      if (!parseParamSpec(s, p, err)) return err;
      specs.push_back(p);
    }
    SweepPlan plan;
    if (makePlan(known, specs, o, plan, err)) return "";
    return err;
  }
  Measure measure(const std::string& text, bool req = false) {
    Measure m;
    std::string err;
    EXPECT_TRUE(parseMeasure(text, req, model(), m, err)) << err;
    return m;
  }
};

TEST(Sweep, ListsWhatTheModelSetsAtCreation) {
  Fixture f(kBall);
  std::vector<std::string> names;
  for (const SweepParam& p : f.known) names.push_back(p.name);
  // Main's own values, and the ball's parameter and private values, in creation order; the
  // object reference b itself cannot be set.
  EXPECT_EQ(names, (std::vector<std::string>{"b.h0", "b.h", "b.h'", "b.h''", "b.e", "b.n", "b.top",
                                             "Main.k", "Main.tag", "Main.v"}));
  EXPECT_TRUE(f.known[0].isParameter);
  EXPECT_FALSE(f.known[4].isParameter);
  EXPECT_EQ(f.known[6].defaultValue.asDouble(), 4.0);  // top := h0 * 2
}

// A run with b.h0 = 5 is the run of the model written with create Ball(5): everything the
// private sections compute from it follows, bit for bit.
TEST(Sweep, OverrideIsTheModelWrittenWithThatValue) {
  Fixture f(kBall);
  Sweep s(f.model(), f.plan({"b.h0=5", "b.e=0.5"}), {f.measure("top=b.top"), f.measure("h=b.h")},
          {});
  SweepRunOptions o;
  o.threads = 1;
  RunResult r = s.runOne(0, o);
  ASSERT_EQ(r.status, RunResult::Status::Pass) << r.message;
  std::string text = kBall;
  text.replace(text.find("create Ball(2)"), 14, "create Ball(5)");
  text.replace(text.find("e := 0.9"), 8, "e := 0.5");
  auto direct = acumen::testing::run(text);
  ASSERT_EQ(direct->status, RunStatus::Finished);
  EXPECT_EQ(r.measures[0]->asDouble(), 10.0);
  acumen::testing::expectBits(r.measures[1]->asDouble(), direct->num("#0.1", "h"), "h");
}

TEST(Sweep, ProductZipRangesAndLists) {
  Fixture f(kBall);
  SweepPlan p = f.plan({"b.h0=1,2", "b.e=0.5:0.25:1"});
  ASSERT_EQ(p.runs.size(), 6u);  // the first --set slowest
  EXPECT_EQ(p.runs[0][0].asInt(), 1);
  EXPECT_EQ(p.runs[0][1].asDouble(), 0.5);
  EXPECT_EQ(p.runs[2][1].asDouble(), 1.0);
  EXPECT_EQ(p.runs[3][0].asInt(), 2);
  SweepPlan ints = f.plan({"Main.k=1:2:7"});
  ASSERT_EQ(ints.runs.size(), 4u);
  EXPECT_TRUE(ints.runs[3][0].isInt());
  EXPECT_EQ(ints.runs[3][0].asInt(), 7);
  PlanOptions zip;
  zip.zip = true;
  SweepPlan z = f.plan({"b.h0=1,2,3", "b.e=0.1,0.2,0.3", "Main.k=4"}, zip);
  ASSERT_EQ(z.runs.size(), 3u);
  EXPECT_EQ(z.runs[2][1].asDouble(), 0.3);
  EXPECT_EQ(z.runs[2][2].asInt(), 4);
  // Values are Acumen constants: vectors, strings, expressions of constants.
  SweepPlan v = f.plan({"Main.v=[0,0,1],[1,1,pi/2]", "Main.tag=\"a,b\""});
  ASSERT_EQ(v.runs.size(), 2u);
  EXPECT_EQ(v.runs[1][0].elems()[2].asDouble(), M_PI / 2);
  EXPECT_EQ(v.runs[0][1].str(), "a,b");
  EXPECT_EQ(f.plan({"k=2"}).params[0].name, "Main.k");  // Main's fields without the prefix
}

TEST(Sweep, DistributionsAreReproducible) {
  Fixture f(kBall);
  PlanOptions o;
  o.samples = 2000;
  o.seed = 7;
  SweepPlan a = f.plan({"b.e=uniform(0.2,0.4)", "b.h0=normal(2,0.5)"}, o);
  SweepPlan b = f.plan({"b.e=uniform(0.2,0.4)", "b.h0=normal(2,0.5)"}, o);
  ASSERT_EQ(a.runs.size(), 2000u);  // drawn together: one factor of N
  double sum = 0, sq = 0;
  for (size_t i = 0; i < a.runs.size(); ++i) {
    double e = a.runs[i][0].asDouble(), h = a.runs[i][1].asDouble();
    EXPECT_TRUE(e >= 0.2 && e < 0.4);
    EXPECT_EQ(e, b.runs[i][0].asDouble());
    EXPECT_EQ(h, b.runs[i][1].asDouble());
    sum += h;
    sq += h * h;
  }
  double mean = sum / 2000, sd = std::sqrt(sq / 2000 - mean * mean);
  EXPECT_NEAR(mean, 2.0, 0.05);  // 4 standard errors
  EXPECT_NEAR(sd, 0.5, 0.04);
  o.seed = 8;
  EXPECT_NE(f.plan({"b.e=uniform(0.2,0.4)"}, o).runs[0][0].asDouble(), a.runs[0][0].asDouble());
  // With a grid: N draws crossed with the list.
  o.samples = 3;
  EXPECT_EQ(f.plan({"Main.k=1,2", "b.e=uniform(0,1)"}, o).runs.size(), 6u);
}

TEST(Sweep, BadSetsSayWhatIsWrong) {
  Fixture f(kBall);
  std::string e = f.planError({"b.mass=3"});
  EXPECT_NE(e.find("no such value"), std::string::npos) << e;
  EXPECT_NE(e.find("b.h0 = 2"), std::string::npos) << e;  // the names that exist
  EXPECT_NE(e.find("Main.tag = \"x\""), std::string::npos) << e;
  e = f.planError({"Main.tag=3"});
  EXPECT_NE(e.find("gives it a string (\"x\"), not a number (3)"), std::string::npos) << e;
  e = f.planError({"Main.v=[1,2]"});
  EXPECT_NE(e.find("a vector of 3"), std::string::npos) << e;
  EXPECT_NE(f.planError({"b.e=1:0:2"}).find("step of '1:0:2' is zero"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=2:0.5:1"}).find("is empty"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=1:2"}).find("a:step:b"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=1,,2"}).find("empty entry"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=foo"}).find("not a value"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=uniform(0,1)"}).find("--samples"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=normal(0,-1)"}).find("sigma"), std::string::npos);
  EXPECT_NE(f.planError({"b.e=1", "b.e=2"}).find("twice"), std::string::npos);
  // 1001 * 1001 runs: more than 10^6 without --yes.
  e = f.planError({"b.e=0:1:1000", "b.h0=0:1:1000"});
  EXPECT_NE(e.find("more than 10^6; add --yes"), std::string::npos) << e;
  PlanOptions yes;
  yes.allowLarge = true;
  EXPECT_EQ(f.planError({"b.e=0:1:1000", "b.h0=0:1:1000"}, yes), "");
  PlanOptions zip;
  zip.zip = true;
  EXPECT_NE(f.planError({"b.e=1,2", "b.h0=1,2,3"}, zip).find("one length"), std::string::npos);
}

TEST(Sweep, MeasuresOverTheRun) {
  Fixture f(kBall);
  Sweep s(f.model(), f.plan({"b.e=0.5,0.9"}),
          {f.measure("peak=max(b.h)"), f.measure("low=min(b.h)"), f.measure("bounces=b.n"),
           f.measure("t=final(simulator.time)"), f.measure("h1=at(0.5, b.h) - 2"),
           f.measure("third=Main.v(2) + k")},
          {f.measure("b.n >= 2", true)});
  SweepRunOptions o;
  std::vector<RunResult> rs = s.run(o);
  ASSERT_EQ(rs.size(), 2u);
  for (const RunResult& r : rs) {
    ASSERT_EQ(r.status, RunResult::Status::Pass) << r.message;
    EXPECT_EQ(r.measures[0]->asDouble(), 2.0);  // dropped from rest at 2
    EXPECT_LT(r.measures[1]->asDouble(), 0.0);  // seen below the floor before the bounce
    EXPECT_GE(r.measures[2]->asInt(), 2);
    EXPECT_NEAR(r.measures[3]->asDouble(), 3.0, 0.011);
    // At 0.5 s a free fall from 2 m has fallen g t^2 / 2 = 1.226 (semi-implicit Euler: a step
    // more).
    EXPECT_NEAR(r.measures[4]->asDouble(), -9.81 * 0.25 / 2, 0.06);
    EXPECT_EQ(r.measures[5]->asInt(), 6);
  }
  // A livelier ball bounces fewer times in 3 s? No: a less lively one settles into more
  // bounces in the same time.
  EXPECT_GT(rs[0].measures[2]->asInt(), rs[1].measures[2]->asInt());
}

// The fan plot's series: the expression at every output row of every run, the same values the
// aggregates see (its maximum is max(...)); a non-number stops it with the reason.
TEST(Sweep, SeriesRecordsOneExpressionPerRow) {
  Fixture f(kBall);
  Sweep s(f.model(), f.plan({"b.h0=1,2"}), {f.measure("peak=max(b.h)")}, {});
  Measure h = f.measure("b.h", true);
  SweepRunOptions o;
  o.series = &h;
  std::vector<RunResult> rs = s.run(o);
  ASSERT_EQ(rs.size(), 2u);
  for (const RunResult& r : rs) {
    EXPECT_EQ(r.seriesError, "");
    ASSERT_EQ(r.series.size(), r.rows);
    EXPECT_EQ(r.series.front().first, 0.0);
    EXPECT_NEAR(r.series.back().first, 3.0, 0.011);
    double top = -1e9;
    for (auto [t, v] : r.series) top = std::max(top, v);
    EXPECT_EQ(top, r.measures[0]->asDouble());
  }
  EXPECT_EQ(rs[0].series.front().second, 1.0);
  EXPECT_EQ(rs[1].series.front().second, 2.0);

  Measure tag = f.measure("Main.tag", true);
  o.series = &tag;
  RunResult bad = s.runOne(0, o);
  EXPECT_TRUE(bad.series.empty());
  EXPECT_EQ(bad.seriesError, "'Main.tag' is \"x\", not a number, at time 0.0");
  EXPECT_EQ(bad.status, RunResult::Status::Pass);  // the run itself is fine
}

TEST(Sweep, FailingRunsSayWhyAndTheOthersGoOn) {
  // Run-time error for n = 5 (index out of range); a measure that cannot evaluate.
  Fixture g(R"(
class Main(simulator)
  private n := 0; v := [1, 2, 3]; y := 0; x := 0; x' := 1 end
  y = v(n);
  if n == 2 simulator.observes := 3 else simulator.observes := 0 end;
  simulator.endTime := 0.1
end
)");
  Sweep s(g.model(), g.plan({"Main.n=0,5,2,1"}), {g.measure("yy=y"), g.measure("bad=v(x)")},
          {g.measure("y < 3", true)});
  SweepRunOptions o;
  std::vector<RunResult> rs = s.run(o);
  ASSERT_EQ(rs.size(), 4u);
  EXPECT_EQ(rs[0].status, RunResult::Status::Error);  // `bad` indexes with a double
  EXPECT_NE(rs[0].message.find("measure bad ('v(x)') does not evaluate"), std::string::npos)
      << rs[0].message;
  EXPECT_EQ(rs[0].measures[0]->asInt(), 1);
  EXPECT_EQ(rs[1].status, RunResult::Status::Error);
  EXPECT_NE(rs[1].message.find("out of bounds"), std::string::npos) << rs[1].message;
  EXPECT_NE(rs[1].message.find("test.acm:4:"), std::string::npos) << rs[1].message;
  EXPECT_EQ(rs[2].status, RunResult::Status::Error);
  EXPECT_EQ(rs[3].status, RunResult::Status::Error);
  std::string sum = summaryText(s, rs);
  EXPECT_NE(sum.find("runs: 4 of 4"), std::string::npos) << sum;
}

TEST(Sweep, AssertionsAndRequirementsFail) {
  Fixture g(R"(
class Main(simulator)
  private n := 0; x := 0; x' := 1 end
  if n == 2 simulator.observes := 3 else simulator.observes := 0 end;
  simulator.endTime := 0.1
end
)");
  Sweep s(g.model(), g.plan({"Main.n=0,2,1"}), {g.measure("t=x")}, {g.measure("n < 1", true)});
  std::vector<RunResult> rs = s.run(SweepRunOptions{});
  EXPECT_EQ(rs[0].status, RunResult::Status::Pass) << rs[0].message;
  EXPECT_EQ(rs[1].status, RunResult::Status::Fail);
  EXPECT_NE(rs[1].message.find("expected 0 but observed 3"), std::string::npos) << rs[1].message;
  EXPECT_EQ(rs[2].status, RunResult::Status::Fail);
  EXPECT_EQ(rs[2].message, "--require 'n < 1' is false");
  EXPECT_TRUE(rs[2].measures[0].has_value());  // a failed run is still measured
}

TEST(Sweep, MeasureNamesAreCheckedBeforeAnyRun) {
  Fixture f(kBall);
  Measure m;
  std::string err;
  EXPECT_FALSE(parseMeasure("p=max(b.hh)", false, f.model(), m, err));
  EXPECT_NE(err.find("measure p ('max(b.hh)')"), std::string::npos) << err;
  EXPECT_NE(err.find("has no field hh (its fields: h0, h, h', h'', e, n, top"), std::string::npos)
      << err;
  EXPECT_FALSE(parseMeasure("p=max(b.h, 1)", false, f.model(), m, err));
  EXPECT_NE(err.find("max takes one expression"), std::string::npos) << err;
  EXPECT_FALSE(parseMeasure("p=b.h +", false, f.model(), m, err));
  EXPECT_FALSE(parseMeasure("p=b.v[2]", false, f.model(), m, err));
  EXPECT_NE(err.find("parentheses"), std::string::npos) << err;
  EXPECT_FALSE(parseMeasure("p=nosuch(1)", false, f.model(), m, err));
  EXPECT_NE(err.find("unknown function nosuch"), std::string::npos) << err;
  EXPECT_FALSE(parseMeasure("max(b.h)", false, f.model(), m, err));  // no name
}

// A model with kernels and native code (1000 steps, past the JIT threshold) whose results
// depend on the parameters: rows identical for 1 thread, 2 threads and a shuffled start order.
TEST(Sweep, ResultsAreIdenticalWhateverTheThreadsAndOrder) {
  Fixture f(R"(
class Osc(k, c)
  private x := 1; x' := 0; x'' := 0; e := 0 end
  x'' = -k * x - c * x';
  e = 0.5 * x'^2 + 0.5 * k * x^2
end
class Main(simulator)
  private a := create Osc(4, 0.1); b := create Osc(9, 0.2) end
  simulator.endTime := 30
end
)");
  Sweep s(f.model(), f.plan({"a.k=1:0.5:5", "b.c=0,0.05,0.3"}),
          {f.measure("peak=max(a.e + b.e)"), f.measure("xa=a.x"), f.measure("xb=at(5, b.x)")}, {});
  ASSERT_EQ(s.runCount(), 27u);
  auto rows = [&](unsigned threads, std::vector<size_t> order, std::set<std::thread::id>* ids) {
    SweepRunOptions o;
    o.threads = threads;
    o.order = std::move(order);
    std::string out;
    std::mutex mu;
    o.onResult = [&](const RunResult& r) {
      std::string line = csvRow(s, r);
      out += line.substr(0, line.rfind(','));  // without the wall time
      out += "\n";
    };
    // The first run waits (up to 20 s, the machine may be loaded) until a second thread has
    // started one: with two threads both must take runs, concurrently.
    std::condition_variable cv;
    o.onStart = [&](size_t) {
      std::unique_lock<std::mutex> l(mu);
      if (!ids) return;
      ids->insert(std::this_thread::get_id());
      cv.notify_all();
      if (threads > 1) cv.wait_for(l, std::chrono::seconds(20), [&] { return ids->size() >= 2; });
    };
    std::vector<RunResult> rs = s.run(o);
    for (const RunResult& r : rs) EXPECT_EQ(r.status, RunResult::Status::Pass) << r.message;
    return out;
  };
  std::set<std::thread::id> ids1, ids2;
  std::string one = rows(1, {}, &ids1);
  std::vector<size_t> shuffled(27);
  for (size_t i = 0; i < 27; ++i) shuffled[i] = i;
  std::shuffle(shuffled.begin(), shuffled.end(), std::mt19937(42));
  std::string two = rows(2, {}, &ids2);
  std::string mixed = rows(2, shuffled, nullptr);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, mixed);
  EXPECT_EQ(ids1.size(), 1u);
  EXPECT_EQ(ids2.size(), 2u);
  EXPECT_EQ(std::count(one.begin(), one.end(), '\n'), 27);
  // Each row is the model run alone with those values (here: run 13 on its own).
  SweepRunOptions o;
  RunResult alone = s.runOne(13, o);
  std::string line = csvRow(s, alone);
  EXPECT_NE(one.find(line.substr(0, line.rfind(','))), std::string::npos);
}

TEST(Sweep, CancelledRunsAreNotHandedOver) {
  Fixture f(kBall);
  Sweep s(f.model(), f.plan({"b.e=0:0.01:0.99"}), {}, {});
  std::atomic<bool> stop{false};
  SweepRunOptions o;
  o.threads = 2;
  o.cancel = &stop;
  size_t handed = 0;
  o.onResult = [&](const RunResult& r) {
    EXPECT_NE(r.status, RunResult::Status::Cancelled);
    if (++handed == 10) stop.store(true);
  };
  std::vector<RunResult> rs = s.run(o);
  size_t cancelled = 0;
  for (const RunResult& r : rs) cancelled += r.status == RunResult::Status::Cancelled;
  EXPECT_GT(cancelled, 50u);
  EXPECT_EQ(handed + cancelled, rs.size());
}

}  // namespace
}  // namespace acumen::sim
