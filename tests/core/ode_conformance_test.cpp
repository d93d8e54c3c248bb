// One conformance suite for every integrator (Drake style): each TYPED_TEST runs against
// euler (the reference fixed-step method), rk4, dopri45 run with a fixed step, dopri45
// adaptive, and bdf (CVODE). Where a property does not apply to a method (an observed order
// for a variable-order method, a stiff problem for an explicit one) the test says so by
// skipping with the reason.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "core/sim/ode_driver.h"
#include "core/sim/ode_integrator.h"

namespace acumen::sim {
namespace {

// ---- the solvers under test ------------------------------------------------------------

struct EulerSolver {
  static constexpr const char* id = "euler";
  static constexpr bool adaptive = false;
  static constexpr int order = 1;        // nominal order, observed when halving h
  static constexpr int exactDegree = 1;  // polynomial solutions reproduced to rounding
  static constexpr bool stiff = false;
  static constexpr double referenceStep = 1e-5;  // for the "agrees with reference" test
  static constexpr double referenceTol = 1e-3;
  static constexpr double impactTol = 0;  // not checked: linear dense output
};
struct Rk4Solver {
  static constexpr const char* id = "rk4";
  static constexpr bool adaptive = false;
  static constexpr int order = 4;
  static constexpr int exactDegree = 4;
  static constexpr bool stiff = false;
  static constexpr double referenceStep = 1e-3;
  static constexpr double referenceTol = 1e-9;
  static constexpr double impactTol = 1e-9;  // the ball's parabola is inside its exactness
};
struct Dopri45FixedSolver {
  static constexpr const char* id = "dopri45";
  static constexpr bool adaptive = false;
  static constexpr int order = 5;
  static constexpr int exactDegree = 5;
  static constexpr bool stiff = false;
  static constexpr double referenceStep = 1e-2;
  static constexpr double referenceTol = 1e-9;
  static constexpr double impactTol = 1e-9;
};
struct Dopri45Solver {
  static constexpr const char* id = "dopri45";
  static constexpr bool adaptive = true;
  static constexpr int order = 0;  // adaptive: the step is not ours to halve
  static constexpr int exactDegree = 5;
  static constexpr bool stiff = false;
  static constexpr double referenceStep = 0;
  static constexpr double referenceTol = 1e-6;  // at relTol 1e-8 over ~10 units of time
  static constexpr double impactTol = 1e-9;
};
struct BdfSolver {
  static constexpr const char* id = "bdf";
  static constexpr bool adaptive = true;
  static constexpr int order = 0;  // variable order 1..5
  static constexpr int exactDegree = 1;
  static constexpr bool stiff = true;
  static constexpr double referenceStep = 0;
  static constexpr double referenceTol = 1e-4;  // BDF's global error runs ahead of relTol
  static constexpr double impactTol = 1e-5;
};

// ---- test systems ----------------------------------------------------------------------

// y_0' = 1, y_k' = y_(k-1): the solution y_k = t^(k+1) / (k+1)! is a polynomial of degree k+1.
class Chain final : public OdeSystem {
 public:
  explicit Chain(std::size_t n) : n_(n) {}
  std::size_t size() const override { return n_; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = 1;
    for (std::size_t k = 1; k < n_; ++k) f[k] = y[k - 1];
    return true;
  }

 private:
  std::size_t n_;
};

// y' = p t^(p-1) (non-autonomous): y = t^p, a quadrature of degree p - 1.
class Monomial final : public OdeSystem {
 public:
  explicit Monomial(int p) : p_(p) {}
  std::size_t size() const override { return 1; }
  bool derivative(double t, const double*, double* f) override {
    f[0] = p_ * std::pow(t, p_ - 1);
    return true;
  }

 private:
  int p_;
};

class Oscillator final : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = -y[0];
    return true;
  }
};

class VanDerPol final : public OdeSystem {
 public:
  explicit VanDerPol(double mu, bool zeroEvent = false) : mu_(mu), zeroEvent_(zeroEvent) {}
  std::size_t size() const override { return 2; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = mu_ * (1 - y[0] * y[0]) * y[1] - y[0];
    return true;
  }
  std::size_t eventCount() const override { return zeroEvent_ ? 1 : 0; }
  bool events(double, const double* y, double* g) override {
    g[0] = y[0];
    return true;
  }

 private:
  double mu_;
  bool zeroEvent_;
};

class Robertson final : public OdeSystem {
 public:
  std::size_t size() const override { return 3; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = -0.04 * y[0] + 1e4 * y[1] * y[2];
    f[2] = 3e7 * y[1] * y[1];
    f[1] = -f[0] - f[2];
    return true;
  }
};

// h' = v, v' = -g; the guard `h < 0 && h' < 0` gives two zero-crossing functions, one per
// relational atom, as the semantics adapters do.
class Ball final : public OdeSystem {
 public:
  static constexpr double g = 9.81;
  std::size_t size() const override { return 2; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = y[1];
    f[1] = -g;
    return true;
  }
  std::size_t eventCount() const override { return 2; }
  bool events(double, const double* y, double* gv) override {
    gv[0] = y[0];
    gv[1] = y[1];
    return true;
  }
  std::string variableName(std::size_t i) const override { return i == 0 ? "ball.h" : "ball.v"; }
  std::string eventName(std::size_t i) const override {
    return i == 0 ? "`h < 0` in the guard at ball.acm:4" : "`h' < 0` in the guard at ball.acm:4";
  }
};

// y' = y^2, y(0) = 1 blows up at t = 1.
class BlowUp final : public OdeSystem {
 public:
  std::size_t size() const override { return 1; }
  bool derivative(double, const double* y, double* f) override {
    f[0] = y[0] * y[0];
    return true;
  }
  std::string variableName(std::size_t) const override { return "blowup.y"; }
};

// ---- helpers -----------------------------------------------------------------------------

struct Sample {
  double t;
  std::vector<double> y;
};

// A discrete phase: returns true when it changed y.
using Discrete = std::function<bool(double t, std::vector<double>& y)>;

struct RunResult {
  Advance last = Advance::Reached;
  double t = 0;
  std::vector<double> y;
  std::string error;
  OdeStats stats;
  std::vector<Sample> samples;
  std::vector<Sample> eventStates;  // the states handed to the discrete phase
};

template <typename S>
OdeOptions optionsFor(double h, double relTol = 1e-8, double absTol = 1e-10) {
  OdeOptions o;
  o.fixedStep = h;
  o.adaptive = S::adaptive;
  o.relTol = relTol;
  o.absTol = absTol;
  return o;
}

template <typename S>
RunResult run(OdeSystem& sys, std::vector<double> y0, double tEnd, const OdeOptions& o,
              double outputStep = 0, const Discrete& discrete = {}, EventPolicy policy = {}) {
  auto integrator = makeOdeIntegrator(S::id, o);
  EXPECT_TRUE(integrator);
  OdeDriver driver(*integrator, policy);
  RunResult r;
  std::vector<double> y = y0;
  double t = 0;
  if (!driver.start(sys, t, y.data())) {
    r.last = Advance::Error;
    r.error = driver.error();
    return r;
  }
  for (;;) {
    r.last = driver.advance(tEnd, outputStep, true, false);
    t = driver.t();
    y.assign(driver.y(), driver.y() + sys.size());
    if (r.last == Advance::Sample) {
      r.samples.push_back({t, y});
      continue;
    }
    if (r.last != Advance::Event) break;
    r.eventStates.push_back({t, y});
    if (discrete) discrete(t, y);
    if (!driver.start(sys, t, y.data())) {
      r.last = Advance::Error;
      break;
    }
  }
  r.t = t;
  r.y = y;
  r.error = driver.error();
  r.stats = driver.stats();
  return r;
}

double factorial(int k) {
  return k <= 1 ? 1.0 : k * factorial(k - 1);
}

template <typename S>
class OdeConformance : public ::testing::Test {};

using Solvers =
    ::testing::Types<EulerSolver, Rk4Solver, Dopri45FixedSolver, Dopri45Solver, BdfSolver>;
class SolverNames {
 public:
  template <typename T>
  static std::string GetName(int) {
    return std::string(T::id) + (T::adaptive ? "" : "_fixed");
  }
};
TYPED_TEST_SUITE(OdeConformance, Solvers, SolverNames);

// ---- exactness ---------------------------------------------------------------------------

// A method of order p reproduces polynomial solutions of degree <= p up to rounding, for the
// autonomous chain (the truncated exponential of a nilpotent matrix) and for quadratures.
TYPED_TEST(OdeConformance, ExactOnPolynomialsUpToItsOrder) {
  using S = TypeParam;
  const int degree = S::exactDegree;
  Chain chain(degree);
  const double tEnd = 2.0;
  RunResult r =
      run<S>(chain, std::vector<double>(degree, 0.0), tEnd, optionsFor<S>(0.1, 1e-6, 1e-9));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  ASSERT_EQ(r.t, tEnd);
  for (int k = 0; k < degree; ++k) {
    const double exact = std::pow(tEnd, k + 1) / factorial(k + 1);
    EXPECT_NEAR(r.y[k], exact, 1e-12 * std::max(1.0, exact)) << "degree " << k + 1;
  }
  Monomial mono(degree);
  r = run<S>(mono, {0.0}, tEnd, optionsFor<S>(0.1, 1e-6, 1e-9));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  const double exact = std::pow(tEnd, degree);
  EXPECT_NEAR(r.y[0], exact, 1e-12 * exact);
}

// One degree more is not reproduced by the fixed-step methods: the exactness test above can
// fail, and the order claimed is not too high.
TYPED_TEST(OdeConformance, NotExactBeyondItsOrder) {
  using S = TypeParam;
  if constexpr (S::adaptive) GTEST_SKIP() << "an adaptive method controls its error instead";
  Chain chain(S::exactDegree + 1);
  RunResult r =
      run<S>(chain, std::vector<double>(S::exactDegree + 1, 0.0), 2.0, optionsFor<S>(0.1));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  const double exact = std::pow(2.0, S::exactDegree + 1) / factorial(S::exactDegree + 1);
  EXPECT_GT(std::abs(r.y[S::exactDegree] - exact), 1e-10);
}

// ---- order of convergence ----------------------------------------------------------------

// Global error at t = 4 of x'' = -x with h and h/2: log2 of the ratio is the order (+-0.2).
TYPED_TEST(OdeConformance, ObservedOrderWhenHalvingStep) {
  using S = TypeParam;
  if constexpr (S::order == 0) GTEST_SKIP() << "adaptive, variable step: no step to halve";
  Oscillator osc;
  const double tEnd = 4.0;
  auto errorAt = [&](double h) {
    RunResult r = run<S>(osc, {1.0, 0.0}, tEnd, optionsFor<S>(h));
    EXPECT_EQ(r.last, Advance::Reached) << r.error;
    return std::hypot(r.y[0] - std::cos(tEnd), r.y[1] + std::sin(tEnd));
  };
  const double h = S::order == 1 ? 0.01 : (S::order == 4 ? 0.1 : 0.2);
  const double e1 = errorAt(h), e2 = errorAt(h / 2), e3 = errorAt(h / 4);
  EXPECT_NEAR(std::log2(e1 / e2), S::order, 0.2) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), S::order, 0.2) << e2 << " " << e3;
}

// Adaptive methods: the error follows the tolerance (tolerance proportionality).
TYPED_TEST(OdeConformance, ErrorFollowsTolerance) {
  using S = TypeParam;
  if constexpr (!S::adaptive) GTEST_SKIP() << "fixed step: see ObservedOrderWhenHalvingStep";
  Oscillator osc;
  const double tEnd = 10.0;
  auto errorAt = [&](double tol) {
    RunResult r = run<S>(osc, {1.0, 0.0}, tEnd, optionsFor<S>(0, tol, tol * 1e-3));
    EXPECT_EQ(r.last, Advance::Reached) << r.error;
    return std::hypot(r.y[0] - std::cos(tEnd), r.y[1] + std::sin(tEnd));
  };
  const double eLoose = errorAt(1e-5), eTight = errorAt(1e-9);
  EXPECT_LT(eLoose, 1e-5 * 1000);  // global error within a few hundred local tolerances
  EXPECT_LT(eTight, 1e-9 * 1000);
  EXPECT_GT(eLoose / eTight, 100.0);  // 4 decades of tolerance give at least 2 of accuracy
}

// ---- agreement with a reference ------------------------------------------------------------

// Van der Pol (mu = 1) to t = 10 against rk4 with h = 1e-4 (global error ~1e-14).
TYPED_TEST(OdeConformance, AgreesWithTinyFixedStepReference) {
  using S = TypeParam;
  VanDerPol vdp(1.0);
  OdeOptions ref;
  ref.fixedStep = 1e-4;
  RunResult reference = run<Rk4Solver>(vdp, {2.0, 0.0}, 10.0, ref);
  ASSERT_EQ(reference.last, Advance::Reached);
  RunResult r = run<S>(vdp, {2.0, 0.0}, 10.0, optionsFor<S>(S::referenceStep, 1e-8, 1e-10));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  EXPECT_EQ(r.t, 10.0);
  EXPECT_NEAR(r.y[0], reference.y[0], S::referenceTol);
  EXPECT_NEAR(r.y[1], reference.y[1], S::referenceTol * 5);
}

// Output rows at every multiple of the output step strictly inside the run, the run ending
// exactly at tEnd (not a multiple), and the dense output accurate there.
TYPED_TEST(OdeConformance, SamplesOnGridAndEndsExactly) {
  using S = TypeParam;
  Oscillator osc;
  const double tEnd = 1.05;
  RunResult r = run<S>(osc, {1.0, 0.0}, tEnd, optionsFor<S>(S::adaptive ? 0.01 : 0.001), 0.1);
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  EXPECT_EQ(r.t, tEnd);
  ASSERT_EQ(r.samples.size(), 10u);
  const double tol = S::order == 1 ? 1e-3 : 1e-6;
  for (std::size_t k = 0; k < r.samples.size(); ++k) {
    EXPECT_EQ(r.samples[k].t, static_cast<double>(k + 1) * 0.1);
    EXPECT_NEAR(r.samples[k].y[0], std::cos(r.samples[k].t), tol) << "at " << r.samples[k].t;
  }
  EXPECT_NEAR(r.y[0], std::cos(tEnd), tol);
}

// ---- energy ----------------------------------------------------------------------------------

// x'' = -x for 10 periods. Explicit Euler multiplies the energy by exactly (1 + h^2) per step;
// the others keep it within a bound set by their accuracy.
TYPED_TEST(OdeConformance, HarmonicOscillatorEnergy) {
  using S = TypeParam;
  Oscillator osc;
  const double tEnd = 20 * std::numbers::pi;
  const double h = S::order == 1 ? 1e-3 : 0.01;
  RunResult r = run<S>(osc, {1.0, 0.0}, tEnd, optionsFor<S>(h, 1e-8, 1e-10));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  const double energy = 0.5 * (r.y[0] * r.y[0] + r.y[1] * r.y[1]);
  if constexpr (S::order == 1) {
    const double steps = std::ceil(tEnd / h - 1e-9);
    EXPECT_NEAR(energy / 0.5, std::pow(1 + h * h, steps), 1e-3);
  } else if constexpr (!S::adaptive) {
    // rk4's energy error per step is h^6/72; dopri's is smaller still.
    EXPECT_NEAR(energy, 0.5, tEnd / h * std::pow(h, 6) / 72 * 2);
  } else {
    // Global error within ~100 local tolerances per period (BDF also damps a little).
    EXPECT_NEAR(energy, 0.5, 100 * 1e-8 * 10);
  }
}

// ---- events ----------------------------------------------------------------------------------

constexpr double kDrop = 5.0;

// Impact k (k = 0, 1, ...) of a ball dropped from kDrop with restitution e.
double impactTime(int k, double e) {
  const double t1 = std::sqrt(2 * kDrop / Ball::g), v1 = Ball::g * t1;
  double t = t1;
  for (int i = 1; i <= k; ++i) t += 2 * std::pow(e, i) * v1 / Ball::g;
  return t;
}

Discrete bounce(double e, std::vector<double>* impacts) {
  return [e, impacts](double t, std::vector<double>& y) {
    if (!(y[0] < 0 && y[1] < 0)) return false;  // the guard: h < 0 && h' < 0
    y[1] = -e * y[1];
    if (impacts) impacts->push_back(t);
    return true;
  };
}

TYPED_TEST(OdeConformance, BouncingBallImpactTimes) {
  using S = TypeParam;
  if constexpr (S::impactTol == 0) GTEST_SKIP() << "linear dense output locates to O(h)";
  Ball ball;
  std::vector<double> impacts;
  // Restitution 0.8 accumulates at 9 t1 = 9.09 s; up to 8 s the location errors (1e-10 t per
  // impact, carried into the next flight) stay below 1e-9.
  const double e = 0.8, tEnd = 8.0;
  RunResult r =
      run<S>(ball, {kDrop, 0.0}, tEnd, optionsFor<S>(0.01, 1e-8, 1e-10), 0.01, bounce(e, &impacts));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  ASSERT_GE(impacts.size(), 5u);
  int k = 0;
  for (double t : impacts) {
    if (impactTime(k, e) > tEnd) break;
    EXPECT_NEAR(t, impactTime(k, e), S::impactTol) << "impact " << k;
    ++k;
  }
  EXPECT_EQ(static_cast<std::size_t>(k), impacts.size());
}

// The ball is never below the floor by more than the event tolerance allows: speed times the
// time tolerance, plus absTol.
TYPED_TEST(OdeConformance, BallNeverBelowFloorBeyondTolerance) {
  using S = TypeParam;
  Ball ball;
  RunResult r =
      run<S>(ball, {kDrop, 0.0}, 8.0, optionsFor<S>(0.01, 1e-8, 1e-10), 0.01, bounce(0.8, nullptr));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  const double vMax = std::sqrt(2 * Ball::g * kDrop);
  const double bound = vMax * EventPolicy{}.timeTolerance * 8.0 + 1e-10;
  double lowest = 0;
  for (const auto& s : r.samples) lowest = std::min(lowest, s.y[0]);
  for (const auto& s : r.eventStates) lowest = std::min(lowest, s.y[0]);
  EXPECT_GE(lowest, -bound);
  EXPECT_GE(r.eventStates.size(), 5u);
}

// Restitution 0.5: impacts accumulate at 3 t1. The run must end there with the chattering
// diagnostic naming the guard, not hang and not tunnel through the floor.
TYPED_TEST(OdeConformance, ZenoBallEndsWithChatteringMessage) {
  using S = TypeParam;
  if constexpr (S::impactTol == 0)
    GTEST_SKIP() << "first order: its velocity error g h per step keeps the ball bouncing";
  Ball ball;
  std::vector<double> impacts;
  RunResult r = run<S>(ball, {kDrop, 0.0}, 10.0, optionsFor<S>(0.01, 1e-8, 1e-10), 0.01,
                       bounce(0.5, &impacts));
  ASSERT_EQ(r.last, Advance::Error);
  EXPECT_NE(r.error.find("chattering"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("in the guard at ball.acm:4"), std::string::npos) << r.error;
  const double accumulation = 3 * std::sqrt(2 * kDrop / Ball::g);
  if constexpr (S::impactTol > 0) {
    EXPECT_NEAR(r.t, accumulation, 1e-4);
  }
  EXPECT_LT(r.t, accumulation + 0.05);
}

// Van der Pol mu = 1000 from (2, 0): the first zero of x is at half the relaxation period,
// T/2 with T = mu (3 - 2 ln 2) + 3 alpha mu^(-1/3) (alpha = 2.338, the first Airy zero).
TYPED_TEST(OdeConformance, StiffVanDerPol) {
  using S = TypeParam;
  if constexpr (!S::stiff) GTEST_SKIP() << "explicit method: mu = 1000 needs ~1e6 steps";
  const double mu = 1000;
  VanDerPol vdp(mu, true);
  RunResult r = run<S>(vdp, {2.0, 0.0}, 3000.0, optionsFor<S>(0, 1e-6, 1e-8));
  ASSERT_FALSE(r.eventStates.empty()) << r.error;
  const double period = mu * (3 - 2 * std::log(2.0)) + 3 * 2.338 * std::cbrt(1 / mu);
  EXPECT_NEAR(r.eventStates.front().t, period / 2, 0.002 * period);
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  EXPECT_EQ(r.t, 3000.0);
  EXPECT_LT(r.stats.steps, 3000);
  EXPECT_LT(r.stats.rhsEvals, 20000);
}

// Robertson's chemical kinetics to t = 40: reference values from Hairer & Wanner, mass
// conservation y1 + y2 + y3 = 1, and few steps (stiffness ratio ~1e11).
TYPED_TEST(OdeConformance, StiffRobertson) {
  using S = TypeParam;
  if constexpr (!S::stiff) GTEST_SKIP() << "explicit method: stiffness ratio ~1e11";
  Robertson rob;
  RunResult r = run<S>(rob, {1.0, 0.0, 0.0}, 40.0, optionsFor<S>(0, 1e-6, 1e-10));
  ASSERT_EQ(r.last, Advance::Reached) << r.error;
  EXPECT_NEAR(r.y[0], 0.7158271, 1e-5);
  EXPECT_NEAR(r.y[1], 9.185535e-6, 1e-9);
  EXPECT_NEAR(r.y[2], 0.2841637, 1e-5);
  EXPECT_NEAR(r.y[0] + r.y[1] + r.y[2], 1.0, 1e-8);
  EXPECT_LT(r.stats.steps, 500);
}

// ---- bad input ---------------------------------------------------------------------------------

TYPED_TEST(OdeConformance, RejectsBadTolerancesOrStep) {
  using S = TypeParam;
  Oscillator osc;
  for (double bad : {0.0, -1e-6, std::nan("")}) {
    OdeOptions o = optionsFor<S>(0.01);
    if (S::adaptive) {
      o.relTol = bad;
    } else {
      o.fixedStep = bad;
    }
    RunResult r = run<S>(osc, {1.0, 0.0}, 1.0, o);
    EXPECT_EQ(r.last, Advance::Error);
    EXPECT_NE(r.error.find(S::adaptive ? "relTol" : "timeStep"), std::string::npos) << r.error;
    if (S::adaptive) {
      o = optionsFor<S>(0.01);
      o.absTol = bad;
      r = run<S>(osc, {1.0, 0.0}, 1.0, o);
      EXPECT_EQ(r.last, Advance::Error);
      EXPECT_NE(r.error.find("absTol"), std::string::npos) << r.error;
    }
  }
}

// y' = y^2 blows up at t = 1: adaptive methods stop there with a message naming the time and
// the variable; fixed-step ones run into infinity and the test only asks that they end.
TYPED_TEST(OdeConformance, StepSizeUnderflowNamesTimeAndVariable) {
  using S = TypeParam;
  if constexpr (!S::adaptive) GTEST_SKIP() << "fixed step: no step-size control";
  BlowUp sys;
  RunResult r = run<S>(sys, {1.0}, 2.0, optionsFor<S>(0, 1e-6, 1e-9));
  ASSERT_EQ(r.last, Advance::Error);
  EXPECT_NE(r.error.find("blowup.y"), std::string::npos) << r.error;
  const std::size_t at = r.error.find("at t = ");
  ASSERT_NE(at, std::string::npos) << r.error;
  EXPECT_NEAR(std::stod(r.error.substr(at + 7)), 1.0, 1e-3) << r.error;
}

}  // namespace
}  // namespace acumen::sim
