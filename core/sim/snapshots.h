// The fixed-point snapshots and the step counter the real Acumen recorded (DIALECT-2015 4.1):
// fed the state after every step (Simulation::setStepObserver), it counts continuous steps
// and @Discrete -> @FixedPoint transitions and keeps the stores of the first four such
// transitions, by the LegacyDumpSample rule (2012-2014: the previous type starts @Discrete)
// or the DumpSample rule (2015: it starts @Initial).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/eval/program.h"
#include "core/sim/semantics.h"

namespace acumen::sim {

class SnapshotRecorder {
 public:
  SnapshotRecorder(const CompiledModel& m, bool legacy, bool typeField);
  void onStep(const State& s);
  int64_t step() const { return counter_; }  // the counter after the last store fed
  // (step, store JSON of trace.h's storeJson), in order, at most four.
  const std::vector<std::pair<int64_t, std::string>>& snapshots() const { return snaps_; }

 private:
  const CompiledModel& m_;
  bool typeField_;
  ResultType prev_;
  int64_t counter_ = -1;
  int transitions_ = 0;
  std::vector<std::pair<int64_t, std::string>> snaps_;
};

}  // namespace acumen::sim
