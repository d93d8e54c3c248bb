// The C++ side of bench/scipy_double_pendulum.py: the double pendulum (unit masses and
// lengths, g = 9.81) for 20 s with the dopri45 integrator of the solver semantics, at the
// relTol / absTol given on the command line. Prints one JSON object: final state, wall time
// per run (best of N), accepted/rejected steps and right-hand-side evaluations.
//   dopri45_double_pendulum [relTol] [absTol] [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/sim/ode_driver.h"
#include "core/sim/ode_integrator.h"

namespace {

using namespace acumen::sim;

// y = (theta1, theta2, omega1, omega2); the equations are the ones the script gives scipy.
class DoublePendulum final : public OdeSystem {
 public:
  std::size_t size() const override { return 4; }
  bool derivative(double, const double* y, double* f) override {
    const double g = 9.81, m1 = 1, m2 = 1, l1 = 1, l2 = 1;
    const double t1 = y[0], t2 = y[1], w1 = y[2], w2 = y[3];
    const double d = t1 - t2;
    const double den = 2 * m1 + m2 - m2 * std::cos(2 * t1 - 2 * t2);
    f[0] = w1;
    f[1] = w2;
    f[2] = (-g * (2 * m1 + m2) * std::sin(t1) - m2 * g * std::sin(t1 - 2 * t2) -
            2 * std::sin(d) * m2 * (w2 * w2 * l2 + w1 * w1 * l1 * std::cos(d))) /
           (l1 * den);
    f[3] = (2 * std::sin(d) *
            (w1 * w1 * l1 * (m1 + m2) + g * (m1 + m2) * std::cos(t1) +
             w2 * w2 * l2 * m2 * std::cos(d))) /
           (l2 * den);
    return true;
  }
};

}  // namespace

int main(int argc, char** argv) {
  OdeOptions o;
  o.relTol = argc > 1 ? std::atof(argv[1]) : 1e-8;
  o.absTol = argc > 2 ? std::atof(argv[2]) : 1e-10;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 20;
  const std::vector<double> y0 = {1.0, 0.5, 0.0, 0.0};
  DoublePendulum sys;
  double best = 1e300;
  OdeStats stats;
  std::vector<double> y(4);
  for (int r = 0; r < repeats; ++r) {
    auto integrator = makeOdeIntegrator("dopri45", o);
    OdeDriver driver(*integrator);
    const auto start = std::chrono::steady_clock::now();
    if (!driver.start(sys, 0.0, y0.data()))
      return std::fprintf(stderr, "%s\n", driver.error().c_str()), 1;
    if (driver.advance(20.0, 0, false, false) != Advance::Reached)
      return std::fprintf(stderr, "%s\n", driver.error().c_str()), 1;
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    best = std::min(best, secs);
    stats = driver.stats();
    std::copy(driver.y(), driver.y() + 4, y.begin());
  }
  std::printf(
      "{\"y\": [%.17g, %.17g, %.17g, %.17g], \"seconds\": %.9g, \"steps\": %ld, \"rejected\": %ld, "
      "\"rhs\": %ld}\n",
      y[0], y[1], y[2], y[3], best, stats.steps, stats.rejected, stats.rhsEvals);
  return 0;
}
