// The discrete events of one run (issue 14 item 5), as the engine reports them
// (core/sim/events.h): one entry per object and guard in each discrete step, with the guard or
// switch case that fired (found from the assignment's source range in the class body), each
// assignment with its value before and after, and Zeno/chattering warnings found as the events
// arrive. Appended on the run's worker thread under the views' lock; read under it.
#pragma once

#include <QString>
#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/value.h"
#include "core/sim/events.h"

namespace acumen::ide {

class EventLog {
 public:
  struct Guard {
    SourceRange range;  // the condition, or the case label
    QString text;       // "if h < 0 && h' < 0", "else of if ...", "case 1 of switch mode"
    int line = 0;       // 1-based line of `range`
  };
  struct Assignment {
    int32_t slot;
    Value before, after;
    SourceRange range;
  };
  struct Event {
    double time;
    uint32_t object;  // store index
    int32_t guard;    // index into guards(), -1: not inside an if or switch
    uint32_t firstAssignment, assignmentCount;
  };
  struct Warning {
    size_t event;  // the event it was found at
    QString text;
  };

  EventLog(const CompiledModel& model, const SourceFile& file) : m_model(model), m_file(file) {}

  // Worker thread, with the views' lock held by the caller.
  void add(const sim::DiscreteEvent& e, double timeStep);

  size_t size() const { return m_events.size(); }
  const Event& event(size_t i) const { return m_events[i]; }
  const Assignment& assignment(size_t i) const { return m_assignments[i]; }
  const Guard* guard(int32_t g) const { return g < 0 ? nullptr : &m_guards[size_t(g)]; }
  QString objectName(uint32_t object) const;  // "#0.1 : Ball"
  QString className(uint32_t object) const;
  QString fieldName(uint32_t object, int32_t slot) const;
  // "h' = -3.2 -> 2.24; bounces = 0 -> 1", each number rounded to `digits` significant
  // digits (0: exact, every digit Acumen prints).
  QString assignmentsText(const Event& e, int digits = 0) const;
  const std::vector<Warning>& warnings() const { return m_warnings; }
  // The objects seen, in the order they first had an event.
  const std::vector<uint32_t>& objects() const { return m_objectOrder; }
  int line(uint32_t offset) const;

 private:
  struct ObjectInfo {
    QString id, cls;
    int32_t classIndex;
  };
  struct Streak {  // successive firings of one (object, guard)
    double last = 0, lastGap = 0, firstGap = 0;
    int steps = 0, shrinking = 0;
    bool warnedChatter = false, warnedZeno = false;
  };
  int32_t findGuard(int32_t cls, SourceRange r);
  void checkStreak(size_t eventIndex, double timeStep);

  const CompiledModel& m_model;
  const SourceFile& m_file;
  std::vector<Event> m_events;
  std::vector<Assignment> m_assignments;
  std::vector<Guard> m_guards;
  std::unordered_map<uint64_t, int32_t> m_guardOf;                // (class, range begin) -> guard
  std::map<std::pair<const CStmt*, int>, int32_t> m_guardOfStmt;  // (if/switch, branch)
  std::unordered_map<uint32_t, ObjectInfo> m_objects;
  std::vector<uint32_t> m_objectOrder;
  std::unordered_map<uint64_t, Streak> m_streaks;  // (object, guard) -> streak
  std::vector<Warning> m_warnings;
  double m_instant = -1;
  int m_atInstant = 0;
  bool m_warnedInstant = false;
};

}  // namespace acumen::ide
