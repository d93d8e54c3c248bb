// The ODE layer: a system y' = f(t, y) with zero-crossing functions g(t, y), and the
// integrators that advance it (rk4, dopri45, bdf, plus a fixed-step Euler used as a reference).
// This layer knows nothing of Acumen models: the semantics adapters (semantics_rk4.cpp,
// semantics_dopri45.cpp, semantics_bdf.cpp) present a model's continuous state as an OdeSystem.
#pragma once

#include <cstddef>
#include <limits>
#include <string>

namespace acumen::sim {

// What the integrators see of a model. Callbacks return false on failure (a run-time error of
// the model); the system keeps its own diagnostic, the integrator just stops with Status::Error.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;

  virtual std::size_t size() const = 0;
  virtual bool derivative(double t, const double* y, double* dydt) = 0;

  // Zero-crossing functions. A guard atom changes its value where g changes sign.
  virtual std::size_t eventCount() const { return 0; }
  virtual bool events(double t, const double* y, double* g) { return true; }

  // Names for messages: a state variable ("Main #0.h") and an event ("guard `h < 0`, line 7").
  virtual std::string variableName(std::size_t i) const { return "y[" + std::to_string(i) + "]"; }
  virtual std::string eventName(std::size_t i) const { return "g[" + std::to_string(i) + "]"; }
};

struct OdeOptions {
  double relTol = 1e-6;  // adaptive methods only
  double absTol = 1e-9;
  double fixedStep = 0.01;  // rk4 / euler; also the dopri45 step when `adaptive` is false
  bool adaptive = true;     // dopri45 only: false runs it as a fixed-step 5th-order method
  double initialStep = 0;   // 0: chosen automatically
  double maxStep = std::numeric_limits<double>::infinity();
  long maxSteps = 10'000'000;  // per OdeDriver::advance, so a stuck run ends with an error
};

struct OdeStats {
  long steps = 0;          // accepted steps
  long rejected = 0;       // rejected steps (error test or convergence failures)
  long rhsEvals = 0;       // evaluations of f, including those for difference-quotient Jacobians
  long jacobianEvals = 0;  // bdf only
  long eventEvals = 0;     // evaluations of the zero-crossing functions
  long events = 0;         // located events
  long restarts = 0;       // start() calls
};

// Tolerances must be finite and positive; returns an empty string when they are.
std::string checkTolerances(double relTol, double absTol);

}  // namespace acumen::sim
