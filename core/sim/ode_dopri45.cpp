// Dormand-Prince 5(4) (Hairer, Norsett & Wanner, Solving ODEs I, II.5 and the code DOPRI5):
// 7 stages with FSAL, local extrapolation (the 5th-order solution is propagated), the mixed
// error norm sqrt(mean((err_i / (absTol + relTol max(|y0_i|, |y1_i|)))^2)), the stabilised
// (PI) step-size controller of DOPRI5, its initial-step heuristic, and Shampine's 4th-order
// continuous extension for dense output.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/sim/ode_integrator.h"

namespace acumen::sim {
namespace {

constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
                 a76 = 11.0 / 84;
// Error estimate: 5th-order minus embedded 4th-order weights.
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;
// Dense output of Shampine (1986).
constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                 d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                 d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

// Controller constants of DOPRI5.
constexpr double kSafe = 0.9, kMinFactor = 0.2, kMaxFactor = 10.0, kBeta = 0.04;
constexpr double kUround = std::numeric_limits<double>::epsilon();

class Dopri45Integrator final : public OdeIntegrator {
 public:
  using OdeIntegrator::OdeIntegrator;
  std::string_view id() const override { return "dopri45"; }
  int order() const override { return 5; }
  bool adaptive() const override { return options_.adaptive; }

  bool step(double tStop) override {
    if (!(tStop > t_))
      return fail("cannot step backwards or by zero from t = " + std::to_string(t_));
    if (!options_.adaptive) return fixedStep(tStop);
    bool rejectedBefore = false;
    for (;;) {
      double h = std::min(h_, options_.maxStep);
      bool last = false;
      if (t_ + 1.01 * h >= tStop) {
        h = tStop - t_;
        last = true;
      }
      if (0.1 * h <= std::abs(t_) * kUround || h < std::numeric_limits<double>::min())
        return underflow(h);
      if (!stages(h)) return false;
      const double err = errorNorm();
      if (!std::isfinite(err)) {
        // A NaN or infinity in a stage: treat as a large error so the step shrinks.
        ++stats_.rejected;
        h_ = h * kMinFactor;
        rejectedBefore = true;
        if (++nonFiniteInRow_ > 50) return fail(nonFiniteMessage());
        continue;
      }
      nonFiniteInRow_ = 0;
      const double fac11 = std::pow(err, 0.2 - kBeta * 0.75);
      if (err <= 1.0) {
        double fac = fac11 / std::pow(facOld_, kBeta);
        fac = std::clamp(fac / kSafe, 1.0 / kMaxFactor, 1.0 / kMinFactor);
        double hNew = h / fac;
        if (rejectedBefore) hNew = std::min(hNew, h);
        facOld_ = std::max(err, 1e-4);
        accept(h, last ? tStop : t_ + h);
        h_ = hNew;
        return true;
      }
      ++stats_.rejected;
      rejectedBefore = true;
      h_ = h / std::min(1.0 / kMinFactor, fac11 / kSafe);
    }
  }

  void interpolate(double t, double* y) override {
    const double h = t_ - tPrev_;
    const double s = h > 0 ? (t - tPrev_) / h : 1.0, s1 = 1.0 - s;
    for (std::size_t i = 0; i < n_; ++i)
      y[i] = r1_[i] + s * (r2_[i] + s1 * (r3_[i] + s * (r4_[i] + s1 * r5_[i])));
  }

 protected:
  bool restart(double t0) override {
    if (options_.adaptive) {
      std::string bad = checkTolerances(options_.relTol, options_.absTol);
      if (!bad.empty()) return fail(bad);
    } else if (!(std::isfinite(options_.fixedStep) && options_.fixedStep > 0)) {
      return fail("simulator.timeStep must be a positive finite number, not " +
                  std::to_string(options_.fixedStep));
    }
    facOld_ = 1e-4;
    nonFiniteInRow_ = 0;
    if (!evalF(t0, y_.data(), k1_.data())) return false;
    for (std::size_t i = 0; i < n_; ++i) r1_[i] = y_[i], r2_[i] = r3_[i] = r4_[i] = r5_[i] = 0;
    if (options_.adaptive) return initialStep(t0);
    return true;
  }

  void resize(std::size_t n) override {
    for (auto* v :
         {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &y1_, &tmp_, &r1_, &r2_, &r3_, &r4_, &r5_})
      v->assign(n, 0.0);
  }

 private:
  // The six new stages of a step of size h from (t_, y_) with k1_ = f(t_, y_); y1_ gets the
  // 5th-order solution, k7_ = f(t_ + h, y1_).
  bool stages(double h) {
    const std::size_t n = n_;
    const double t = t_;
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + h * a21 * k1_[i];
    if (!evalF(t + c2 * h, tmp_.data(), k2_.data())) return false;
    for (std::size_t i = 0; i < n; ++i) tmp_[i] = y_[i] + h * (a31 * k1_[i] + a32 * k2_[i]);
    if (!evalF(t + c3 * h, tmp_.data(), k3_.data())) return false;
    for (std::size_t i = 0; i < n; ++i)
      tmp_[i] = y_[i] + h * (a41 * k1_[i] + a42 * k2_[i] + a43 * k3_[i]);
    if (!evalF(t + c4 * h, tmp_.data(), k4_.data())) return false;
    for (std::size_t i = 0; i < n; ++i)
      tmp_[i] = y_[i] + h * (a51 * k1_[i] + a52 * k2_[i] + a53 * k3_[i] + a54 * k4_[i]);
    if (!evalF(t + c5 * h, tmp_.data(), k5_.data())) return false;
    for (std::size_t i = 0; i < n; ++i)
      tmp_[i] =
          y_[i] + h * (a61 * k1_[i] + a62 * k2_[i] + a63 * k3_[i] + a64 * k4_[i] + a65 * k5_[i]);
    if (!evalF(t + h, tmp_.data(), k6_.data())) return false;
    for (std::size_t i = 0; i < n; ++i)
      y1_[i] =
          y_[i] + h * (a71 * k1_[i] + a73 * k3_[i] + a74 * k4_[i] + a75 * k5_[i] + a76 * k6_[i]);
    if (!evalF(t + h, y1_.data(), k7_.data())) return false;
    hLast_ = h;
    return true;
  }

  double errorNorm() {
    double sum = 0;
    worst_ = 0;
    double worstRatio = -1;
    for (std::size_t i = 0; i < n_; ++i) {
      const double e = hLast_ * (e1 * k1_[i] + e3 * k3_[i] + e4 * k4_[i] + e5 * k5_[i] +
                                 e6 * k6_[i] + e7 * k7_[i]);
      const double sc =
          options_.absTol + options_.relTol * std::max(std::abs(y_[i]), std::abs(y1_[i]));
      const double r = e / sc;
      if (!(std::abs(r) <= worstRatio)) worstRatio = std::abs(r), worst_ = i;
      sum += r * r;
    }
    return n_ == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n_));
  }

  void accept(double h, double tNew) {
    for (std::size_t i = 0; i < n_; ++i) {
      const double dy = y1_[i] - y_[i];
      const double bspl = h * k1_[i] - dy;
      r1_[i] = y_[i];
      r2_[i] = dy;
      r3_[i] = bspl;
      r4_[i] = dy - h * k7_[i] - bspl;
      r5_[i] =
          h * (d1 * k1_[i] + d3 * k3_[i] + d4 * k4_[i] + d5 * k5_[i] + d6 * k6_[i] + d7 * k7_[i]);
      y_[i] = y1_[i];
      k1_[i] = k7_[i];  // FSAL
    }
    tPrev_ = t_;
    t_ = tNew;
    ++stats_.steps;
  }

  bool fixedStep(double tStop) {
    const double next = nextFixedTime(tStop);
    const bool onGrid = next == t0_ + static_cast<double>(gridIndex_ + 1) * options_.fixedStep;
    if (!stages(next - t_)) return false;
    accept(next - t_, next);
    if (onGrid) ++gridIndex_;
    return true;
  }

  // DOPRI5's starting step: an explicit Euler step sized from the norms of y0 and f0, then
  // corrected by an estimate of the second derivative.
  bool initialStep(double t0) {
    if (options_.initialStep > 0) {
      h_ = options_.initialStep;
      return true;
    }
    double dnf = 0, dny = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double sk = options_.absTol + options_.relTol * std::abs(y_[i]);
      dnf += (k1_[i] / sk) * (k1_[i] / sk);
      dny += (y_[i] / sk) * (y_[i] / sk);
    }
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : std::sqrt(dny / dnf) * 0.01;
    h = std::min(h, options_.maxStep);
    for (std::size_t i = 0; i < n_; ++i) tmp_[i] = y_[i] + h * k1_[i];
    if (!evalF(t0 + h, tmp_.data(), k2_.data())) return false;
    double der2 = 0;
    for (std::size_t i = 0; i < n_; ++i) {
      const double sk = options_.absTol + options_.relTol * std::abs(y_[i]);
      const double d = (k2_[i] - k1_[i]) / sk;
      der2 += d * d;
    }
    der2 = std::sqrt(der2) / h;
    const double der12 = std::max(std::abs(der2), std::sqrt(dnf));
    const double h1 = der12 <= 1e-15 ? std::max(1e-6, h * 1e-3) : std::pow(0.01 / der12, 0.2);
    h_ = std::min({100 * h, h1, options_.maxStep});
    if (!std::isfinite(h_) || !(h_ > 0)) h_ = 1e-6;
    return true;
  }

  bool underflow(double h) {
    errorVariable_ = worst_;
    std::ostringstream out;
    out.precision(17);
    out << "step size underflow at t = " << t_ << ": the step " << h
        << " is below the resolution of time; the variable forcing it is "
        << system_->variableName(worst_) << std::setprecision(6) << " (relTol " << options_.relTol
        << ", absTol " << options_.absTol << ")";
    return fail(out.str());
  }

  std::string nonFiniteMessage() {
    errorVariable_ = worst_;
    std::ostringstream out;
    out.precision(17);
    out << "the derivative is not finite near t = " << t_ << " for every step size tried; "
        << "the variable concerned is " << system_->variableName(worst_);
    return out.str();
  }

  std::vector<double> k1_, k2_, k3_, k4_, k5_, k6_, k7_, y1_, tmp_;
  std::vector<double> r1_, r2_, r3_, r4_, r5_;  // dense-output coefficients of the last step
  double h_ = 0, hLast_ = 0, facOld_ = 1e-4;
  std::size_t worst_ = 0;
  int nonFiniteInRow_ = 0;
};

}  // namespace

std::unique_ptr<OdeIntegrator> makeDopri45Integrator(const OdeOptions& options) {
  return std::make_unique<Dopri45Integrator>(options);
}

}  // namespace acumen::sim
