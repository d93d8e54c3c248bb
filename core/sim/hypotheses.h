// Hypotheses (DIALECT-2015 5.1, Metadata.scala): each evaluation gives an outcome triple
// (initial, momentary, overall) per (object, class, name); successive evaluations are combined
// (the earliest failure wins; a failure at the instant of the next evaluation becomes
// momentary); the end-of-run report in text (4.5) and JSON (4.4) forms.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/eval/value.h"

namespace acumen::sim {

struct HypothesisOutcome {
  enum Kind : uint8_t { Success, InitialFailure, Failure } kind = Success;
  double time = 0;
  std::vector<std::pair<std::string, std::string>> counterexample;  // (field, value text)
};

class HypothesisLog {
 public:
  struct Result {
    std::vector<int32_t> id;  // the object's id, for the order of the report (FIX-24)
    std::string idText;       // "#0.1"
    std::string className;
    std::string name;
    bool named = false;
    uint32_t order = 0;  // the statement's position in its class
    HypothesisOutcome initial, momentary, overall;
  };
  // One evaluation of every hypothesis collected in a step, over the time domain [lo, hi].
  void combine(std::vector<Result> fresh, double lo, double hi);
  bool empty() const { return !any_; }
  std::string reportText() const;
  std::string reportJson() const;  // {"report": ..., "results": [...]}

 private:
  bool any_ = false;
  double lo_ = 0, hi_ = 0;
  std::vector<Result> results_;
};

}  // namespace acumen::sim
