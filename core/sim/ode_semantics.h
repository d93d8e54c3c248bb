// The solver semantics (rk4, dopri45, bdf) share one adapter between the engine hooks of
// engine.h and the ODE layer (ode_driver.h): the continuous state is every field with a
// declared derivative, one right-hand-side evaluation is Traditional's continuous traversal
// with no integration writes, and the discrete phases are Traditional's. See core/sim/README.md,
// section "Non-2013 semantics".
#pragma once

#include <memory>
#include <string>

#include "core/sim/semantics.h"

namespace acumen::sim {

struct OdeSemanticsSpec {
  SemanticsInfo info;
  std::string integrator;  // an id for makeOdeIntegrator: "rk4", "dopri45", "bdf"
  // true: zero crossings of the guard atoms are located and become events (dopri45, bdf).
  // false: fixed steps of timeStep with the discrete phase after every step (rk4).
  bool locateEvents = true;
};

std::unique_ptr<Semantics> makeOdeSemantics(OdeSemanticsSpec spec);

}  // namespace acumen::sim
