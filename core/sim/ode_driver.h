// Runs an OdeIntegrator between discrete phases: steps towards a stop time, samples output rows
// on a fixed grid from the dense output, locates zero crossings of the event functions by a
// bracketing method on the dense output, and applies the chattering (Zeno) policy.
#pragma once

#include <string>
#include <vector>

#include "core/sim/ode_integrator.h"

namespace acumen::sim {

struct EventPolicy {
  // Crossings are bracketed to timeTolerance * max(|t|, step length) and reported at the
  // bracket's right end, where the function already has its new sign.
  double timeTolerance = 1e-10;
  // Chattering / Zeno: more than zenoMaxEvents events within zenoWindow * max(1, |t|)
  // simulated seconds end the run with an error naming the last crossing.
  int zenoMaxEvents = 20;
  double zenoWindow = 1e-6;
};

enum class Advance {
  Sample,   // t() is the next multiple of the output step, y() the dense output there
  Reached,  // t() == tEnd
  Stepped,  // one step taken (only with stopEveryStep)
  Event,    // stopped at a located crossing; t() is its time, eventIndex() the function
  Error,    // error() says why, or systemFailed()
};

enum class DriverError { None, Integrator, System, Zeno, TooManySteps, Usage };

class OdeDriver {
 public:
  explicit OdeDriver(OdeIntegrator& integrator, EventPolicy policy = {});

  // (Re)starts at t0 from y0: after the initial or any later discrete phase. Takes the
  // reference signs of the event functions there (their count may have changed).
  bool start(OdeSystem& system, double t0, const double* y0);

  // Integrates towards tEnd and returns at the next point of interest: a multiple of
  // outputStep (> 0; 0 for none) strictly between the start and the stop, taken from the dense
  // output without disturbing the integrator's step; a located event (start() must then be
  // called again, after the discrete phase); tEnd; or, with stopEveryStep, the end of each
  // step. locateEvents false: crossings are not looked for (the caller runs its discrete
  // phase after every step, Traditional style).
  Advance advance(double tEnd, double outputStep, bool locateEvents, bool stopEveryStep);

  double t() const { return tStop_; }
  const double* y() const { return yStop_.data(); }
  std::size_t eventIndex() const { return eventIndex_; }
  const std::string& error() const { return error_; }
  DriverError errorKind() const { return errorKind_; }
  bool systemFailed() const { return errorKind_ == DriverError::System; }
  OdeStats stats() const;
  OdeIntegrator& integrator() { return integrator_; }

 private:
  bool evalEvents(double t, const double* y, double* g);
  bool crossed(std::size_t j, double g) const;
  bool detectAndLocate(bool& found);
  bool locate(std::size_t j, double tl, double gl, double& tr);
  bool zenoCheck(double tEvent);
  Advance failIntegrator();
  Advance failWith(DriverError kind, std::string message);
  Advance stopAt(double t, Advance result);

  OdeIntegrator& integrator_;
  EventPolicy policy_;
  OdeSystem* system_ = nullptr;
  std::size_t m_ = 0;             // number of event functions
  std::vector<signed char> ref_;  // sign of each g at the start or last step (0: unknown)
  std::vector<double> gPrev_, gNew_, gMid_, gRight_, yMid_, yStop_;
  double tStop_ = 0;
  double outputStep_ = 0;
  long nextOutput_ = 0;  // index k of the next output time k * outputStep_
  std::size_t eventIndex_ = 0;
  std::vector<double> eventTimes_;  // ring of the last zenoMaxEvents + 1 event times
  std::size_t eventCount_ = 0;
  long eventEvals_ = 0, events_ = 0;
  bool stepPending_ = false;   // the last step's samples and event are not all handed out
  bool eventPending_ = false;  // that step holds a located crossing at eventTime_
  bool needsStart_ = false;    // an event was handed out: start() comes next
  double eventTime_ = 0;
  std::string error_;
  DriverError errorKind_ = DriverError::None;
};

}  // namespace acumen::sim
