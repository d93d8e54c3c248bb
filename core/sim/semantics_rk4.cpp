// rk4: classic fourth-order Runge-Kutta with the fixed step simulator.timeStep, the discrete
// phase after every step as in Traditional (no event location), ending exactly at endTime.
#include "core/sim/semantics_rk4.h"

#include "core/sim/ode_semantics.h"

namespace acumen::sim {

void registerRk4Semantics(SemanticsRegistry& registry) {
  registry.add(makeOdeSemantics(
      {{"rk4",
        {"runge-kutta"},
        "Runge-Kutta 4 (fixed step)",
        "Classic RK4 with step timeStep on the declared derivatives; Traditional's discrete "
        "phase after every step"},
       "rk4",
       false}));
}

}  // namespace acumen::sim
