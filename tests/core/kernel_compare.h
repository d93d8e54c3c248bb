// The kernels' differential comparison (tests/core/kernel_test.cpp, kernel_fuzz_test.cpp): a
// model run with kernels against the same model run by the tree walk alone must agree in
// everything observable, doubles by bit pattern (Value::sameBits, FIX-14's comparison).
#pragma once

#include <bit>
#include <cstdint>
#include <regex>
#include <sstream>
#include <string>

#include "tests/core/sim_helpers.h"

namespace acumen::testing {

// A value for a message, with its kind and, for a double, its bits.
inline std::string show(const Value& v) {
  std::string s = formatValue(v);
  s += " (";
  s += valueKindName(v.kind());
  if (v.isDouble()) {
    std::ostringstream o;
    o << std::hex << std::bit_cast<uint64_t>(v.rawDouble());
    s += " 0x" + o.str();
  }
  return s + ")";
}

inline bool sameBitsD(double a, double b) {
  return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b);
}

// The first difference between run `k` (kernels) and run `t` (tree walk only), or "".
inline std::string firstDifference(const Run& k, const Run& t) {
  std::ostringstream o;
  if (k.status != t.status) {
    o << "status " << static_cast<int>(k.status) << " vs " << static_cast<int>(t.status)
      << "; errors: [" << k.errorText() << "] vs [" << t.errorText() << "]";
    return o.str();
  }
  const Diagnostic* dk = k.sim->error();
  const Diagnostic* dt = t.sim->error();
  if ((dk == nullptr) != (dt == nullptr)) return "error present in only one run";
  if (dk) {
    if (dk->message != dt->message)
      return "error message [" + dk->message + "] vs [" + dt->message + "]";
    if (dk->range.begin != dt->range.begin || dk->range.end != dt->range.end) {
      o << "error range " << dk->range.begin << ".." << dk->range.end << " vs " << dt->range.begin
        << ".." << dt->range.end << " (" << dk->message << ")";
      return o.str();
    }
    if (dk->kind != dt->kind) return "error kind differs";
    const RuntimeError &ek = k.sim->errorInfo(), &et = t.sim->errorInfo();
    if (ek.message != et.message || ek.object != et.object || ek.field != et.field)
      return "errorInfo differs: [" + ek.message + "|" + ek.field + "] vs [" + et.message + "|" +
             et.field + "]";
    if (!sameBitsD(k.sim->state().errorTime, t.sim->state().errorTime))
      return "errorTime " + formatDouble(k.sim->state().errorTime) + " vs " +
             formatDouble(t.sim->state().errorTime);
  }
  if (k.sim->stepCount() != t.sim->stepCount()) {
    o << "stepCount " << k.sim->stepCount() << " vs " << t.sim->stepCount();
    return o.str();
  }
  if (k.sim->rowCount() != t.sim->rowCount()) {
    o << "rowCount " << k.sim->rowCount() << " vs " << t.sim->rowCount();
    return o.str();
  }
  if (!sameBitsD(k.time(), t.time()))
    return "final time " + formatDouble(k.time()) + " vs " + formatDouble(t.time());

  const sim::Trace &a = k.trace, &b = t.trace;
  if (a.rowCount() != b.rowCount()) {
    o << "trace rows " << a.rowCount() << " vs " << b.rowCount();
    return o.str();
  }
  for (size_t r = 0; r < a.rowCount(); ++r) {
    if (!sameBitsD(a.time(r), b.time(r)) || a.resultType(r) != b.resultType(r)) {
      o << "row " << r << ": time " << formatDouble(a.time(r)) << " "
        << resultTypeSpelling(a.resultType(r)) << " vs " << formatDouble(b.time(r)) << " "
        << resultTypeSpelling(b.resultType(r));
      return o.str();
    }
  }
  if (a.columnCount() != b.columnCount()) {
    o << "trace columns " << a.columnCount() << " vs " << b.columnCount();
    return o.str();
  }
  for (size_t c = 0; c < a.columnCount(); ++c) {
    const sim::Trace::Column &ca = a.column(c), &cb = b.column(c);
    if (ca.header != cb.header || ca.firstRow != cb.firstRow ||
        ca.values.size() != cb.values.size()) {
      o << "column " << c << ": " << ca.header << " from " << ca.firstRow << " x"
        << ca.values.size() << " vs " << cb.header << " from " << cb.firstRow << " x"
        << cb.values.size();
      return o.str();
    }
    for (size_t r = 0; r < ca.values.size(); ++r)
      if (!Value::sameBits(ca.values[r], cb.values[r])) {
        o << "row " << ca.firstRow + r << " (time " << formatDouble(a.time(ca.firstRow + r)) << " "
          << resultTypeSpelling(a.resultType(ca.firstRow + r)) << ") " << ca.header << ": "
          << show(ca.values[r]) << " vs " << show(cb.values[r]);
        return o.str();
      }
  }
  if (a.objects().size() != b.objects().size()) return "trace objects differ";
  for (size_t i = 0; i < a.objects().size(); ++i) {
    const auto &x = a.objects()[i], &y = b.objects()[i];
    if (x.id != y.id || x.className != y.className || x.firstRow != y.firstRow ||
        x.endRow != y.endRow)
      return "trace object " + x.id + " vs " + y.id;
  }

  const Store &sa = k.sim->state().store(), &sb = t.sim->state().store();
  if (sa.objects.size() != sb.objects.size() || sa.slots.size() != sb.slots.size())
    return "store sizes differ";
  for (size_t i = 0; i < sa.objects.size(); ++i) {
    const ObjectRec &x = sa.objects[i], &y = sb.objects[i];
    if (sa.idText(uint32_t(i)) != sb.idText(uint32_t(i)) || x.cls != y.cls || x.alive != y.alive ||
        x.parent != y.parent || x.base != y.base ||
        sa.children(uint32_t(i)) != sb.children(uint32_t(i)))
      return "store object " + sa.idText(uint32_t(i)) + " vs " + sb.idText(uint32_t(i));
  }
  for (size_t s = 0; s < sa.slots.size(); ++s)
    if (!Value::sameBits(sa.slots[s], sb.slots[s])) {
      o << "final store slot " << s << ": " << show(sa.slots[s]) << " vs " << show(sb.slots[s]);
      return o.str();
    }
  return "";
}

// Kernel lanes that really ran (not all handed to the interpreter), summed over the report.
inline uint64_t kernelLanesDone(const std::string& report) {
  static const std::regex re(R"((\d+) lanes, (\d+) run by the interpreter)");
  uint64_t done = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), re);
       it != std::sregex_iterator(); ++it) {
    uint64_t run = std::stoull((*it)[1]), failed = std::stoull((*it)[2]);
    if (run > failed) done += run - failed;
  }
  return done;
}

// Kernel lanes run, including those handed to the interpreter.
inline uint64_t kernelLanesTried(const std::string& report) {
  static const std::regex re(R"((\d+) lanes, (\d+) run by the interpreter)");
  uint64_t tried = 0;
  for (auto it = std::sregex_iterator(report.begin(), report.end(), re);
       it != std::sregex_iterator(); ++it)
    tried += std::stoull((*it)[1]);
  return tried;
}

}  // namespace acumen::testing
