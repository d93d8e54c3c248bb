// The table of limits (core/README.md "Limits"): every bound a run or a check enforces that
// the user can set, with the one name the command line (`--NAME`), the IDE (Model >
// Limits...) and the messages (core/support/limits.h) use, its largest accepted value and
// where it lives in the options. The IDE's dialog is built from this table; the CLI parses
// its flags through it.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/sim/pipeline.h"

namespace acumen::sim {

struct LimitInfo {
  const char* name;   // "max-objects"
  const char* label;  // "Live objects", for the IDE
  const char* what;   // one line of help
  uint64_t max;       // the largest value accepted (the smallest is 1)
  bool frontEnd;      // also read by `check` (FrontEndOptions), not only by a run
  uint64_t (*get)(const FrontEndOptions&, const RunLimits&);
  void (*set)(FrontEndOptions&, RunLimits&, uint64_t);
};

// In the order of core/README.md's table.
const std::vector<LimitInfo>& limitTable();
// The entry named `name` ("max-objects"), or null.
const LimitInfo* findLimit(std::string_view name);

}  // namespace acumen::sim
