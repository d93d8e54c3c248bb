// DIALECT-2015 5.1: combining hypothesis outcomes and the report (SomeMetadata.combine,
// StringHypothesisOutcomeSummary of HEAD's Metadata.scala).
#include "core/sim/hypotheses.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "core/eval/store.h"

namespace acumen::sim {

namespace {

using Outcome = HypothesisOutcome;

// The more significant of two outcomes: a failure before a success, the earlier failure first.
const Outcome& pick(const Outcome& a, const Outcome& b) {
  if (a.kind == Outcome::Success) return b;
  if (a.kind == Outcome::InitialFailure) return a;
  if (b.kind == Outcome::Failure) return a.time <= b.time ? a : b;
  return a;
}

bool sameKey(const HypothesisLog::Result& a, const HypothesisLog::Result& b) {
  return a.idText == b.idText && a.className == b.className && a.named == b.named &&
         (!a.named || a.name == b.name);
}

// A failure at the end of the old domain, which the new evaluation shares: only momentary.
bool momentary(const Outcome& o, double oldHi, double newHi) {
  return oldHi == newHi && o.kind == Outcome::Failure && o.time == oldHi;
}

std::string failText(const std::string& prefix, const std::string& t, const Outcome& o) {
  std::string s = prefix + (t.empty() ? "" : " " + t);
  for (size_t i = 0; i < o.counterexample.size(); ++i)
    s += (i ? ", " : ", where ") + o.counterexample[i].first + " = " + o.counterexample[i].second;
  return s;
}

struct Verdict {
  char symbol;
  const char* word;
  std::vector<std::string> lines;  // the first is the verdict's own line
};

Verdict verdictOf(const HypothesisLog::Result& r) {
  Verdict v{'+', "TRUE", {}};
  std::vector<std::string> sub;
  if (r.momentary.kind == Outcome::Failure)
    sub.push_back(
        failText("Falsified momentarily at", formatDouble(r.momentary.time), r.momentary));
  if (r.initial.kind == Outcome::InitialFailure)
    sub.push_back(failText("Falsified initially", "", r.initial));
  if (r.overall.kind == Outcome::Failure) {
    v = {'-', "FALSE", {failText("Falsified at", formatDouble(r.overall.time), r.overall)}};
  } else if (!sub.empty()) {
    v = {'~', "INCONCLUSIVE", {"Tested almost everywhere"}};
  } else {
    v.lines = {"Tested"};
    return v;
  }
  v.lines.insert(v.lines.end(), sub.begin(), sub.end());
  return v;
}

}  // namespace

void HypothesisLog::combine(std::vector<Result> fresh, double lo, double hi) {
  if (fresh.empty()) return;
  // Within one evaluation a key appears once (the last one wins, as in a map).
  std::vector<Result> now;
  for (Result& r : fresh) {
    auto it = std::find_if(now.begin(), now.end(), [&](const Result& x) { return sameKey(x, r); });
    if (it != now.end())
      *it = std::move(r);
    else
      now.push_back(std::move(r));
  }
  if (!any_) {
    any_ = true;
    lo_ = lo;
    hi_ = hi;
    results_ = std::move(now);
    return;
  }
  std::vector<bool> seen(now.size(), false);
  for (Result& old : results_) {
    auto it =
        std::find_if(now.begin(), now.end(), [&](const Result& x) { return sameKey(x, old); });
    if (it == now.end()) {
      if (momentary(old.overall, hi_, hi)) {
        old.momentary = pick(old.overall, old.momentary);
        old.overall = Outcome{};
      }
      continue;
    }
    seen[static_cast<size_t>(it - now.begin())] = true;
    Outcome i = pick(old.initial, it->initial);
    if (momentary(old.overall, hi_, hi)) {
      old.momentary = pick(pick(old.momentary, old.overall), it->momentary);
      old.overall = it->overall;
    } else {
      old.momentary = pick(old.momentary, it->momentary);
      old.overall = pick(old.overall, it->overall);
    }
    old.initial = i;
  }
  for (size_t k = 0; k < now.size(); ++k)
    if (!seen[k]) results_.push_back(std::move(now[k]));
  lo_ = std::min(lo_, lo);
  hi_ = std::max(hi_, hi);
}

std::string HypothesisLog::reportText() const {
  if (!any_) return {};
  std::vector<const Result*> order;
  for (const Result& r : results_) order.push_back(&r);
  std::stable_sort(order.begin(), order.end(), [](const Result* a, const Result* b) {
    if (a->id != b->id) return idLess(a->id, b->id);
    return a->order < b->order;
  });
  size_t lenId = 0, lenCls = 0, lenName = 0;
  for (const Result* r : order) {
    lenId = std::max(lenId, r->idText.size() - 1);
    lenCls = std::max(lenCls, r->className.size());
    lenName = std::max(lenName, r->named ? r->name.size() : 0);
  }
  int t = 0, f = 0, u = 0;
  std::string body;
  for (const Result* r : order) {
    Verdict v = verdictOf(*r);
    (v.symbol == '+' ? t : v.symbol == '-' ? f : u)++;
    std::string sid = "(" + r->idText + ":" + r->className + ")";
    if (sid.size() < lenId + lenCls + 2) sid.resize(lenId + lenCls + 2, ' ');
    std::string shn = r->named ? "'" + r->name + "'" : "";
    if (shn.size() < lenName + 2) shn.resize(lenName + 2, ' ');
    body += std::string(1, v.symbol) + " " + sid + " " + shn + " " + v.lines[0] + "\n";
    for (size_t k = 1; k < v.lines.size(); ++k)
      body += std::string(lenId + lenCls + lenName + 10, ' ') + v.lines[k] + "\n";
  }
  std::string domain = " OVER [" + formatDouble(lo_) + ".." + formatDouble(hi_) + "]";
  std::string header = f > 0   ? "SOME HYPOTHESES FALSIFIED" + domain
                       : u > 0 ? "SOME HYPOTHESES INCONCLUSIVE" + domain
                               : "NO HYPOTHESES FALSIFIED" + domain;
  return header + "\n" + std::to_string(t) + " TRUE, " + std::to_string(f) + " FALSE, " +
         std::to_string(u) + " INCONCLUSIVE\n" + body + "\n";
}

std::string HypothesisLog::reportJson() const {
  nlohmann::ordered_json doc;
  doc["report"] = reportText();
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Result& r : results_) {
    Verdict v = verdictOf(r);
    nlohmann::ordered_json one;
    one["object"] = r.idText;
    one["class"] = r.className;
    one["name"] = r.named ? nlohmann::ordered_json(r.name) : nlohmann::ordered_json(nullptr);
    one["verdict"] = v.word;
    one["lines"] = v.lines;
    list.push_back(std::move(one));
  }
  doc["results"] = std::move(list);
  return doc.dump();
}

}  // namespace acumen::sim
