// The semantics interface and its registry (spec 8 and 9). A semantics is a step function
// `step(const CompiledModel&, State&)` over the mutable simulation State; the registry lists
// every semantics with an id, aliases, a display name and a one-line description for the CLI
// (`acumen-cli semantics`, `--semantics ID`) and the IDE's Semantics menu.
//
// Built in: traditional (alias reference; spec 8, bit-faithful), forward-euler (alias
// experimental; spec 9 "Traditional (Exp.)"), sequential-2012 (alias original; spec 9
// "Traditional 2012", local expansion); reference-2014 and reference-2015 (DIALECT-2015 3,
// semantics_reference.h).
//
// Writing another semantics in its own file (see core/sim/README.md and engine.h for the hooks):
//   class MySemantics : public Semantics { ... };
//   void registerMySemantics(SemanticsRegistry& r) { r.add(std::make_unique<MySemantics>()); }
// and either list it in semantics.cpp's built-in table, or (for the solver semantics) provide
// the header core/sim/semantics_rk4.h / semantics_dopri45.h / semantics_bdf.h declaring
// `void registerRk4Semantics(SemanticsRegistry&)` (resp. registerDopri45Semantics,
// registerBdfSemantics): semantics.cpp includes each header that exists (__has_include) and
// calls the function, which also makes the linker keep that object file of the static library.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/vm.h"
#include "core/sim/events.h"
#include "core/support/diagnostics.h"

namespace acumen::sim {

struct SemanticsInfo {
  std::string id;                    // "traditional"
  std::vector<std::string> aliases;  // {"reference"}
  std::string displayName;           // "Traditional (2013)"
  std::string description;           // one line
};

// Per-run data a semantics may keep in the State (solver buffers, an integrator ...).
class SemanticsData {
 public:
  virtual ~SemanticsData() = default;
};

enum class StepStatus { Ok, Error, Cancelled };

// Options the driver passes into the State. Each limit is documented in the table of
// core/README.md ("Limits"), set per run by the CLI flag of the same name, and named in the
// error that reports it.
struct RunLimits {
  uint64_t maxDiscreteSteps = 100'000;  // --max-discrete-steps: at one instant (FIX-13)
  size_t maxLiveObjects = 10'000'000;   // --max-objects: a bound instead of an out-of-memory kill
  uint64_t maxTimeSteps = 100'000'000;  // --max-time-steps: continuous steps of one run
  size_t maxObjectDepth = 1000;         // --max-object-depth: depth of the object tree
  size_t maxVectorLength = 1'000'000;   // --max-vector-length: values in one vector, nested too
};

// The mutable simulation state: the store (spec 8.1) plus the interpreter's scratch buffers.
struct State {
  explicit State(const CompiledModel& m) : machine(m) {}
  Machine machine;
  ResultType resultType = ResultType::Discrete;
  uint64_t discreteStepsAtInstant = 0;
  RunLimits limits;
  std::optional<Diagnostic> error;  // set when a step returns StepStatus::Error
  RuntimeError errorInfo;           // the structured form of `error`
  double errorTime = 0;
  std::unique_ptr<SemanticsData> data;  // owned by the semantics that runs this state
  bool runEnded = false;  // set by a semantics that ends exactly at endTime (rk4, dopri45, bdf)
  EventListener* events = nullptr;  // discrete events are reported here when set (events.h)

  Store& store() { return machine.store; }
  const Store& store() const { return machine.store; }
  double time() const;
  double timeStep() const;
  double endTime() const;
  void setTime(double t);
  void setResultType(ResultType r);  // also updates simulator.resultType
};

class Semantics {
 public:
  virtual ~Semantics() = default;
  virtual const SemanticsInfo& info() const = 0;
  // The interpreter switches this semantics runs with (expansion, discrete/continuous writes).
  virtual ExecConfig execConfig() const { return {}; }
  // Called once after the initial store is built (allocate solver buffers in state.data).
  virtual StepStatus start(const CompiledModel& m, State& s) const { return StepStatus::Ok; }
  // One step of the state machine (8.3): discrete when resultType is @Discrete or
  // @Continuous, continuous when it is @FixedPoint. Sets state.resultType.
  virtual StepStatus step(const CompiledModel& m, State& s) const = 0;
  // The end rule, checked before every step (8.7: the run is over once time > endTime).
  virtual bool endReached(const State& s, double time, double endTime) const {
    return time > endTime;
  }
  // Output rules (DIALECT-2015 4): the snapshots of LegacyDumpSample (true) or DumpSample,
  // and whether stores show the 2015 `type` field.
  virtual bool legacySnapshots() const { return true; }
  virtual bool typeField() const { return false; }
  // The static checks of Reference 2014/2015 (checkReferenceRules, resolve.h) apply before a
  // run (DIALECT-2015 2.1, 5.1, 7.2); the pipeline makes them when this semantics is chosen.
  virtual bool referenceRules() const { return false; }
  // Runs the program after the binding-time specialization of HEAD's 2015 recorder
  // (CompiledModel::specialized, core/eval/specialize.h) when the model has one.
  virtual bool specialized() const { return false; }
  // Runs the constructs only HEAD's Reference 2015 has (the field test `a?f`, `create f.g()`
  // in `initially`); for the others the pipeline reports them (checkReference2015Only).
  virtual bool runs2015Only() const { return false; }
  // The real Acumen's version of this semantics rejects the 2016 derivative notation
  // (symbolicDifWithoutBTA); ours runs it after the symbolic pass and warns (FIX-20).
  virtual bool symbolicDifWithoutBta() const { return false; }
  // HEAD's Reference interpreters take a continuous step whatever simulator.timeStep holds:
  // `time := time + timeStep` may leave time where it is (a step of 0, or one too small to
  // change time), and the step still integrates and applies the continuous assignments. A
  // semantics that says so is given such steps (Simulation::checkTime), at most
  // kMaxStalledSteps in a row; the others report them as errors.
  virtual bool stallingSteps() const { return false; }
};

// Continuous steps in a row that leave simulator.time unchanged, for the semantics with
// stallingSteps(): more is the error that time does not advance.
inline constexpr uint64_t kMaxStalledSteps = 10000;

class SemanticsRegistry {
 public:
  void add(std::unique_ptr<Semantics> s);
  // By id or alias; null when unknown.
  const Semantics* find(std::string_view idOrAlias) const;
  const std::vector<std::unique_ptr<Semantics>>& all() const { return list_; }
  const Semantics& defaultSemantics() const;  // traditional

 private:
  std::vector<std::unique_ptr<Semantics>> list_;
};

// The process-wide registry, filled on first use with the built-in semantics and every
// registration function described above.
SemanticsRegistry& registry();

// Static registrar, for semantics linked into an executable directly (not via the library).
struct RegisterSemantics {
  explicit RegisterSemantics(std::unique_ptr<Semantics> s) { registry().add(std::move(s)); }
};

}  // namespace acumen::sim
