// bdf: stiff integration by SUNDIALS CVODE (BDF orders 1-5, Newton, dense difference-quotient
// Jacobian), with the same rows and event location as dopri45.
#include "core/sim/semantics_bdf.h"

#include "core/sim/ode_semantics.h"

namespace acumen::sim {

void registerBdfSemantics(SemanticsRegistry& registry) {
  registry.add(makeOdeSemantics(
      {{"bdf",
        {"cvode", "stiff"},
        "BDF (stiff, CVODE)",
        "Variable-order BDF with Newton iteration and a dense Jacobian (CVODE); relTol/absTol; "
        "guard crossings located to 1e-10"},
       "bdf",
       true}));
}

}  // namespace acumen::sim
