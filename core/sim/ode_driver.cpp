#include "core/sim/ode_driver.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace acumen::sim {
namespace {

signed char signOf(double g) {
  return g > 0 ? 1 : (g < 0 ? -1 : 0);
}

}  // namespace

OdeDriver::OdeDriver(OdeIntegrator& integrator, EventPolicy policy)
    : integrator_(integrator), policy_(policy) {
  eventTimes_.assign(static_cast<std::size_t>(std::max(policy_.zenoMaxEvents, 1)) + 1, 0.0);
}

bool OdeDriver::start(OdeSystem& system, double t0, const double* y0) {
  system_ = &system;
  error_.clear();
  errorKind_ = DriverError::None;
  stepPending_ = eventPending_ = needsStart_ = false;
  if (!integrator_.start(system, t0, y0)) {
    failIntegrator();
    return false;
  }
  const std::size_t n = system.size();
  if (yMid_.size() != n) yMid_.assign(n, 0.0), yStop_.assign(n, 0.0);
  std::copy(y0, y0 + n, yStop_.begin());
  tStop_ = t0;
  m_ = system.eventCount();
  if (ref_.size() != m_) {
    ref_.assign(m_, 0);
    for (auto* v : {&gPrev_, &gNew_, &gMid_, &gRight_}) v->assign(m_, 0.0);
  }
  outputStep_ = 0;  // re-anchor the output grid after the new start time
  if (m_ == 0) return true;
  if (!evalEvents(t0, y0, gPrev_.data())) {
    errorKind_ = DriverError::System;
    return false;
  }
  for (std::size_t j = 0; j < m_; ++j) ref_[j] = signOf(gPrev_[j]);
  return true;
}

bool OdeDriver::evalEvents(double t, const double* y, double* g) {
  ++eventEvals_;
  return system_->events(t, y, g);
}

// A function has crossed once it has the sign opposite to its reference sign; zero is not a
// crossing yet (the guard may still hold its old value there). With no reference sign (the
// function was exactly zero at the start) any non-zero value counts.
bool OdeDriver::crossed(std::size_t j, double g) const {
  switch (ref_[j]) {
    case 1:
      return g < 0;
    case -1:
      return g > 0;
    default:
      return g != 0 && !std::isnan(g);
  }
}

Advance OdeDriver::advance(double tEnd, double outputStep, bool locateEvents, bool stopEveryStep) {
  OdeIntegrator& in = integrator_;
  if (needsStart_ || !system_)
    return failWith(DriverError::Usage, "OdeDriver::advance: start() must follow an event");
  const bool sampling = outputStep > 0 && std::isfinite(outputStep);
  if (outputStep != outputStep_) {
    outputStep_ = outputStep;
    if (sampling) {
      const double from = tStop_;  // the last point handed out (start, sample or event)
      double k = std::floor(from / outputStep) + 1;
      while ((k - 1) * outputStep > from) k -= 1;
      while (k * outputStep <= from) k += 1;
      nextOutput_ = static_cast<long>(k);
    }
  }
  long steps = 0;
  for (;;) {
    if (stepPending_) {
      // Samples inside the last step come first: up to its end, or strictly before its event
      // (the event makes its own row), never tEnd itself (the caller's final row).
      const double limit = eventPending_ ? eventTime_ : in.t();
      const bool inclusive = !eventPending_ && in.t() < tEnd;
      if (sampling) {
        const double ts = static_cast<double>(nextOutput_) * outputStep;
        const double eps = 1e-12 * std::max(1.0, std::abs(limit));
        if (inclusive ? ts <= limit : ts < limit - eps) {
          ++nextOutput_;
          in.interpolate(ts, yStop_.data());
          tStop_ = ts;
          return Advance::Sample;
        }
      }
      stepPending_ = false;
      if (eventPending_) {
        eventPending_ = false;
        needsStart_ = true;
        tStop_ = eventTime_;
        in.interpolate(tStop_, yStop_.data());
        ++events_;
        return zenoCheck(tStop_) ? Advance::Event : Advance::Error;
      }
      if (in.t() >= tEnd) return stopAt(in.t(), Advance::Reached);
      if (stopEveryStep) return stopAt(in.t(), Advance::Stepped);
    }
    if (in.t() >= tEnd) return stopAt(in.t(), Advance::Reached);
    if (++steps > in.options().maxSteps) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "more than " << in.options().maxSteps << " steps of " << in.id()
          << " without reaching t = " << tEnd << " (stuck at t = " << in.t() << ")";
      return failWith(DriverError::TooManySteps, msg.str());
    }
    if (!in.step(tEnd)) return failIntegrator();
    stepPending_ = true;
    if (locateEvents && m_ > 0) {
      bool found = false;
      if (!detectAndLocate(found)) {
        errorKind_ = DriverError::System;
        return Advance::Error;
      }
      eventPending_ = found;
      eventTime_ = tStop_;
    }
  }
}

Advance OdeDriver::stopAt(double t, Advance result) {
  tStop_ = t;
  std::copy(integrator_.y(), integrator_.y() + integrator_.size(), yStop_.begin());
  return result;
}

// After a step [tPrev, t]: which functions crossed, and the earliest crossing among them.
// Each located crossing narrows the bracket for the next candidate, so the result is the
// first crossing in the step (a function crossing twice within one step is not seen).
bool OdeDriver::detectAndLocate(bool& found) {
  OdeIntegrator& in = integrator_;
  found = false;
  if (!evalEvents(in.t(), in.y(), gNew_.data())) return false;
  bool any = false;
  for (std::size_t j = 0; j < m_ && !any; ++j) any = crossed(j, gNew_[j]);
  if (!any) {
    for (std::size_t j = 0; j < m_; ++j) {
      if (gNew_[j] != 0 && !std::isnan(gNew_[j])) ref_[j] = signOf(gNew_[j]);
      gPrev_[j] = gNew_[j];
    }
    return true;
  }
  gRight_ = gNew_;  // same size: no allocation
  double tBest = in.t();
  for (std::size_t j = 0; j < m_; ++j) {
    if (!crossed(j, gRight_[j])) continue;
    double tr = tBest;
    if (!locate(j, in.tPrev(), gPrev_[j], tr)) return false;
    tBest = tr;
    eventIndex_ = j;
  }
  tStop_ = tBest;
  found = true;
  return true;
}

// Illinois (modified regula falsi) on the dense output, bracket [tl, tr] with the function not
// crossed at tl and crossed at tr; bisection when it has no usable secant (no reference sign,
// non-finite values) or when the bracket fails to halve over two iterations.
bool OdeDriver::locate(std::size_t j, double tl, double gl, double& tr) {
  OdeIntegrator& in = integrator_;
  double gr = gRight_[j];
  const double eps = std::numeric_limits<double>::epsilon();
  const double tol =
      std::max(policy_.timeTolerance * std::max(std::abs(tr), tr - tl), 4 * eps * std::abs(tr));
  int side = 0;
  double width2 = tr - tl, width1 = tr - tl;
  for (int iter = 0; iter < 300 && tr - tl > tol; ++iter) {
    const double width = tr - tl;
    const bool canSecant = ref_[j] != 0 && std::isfinite(gl) && std::isfinite(gr) && gl != gr;
    const bool stalled = iter >= 2 && width > 0.5 * width2;
    double tm = (canSecant && !stalled) ? tr - gr * (width / (gr - gl)) : 0.5 * (tl + tr);
    tm = std::clamp(tm, tl + 0.25 * tol, tr - 0.25 * tol);
    width2 = width1;
    width1 = width;
    in.interpolate(tm, yMid_.data());
    if (!evalEvents(tm, yMid_.data(), gMid_.data())) return false;
    if (crossed(j, gMid_[j])) {
      tr = tm;
      gr = gMid_[j];
      gRight_ = gMid_;
      if (side == 1) gl *= 0.5;
      side = 1;
    } else {
      tl = tm;
      gl = gMid_[j];
      if (side == -1) gr *= 0.5;
      side = -1;
    }
  }
  return true;
}

bool OdeDriver::zenoCheck(double tEvent) {
  const std::size_t cap = eventTimes_.size();
  eventTimes_[eventCount_ % cap] = tEvent;
  ++eventCount_;
  if (eventCount_ < cap) return true;
  const double oldest = eventTimes_[eventCount_ % cap];  // cap events back
  const double window = policy_.zenoWindow * std::max(1.0, std::abs(tEvent));
  if (tEvent - oldest > window) return true;
  std::ostringstream msg;
  msg.precision(17);
  msg << "chattering (Zeno behaviour) at t = " << tEvent << ": " << cap << " events within "
      << std::setprecision(3) << (tEvent - oldest) << " s; the last was a crossing of "
      << system_->eventName(eventIndex_) << std::setprecision(6)
      << " (policy: a run stops after more than " << policy_.zenoMaxEvents << " events within "
      << policy_.zenoWindow << " * max(1, |t|) s)";
  error_ = msg.str();
  errorKind_ = DriverError::Zeno;
  return false;
}

Advance OdeDriver::failIntegrator() {
  error_ = integrator_.error();
  errorKind_ = integrator_.systemFailed() ? DriverError::System : DriverError::Integrator;
  return Advance::Error;
}

Advance OdeDriver::failWith(DriverError kind, std::string message) {
  error_ = std::move(message);
  errorKind_ = kind;
  return Advance::Error;
}

OdeStats OdeDriver::stats() const {
  OdeStats s = integrator_.stats();
  s.eventEvals = eventEvals_;
  s.events = events_;
  return s;
}

}  // namespace acumen::sim
