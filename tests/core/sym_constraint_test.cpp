// Issue 15 items 4-6: `lagrange ... subject to` (holonomic constraints with multipliers and
// Baumgarte stabilisation) and `dissipation R` (Rayleigh), checked against physics: the
// Cartesian pendulum against the angle form and the rod tension, the constraint residual and
// the energy over 10 s under dopri45, the damped pendulum against its closed form and the
// energy lost against the integral of 2R; and every bad input as a positioned error.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "tests/core/sim_helpers.h"

using namespace acumen;
using namespace acumen::testing;

namespace {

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

std::string example(const std::string& name) {
  return readFile(std::string(ACUMEN_SOURCE_DIR) + "/examples/" + name + ".acm");
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

const char* kTight =
    "simulator.timeStep := 0.01; simulator.relTol := 1.0e-12; simulator.absTol := 1.0e-12;";

// "line:col" of the run-time error, or of the first diagnostic.
std::string where(const Run& r) {
  const Diagnostic* d = r.sim && r.sim->error() ? r.sim->error() : nullptr;
  if (!d && !r.diags.all().empty()) d = &r.diags.all().front();
  if (!d) return "";
  LineCol lc = r.file->lineCol(d->range.begin);
  return std::to_string(lc.line) + ":" + std::to_string(lc.column);
}

// The same pendulum twice: in Cartesian coordinates with a constraint (#0.1) and by its angle
// (#0.2), started at the same angle. The constraint is scaled so that lambda1 is the tension.
const char* kTwoPendulums = R"(
class Cartesian(m, l, a0)
  private
    x := l*sin(a0); x' := 0; x'' := 0; z := -l*cos(a0); z' := 0; z'' := 0;
    g := 9.81; L := 0; E := 0
  end
  L = 0.5*m*(x'^2 + z'^2) - m*g*z;
  lagrange L over x, z subject to (x^2 + z^2 - l^2)/(2*l);
  E = 0.5*m*(x'^2 + z'^2) + m*g*z
end
class Angle(m, l, a0)
  private a := a0; a' := 0; a'' := 0; g := 9.81; L := 0 end
  L = 0.5*m*(l*a')^2 + m*g*l*cos(a);
  lagrange L over a
end
class Main(simulator)
  private p := create Cartesian(2, 1.5, 2.5); q := create Angle(2, 1.5, 2.5) end
  SETTINGS
  simulator.endTime := 10
end
)";

TEST(SymConstraint, CartesianPendulumMatchesTheAngleFormAndTheTension) {
  auto r = run(replaced(kTwoPendulums, "SETTINGS", kTight), "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto x = column(*r, "#0.1", "x"), z = column(*r, "#0.1", "z"),
       lam = column(*r, "#0.1", "lambda1");
  auto xd = column(*r, "#0.1", "x'"), zd = column(*r, "#0.1", "z'"), E = column(*r, "#0.1", "E");
  auto a = column(*r, "#0.2", "a"), ad = column(*r, "#0.2", "a'");
  ASSERT_GT(x.size(), 1000u);
  const double m = 2, l = 1.5, g = 9.81;
  double worstPos = 0, worstRes = 0, worstE = 0, worstT = 0, worstVel = 0;
  for (size_t i = 1; i < x.size(); ++i) {
    worstPos = std::max(
        {worstPos, std::fabs(x[i] - l * std::sin(a[i])), std::fabs(z[i] + l * std::cos(a[i]))});
    worstVel = std::max(worstVel, std::fabs(xd[i] - l * std::cos(a[i]) * ad[i]));
    worstRes = std::max(worstRes, std::fabs(std::sqrt(x[i] * x[i] + z[i] * z[i]) - l));
    worstE = std::max(worstE, std::fabs(E[i] - E[1]));
    // the rod tension m (g cos(a) + l a'^2)
    worstT = std::max(worstT, std::fabs(lam[i] - m * (g * std::cos(a[i]) + l * ad[i] * ad[i])));
  }
  EXPECT_LT(worstPos, 1e-8);
  EXPECT_LT(worstVel, 1e-8);
  EXPECT_LT(worstRes, 1e-8);
  EXPECT_LT(worstE, 1e-8 * std::fabs(E[1])) << "E0 " << E[1];
  EXPECT_LT(worstT, 1e-8 * m * g);
  // It swings through the bottom (the tension is largest there), over 10 s.
  EXPECT_GT(*std::max_element(lam.begin() + 1, lam.end()), 3 * m * g);
}

TEST(SymConstraint, BaumgartePullsADriftBackUnderEuler) {
  // Semi-implicit Euler at h = 0.001 drifts off the circle at first order; the stabilisation
  // keeps the residual bounded (it does not grow over the run) and small.
  auto r = run(replaced(kTwoPendulums, "SETTINGS", "simulator.timeStep := 0.001;"));
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto x = column(*r, "#0.1", "x"), z = column(*r, "#0.1", "z");
  double firstHalf = 0, secondHalf = 0;
  for (size_t i = 1; i < x.size(); ++i) {
    double res = std::fabs(std::sqrt(x[i] * x[i] + z[i] * z[i]) - 1.5);
    (i < x.size() / 2 ? firstHalf : secondHalf) =
        std::max(i < x.size() / 2 ? firstHalf : secondHalf, res);
  }
  EXPECT_LT(firstHalf, 5e-3);
  EXPECT_LT(secondHalf, 1.5 * firstHalf) << firstHalf;
}

TEST(SymConstraint, TheConstrainedExamplesRunAndAnimate) {
  for (const char* name : {"lagrange_cartesian_pendulum", "lagrange_slider_crank",
                           "lagrange_damped_pendulum", "lagrange_bead_hoop"}) {
    std::string text = example(name);
    ASSERT_FALSE(text.empty()) << name;
    sim::SimulationOptions opts;
    opts.endTime = 2;
    auto r = run(text, "traditional", opts);
    EXPECT_EQ(r->status, sim::RunStatus::Finished)
        << name << ": " << r->errorText() << r->diagText();
    EXPECT_EQ(r->field("#0.1", "_3D").kind(), ValueKind::Vector) << name;
  }
}

TEST(SymConstraint, SliderCrankKeepsItsLoopClosedAndItsEnergy) {
  auto r = run(replaced(example("lagrange_slider_crank"), "simulator.timeStep := 0.001;", kTight),
               "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto a = column(*r, "#0.1", "a"), b = column(*r, "#0.1", "b"), s = column(*r, "#0.1", "s");
  auto E = column(*r, "#0.1", "E");
  ASSERT_GT(a.size(), 1000u);
  const double l1 = 0.5, l2 = 1.5;
  double worstRes = 0, worstE = 0;
  for (size_t i = 1; i < a.size(); ++i) {
    worstRes = std::max({worstRes, std::fabs(l1 * std::cos(a[i]) + l2 * std::cos(b[i]) - s[i]),
                         std::fabs(l1 * std::sin(a[i]) - l2 * std::sin(b[i]))});
    worstE = std::max(worstE, std::fabs(E[i] - E[1]));
  }
  EXPECT_LT(worstRes, 1e-8);
  EXPECT_NEAR(E[1], 12.1, 1e-8);  // 9 (flywheel) + 0.45 + 0.15 (rod) + 2.5 (spring)
  EXPECT_LT(worstE, 1e-8 * E[1]);
  EXPECT_GT(a.back(), 6 * M_PI);  // the crank goes round several times
}

// A rheonomic constraint: the bead on the spinning hoop against its reduced equation
// a'' = sin(a) (W^2 cos(a) - g/R), integrated beside it (#0.2).
TEST(SymConstraint, BeadOnASpinningHoopMatchesItsReducedEquation) {
  std::string text =
      replaced(example("lagrange_bead_hoop"), "simulator.timeStep := 0.001;", kTight);
  text = replaced(text, "create BeadOnHoop(0.1, 0.5, 6, 0.5) end",
                  "create BeadOnHoop(0.1, 0.5, 6, 0.5); r := create Reduced(0.5, 6, 0.5) end");
  text += R"(
class Reduced(R, W, a0)
  private a := a0; a' := 0; a'' := 0; g := 9.81 end
  a'' = sin(a)*(W^2*cos(a) - g/R)
end
)";
  auto r = run(text, "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto a = column(*r, "#0.1", "a"), ref = column(*r, "#0.2", "a");
  auto x = column(*r, "#0.1", "x"), y = column(*r, "#0.1", "y"), z = column(*r, "#0.1", "z");
  auto phi = column(*r, "#0.1", "phi");
  double worst = 0, worstRes = 0, top = 0;
  for (size_t i = 1; i < a.size(); ++i) {
    worst = std::max(worst, std::fabs(a[i] - ref[i]));
    worstRes = std::max({worstRes, std::fabs(x[i] * std::sin(phi[i]) - y[i] * std::cos(phi[i])),
                         std::fabs(x[i] * x[i] + y[i] * y[i] + z[i] * z[i] - 0.25)});
    top = std::max(top, a[i]);
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_LT(worstRes, 1e-8);
  // W^2 = 36 > g/R = 19.62: the bead leaves the bottom and swings about acos(g/(R W^2)) = 0.996
  EXPECT_GT(top, 1.3);
}

// ---- dissipation

// A pendulum linearised (V = m g l a^2 / 2, so that the closed form is exact) with viscous
// damping R = c a'^2 / 2: m l^2 a'' + c a' + m g l a = 0.
TEST(SymDissipation, DampedPendulumMatchesItsClosedForm) {
  auto r = run(std::string(R"(
class P(m, l, c, a0)
  private a := a0; a' := 0; a'' := 0; g := 9.81; L := 0 end
  L = 0.5*m*(l*a')^2 - 0.5*m*g*l*a^2;
  lagrange L over a dissipation 0.5*c*a'^2
end
class Main(simulator)
  private p := create P(2, 1.5, 1.2, 0.3) end
  )") + kTight + R"(
  simulator.endTime := 10
end
)",
               "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto a = column(*r, "#0.1", "a"), t = column(*r, "#0.0", "time");
  const double m = 2, l = 1.5, c = 1.2, g = 9.81, a0 = 0.3;
  double sigma = c / (2 * m * l * l), wd = std::sqrt(g / l - sigma * sigma);
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double exact =
        a0 * std::exp(-sigma * t[i]) * (std::cos(wd * t[i]) + sigma / wd * std::sin(wd * t[i]));
    worst = std::max(worst, std::fabs(a[i] - exact));
  }
  EXPECT_LT(worst, 1e-9 * a0);
  EXPECT_LT(std::fabs(a.back()), 0.3 * a0);  // it has decayed (exp(-sigma 10) = 0.26)
}

// The full pendulum with R = c (l a')^2 / 2: dE/dt = -2R, so E(t) + W(t) = E(0) where W
// integrates the dissipated power 2R.
TEST(SymDissipation, EnergyLossMatchesTheDissipatedPower) {
  auto r = run(std::string(R"(
class P(m, l, c, a0)
  private
    a := a0; a' := 0; a'' := 0; g := 9.81; L := 0; R := 0; E := 0; W := 0; W' := 0
  end
  L = 0.5*m*(l*a')^2 + m*g*l*cos(a);
  R = 0.5*c*(l*a')^2;
  lagrange L over a dissipation R;
  E = 0.5*m*(l*a')^2 - m*g*l*cos(a);
  W' = 2*R
end
class Main(simulator)
  private p := create P(1, 1, 0.3, 2.8) end
  )") + kTight + R"(
  simulator.endTime := 10
end
)",
               "dopri45");
  ASSERT_EQ(r->status, sim::RunStatus::Finished) << r->errorText() << r->diagText();
  auto E = column(*r, "#0.1", "E"), W = column(*r, "#0.1", "W");
  double E0 = E[1] + W[1], worst = 0;  // row 0 holds the initial E := 0
  for (size_t i = 1; i < E.size(); ++i) worst = std::max(worst, std::fabs(E[i] + W[i] - E0));
  EXPECT_GT(W.back(), 0.5 * std::fabs(E0 + 9.81));  // most of the swing energy is gone
  EXPECT_LT(worst, 1e-8 * std::fabs(E0)) << "E0 " << E0;
}

// ---- bad input (item 6): static errors with their position

const char* kTemplate = R"(
class P(l)
  private x := 0.6; x' := 0; x'' := 0; z := -0.8; z' := 0; z'' := 0; L := 0; k := 0 end
  L = 0.5*(x'^2 + z'^2) - 9.81*z;
  lagrange L over x, z subject to CONSTRAINTS
end
class Main(simulator)
  private p := create P(1) end
  simulator.timeStep := 0.25
end
)";

std::unique_ptr<Run> withConstraints(const std::string& cs) {
  return compileOnly(replaced(kTemplate, "CONSTRAINTS", cs));
}

TEST(SymConstraintErrors, AConstraintWithoutACoordinate) {
  auto r = withConstraints("x^2 + z^2 - l^2, l - k");
  EXPECT_FALSE(r->model);
  EXPECT_NE(r->diagText().find("constraint 2 does not depend on any coordinate (x, z)"),
            std::string::npos)
      << r->diagText();
  EXPECT_EQ(where(*r), "5:52") << r->diagText();
}

TEST(SymConstraintErrors, ANonDifferentiableConstraint) {
  auto r = withConstraints("floor(x) + z");
  EXPECT_FALSE(r->model);
  EXPECT_NE(r->diagText().find("cannot differentiate floor(x)"), std::string::npos)
      << r->diagText();
  EXPECT_EQ(where(*r), "5:35") << r->diagText();
}

TEST(SymConstraintErrors, AConstraintOnAVelocity) {
  auto r = withConstraints("x' - z");
  EXPECT_FALSE(r->model);
  EXPECT_NE(r->diagText().find("constraint 1 depends on the velocity x'"), std::string::npos)
      << r->diagText();
}

TEST(SymConstraintErrors, MoreConstraintsThanCoordinates) {
  auto r = withConstraints("x^2 + z^2 - 1, x - 0.6, z + 0.8");
  EXPECT_FALSE(r->model);
  EXPECT_NE(r->diagText().find("3 constraints but only 2 coordinates"), std::string::npos)
      << r->diagText();
  EXPECT_EQ(where(*r), "5:35") << r->diagText();
}

TEST(SymConstraintErrors, AMultiplierFieldAssignedElsewhere) {
  auto r = compileOnly(replaced(replaced(kTemplate, "CONSTRAINTS", "x^2 + z^2 - 1"), "L = 0.5",
                                "lambda1 = 0; L = 0.5"));
  EXPECT_FALSE(r->model);
  EXPECT_NE(r->diagText().find("lambda1 receives the multiplier of constraint 1"),
            std::string::npos)
      << r->diagText();
}

// ---- bad input found at the start of the run, and during it

std::unique_ptr<Run> runWith(const std::string& cs, const std::string& inits = "") {
  std::string text = replaced(kTemplate, "CONSTRAINTS", cs);
  if (!inits.empty()) text = replaced(text, "x := 0.6; x' := 0;", inits);
  return run(text);
}

TEST(SymConstraintErrors, InitialValuesThatViolateAConstraint) {
  auto r = runWith("x^2 + z^2 - l^2", "x := 0.5; x' := 0;");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(
      r->errorText().find("the initial values violate constraint 1: its residual is -0.1099999"),
      std::string::npos)
      << r->errorText();
  EXPECT_EQ(where(*r), "5:35");
}

TEST(SymConstraintErrors, InitialVelocitiesThatViolateAConstraint) {
  auto r = runWith("x^2 + z^2 - l^2", "x := 0.6; x' := 1;");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("the initial velocities violate constraint 1: its rate of change "
                                "J q' is 1.2"),
            std::string::npos)
      << r->errorText();
}

TEST(SymConstraintErrors, RedundantConstraintsAreNamed) {
  auto r = runWith("x^2 + z^2 - l^2, 2*(x^2 + z^2) - 2");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("constraint 2 is redundant at the initial values: its gradient is "
                                "a combination of constraint 1 (the constraint Jacobian has rank "
                                "1 < 2)"),
            std::string::npos)
      << r->errorText();
  EXPECT_EQ(where(*r), "5:52");
  EXPECT_LE(r->trace.rowCount(), 1u);  // stopped at its first evaluation
}

TEST(SymConstraintErrors, AConstraintWithAZeroGradientAtTheStart) {
  auto r = runWith("x^2", "x := 0; x' := 0;");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("constraint 1 has a zero gradient at the initial values"),
            std::string::npos)
      << r->errorText();
}

TEST(SymConstraintErrors, ASystemThatBecomesSingularStopsWithItsRows) {
  // A point on the line z = 0 (c = x*z), gliding at x' = 1 from x = -1: at x = 0 the gradient
  // (z, x) vanishes and the multiplier is undetermined. Time steps of 0.25 hit x = 0 exactly.
  auto r = run(R"(
class P()
  private x := -1; x' := 1; x'' := 0; z := 0; z' := 0; z'' := 0; L := 0 end
  L = 0.5*(x'^2 + z'^2);
  lagrange L over x, z subject to x*z
end
class Main(simulator)
  private p := create P() end
  simulator.timeStep := 0.25
end
)");
  EXPECT_EQ(r->status, sim::RunStatus::Error);
  EXPECT_NE(r->errorText().find("the constrained lagrange equations are singular at time 1"),
            std::string::npos)
      << r->errorText();
  EXPECT_GE(r->trace.rowCount(), 4u);  // the rows before the error are kept
}

}  // namespace
