// DIALECT-2015 4.1: the dumper's counter and marked stores.
#include "core/sim/snapshots.h"

#include "core/sim/trace.h"

namespace acumen::sim {

SnapshotRecorder::SnapshotRecorder(const CompiledModel& m, bool legacy, bool typeField)
    : m_(m), typeField_(typeField), prev_(legacy ? ResultType::Discrete : ResultType::Initial) {}

void SnapshotRecorder::onStep(const State& s) {
  const ResultType t = s.resultType;
  if (prev_ == ResultType::Discrete && t == ResultType::FixedPoint) {
    ++counter_;
    if (transitions_++ < 4)
      snaps_.push_back({counter_, storeJson(m_, s.store(), s.time(), typeField_)});
  } else if (t == ResultType::Continuous) {
    ++counter_;
  }
  prev_ = t;
}

}  // namespace acumen::sim
