// Discrete events as the engine makes them (issue 14 item 5): every discrete step that changes
// the store is reported, with each assignment's field, its value before and after, and the
// source range of the assignment, to the EventListener installed in the State (State::events,
// Simulation::setEventListener). Nobody listening costs one null test per discrete step.
// Reported by the discrete step the Traditional family shares (engine.cpp: traditional,
// traditional-2012, rk4, dopri45, bdf) and by the Reference 2014/2015 discrete steps
// (semantics_reference.cpp: the collected `:=` assignments that change their field; 2015's
// writes to _3D, _3DView and _plot and the equations' new values are no events).
#pragma once

#include <cstdint>
#include <vector>

#include "core/eval/value.h"
#include "core/support/source.h"

namespace acumen {
class Machine;
}

namespace acumen::sim {

struct EventAssignment {
  uint32_t object;      // store index
  int32_t slot;         // field slot in the object's class
  const Value* before;  // valid during the call only
  const Value* after;
  SourceRange range;  // of the assignment statement
};

struct DiscreteEvent {
  double time = 0;
  uint64_t stepAtInstant = 0;  // 1 for the first discrete step at this time
  std::vector<EventAssignment> assignments;
  bool created = false;              // the step created objects
  size_t terminated = 0;             // objects it terminated
  const Machine* machine = nullptr;  // the store before the step is applied
};

class EventListener {
 public:
  virtual ~EventListener() = default;
  virtual void onEvent(const DiscreteEvent& e) = 0;
};

}  // namespace acumen::sim
