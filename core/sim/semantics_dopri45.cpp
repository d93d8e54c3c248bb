// dopri45: adaptive Dormand-Prince 5(4) with simulator.relTol / absTol, dense output for the
// rows at multiples of timeStep, and the zero crossings of guard atoms located as events.
#include "core/sim/semantics_dopri45.h"

#include "core/sim/ode_semantics.h"

namespace acumen::sim {

void registerDopri45Semantics(SemanticsRegistry& registry) {
  registry.add(makeOdeSemantics(
      {{"dopri45",
        {"dormand-prince", "rk45"},
        "Dormand-Prince 4(5)",
        "Adaptive Dormand-Prince with relTol/absTol, dense output rows every timeStep, "
        "guard crossings located to 1e-10"},
       "dopri45",
       true}));
}

}  // namespace acumen::sim
