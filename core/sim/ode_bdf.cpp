// Stiff integration by SUNDIALS CVODE (Debian's libsundials-dev 6.4): variable-order BDF
// (orders 1 to 5), Newton iteration, a dense linear solver whose Jacobian CVODE builds by
// difference quotients. CVODE is driven one internal step at a time (CV_ONE_STEP with a stop
// time), and its Nordsieck history gives the dense output (CVodeGetDky).
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/sim/ode_integrator.h"

namespace acumen::sim {
namespace {

class BdfIntegrator final : public OdeIntegrator {
 public:
  using OdeIntegrator::OdeIntegrator;
  ~BdfIntegrator() override { release(); }

  std::string_view id() const override { return "bdf"; }
  int order() const override { return 5; }  // the maximum order; CVODE varies it
  bool adaptive() const override { return true; }

  bool step(double tStop) override {
    if (!(tStop > t_))
      return fail("cannot step backwards or by zero from t = " + std::to_string(t_));
    if (n_ == 0) {
      tPrev_ = t_;
      t_ = tStop;
      ++stats_.steps;
      return true;
    }
    CVodeSetStopTime(mem_, tStop);
    double tReturned = t_;
    cvodeMessage_.clear();
    const int flag = CVode(mem_, tStop, yv_, &tReturned, CV_ONE_STEP);
    updateStats();
    if (flag < 0) return cvodeFailure(flag);
    // Next to a NaN (sqrt(1 - 10 t) past t = 0.1) CVODE retries every step smaller until the
    // steps no longer advance time, then takes them forever (10^7 steps, over a minute). So
    // 50 successive steps that stay at one time are a failure: the NaN's, if one was met.
    if (flag != CV_TSTOP_RETURN && !(tReturned > t_)) {
      if (++stalledSteps_ > 50)
        return nonFiniteVariable_ != kNoVariable ? nonFiniteFailure() : stalled(tReturned);
    } else {
      stalledSteps_ = 0;
      nonFiniteVariable_ = kNoVariable;
    }
    double hLast = 0;
    CVodeGetLastStep(mem_, &hLast);
    const double* y = N_VGetArrayPointer(yv_);
    for (std::size_t i = 0; i < n_; ++i) y_[i] = y[i];
    t_ = flag == CV_TSTOP_RETURN ? tStop : tReturned;
    tPrev_ = tReturned - hLast;
    if (tPrev_ > t_) tPrev_ = t_;
    return true;
  }

  void interpolate(double t, double* y) override {
    if (n_ == 0) return;
    double tc = t;
    if (tc < tPrev_) tc = tPrev_;
    if (tc > t_) tc = t_;
    if (CVodeGetDky(mem_, tc, 0, dky_) != CV_SUCCESS) {
      for (std::size_t i = 0; i < n_; ++i) y[i] = y_[i];
      return;
    }
    const double* d = N_VGetArrayPointer(dky_);
    for (std::size_t i = 0; i < n_; ++i) y[i] = d[i];
  }

 protected:
  bool restart(double t0) override {
    std::string bad = checkTolerances(options_.relTol, options_.absTol);
    if (!bad.empty()) return fail(bad);
    statsBase_ = stats_;
    stalledSteps_ = 0;
    nonFiniteVariable_ = kNoVariable;
    if (n_ == 0) return true;
    double* y = N_VGetArrayPointer(yv_);
    for (std::size_t i = 0; i < n_; ++i) y[i] = y_[i];
    int flag = CVodeReInit(mem_, t0, yv_);
    if (flag == CV_SUCCESS) flag = CVodeSStolerances(mem_, options_.relTol, options_.absTol);
    if (flag == CV_SUCCESS && options_.initialStep > 0)
      flag = CVodeSetInitStep(mem_, options_.initialStep);
    if (flag == CV_SUCCESS && std::isfinite(options_.maxStep))
      flag = CVodeSetMaxStep(mem_, options_.maxStep);
    if (flag != CV_SUCCESS) return cvodeFailure(flag);
    return true;
  }

  // CVODE's memory is created once per system size; restarts only re-initialise it.
  void resize(std::size_t n) override {
    release();
    if (n == 0) return;
    SUNContext_Create(nullptr, &ctx_);
    const auto len = static_cast<sunindextype>(n);
    yv_ = N_VNew_Serial(len, ctx_);
    dky_ = N_VNew_Serial(len, ctx_);
    weights_ = N_VNew_Serial(len, ctx_);
    errors_ = N_VNew_Serial(len, ctx_);
    N_VConst(0.0, yv_);
    matrix_ = SUNDenseMatrix(len, len, ctx_);
    solver_ = SUNLinSol_Dense(yv_, matrix_, ctx_);
    mem_ = CVodeCreate(CV_BDF, ctx_);
    CVodeInit(mem_, &BdfIntegrator::rhs, 0.0, yv_);
    CVodeSetUserData(mem_, this);
    CVodeSetErrHandlerFn(mem_, &BdfIntegrator::onError, this);
    CVodeSetLinearSolver(mem_, solver_, matrix_);  // no Jacobian function: difference quotients
    CVodeSetMaxNumSteps(mem_, -1);  // one step per call; OdeDriver bounds the number of steps
    CVodeSStolerances(mem_, 1e-6, 1e-9);
  }

 private:
  // A NaN or infinity in the derivative is a recoverable failure (a positive return): CVODE
  // retries with a smaller step; step() and cvodeFailure give up with the NaN message.
  static int rhs(double t, N_Vector y, N_Vector ydot, void* data) {
    auto* self = static_cast<BdfIntegrator*>(data);
    double* dydt = N_VGetArrayPointer(ydot);
    if (!self->evalF(t, N_VGetArrayPointer(y), dydt)) return -1;
    for (std::size_t i = 0; i < self->n_; ++i) {
      if (!std::isfinite(dydt[i])) {
        self->nonFiniteVariable_ = i;
        return 1;
      }
    }
    return 0;
  }

  static void onError(int code, const char* module, const char* function, char* message,
                      void* data) {
    auto* self = static_cast<BdfIntegrator*>(data);
    if (code < 0) self->cvodeMessage_ = message ? message : "";
  }

  void updateStats() {
    long steps = 0, errFails = 0, convFails = 0, jacs = 0;
    CVodeGetNumSteps(mem_, &steps);
    CVodeGetNumErrTestFails(mem_, &errFails);
    CVodeGetNumNonlinSolvConvFails(mem_, &convFails);
    CVodeGetNumJacEvals(mem_, &jacs);
    stats_.steps = statsBase_.steps + steps;
    stats_.rejected = statsBase_.rejected + errFails + convFails;
    stats_.jacobianEvals = statsBase_.jacobianEvals + jacs;
  }

  // The component with the largest weighted local error estimate forces the failure.
  std::size_t worstComponent() {
    if (CVodeGetErrWeights(mem_, weights_) != CV_SUCCESS ||
        CVodeGetEstLocalErrors(mem_, errors_) != CV_SUCCESS)
      return 0;
    const double* w = N_VGetArrayPointer(weights_);
    const double* e = N_VGetArrayPointer(errors_);
    std::size_t worst = 0;
    double worstValue = -1;
    for (std::size_t i = 0; i < n_; ++i) {
      const double v = std::abs(e[i] * w[i]);
      if (v > worstValue) worstValue = v, worst = i;
    }
    return worst;
  }

  bool cvodeFailure(int flag) {
    if (systemFailed_) return false;  // the model's own error, already recorded
    if (nonFiniteVariable_ != kNoVariable) return nonFiniteFailure();
    double tCur = t_;
    if (mem_) CVodeGetCurrentTime(mem_, &tCur);
    std::ostringstream out;
    out.precision(17);
    switch (flag) {
      case CV_TOO_MUCH_ACC:
        out << std::setprecision(6) << "the tolerances relTol " << options_.relTol << ", absTol "
            << options_.absTol << std::setprecision(17)
            << " ask for more accuracy than doubles give at t = " << tCur;
        break;
      case CV_ERR_FAILURE:
      case CV_CONV_FAILURE:
        errorVariable_ = worstComponent();
        out << "step size underflow at t = " << tCur << " ("
            << (flag == CV_ERR_FAILURE ? "repeated error-test failures"
                                       : "the Newton iteration does not converge")
            << "); the variable forcing it is " << system_->variableName(errorVariable_);
        break;
      default:
        out << "bdf (CVODE) failed at t = " << tCur << ": " << CVodeGetReturnFlagName(flag);
        if (!cvodeMessage_.empty()) out << ": " << cvodeMessage_;
    }
    return fail(out.str());
  }

  // dopri45's message for the same case (with "at t", as every bdf failure names the time);
  // the caller blames the variable's equation.
  bool nonFiniteFailure() {
    errorVariable_ = nonFiniteVariable_;
    double tCur = t_;
    if (mem_) CVodeGetCurrentTime(mem_, &tCur);
    std::ostringstream out;
    out.precision(17);
    out << "the derivative is not finite at t = " << tCur << " for every step size tried; "
        << "the variable concerned is " << system_->variableName(errorVariable_);
    return fail(out.str());
  }

  bool stalled(double tCur) {
    errorVariable_ = worstComponent();
    std::ostringstream out;
    out.precision(17);
    out << "step size underflow at t = " << tCur << " (the steps no longer advance time); "
        << "the variable forcing it is " << system_->variableName(errorVariable_);
    return fail(out.str());
  }

  void release() {
    if (mem_) CVodeFree(&mem_);
    if (solver_) SUNLinSolFree(solver_);
    if (matrix_) SUNMatDestroy(matrix_);
    for (N_Vector* v : {&yv_, &dky_, &weights_, &errors_})
      if (*v) N_VDestroy(*v), *v = nullptr;
    if (ctx_) SUNContext_Free(&ctx_);
    mem_ = nullptr;
    solver_ = nullptr;
    matrix_ = nullptr;
    ctx_ = nullptr;
  }

  SUNContext ctx_ = nullptr;
  void* mem_ = nullptr;
  N_Vector yv_ = nullptr, dky_ = nullptr, weights_ = nullptr, errors_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  OdeStats statsBase_;
  std::string cvodeMessage_;
  std::size_t nonFiniteVariable_ = kNoVariable;  // the last non-finite component met since
                                                 // time last advanced
  int stalledSteps_ = 0;                         // successive steps that stayed at one time
};

}  // namespace

std::unique_ptr<OdeIntegrator> makeBdfIntegrator(const OdeOptions& options) {
  return std::make_unique<BdfIntegrator>(options);
}

}  // namespace acumen::sim
