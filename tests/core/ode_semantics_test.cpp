// End to end: the solver semantics (rk4, dopri45, bdf) run real models through the engine's
// Simulation API. The ODE layer itself is tested by ode_conformance_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <tuple>

#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

struct Series {
  std::vector<double> t;
  std::vector<ResultType> type;
  std::vector<double> v;
};

// Rows of one numeric field of object `id`.
Series series(const Run& r, const std::string& id, const std::string& field) {
  Series s;
  const sim::Trace& tr = r.trace;
  int col = -1;
  for (size_t c = 0; c < tr.columnCount(); ++c)
    if (tr.objects()[tr.column(c).object].id == id && tr.column(c).field == field)
      col = static_cast<int>(c);
  EXPECT_GE(col, 0) << "no column " << id << "." << field;
  if (col < 0) return s;
  for (size_t row = 0; row < tr.rowCount(); ++row) {
    const Value* v = tr.value(row, static_cast<size_t>(col));
    if (!v || !v->isNumber()) continue;
    s.t.push_back(tr.time(row));
    s.type.push_back(tr.resultType(row));
    s.v.push_back(v->asDouble());
  }
  return s;
}

// The last @Continuous row: the state at the end of the run.
double lastContinuousTime(const Run& r) {
  for (size_t row = r.trace.rowCount(); row-- > 0;)
    if (r.trace.resultType(row) == ResultType::Continuous) return r.trace.time(row);
  return std::nan("");
}

const char* kBall = R"(class Main(simulator)
  private h := 5; h' := 0; h'' := 0 end
  simulator.endTime := 5; simulator.timeStep := 0.01;
  h'' = -9.81;
  if h < 0 && h' < 0  h' := -0.8 * h'  end
end
)";

constexpr double g = 9.81;
double impact(int k, double e, double h0) {
  const double t1 = std::sqrt(2 * h0 / g), v1 = g * t1;
  double t = t1;
  for (int i = 1; i <= k; ++i) t += 2 * std::pow(e, i) * v1 / g;
  return t;
}

TEST(OdeSemantics, RegistryListsTheSolverSemantics) {
  for (const char* id :
       {"traditional", "forward-euler", "sequential-2012", "rk4", "dopri45", "bdf"})
    EXPECT_NE(sim::registry().find(id), nullptr) << id;
  EXPECT_EQ(sim::registry().find("rk45"), sim::registry().find("dopri45"));
  EXPECT_EQ(sim::registry().find("cvode"), sim::registry().find("bdf"));
}

// dopri45 on the bouncing ball: rows at every multiple of timeStep, one at each impact at the
// analytic time, the ball never below the floor beyond the event tolerance, end exactly at
// endTime. Traditional, for contrast, sinks by about v h = 0.1.
TEST(OdeSemantics, Dopri45BouncingBall) {
  auto r = run(kBall, "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  Series h = series(*r, "#0", "h");
  ASSERT_FALSE(h.t.empty());
  EXPECT_EQ(lastContinuousTime(*r), 5.0);
  std::vector<double> impacts;
  double lowest = 0;
  size_t gridRows = 0;
  for (size_t i = 0; i < h.t.size(); ++i) {
    lowest = std::min(lowest, h.v[i]);
    if (h.type[i] == ResultType::Discrete) impacts.push_back(h.t[i]);
    const double k = std::round(h.t[i] / 0.01);
    if (h.type[i] == ResultType::Continuous && h.t[i] == k * 0.01) ++gridRows;
  }
  EXPECT_GE(gridRows, 500u);      // 0.01, 0.02, ... 4.99 (k * 0.01, no accumulated drift), 5
  ASSERT_EQ(impacts.size(), 4u);  // at 1.01, 2.63, 3.92, 4.95
  for (size_t k = 0; k < impacts.size(); ++k)
    EXPECT_NEAR(impacts[k], impact(static_cast<int>(k), 0.8, 5.0), 1e-9) << "impact " << k;
  EXPECT_GE(lowest, -std::sqrt(2 * g * 5.0) * 1e-10 * 5.0 - 1e-9);

  auto trad = run(kBall, "traditional");
  ASSERT_EQ(trad->status, sim::RunStatus::Finished);
  Series th = series(*trad, "#0", "h");
  double tradLowest = 0;
  for (double v : th.v) tradLowest = std::min(tradLowest, v);
  EXPECT_LT(tradLowest, -0.01);
}

TEST(OdeSemantics, BdfBouncingBall) {
  auto r = run(kBall, "bdf");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  Series h = series(*r, "#0", "h");
  std::vector<double> impacts;
  for (size_t i = 0; i < h.t.size(); ++i)
    if (h.type[i] == ResultType::Discrete) impacts.push_back(h.t[i]);
  ASSERT_EQ(impacts.size(), 4u);
  for (size_t k = 0; k < impacts.size(); ++k)
    EXPECT_NEAR(impacts[k], impact(static_cast<int>(k), 0.8, 5.0), 1e-4) << "impact " << k;
  EXPECT_EQ(lastContinuousTime(*r), 5.0);
}

// rk4 on x'' = -x: fourth-order accurate where Traditional's semi-implicit Euler is first
// order, and the run ends at 10 exactly, not 10.01.
TEST(OdeSemantics, Rk4HarmonicOscillator) {
  const char* model = R"(class Main(simulator)
  private x := 1; x' := 0; x'' := 0 end
  x'' = -x
end
)";
  auto r = run(model, "rk4");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_EQ(lastContinuousTime(*r), 10.0);
  Series x = series(*r, "#0", "x");
  ASSERT_EQ(x.t.back(), 10.0);
  EXPECT_NEAR(x.v.back(), std::cos(10.0), 1e-8);
  for (size_t i = 0; i < x.t.size(); ++i) EXPECT_NEAR(x.v[i], std::cos(x.t[i]), 1e-8);
  auto trad = run(model, "traditional");
  EXPECT_GT(std::abs(trad->num("#0", "x") - std::cos(trad->time())), 1e-4);
}

// The parent writes the child's derivative from the child's algebraic output, which the child
// computes later in the traversal: one sweep would see the previous stage's value (and make
// rk4 first order); the evaluation repeats the traversal until the derivatives settle.
TEST(OdeSemantics, ParentReadsChildOutputWithinOneEvaluation) {
  const char* model = R"(class Cell()
  private x := 1; x' := 0; v := 0 end
  v = -x
end
class Main(simulator)
  private c := create Cell() end
  simulator.endTime := 1;
  c.x' = c.v
end
)";
  for (const char* sem : {"rk4", "dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << ": " << r->errorText();
    EXPECT_NEAR(r->num("#0.1", "x"), std::exp(-1.0), std::string(sem) == "rk4" ? 1e-8 : 1e-5)
        << sem;
  }
}

// A row holds its algebraic fields at the row's own state (core/sim/README.md, non-2013 rule
// 4), even when one reads a field written later in the traversal: Main copies its child's
// e = x^2 before the child computes it. dopri45 and bdf take steps much longer than the 0.01 of
// the rows, so without the row's extra sweep the copy showed e at the solver's last stage, up to
// a whole step ahead (examples/bouncing_ball's energy bar at twice its value). Every
// @Continuous row: copy == e == x^2 bit for bit, and x = t.
TEST(OdeSemantics, RowsHoldAlgebraicFieldsAtTheRowsState) {
  const char* model = R"(class Cell()
  private x := 0; x' := 1; e := 0 end
  e = x * x
end
class Main(simulator)
  private c := create Cell(); copy := 0 end
  simulator.endTime := 2; simulator.timeStep := 0.01;
  copy = c.e
end
)";
  for (const char* sem : {"rk4", "dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << ": " << r->errorText();
    Series copy = series(*r, "#0", "copy"), e = series(*r, "#0.1", "e"),
           x = series(*r, "#0.1", "x");
    ASSERT_EQ(copy.t.size(), e.t.size());
    ASSERT_EQ(x.t.size(), e.t.size());
    size_t rows = 0;
    for (size_t i = 0; i < e.t.size(); ++i) {
      if (e.type[i] != ResultType::Continuous || e.t[i] == 0) continue;
      ++rows;
      EXPECT_NEAR(x.v[i], e.t[i], 1e-9) << sem << " at " << e.t[i];
      EXPECT_EQ(e.v[i], x.v[i] * x.v[i]) << sem << " at " << e.t[i];
      EXPECT_EQ(copy.v[i], e.v[i]) << sem << " at " << e.t[i];
    }
    EXPECT_GE(rows, 199u) << sem;
  }
}

// Two accelerations that read each other (x'' = -x - y''/2, y'' = -y - x''/2, the shape of the
// paper's double pendulum): the traversal alone never settles (each sweep shrinks the error by
// 4), so the evaluation solves the loop; the exact solution is two normal modes,
// x = (cos(w1 t) + cos(w2 t))/2, y = (cos(w1 t) - cos(w2 t))/2, w1 = sqrt(2/3), w2 = sqrt(2).
// The right-hand sides ran as kernels (the report's derivative lanes).
TEST(OdeSemantics, DerivativesThatReadEachOtherAreSolved) {
  const char* model = R"(class Main(simulator)
  private x := 1; y := 0; x' := 0; y' := 0; x'' := 0; y'' := 0 end
  simulator.endTime := 2;
  x'' = -x - 0.5*y'';
  y'' = -y - 0.5*x''
end
)";
  const double w1 = std::sqrt(2.0 / 3.0), w2 = std::sqrt(2.0);
  for (const char* sem : {"rk4", "dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << ": " << r->errorText();
    const double t = r->time(), tol = std::string(sem) == "rk4" ? 1e-8 : 1e-4;
    EXPECT_NEAR(r->num("#0", "x"), 0.5 * (std::cos(w1 * t) + std::cos(w2 * t)), tol) << sem;
    EXPECT_NEAR(r->num("#0", "y"), 0.5 * (std::cos(w1 * t) - std::cos(w2 * t)), tol) << sem;
    EXPECT_NEAR(r->num("#0", "x''"), (-r->num("#0", "x") + 0.5 * r->num("#0", "y")) / 0.75, 1e-9)
        << sem;
    const std::string report = r->sim->state().machine.kernelReport();
    EXPECT_NE(report.find("Main derivatives: "), std::string::npos) << report;
    EXPECT_EQ(report.find("Main derivatives: not compiled"), std::string::npos) << report;
  }
}

// The paper's double pendulum (examples/double_pendulum.acm's equations, released with both
// arms horizontal) under rk4 against classic RK4 on the same equations solved as a 2x2 system
// by hand: the loop between t_1'' and t_2'' is solved, not swept (the sweeps settled at the
// release and then lagged: t_1'' was 0.17 % off at 0.5 s).
TEST(OdeSemantics, PaperDoublePendulumMatchesTheSolvedSystem) {
  const char* model = R"(class P(m_1, m_2, L_1, L_2)
  private t_1 := 0; t_2 := 0; t_1' := 0; t_2' := 0; t_1'' := 0; t_2'' := 0; g := 9.81 end
  t_1'' = (m_2*L_2*(t_2''*cos(t_1-t_2) + t_2'^2*sin(t_1-t_2)) + (m_1+m_2)*g*cos(t_1))
          *(-1)/((m_1+m_2)*L_1);
  t_2'' = (m_2*L_1*(t_1''*cos(t_1-t_2) - t_1'^2*sin(t_1-t_2)) + m_2*g*cos(t_2))*(-1)/(m_2*L_2)
end
class Main(simulator)
  private d := create P(1, 1, 1, 1) end
  simulator.timeStep := 0.001;
  simulator.endTime := 0.5
end
)";
  auto f = [](const std::array<double, 4>& y) {
    const double g = 9.81, c = std::cos(y[0] - y[1]), s = std::sin(y[0] - y[1]);
    const double p = (y[3] * y[3] * s + 2 * g * std::cos(y[0])) * -0.5, q = c * -0.5;
    const double r = -(-y[2] * y[2] * s + g * std::cos(y[1])), sa = -c;
    const double a = (p + q * r) / (1 - q * sa);
    return std::array<double, 4>{y[2], y[3], a, r + sa * a};
  };
  std::array<double, 4> y{0, 0, 0, 0};
  const double h = 0.001;
  for (int i = 0; i < 500; ++i) {
    auto k1 = f(y), y2 = y, y3 = y, y4 = y;
    for (int j = 0; j < 4; ++j) y2[j] = y[j] + h / 2 * k1[j];
    auto k2 = f(y2);
    for (int j = 0; j < 4; ++j) y3[j] = y[j] + h / 2 * k2[j];
    auto k3 = f(y3);
    for (int j = 0; j < 4; ++j) y4[j] = y[j] + h * k3[j];
    auto k4 = f(y4);
    for (int j = 0; j < 4; ++j) y[j] = y[j] + h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  auto r = run(model, "rk4");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  EXPECT_NEAR(r->num("#0.1", "t_1"), y[0], 1e-12);
  EXPECT_NEAR(r->num("#0.1", "t_2"), y[1], 1e-12);
  EXPECT_NEAR(r->num("#0.1", "t_1'"), y[2], 1e-11);
  EXPECT_NEAR(r->num("#0.1", "t_1''"), f(y)[2], 1e-10);
  const std::string report = r->sim->state().machine.kernelReport();
  EXPECT_NE(report.find("P derivatives: "), std::string::npos) << report;
  EXPECT_EQ(report.find("P derivatives: not compiled"), std::string::npos) << report;
}

// A pendulum with dopri45 keeps its energy within the tolerance's reach over 10 s.
TEST(OdeSemantics, Dopri45PendulumEnergy) {
  const char* model = R"(class Main(simulator)
  private th := 1; th' := 0; th'' := 0; E := 0 end
  th'' = -9.81 * sin(th);
  E = 0.5 * th' * th' - 9.81 * cos(th)
end
)";
  auto r = run(model, "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  Series e = series(*r, "#0", "E");
  const double e0 = -9.81 * std::cos(1.0);
  ASSERT_GT(e.v.size(), 900u);
  for (size_t i = 1; i < e.v.size(); ++i) EXPECT_NEAR(e.v[i], e0, 1e-4) << "t = " << e.t[i];
}

// A clock guard is hit at its time (to the 1e-10 location tolerance), and a guard on a string
// is discrete only.
TEST(OdeSemantics, ClockGuardAndStringGuard) {
  const char* model = R"(class Main(simulator)
  private c := 0; c' := 1; mode := "wait"; at := -1 end
  simulator.endTime := 2;
  if c > 1.2345 && mode == "wait"  mode := "done"; at := c  end
end
)";
  for (const char* sem : {"dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sem << ": " << r->errorText();
    EXPECT_EQ(r->field("#0", "mode").str(), "done") << sem;
    EXPECT_NEAR(r->num("#0", "at"), 1.2345, 1.2345e-10 * 2) << sem;
    EXPECT_NEAR(r->num("#0", "c"), 2.0, 1e-9) << sem;
  }
}

// Restitution 0.5: the impacts accumulate at 3 t1 = 3.03 s; the run ends there with the
// chattering diagnostic pointing at the guard's line, instead of hanging or tunnelling.
TEST(OdeSemantics, ZenoBallEndsWithDiagnostic) {
  const char* model = R"(class Main(simulator)
  private h := 5; h' := 0; h'' := 0 end
  simulator.endTime := 10;
  h'' = -9.81;
  if h < 0 && h' < 0  h' := -0.5 * h'  end
end
)";
  for (const char* sem : {"dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Error) << sem;
    const std::string msg = r->errorText();
    EXPECT_NE(msg.find("chattering"), std::string::npos) << msg;
    EXPECT_NE(msg.find("test.acm:5"), std::string::npos) << msg;
    ASSERT_TRUE(r->sim->error());
    EXPECT_EQ(r->file->lineCol(r->sim->error()->range.begin).line, 5u);
    EXPECT_NEAR(r->sim->state().errorTime, 3 * std::sqrt(2 * 5.0 / g), 1e-3) << sem;
  }
}

// simulator.relTol / absTol reach the error control: tighter tolerances give a more accurate
// pendulum; zero, negative or NaN tolerances are errors naming the parameter.
TEST(OdeSemantics, TolerancesFromTheModel) {
  const char* tmpl = R"(class Main(simulator)
  private th := 1; th' := 0; th'' := 0; E := 0 end
  simulator.relTol := %s; simulator.absTol := %s;
  th'' = -9.81 * sin(th);
  E = 0.5 * th' * th' - 9.81 * cos(th)
end
)";
  auto model = [&](const char* rel, const char* abs) {
    char buf[512];
    std::snprintf(buf, sizeof buf, tmpl, rel, abs);
    return std::string(buf);
  };
  const double e0 = -9.81 * std::cos(1.0);
  for (const char* sem : {"dopri45", "bdf"}) {
    auto loose = run(model("1.0e-4", "1.0e-6"), sem);
    auto tight = run(model("1.0e-10", "1.0e-12"), sem);
    ASSERT_EQ(loose->status, sim::RunStatus::Finished) << loose->errorText();
    ASSERT_EQ(tight->status, sim::RunStatus::Finished) << tight->errorText();
    const double eLoose = std::abs(loose->num("#0", "E") - e0);
    const double eTight = std::abs(tight->num("#0", "E") - e0);
    EXPECT_LT(eTight, 1e-6) << sem;
    EXPECT_GT(eLoose, 100 * eTight) << sem;
    for (auto [rel, abs, name] :
         {std::tuple{"0", "1.0e-9", "relTol"}, std::tuple{"1.0e-6", "-1.0", "absTol"},
          std::tuple{"0.0/0.0", "1.0e-9", "relTol"}}) {
      auto bad = run(model(rel, abs), sem);
      ASSERT_EQ(bad->status, sim::RunStatus::Error) << sem << " " << rel << " " << abs;
      EXPECT_NE(bad->errorText().find(std::string("simulator.") + name), std::string::npos)
          << bad->errorText();
    }
  }
}

TEST(OdeSemantics, BadTimeStepIsAnError) {
  const char* model = R"(class Main(simulator)
  private x := 1; x' := 0 end
  simulator.timeStep := -0.1;
  x' = -x
end
)";
  for (const char* sem : {"rk4", "dopri45", "bdf"}) {
    auto r = run(model, sem);
    ASSERT_EQ(r->status, sim::RunStatus::Error) << sem;
    EXPECT_NE(r->errorText().find("timeStep"), std::string::npos) << r->errorText();
  }
}

// y' = y^2 from 1 blows up at t = 1: dopri45 names the time and the variable.
TEST(OdeSemantics, StepSizeUnderflowNamesVariable) {
  const char* model = R"(class Main(simulator)
  private y := 1; y' := 0 end
  simulator.endTime := 2;
  y' = y * y
end
)";
  auto r = run(model, "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Error);
  const std::string msg = r->errorText();
  EXPECT_NE(msg.find("step size underflow"), std::string::npos) << msg;
  EXPECT_NE(msg.find("field y"), std::string::npos) << msg;
  EXPECT_NEAR(r->sim->state().errorTime, 1.0, 1e-3) << msg;
}

// Van der Pol with mu = 1000 is stiff: bdf crosses the first half period (x changes sign near
// t = 807) quickly; the run's rows stay on the timeStep grid.
TEST(OdeSemantics, BdfStiffVanDerPol) {
  const char* model = R"(class Main(simulator)
  private x := 2; x' := 0; x'' := 0 end
  simulator.endTime := 1000; simulator.timeStep := 1;
  x'' = 1000 * (1 - x * x) * x' - x
end
)";
  auto r = run(model, "bdf");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  Series x = series(*r, "#0", "x");
  double firstNegative = -1;
  for (size_t i = 0; i < x.t.size() && firstNegative < 0; ++i)
    if (x.v[i] < 0) firstNegative = x.t[i];
  const double period = 1000 * (3 - 2 * std::log(2.0)) + 3 * 2.338 / 10;
  EXPECT_NEAR(firstNegative, period / 2, 0.002 * period);
  EXPECT_EQ(lastContinuousTime(*r), 1000.0);
}

std::string readExample(const std::string& name) {
  std::ifstream in(std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The front end's example models run under every solver semantics to their end time.
TEST(OdeSemantics, ExamplesRun) {
  for (const char* file : {"bouncing_ball.acm", "pendulum.acm"}) {
    const std::string text = readExample(file);
    if (text.empty()) {
      ADD_FAILURE() << "examples/" << file << " is missing";
      continue;
    }
    for (const char* sem : {"rk4", "dopri45", "bdf"}) {
      auto r = run(text, sem);
      EXPECT_TRUE(r->status == sim::RunStatus::Finished ||
                  r->errorText().find("chattering") != std::string::npos)
          << file << " " << sem << ": " << r->errorText();
      EXPECT_GT(r->trace.rowCount(), 10u) << file << " " << sem;
    }
  }
}

// examples/pendulum.acm: theta'' = g cos(theta) (l = 1) from rest at 0 keeps
// E = theta'^2 / 2 - g sin(theta) = 0; dopri45 and rk4 hold it, Traditional drifts.
TEST(OdeSemantics, PendulumExampleEnergy) {
  const std::string text = readExample("pendulum.acm");
  if (text.empty()) GTEST_SKIP() << "examples/pendulum.acm not written yet";
  double worst[3] = {0, 0, 0};
  const char* sems[3] = {"dopri45", "rk4", "traditional"};
  for (int k = 0; k < 3; ++k) {
    auto r = run(text, sems[k]);
    ASSERT_EQ(r->status, sim::RunStatus::Finished) << sems[k] << ": " << r->errorText();
    Series th = series(*r, "#0.1", "theta"), w = series(*r, "#0.1", "theta'");
    ASSERT_EQ(th.v.size(), w.v.size());
    ASSERT_GT(th.v.size(), 900u);
    for (size_t i = 0; i < th.v.size(); ++i)
      worst[k] = std::max(worst[k], std::abs(0.5 * w.v[i] * w.v[i] - 9.81 * std::sin(th.v[i])));
  }
  // relTol 1e-6 over 118 steps: a global error of ~1e-4 (1.3e-4 measured on the pure ODE)
  EXPECT_LT(worst[0], 5e-4) << "dopri45";
  EXPECT_LT(worst[0] * 100, worst[2]) << "dopri45 vs traditional";
  EXPECT_LT(worst[1], 1e-5) << "rk4";
  EXPECT_GT(worst[2], 1e-2) << "traditional";
  std::printf("pendulum max energy error: dopri45 %g, rk4 %g, traditional %g\n", worst[0], worst[1],
              worst[2]);
}

// examples/bouncing_ball.acm (restitution 0.9, dropped from 3 m): with dopri45 the mass
// never goes below the floor beyond the event tolerance; Traditional sinks by ~v h.
TEST(OdeSemantics, BouncingBallExampleStaysAboveFloor) {
  const std::string text = readExample("bouncing_ball.acm");
  if (text.empty()) GTEST_SKIP() << "examples/bouncing_ball.acm not written yet";
  auto r = run(text, "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  Series p = series(*r, "#0.1.0", "p");
  ASSERT_GT(p.v.size(), 1000u);
  EXPECT_GE(*std::min_element(p.v.begin(), p.v.end()), -std::sqrt(2 * g * 3) * 1e-10 * 10 - 1e-9);
  EXPECT_EQ(lastContinuousTime(*r), 10.0);
  EXPECT_EQ(r->time(), 10.0);  // the run ends at endTime exactly (State::runEnded)
  // The analytic flight after the last impact before 10 s (every impact time from the
  // previous one: interval 2 e^k v1 / g).
  double t = std::sqrt(2 * 3 / g), v = g * t;
  for (;;) {
    const double flight = 2 * (v * 0.9) / g;
    if (t + flight > 10) break;
    v *= 0.9;
    t += flight;
  }
  v *= 0.9;
  const double dt = 10 - t;
  EXPECT_NEAR(r->num("#0.1.0", "p"), v * dt - 0.5 * g * dt * dt, 1e-7);
  EXPECT_NEAR(r->num("#0.1.0", "p'"), v - g * dt, 1e-7);
  auto trad = run(text, "traditional");
  Series tp = series(*trad, "#0.1.0", "p");
  EXPECT_LT(*std::min_element(tp.v.begin(), tp.v.end()), -0.01);
}

}  // namespace
