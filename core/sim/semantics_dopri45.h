// Registers the "dopri45" semantics (core/sim/README.md, "Non-2013 semantics").
#pragma once

#include "core/sim/semantics.h"

namespace acumen::sim {

void registerDopri45Semantics(SemanticsRegistry& registry);

}  // namespace acumen::sim
