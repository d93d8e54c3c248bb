// One interface for every integrator: start (or restart after a discrete phase), take one step
// towards a stop time, and evaluate the method's continuous extension inside the last step.
// Event location and output sampling are done on top of it by OdeDriver (ode_driver.h).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/sim/ode_system.h"

namespace acumen::sim {

class OdeIntegrator {
 public:
  explicit OdeIntegrator(const OdeOptions& options) : options_(options) {}
  virtual ~OdeIntegrator() = default;
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  virtual std::string_view id() const = 0;
  virtual int order() const = 0;  // of the solution the integrator propagates
  virtual bool adaptive() const = 0;

  // Starts afresh at t0 from y0, forgetting all history (the state may have jumped).
  // Allocates only when the system's size changed since the last start.
  bool start(OdeSystem& system, double t0, const double* y0);
  // One step towards tStop, never beyond it; lands exactly on tStop when it gets there.
  virtual bool step(double tStop) = 0;
  // The solution at t in [tPrev(), t()] from the method's continuous extension.
  virtual void interpolate(double t, double* y) = 0;

  double t() const { return t_; }
  double tPrev() const { return tPrev_; }
  const double* y() const { return y_.data(); }
  std::size_t size() const { return n_; }
  const OdeOptions& options() const { return options_; }
  const OdeStats& stats() const { return stats_; }
  // Set when step() or start() failed: empty if the system itself failed (it holds the
  // diagnostic), otherwise the integrator's message (tolerances, step-size underflow, ...).
  const std::string& error() const { return error_; }
  bool systemFailed() const { return systemFailed_; }
  // The state variable an error concerns (step-size underflow), or kNoVariable.
  static constexpr std::size_t kNoVariable = static_cast<std::size_t>(-1);
  std::size_t errorVariable() const { return errorVariable_; }

 protected:
  virtual bool restart(double t0) = 0;  // y_ holds y0, t_ = tPrev_ = t0
  virtual void resize(std::size_t n) = 0;
  bool evalF(double t, const double* y, double* dydt);
  bool fail(std::string message);
  // The next fixed-step grid point after t_: t0 + k*h by multiplication (no drift), with the
  // last step shortened (or a sliver below 1e-9 h absorbed) so that tStop is hit exactly.
  double nextFixedTime(double tStop) const;

  OdeOptions options_;
  OdeSystem* system_ = nullptr;
  std::size_t n_ = 0;
  double t_ = 0, tPrev_ = 0, t0_ = 0;
  long gridIndex_ = 0;  // fixed-step methods: t_ == t0_ + gridIndex_ * h unless shortened
  std::vector<double> y_;
  OdeStats stats_;
  std::string error_;
  bool systemFailed_ = false;
  std::size_t errorVariable_ = kNoVariable;
};

// "euler" (explicit, order 1, reference only), "rk4", "dopri45", "bdf". Returns null for an
// unknown id.
std::unique_ptr<OdeIntegrator> makeOdeIntegrator(std::string_view id, const OdeOptions& options);

std::unique_ptr<OdeIntegrator> makeEulerIntegrator(const OdeOptions& options);
std::unique_ptr<OdeIntegrator> makeRk4Integrator(const OdeOptions& options);
std::unique_ptr<OdeIntegrator> makeDopri45Integrator(const OdeOptions& options);
std::unique_ptr<OdeIntegrator> makeBdfIntegrator(const OdeOptions& options);

}  // namespace acumen::sim
