// Parameter sweeps (virtual testing, issue 13): one compiled model run over many values of the
// parameters it sets at creation, every run checked and measured.
//
//  * Parameters (sweepParameters): every value the initial store takes from a create argument or
//    a private initialiser of Main or of an object created directly in a private section
//    (`q := create HoverQuad(1.5)` in Main, then `quad := create QuadCopter(...)` in HoverQuad),
//    named by the path of fields from Main: `Main.kp`, `q.height`, `q.quad.Ax`, `q.pid.k_p`.
//    A run replaces them through Machine::initOverrides, so everything computed from them in the
//    private sections follows, exactly as if the model had been written with the other value.
//  * Plan (makePlan): `--set NAME=SPEC` lists (value, `a,b,c`, range `a:step:b`) and
//    distributions (`uniform(a,b)`, `normal(mu,sigma)`, `--samples N --seed S`), crossed (or
//    zipped) into one row of values per run. The random draws depend on the seed, the name and
//    the sample number only (splitmix64, Box-Muller), so a plan is the same on every machine.
//  * Measures: Acumen expressions (the project's parser, ParseOptions::pathAccess, and the
//    operator and function tables of core/eval/builtins.h) over the fields reached from Main,
//    evaluated on the final store, or over the output rows with max(E), min(E), final(E),
//    at(t, E) (E at the last row at or before t), and for a condition C: count(C) (how many
//    times C became true), first(C) and last(C) (the time of the first and last row where C
//    holds; an error when it never does). `--require EXPR` is a boolean measure a passing run
//    must make true.
//  * Runs (Sweep::run): each run its own Simulation (State, Machine with its kernels and native
//    code) over the one shared, immutable CompiledModel and plan, on a oneTBB task arena; results
//    are handed over in run order, so rows and summaries are the same whatever the thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/vm.h"
#include "core/lang/ast.h"
#include "core/sim/semantics.h"
#include "core/sim/simulation.h"

namespace acumen::sim {

// A value the model sets at creation that a sweep can replace.
struct SweepParam {
  std::string name;           // "q.pid.k_p"
  std::vector<int32_t> path;  // InitOverride::path
  int32_t slot = -1;
  bool isParameter = false;  // a create argument (else a private initialiser)
  Value defaultValue;
  SourceRange range;  // the argument or initialiser in the model
};

// Builds the initial store once (with no overrides) and lists every such value, in creation
// order. Object references, #none and class names are left out (they cannot be set). False,
// with `error`, when Main's private section fails.
bool sweepParameters(const CompiledModel& model, std::vector<SweepParam>& out, std::string& error);

// One --set NAME=SPEC.
struct ParamSpec {
  enum class Kind { Values, Uniform, Normal };
  std::string name;
  std::string text;  // SPEC as given
  Kind kind = Kind::Values;
  std::vector<Value> values;  // Values: the value, the list, or the range expanded
  double a = 0, b = 0;        // uniform(a, b) / normal(mu, sigma)
};
// Parses "NAME=SPEC". SPEC: an Acumen constant (number, string, boolean, vector, `pi/2` ...),
// a list `a,b,c` of them, a range `a:step:b` (a + i*step, by multiplication, up to b; integers
// stay integers), `uniform(a,b)` or `normal(mu,sigma)`. False with a message on bad input.
bool parseParamSpec(const std::string& text, ParamSpec& out, std::string& error);

struct PlanOptions {
  bool zip = false;    // the lists side by side (equal lengths) instead of their product
  size_t samples = 0;  // draws of the distributions (required when there is one)
  uint64_t seed = 1;
  size_t maxRuns = 1'000'000;  // more needs `allowLarge`
  bool allowLarge = false;
};

struct SweepPlan {
  std::vector<SweepParam> params;        // the parameters varied, in --set order
  std::vector<std::string> specs;        // their SPEC texts
  std::vector<std::vector<Value>> runs;  // per run, one value per parameter
  uint64_t seed = 1;
  size_t samples = 0;
  bool zip = false;
};

// Without --zip: the product of the lists in --set order (the first slowest), the
// distributions drawn `samples` times together as one more factor at the place of the first
// of them. With --zip: run i takes entry i of every list (a single value repeats), the
// distributions drawn once per run. Checks names (listing those that exist), types against the
// model's own values (numbers, booleans, strings, vectors of the same length), the run count.
bool makePlan(const std::vector<SweepParam>& known, const std::vector<ParamSpec>& sets,
              const PlanOptions& options, SweepPlan& out, std::string& error);

// The overrides of run `i` of a plan.
std::vector<InitOverride> planOverrides(const SweepPlan& plan, size_t i);
// The overrides of one run given as NAME=VALUE texts (one value each), for opening one run of a
// sweep again as an ordinary run (SimulationOptions::initOverrides). False with a message.
bool overridesFor(const CompiledModel& model, const std::vector<std::string>& sets,
                  std::vector<InitOverride>& out, std::string& error);

// A measure (or a requirement): NAME=EXPR.
struct Measure {
  std::string name;
  std::string text;
  std::shared_ptr<const SourceFile> source;  // the text, for the parser's ranges
  std::shared_ptr<const Expr> expr;
  // Interned name ids of the Var and Field nodes (-1: not a name of the model).
  std::vector<std::pair<const Expr*, int32_t>> nameIds;
  // The aggregate calls (max, min, final, at, count, first, last) inside expr, in order;
  // `atTime` for at(t, E).
  struct Aggregate {
    enum class Kind { Max, Min, Final, At, Count, First, Last } kind;
    const Expr* call;  // the call node
    const Expr* arg;   // E
    double atTime = 0;
  };
  std::vector<Aggregate> aggregates;
};
// Parses "NAME=EXPR" (a requirement may be given without a name: its name is then its text).
// `model` checks the names a measure reads against the initial store (a typo is an error now,
// not in every run). False with a message naming the measure and its text.
bool parseMeasure(const std::string& text, bool nameOptional, const CompiledModel& model,
                  Measure& out, std::string& error);

struct RunResult {
  enum class Status { Pass, Fail, Error, Cancelled };
  size_t index = 0;
  Status status = Status::Pass;
  std::vector<std::optional<Value>> measures;  // nullopt: did not evaluate (message says why)
  std::string message;                         // why the run failed; empty when it passed
  double endTime = 0;                          // the simulated time reached
  uint64_t rows = 0;
  double wallSeconds = 0;
  // SweepRunOptions::series at each output row (time, value); seriesError says why it stopped.
  std::vector<std::pair<double, double>> series;
  std::string seriesError;
};
const char* statusName(RunResult::Status s);  // "pass", "fail", "error", "cancelled"

struct SweepRunOptions {
  const Semantics* semantics = nullptr;  // default: traditional
  SimulationOptions simulation;          // the engine switches too (SimulationOptions::engine)
  unsigned threads = 0;                  // 0: every core
  // The order in which runs start (a permutation of 0..n-1; empty: 0, 1, ...). Results are
  // handed over in run order whatever it is (tests shuffle it).
  std::vector<size_t> order;
  const std::atomic<bool>* cancel = nullptr;
  // A numeric expression over one row (a measure without aggregates) recorded at every output
  // row of every run into RunResult::series: the IDE's fan plot. Null: nothing recorded.
  const Measure* series = nullptr;
  // Called with each finished run, in run order, one at a time (any thread). Cancelled runs
  // are not passed on.
  std::function<void(const RunResult&)> onResult;
  // Called on the run's thread as run `index` starts (not serialised: may be concurrent).
  std::function<void(size_t index)> onStart;
  // Called after each run finishes (done counts finished runs), one at a time.
  std::function<void(size_t done, size_t total)> onProgress;
};

class Sweep {
 public:
  Sweep(const CompiledModel& model, SweepPlan plan, std::vector<Measure> measures,
        std::vector<Measure> requirements);
  const SweepPlan& plan() const { return plan_; }
  const std::vector<Measure>& measures() const { return measures_; }
  const std::vector<Measure>& requirements() const { return requirements_; }
  size_t runCount() const { return plan_.runs.size(); }
  // Runs `indices` (all when empty) and returns their results in the order given by `indices`
  // (run order when empty); a cancelled run has status Cancelled.
  std::vector<RunResult> run(const SweepRunOptions& options,
                             const std::vector<size_t>& indices = {}) const;
  // One run, on the calling thread.
  RunResult runOne(size_t index, const SweepRunOptions& options) const;

 private:
  const CompiledModel& model_;
  SweepPlan plan_;
  std::vector<Measure> measures_, requirements_;
};

// Output: a value as it appears in a row (numbers shortest round-trip, `true`, strings and
// vectors in source form).
std::string rowValueText(const Value& v);
// CSV: a header line, then one line per run.
std::string csvHeader(const Sweep& s);
std::string csvRow(const Sweep& s, const RunResult& r);
// JSON lines: one object per run {"run", "params": {...}, "measures": {...}, "status",
// "message", "end_time", "wall_s"}.
std::string jsonRow(const Sweep& s, const RunResult& r);

// Reads a line jsonRow wrote back (measures as JSON holds them: integers, doubles, booleans,
// strings, vectors; "nan", "inf", "-inf" as doubles). False with a message.
bool parseJsonRow(const std::string& line, const Sweep& s, RunResult& out, std::string& error);

// A fingerprint of a model's text (FNV-1a, 16 hex digits): a plan directory records it and
// refuses to run or collect for another version of the model.
std::string modelFingerprint(const std::string& text);
// Chunk i of k of a sweep of n runs: the run indices i*n/k .. (i+1)*n/k - 1.
std::vector<size_t> chunkIndices(size_t runs, size_t chunks, size_t i);

// The summary: runs, passed, failed, and per measure the largest and smallest value with the
// run and parameters that gave them (the worst case, whichever way is worse for it).
std::string summaryText(const Sweep& s, const std::vector<RunResult>& results);

}  // namespace acumen::sim
