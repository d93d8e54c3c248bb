// Registers "reference-2014" and "reference-2015" (DIALECT-2015 section 3): the Reference
// semantics of the later Acumen releases, on the interpreter's collect mode (core/eval/vm.h).
#pragma once

#include "core/sim/semantics.h"

namespace acumen::sim {

void registerReferenceSemantics(SemanticsRegistry& registry);

}  // namespace acumen::sim
