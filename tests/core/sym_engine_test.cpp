// The symbolic pass end to end through the engine: the Lagrangian double pendulum against the
// closed-form solution of its 2x2 system, energy conservation (Traditional and dopri45), the
// singular-matrix run-time error, and the four lagrange_* examples.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

// Values of a numeric field of object `id`, one per output row.
std::vector<double> column(const Run& r, const std::string& id, const std::string& field) {
  const sim::Trace& tr = r.trace;
  std::vector<double> out;
  for (size_t c = 0; c < tr.columnCount(); ++c) {
    if (tr.objects()[tr.column(c).object].id != id || tr.column(c).field != field) continue;
    for (size_t row = 0; row < tr.rowCount(); ++row) {
      const Value* v = tr.value(row, c);
      out.push_back(v && v->isNumber() ? v->asDouble() : std::nan(""));
    }
    return out;
  }
  ADD_FAILURE() << "no column " << id << "." << field;
  return out;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The spec's Lagrangian double pendulum (a, b) next to the same pendulum (c, d) whose 2x2
// system A u = -b is solved by hand in closed form (Cramer's rule): no coupling between the
// accelerations, so both are exact at every step up to rounding.
std::string doublePendulum(const std::string& mainExtra) {
  return R"(
class DP(m1, m2, l1, l2)
  private
    a := 1.2; a' := 0; a'' := 0;  b := -0.5; b' := 0.3; b'' := 0;
    c := 1.2; c' := 0; c'' := 0;  d := -0.5; d' := 0.3; d'' := 0;
    g := 9.81; T := 0; V := 0; L := 0; E := 0
  end
  T = 0.5*m1*(l1*a')^2
      + 0.5*m2*((l1*a')^2 + (l2*b')^2 + 2*l1*l2*a'*b'*cos(a - b));
  V = -(m1 + m2)*g*l1*cos(a) - m2*g*l2*cos(b);
  L = T - V;
  lagrange L over a, b;
  E = T + V;
  c'' = let A11 = (m1 + m2)*l1^2; A12 = m2*l1*l2*cos(c - d); A22 = m2*l2^2;
            b1 = m2*l1*l2*d'^2*sin(c - d) + (m1 + m2)*g*l1*sin(c);
            b2 = -m2*l1*l2*c'^2*sin(c - d) + m2*g*l2*sin(d)
        in (A12*b2 - A22*b1)/(A11*A22 - A12^2) end;
  d'' = let A11 = (m1 + m2)*l1^2; A12 = m2*l1*l2*cos(c - d); A22 = m2*l2^2;
            b1 = m2*l1*l2*d'^2*sin(c - d) + (m1 + m2)*g*l1*sin(c);
            b2 = -m2*l1*l2*c'^2*sin(c - d) + m2*g*l2*sin(d)
        in (A12*b1 - A11*b2)/(A11*A22 - A12^2) end
end
class Main(simulator)
  private p := create DP(1.5, 0.8, 1.1, 0.7) end
  )" + mainExtra +
         R"(
end
)";
}

}  // namespace

TEST(SymEngine, LagrangianDoublePendulumMatchesClosedFormAtEveryStep) {
  auto r = run(doublePendulum("simulator.timeStep := 0.001; simulator.endTime := 3"));
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto a = column(*r, "#0.1", "a"), b = column(*r, "#0.1", "b");
  auto c = column(*r, "#0.1", "c"), d = column(*r, "#0.1", "d");
  ASSERT_GT(a.size(), 2900u);
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max({worst, std::fabs(a[i] - c[i]), std::fabs(b[i] - d[i])});
  }
  // Same equations, different rounding (solver vs closed form): differences stay at rounding
  // level for the 3000 steps (the motion is chaotic, so they do grow slowly).
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(std::fabs(a.back() - a.front()), 0.1);  // it does move
}

// Largest |E - E(first evaluated row)| over a run (row 0 is the initial fixed point, before E
// is first computed).
double energyDrift(const Run& r) {
  auto E = column(r, "#0.1", "E");
  double worst = 0;
  for (size_t i = 2; i < E.size(); ++i) worst = std::max(worst, std::fabs(E[i] - E[1]));
  return worst;
}

std::string withSettings(std::string text, const std::string& settings) {
  const std::string from = "simulator.timeStep := 0.001;";
  text.replace(text.find(from), from.size(), settings);
  return text;
}

TEST(SymEngine, DoublePendulumEnergyDriftIsBoundedUnderTraditional) {
  // Semi-implicit Euler is first order: the energy error is bounded by a constant times h.
  // A replica of the same scheme in Python on the closed form gives 0.7022 at h = 0.001.
  auto coarse = run(doublePendulum("simulator.timeStep := 0.001; simulator.endTime := 10"));
  auto fine = run(doublePendulum("simulator.timeStep := 0.0005; simulator.endTime := 10"));
  ASSERT_EQ(coarse->status, sim::RunStatus::Finished) << coarse->errorText();
  ASSERT_EQ(fine->status, sim::RunStatus::Finished) << fine->errorText();
  double e0 = column(*coarse, "#0.1", "E")[1];
  double dc = energyDrift(*coarse), df = energyDrift(*fine);
  EXPECT_NEAR(dc, 0.7022, 0.01);
  EXPECT_LT(dc, 0.06 * std::fabs(e0)) << "E0 " << e0;
  EXPECT_GT(dc / df, 1.6) << dc << " " << df;  // halving h about halves the drift
  EXPECT_LT(dc / df, 2.6) << dc << " " << df;
}

TEST(SymEngine, DoublePendulumConservesEnergyWithDopri45) {
  // Default tolerances (relTol 1e-6, absTol 1e-9): the simulator object has no relTol field
  // to tighten them from a model yet.
  auto r = run(doublePendulum("simulator.timeStep := 0.01; simulator.endTime := 10"), "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  double e0 = column(*r, "#0.1", "E")[1];
  EXPECT_LT(energyDrift(*r), 1e-4 * std::fabs(e0)) << energyDrift(*r);
}

TEST(SymEngine, RiceWristConservesEnergy) {
  std::string text = readFile(std::string(ACUMEN_SOURCE_DIR) + "/examples/lagrange_ricewrist.acm");
  ASSERT_FALSE(text.empty());
  auto coarse = run(text);
  auto fine = run(withSettings(text, "simulator.timeStep := 0.0005;"));
  ASSERT_EQ(coarse->status, sim::RunStatus::Finished) << coarse->errorText() << coarse->diagText();
  ASSERT_EQ(fine->status, sim::RunStatus::Finished) << fine->errorText();
  double e0 = column(*coarse, "#0.1", "E")[1];
  double dc = energyDrift(*coarse), df = energyDrift(*fine);
  EXPECT_LT(dc, 0.01 * std::fabs(e0)) << "E0 " << e0;
  EXPECT_GT(dc / df, 1.6) << dc << " " << df;
  EXPECT_LT(dc / df, 2.6) << dc << " " << df;
  auto precise = run(withSettings(text, "simulator.timeStep := 0.01;"), "dopri45");
  ASSERT_EQ(precise->status, sim::RunStatus::Finished) << precise->errorText();
  EXPECT_LT(energyDrift(*precise), 1e-4 * std::fabs(e0)) << energyDrift(*precise);
}

// Issue 15: with tight tolerances the derived equations conserve energy to 1e-8 relative
// over 10 s (the derived right-hand side is exact up to rounding; dopri45's error is what
// is left).
TEST(SymEngine, DoublePendulumConservesEnergyTo1e8WithTightDopri45) {
  auto r = run(doublePendulum("simulator.timeStep := 0.01; simulator.endTime := 10; "
                              "simulator.relTol := 1.0e-12"),
               "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  double e0 = column(*r, "#0.1", "E")[1];
  EXPECT_LT(energyDrift(*r), 1e-8 * std::fabs(e0)) << energyDrift(*r) << " E0 " << e0;
  auto a = column(*r, "#0.1", "a");
  EXPECT_GT(std::fabs(a.back() - a[1]), 0.01);  // it does move
}

TEST(SymEngine, RiceWristConservesEnergyTo1e8WithTightDopri45) {
  std::string text = readFile(std::string(ACUMEN_SOURCE_DIR) + "/examples/lagrange_ricewrist.acm");
  ASSERT_FALSE(text.empty());
  auto r = run(withSettings(text, "simulator.timeStep := 0.01; simulator.relTol := 1.0e-12;"),
               "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto E = column(*r, "#0.1", "E");
  ASSERT_GT(E.size(), 900u);  // 10 s at 0.01
  double e0 = E[1];
  EXPECT_LT(energyDrift(*r), 1e-8 * std::fabs(e0)) << energyDrift(*r) << " E0 " << e0;
}

TEST(SymEngine, SingularSystemIsARunTimeErrorAtItsTime) {
  // The coefficient of x'' is 1 - t: singular when the local clock t reaches 1.
  auto r = run(R"(
class Main(simulator)
  private t := 0; t' := 1; x := 0; x' := 0; x'' := 0 end
  simulator.timeStep := 0.25;
  implicit x''
    (1 - t)*x'' = 1
  end
end
)");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  ASSERT_NE(r->sim->error(), nullptr);
  EXPECT_NE(r->errorText().find("implicit equations are singular at time 1"), std::string::npos)
      << r->errorText();
  EXPECT_GE(r->trace.rowCount(), 4u);  // the rows before the error are kept
}

TEST(SymEngine, TheLagrangeExamplesRunAndAnimate) {
  for (const char* name :
       {"lagrange_pendulum", "lagrange_double_pendulum", "lagrange_rod", "lagrange_ricewrist"}) {
    std::string text = readFile(std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name + ".acm");
    ASSERT_FALSE(text.empty()) << name;
    sim::SimulationOptions opts;
    opts.endTime = 2;
    auto r = run(text, "traditional", opts);
    EXPECT_EQ(r->status, sim::RunStatus::Finished)
        << name << ": " << r->errorText() << r->diagText();
    Value scene = r->field("#0.1", "_3D");
    EXPECT_EQ(scene.kind(), ValueKind::Vector) << name;
  }
}

TEST(SymEngine, SinglePendulumMatchesTheExplicitForm) {
  std::string text = readFile(std::string(ACUMEN_SOURCE_DIR) + "/examples/lagrange_pendulum.acm");
  auto r = run(text);
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText();
  // Period of a pendulum of amplitude pi/3: 2*pi*sqrt(l/g) * 1.07318 (elliptic integral).
  auto a = column(*r, "#0.1", "a");
  auto t = [&](size_t i) { return 0.001 * static_cast<double>(i); };
  std::vector<double> ups;  // times of upward zero crossings
  for (size_t i = 2; i < a.size(); ++i) {
    if (a[i - 1] < 0 && a[i] >= 0) ups.push_back(t(i));
  }
  ASSERT_GE(ups.size(), 3u);
  double period = (ups.back() - ups.front()) / static_cast<double>(ups.size() - 1);
  EXPECT_NEAR(period, 2 * M_PI * std::sqrt(1 / 9.81) * 1.0731820, 2e-3);
}
