// The core headers come before any Qt header (Qt's `slots` macro, see engine_session.cpp).
#include "core/eval/store.h"
#include "core/eval/vm.h"
#include "core/sim/events.h"

#include "app/ide/event_log.h"

#include <algorithm>
#include <cmath>

namespace acumen::ide {
namespace {

bool inside(SourceRange outer, SourceRange inner) {
  return outer.begin <= inner.begin && inner.end <= outer.end && outer.end > outer.begin;
}

// The innermost if branch or switch case of `body` holding `r`.
struct Found {
  const CStmt* stmt = nullptr;
  int branch = 0;  // if: 0 then, 1 else; switch: the case
};
void innermost(const std::vector<CStmt>& body, SourceRange r, Found& f) {
  for (const CStmt& s : body) {
    if (!inside(s.range, r)) continue;
    if (s.op == StmtOp::If) {
      bool inElse = false;
      for (const CStmt& e : s.elseBody) inElse = inElse || inside(e.range, r);
      f = {&s, inElse ? 1 : 0};
      innermost(inElse ? s.elseBody : s.body, r, f);
    } else if (s.op == StmtOp::Switch) {
      for (size_t k = 0; k < s.cases.size(); ++k) {
        bool here = k < s.caseRanges.size() && inside(s.caseRanges[k], r);
        for (const CStmt& c : s.cases[k]) here = here || inside(c.range, r);
        if (!here) continue;
        f = {&s, static_cast<int>(k)};
        innermost(s.cases[k], r, f);
        break;
      }
    } else {
      innermost(s.body, r, f);
      innermost(s.elseBody, r, f);
    }
    return;
  }
}

constexpr int kChatterSteps = 20;   // successive steps one guard fires in: chattering
constexpr int kZenoShrinks = 8;     // successive shrinking gaps between firings: Zeno
constexpr int kInstantSteps = 100;  // discrete steps at one instant

}  // namespace

int EventLog::line(uint32_t offset) const {
  std::string_view t = m_file.text();
  return 1 + static_cast<int>(
                 std::count(t.begin(), t.begin() + std::min<size_t>(offset, t.size()), '\n'));
}

int32_t EventLog::findGuard(int32_t cls, SourceRange r) {
  uint64_t key = (uint64_t(uint32_t(cls)) << 32) | r.begin;
  auto it = m_guardOf.find(key);
  if (it != m_guardOf.end()) return it->second;
  Found f;
  if (cls >= 0 && size_t(cls) < m_model.classes.size())
    innermost(m_model.classes[size_t(cls)].body, r, f);
  // An assignment to another object's field (bouncing_ball's `m.p' := ...` writes the
  // mass_1d) sits in the class of the object that ran it: the one whose body holds it.
  for (size_t c = 0; !f.stmt && c < m_model.classes.size(); ++c)
    if (int32_t(c) != cls) innermost(m_model.classes[c].body, r, f);
  int32_t g = -1;
  auto known = m_guardOfStmt.find({f.stmt, f.branch});
  if (f.stmt && known != m_guardOfStmt.end()) {
    g = known->second;
  } else if (f.stmt) {
    auto slice = [&](SourceRange sr) {
      return QString::fromStdString(std::string(m_file.slice(sr))).simplified();
    };
    Guard guard;
    SourceRange cond =
        f.stmt->expr >= 0 ? m_model.nodes[size_t(f.stmt->expr)].range : f.stmt->range;
    if (f.stmt->op == StmtOp::If) {
      guard.range = cond;
      guard.text = (f.branch ? QStringLiteral("else of if ") : QStringLiteral("if ")) + slice(cond);
    } else {
      SourceRange label = size_t(f.branch) < f.stmt->caseRanges.size()
                              ? f.stmt->caseRanges[size_t(f.branch)]
                              : f.stmt->range;
      guard.range = label;
      guard.text = slice(label) + QStringLiteral(" of switch ") + slice(cond);
    }
    guard.line = line(guard.range.begin);
    g = static_cast<int32_t>(m_guards.size());
    m_guards.push_back(std::move(guard));
    m_guardOfStmt.emplace(std::make_pair(f.stmt, f.branch), g);
  }
  m_guardOf.emplace(key, g);
  return g;
}

void EventLog::add(const sim::DiscreteEvent& e, double timeStep) {
  const Machine& M = *e.machine;
  if (e.time != m_instant) {
    m_instant = e.time;
    m_atInstant = 0;
  }
  size_t firstNew = m_events.size();
  for (const sim::EventAssignment& a : e.assignments) {
    auto [it, fresh] = m_objects.try_emplace(a.object);
    if (fresh) {
      const ObjectRec& o = M.store.objects[a.object];
      it->second.id = QString::fromStdString(M.store.idText(a.object));
      it->second.classIndex = o.cls;
      it->second.cls =
          o.cls >= 0 ? QString::fromStdString(m_model.classes[size_t(o.cls)].name) : QString();
      m_objectOrder.push_back(a.object);
    }
    int32_t g = findGuard(it->second.classIndex, a.range);
    // Assignments of one object under one guard form one event (one row of the inspector).
    Event* ev = nullptr;
    for (size_t i = firstNew; i < m_events.size(); ++i)
      if (m_events[i].object == a.object && m_events[i].guard == g &&
          m_events[i].firstAssignment + m_events[i].assignmentCount == m_assignments.size())
        ev = &m_events[i];
    if (!ev) {
      m_events.push_back({e.time, a.object, g, static_cast<uint32_t>(m_assignments.size()), 0});
      ev = &m_events.back();
    }
    m_assignments.push_back({a.slot, *a.before, *a.after, a.range});
    ++ev->assignmentCount;
  }
  for (size_t i = firstNew; i < m_events.size(); ++i) checkStreak(i, timeStep);
  if (++m_atInstant >= kInstantSteps && !m_warnedInstant && !m_events.empty()) {
    m_warnedInstant = true;
    m_warnings.push_back(
        {m_events.size() - 1, QStringLiteral("Chattering: %1 discrete steps at time %2 without a "
                                             "fixed point")
                                  .arg(m_atInstant)
                                  .arg(e.time, 0, 'g', 10)});
  }
}

// Chattering: one guard fires in many successive time steps. Zeno: the gaps between its
// firings keep shrinking (the events accumulate towards a point in time).
void EventLog::checkStreak(size_t i, double timeStep) {
  const Event& ev = m_events[i];
  Streak& s = m_streaks[(uint64_t(ev.object) << 32) | uint32_t(ev.guard)];
  double gap = ev.time - s.last;
  bool first = s.steps == 0;
  s.steps = !first && gap <= 1.5 * timeStep ? s.steps + 1 : 1;
  if (!first && gap > 0) {
    s.shrinking = s.lastGap > 0 && gap < 0.95 * s.lastGap ? s.shrinking + 1 : 0;
    if (s.shrinking == 1) s.firstGap = s.lastGap;
    s.lastGap = gap;
  }
  s.last = ev.time;
  QString where = objectName(ev.object);
  if (const Guard* g = guard(ev.guard))
    where += QStringLiteral(", line %1 (%2)").arg(g->line).arg(g->text);
  if (s.steps >= kChatterSteps && !s.warnedChatter) {
    s.warnedChatter = true;
    m_warnings.push_back({i, QStringLiteral("Chattering: %1 fired in %2 successive time steps up "
                                            "to time %3")
                                 .arg(where)
                                 .arg(s.steps)
                                 .arg(ev.time, 0, 'g', 10)});
  }
  if (s.shrinking >= kZenoShrinks && !s.warnedZeno) {
    s.warnedZeno = true;
    m_warnings.push_back({i, QStringLiteral("Zeno behaviour: the events of %1 come ever faster "
                                            "(gap %2 down to %3) near time %4")
                                 .arg(where)
                                 .arg(s.firstGap, 0, 'g', 4)
                                 .arg(s.lastGap, 0, 'g', 4)
                                 .arg(ev.time, 0, 'g', 10)});
  }
}

QString EventLog::objectName(uint32_t object) const {
  auto it = m_objects.find(object);
  return it == m_objects.end() ? QString() : it->second.id + QStringLiteral(" : ") + it->second.cls;
}

QString EventLog::className(uint32_t object) const {
  auto it = m_objects.find(object);
  return it == m_objects.end() ? QString() : it->second.cls;
}

QString EventLog::fieldName(uint32_t object, int32_t slot) const {
  auto it = m_objects.find(object);
  if (it == m_objects.end() || it->second.classIndex < 0) return QString();
  const ClassInfo& c = m_model.classes[size_t(it->second.classIndex)];
  return slot >= 0 && size_t(slot) < c.fields.size()
             ? QString::fromStdString(c.fields[size_t(slot)].str())
             : QString();
}

QString EventLog::assignmentsText(const Event& e, int digits) const {
  QString out;
  // Acumen's number format, of the value rounded to `digits` significant digits (0: exact).
  auto show = [digits](const Value& v) {
    if (!v.isNumber()) return QString::fromStdString(formatValue(v));
    double x = v.asDouble();
    if (digits > 0 && std::isfinite(x)) x = QString::number(x, 'g', digits).toDouble();
    return QString::fromStdString(formatDouble(x));
  };
  for (uint32_t k = 0; k < e.assignmentCount; ++k) {
    const Assignment& a = m_assignments[e.firstAssignment + k];
    if (!out.isEmpty()) out += QStringLiteral("; ");
    out += fieldName(e.object, a.slot) + QStringLiteral(" = ") + show(a.before) +
           QStringLiteral(" \u2192 ") + show(a.after);
  }
  return out;
}

}  // namespace acumen::ide
