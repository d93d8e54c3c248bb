// Registers "reference-2014" and "reference-2015" (DIALECT-2015 section 3): the Reference
// semantics of the later Acumen releases, on the interpreter's collect mode (core/eval/vm.h).
#pragma once

#include "core/sim/semantics.h"

namespace acumen::sim {

void registerReferenceSemantics(SemanticsRegistry& registry);

class HypothesisLog;
// The hypotheses tested by a reference-2014/2015 run so far (hypotheses.h), or null when the
// state belongs to another semantics or the model has none.
const HypothesisLog* hypothesisLog(const State& s);

}  // namespace acumen::sim
