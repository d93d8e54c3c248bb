#include "core/sim/limits.h"

namespace acumen::sim {

namespace {

// Object ids are 32-bit; step counts stop at 10^15 (far beyond any run that ends).
const std::vector<LimitInfo> kLimits = {
    {"max-objects", "Live objects", "objects alive at once; a create beyond it is an error",
     4'000'000'000, false,
     [](const FrontEndOptions&, const RunLimits& l) -> uint64_t { return l.maxLiveObjects; },
     [](FrontEndOptions&, RunLimits& l, uint64_t n) { l.maxLiveObjects = n; }},
    {"max-object-depth", "Object-tree depth",
     "how deep objects may nest (a create deeper is an error)", 1'000'000, false,
     [](const FrontEndOptions&, const RunLimits& l) -> uint64_t { return l.maxObjectDepth; },
     [](FrontEndOptions&, RunLimits& l, uint64_t n) { l.maxObjectDepth = n; }},
    {"max-discrete-steps", "Discrete steps at one instant",
     "discrete steps without a fixed point before the run stops (FIX-13)", 1'000'000'000'000'000,
     false,
     [](const FrontEndOptions&, const RunLimits& l) -> uint64_t { return l.maxDiscreteSteps; },
     [](FrontEndOptions&, RunLimits& l, uint64_t n) { l.maxDiscreteSteps = n; }},
    {"max-time-steps", "Continuous steps per run",
     "continuous steps a run may take; a run that would need more says so at its start",
     1'000'000'000'000'000, false,
     [](const FrontEndOptions&, const RunLimits& l) -> uint64_t { return l.maxTimeSteps; },
     [](FrontEndOptions&, RunLimits& l, uint64_t n) { l.maxTimeSteps = n; }},
    {"max-vector-length", "Largest vector",
     "values in one vector the model builds, nested vectors' values included", 1'000'000'000'000,
     false,
     [](const FrontEndOptions&, const RunLimits& l) -> uint64_t { return l.maxVectorLength; },
     [](FrontEndOptions&, RunLimits& l, uint64_t n) { l.maxVectorLength = n; }},
    {"max-nesting-depth", "Nesting depth of the source",
     "parentheses, vectors, calls, statements and operator chains nested in the model text",
     1'000'000, true,
     [](const FrontEndOptions& f, const RunLimits&) -> uint64_t { return f.maxNestingDepth; },
     [](FrontEndOptions& f, RunLimits&, uint64_t n) {
       f.maxNestingDepth = static_cast<unsigned>(n);
     }},
    {"max-expansion-nodes", "Symbolic expansion nodes",
     "expression nodes the symbolic pass may build per class (partial, ddt, implicit, lagrange)",
     1'000'000'000, true,
     [](const FrontEndOptions& f, const RunLimits&) -> uint64_t { return f.maxExpansionNodes; },
     [](FrontEndOptions& f, RunLimits&, uint64_t n) { f.maxExpansionNodes = n; }},
};

}  // namespace

const std::vector<LimitInfo>& limitTable() {
  return kLimits;
}

const LimitInfo* findLimit(std::string_view name) {
  for (const LimitInfo& l : kLimits)
    if (name == l.name) return &l;
  return nullptr;
}

}  // namespace acumen::sim
