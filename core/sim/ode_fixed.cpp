// Fixed-step explicit methods: classic Runge-Kutta (rk4) and forward Euler (the reference of
// the conformance suite). Dense output: cubic Hermite for rk4 (its local error is O(h^4), in
// keeping with the method), linear for Euler.
#include <cmath>
#include <string>

#include "core/sim/ode_integrator.h"

namespace acumen::sim {
namespace {

std::string checkFixedStep(double h) {
  if (std::isfinite(h) && h > 0) return {};
  return "simulator.timeStep must be a positive finite number, not " + std::to_string(h);
}

class FixedStepIntegrator : public OdeIntegrator {
 public:
  using OdeIntegrator::OdeIntegrator;
  bool adaptive() const override { return false; }

  bool step(double tStop) override {
    if (!(tStop > t_))
      return fail("cannot step backwards or by zero from t = " + std::to_string(t_));
    const double next = nextFixedTime(tStop);
    const bool onGrid = next == t0_ + static_cast<double>(gridIndex_ + 1) * options_.fixedStep;
    for (std::size_t i = 0; i < n_; ++i) yPrev_[i] = y_[i];
    if (!advance(t_, next - t_)) return false;
    tPrev_ = t_;
    t_ = next;
    if (onGrid) ++gridIndex_;
    ++stats_.steps;
    return true;
  }

 protected:
  virtual bool advance(double t, double h) = 0;  // y_ from t to t + h
  bool restart(double) override {
    std::string bad = checkFixedStep(options_.fixedStep);
    return bad.empty() ? true : fail(bad);
  }
  void resize(std::size_t n) override { yPrev_.assign(n, 0.0); }

  std::vector<double> yPrev_;
};

class EulerIntegrator final : public FixedStepIntegrator {
 public:
  using FixedStepIntegrator::FixedStepIntegrator;
  std::string_view id() const override { return "euler"; }
  int order() const override { return 1; }

  void interpolate(double t, double* y) override {
    const double h = t_ - tPrev_;
    const double theta = h > 0 ? (t - tPrev_) / h : 1.0;
    for (std::size_t i = 0; i < n_; ++i) y[i] = yPrev_[i] + theta * (y_[i] - yPrev_[i]);
  }

 protected:
  bool advance(double t, double h) override {
    if (!evalF(t, y_.data(), f_.data())) return false;
    for (std::size_t i = 0; i < n_; ++i) y_[i] += h * f_[i];
    return true;
  }
  void resize(std::size_t n) override {
    FixedStepIntegrator::resize(n);
    f_.assign(n, 0.0);
  }

 private:
  std::vector<double> f_;
};

class Rk4Integrator final : public FixedStepIntegrator {
 public:
  using FixedStepIntegrator::FixedStepIntegrator;
  std::string_view id() const override { return "rk4"; }
  int order() const override { return 4; }

  // Cubic Hermite on (yPrev, k1) and (y, f(t, y)); f(t, y) is kept for the next step's k1.
  void interpolate(double t, double* y) override {
    const double h = t_ - tPrev_;
    if (!(h > 0)) {
      for (std::size_t i = 0; i < n_; ++i) y[i] = y_[i];
      return;
    }
    if (!fEndValid_) {
      if (!evalF(t_, y_.data(), fEnd_.data())) {
        for (std::size_t i = 0; i < n_; ++i) y[i] = std::nan("");
        return;
      }
      fEndValid_ = true;
    }
    const double s = (t - tPrev_) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                 h11 = s3 - s2;
    for (std::size_t i = 0; i < n_; ++i)
      y[i] = h00 * yPrev_[i] + h10 * h * fStart_[i] + h01 * y_[i] + h11 * h * fEnd_[i];
  }

 protected:
  bool advance(double t, double h) override {
    const std::size_t n = n_;
    double* k1 = fStart_.data();
    if (fEndValid_) {
      for (std::size_t i = 0; i < n; ++i) k1[i] = fEnd_[i];
    } else if (!evalF(t, y_.data(), k1)) {
      return false;
    }
    fEndValid_ = false;
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + 0.5 * h * k1[i];
    if (!evalF(t + 0.5 * h, tmp_.data(), k2_.data())) return false;
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + 0.5 * h * k2_[i];
    if (!evalF(t + 0.5 * h, tmp_.data(), k3_.data())) return false;
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + h * k3_[i];
    if (!evalF(t + h, tmp_.data(), k4_.data())) return false;
    for (std::size_t i = 0; i < n; ++i)
      y_[i] += h / 6.0 * (k1[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
    return true;
  }
  bool restart(double t0) override {
    fEndValid_ = false;
    return FixedStepIntegrator::restart(t0);
  }
  void resize(std::size_t n) override {
    FixedStepIntegrator::resize(n);
    for (auto* v : {&fStart_, &fEnd_, &k2_, &k3_, &k4_, &tmp_}) v->assign(n, 0.0);
  }

 private:
  std::vector<double> fStart_, fEnd_, k2_, k3_, k4_, tmp_;
  bool fEndValid_ = false;
};

}  // namespace

std::unique_ptr<OdeIntegrator> makeEulerIntegrator(const OdeOptions& options) {
  return std::make_unique<EulerIntegrator>(options);
}

std::unique_ptr<OdeIntegrator> makeRk4Integrator(const OdeOptions& options) {
  return std::make_unique<Rk4Integrator>(options);
}

}  // namespace acumen::sim
