// Registers the "bdf" semantics (core/sim/README.md, "Non-2013 semantics").
#pragma once

#include "core/sim/semantics.h"

namespace acumen::sim {

void registerBdfSemantics(SemanticsRegistry& registry);

}  // namespace acumen::sim
