#include "core/sim/ode_integrator.h"

#include <cmath>
#include <sstream>

namespace acumen::sim {

std::string checkTolerances(double relTol, double absTol) {
  auto bad = [](double v) { return !std::isfinite(v) || !(v > 0); };
  std::ostringstream out;
  if (bad(relTol)) out << "simulator.relTol must be a positive finite number, not " << relTol;
  if (bad(relTol) && bad(absTol)) out << "; ";
  if (bad(absTol)) out << "simulator.absTol must be a positive finite number, not " << absTol;
  return out.str();
}

bool OdeIntegrator::start(OdeSystem& system, double t0, const double* y0) {
  system_ = &system;
  error_.clear();
  systemFailed_ = false;
  errorVariable_ = kNoVariable;
  if (system.size() != n_ || y_.size() != system.size()) {
    n_ = system.size();
    y_.assign(n_, 0.0);
    resize(n_);
  }
  for (std::size_t i = 0; i < n_; ++i) y_[i] = y0[i];
  t_ = tPrev_ = t0_ = t0;
  gridIndex_ = 0;
  ++stats_.restarts;
  if (!std::isfinite(t0)) return fail("the start time is not finite");
  return restart(t0);
}

bool OdeIntegrator::evalF(double t, const double* y, double* dydt) {
  ++stats_.rhsEvals;
  if (system_->derivative(t, y, dydt)) return true;
  systemFailed_ = true;
  error_.clear();
  return false;
}

bool OdeIntegrator::fail(std::string message) {
  error_ = std::move(message);
  systemFailed_ = false;
  return false;
}

double OdeIntegrator::nextFixedTime(double tStop) const {
  const double h = options_.fixedStep;
  const double next = t0_ + static_cast<double>(gridIndex_ + 1) * h;
  if (next >= tStop - 1e-9 * h) return tStop;
  return next;
}

std::unique_ptr<OdeIntegrator> makeOdeIntegrator(std::string_view id, const OdeOptions& options) {
  if (id == "euler") return makeEulerIntegrator(options);
  if (id == "rk4") return makeRk4Integrator(options);
  if (id == "dopri45") return makeDopri45Integrator(options);
  if (id == "bdf") return makeBdfIntegrator(options);
  return nullptr;
}

}  // namespace acumen::sim
