// The interpreter: evaluates compiled expressions and executes compiled statements of one
// object in the discrete or continuous mode of spec 8.4/8.5, with the pending-assignment set
// A, the continuous write set E and their conflict checks, create/terminate/move (7.5, 7.6)
// and the access rules of 7.7. Steady-state execution does not allocate: every scratch
// buffer keeps its capacity between steps.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/eval/kernel.h"
#include "core/eval/kernel_jit.h"
#include "core/eval/program.h"
#include "core/eval/store.h"

namespace acumen {

// How the statements behave; the semantics of spec 8 and 9 differ only in these switches.
struct ExecConfig {
  bool body2012 = false;           // run the local expansion (Traditional 2012)
  bool immediateDiscrete = false;  // `:=` writes at once, no conflict check (2012)
  bool deferContinuous = false;    // every continuous write collected and applied at the end (Exp.)
  bool skipIntegration = false;    // derivative evaluation: `=[i]` writes are skipped
  // Reference 2014/2015 (DIALECT-2015 3.1, vm_collect.cpp): nothing is written during the
  // traversal; assignments, equations (with the local inline ODEs of 2.4), terminations and
  // moves are collected for the semantics to evaluate and apply afterwards. Tree walk only.
  bool collect = false;
  bool collectEquationsAlways = false;  // 2015: equations are collected in discrete steps too
  bool deferCreate = false;             // 2015: creations collected, performed after traversal
};

// Which engine runs the class bodies, and its switches: run options passed down from the
// caller (sim::SimulationOptions::engine). core/ reads no environment variable; app/ fills
// these from its flags and from ACUMEN_NO_KERNELS, ACUMEN_NO_JIT, ACUMEN_JIT_THRESHOLD,
// ACUMEN_KERNEL_DUMP and ACUMEN_JIT_DUMP (app/engine_environment.h).
struct EngineOptions {
  enum class Engine : uint8_t {
    Reference,  // the interpreter alone: no kernels, no native code
    Kernels,    // class bodies as compiled kernels where they compile (kernel.h)
    Native,     // and native code for a single-object kernel that runs often (kernel_jit.h)
  };
  Engine engine = Engine::Native;
  uint64_t jitThreshold = 200;  // runs of a kernel before it gets native code (Native)
  bool kernelDump = false;      // each kernel's listing, native code sizes, on stderr
  bool jitDump = false;         // the native code as assembly, on stderr
  // Where `print` writes its text (DIALECT-2015 5.3), one call per evaluation, in evaluation
  // order; empty: the text is dropped. The CLI writes to stderr, the IDE to its console.
  std::function<void(const std::string&)> print;
};

// A run-time error of the model, with where it happened. Thrown inside the engine only; the
// simulation layer turns it into a Diagnostic.
struct RuntimeError {
  std::string message;
  SourceRange range;
  uint32_t object = kNoObject;
  std::string field;
};

// Thrown when the cancellation flag is seen.
struct Cancelled {};

// A run-time error with its position already set, thrown inside the interpreter (vm*.cpp) and
// turned back into a RuntimeError where control leaves the Machine.
struct Located {
  RuntimeError e;
};

// A statement collected by a traversal in collect mode (DIALECT-2015 3.1): the object whose
// body holds it (and the locals it sees), the resolved target, and its right side: a node, or
// for the ODEs x^(k) =[i] x^(k+1) of the inline expansion (2.4) the field slot it reads.
struct Collected {
  uint32_t self;
  int32_t selfClass;
  uint32_t obj;
  int32_t slot;
  int32_t expr;  // right side node, or -1: read field srcSlot of obj
  int32_t srcSlot;
  uint32_t env, envCount;  // the locals, in Machine::envPool
  SourceRange range;       // the statement
  // An unknown of a collected SolveLinear (implicit, lagrange): component `component` of the
  // solution of Machine::cSolves[solve] (expr and srcSlot unused); -1: not one.
  int32_t solve = -1;
  uint32_t component = 0;
};

// A creation collected by a Reference 2015 traversal: performed after it (3.3).
struct CollectedCreate {
  uint32_t parent;
  int32_t cls;
  uint32_t args, argCount;  // evaluated arguments, in Machine::envPool
  uint32_t targetObj;       // x+ = create ...: the field written with the new reference
  int32_t targetSlot;       // -1: none
  SourceRange range;
};

struct PendingWrite {
  uint32_t obj;
  uint32_t abs;  // absolute slot index into Store::slots
  int32_t slot;
  Value value;
  SourceRange range;
};

// A comparison atom of an if/switch condition, recorded during a continuous traversal when a
// recorder is installed (zero-crossing detection for the solver semantics): value = lhs - rhs.
struct GuardSample {
  uint32_t object;
  int32_t atom;
  double value;
};

// A value set at creation instead of the model's own (parameter sweeps, core/sim/sweep.h): field
// `slot` of the object reached from Main through `path`, each entry the slot (in its parent's
// class) of a private field whose initialiser is exactly `create C(...)`; an empty path is Main.
// For a parameter slot the value replaces that create's argument, for a private field its
// initialiser (which is then not evaluated).
struct InitOverride {
  std::vector<int32_t> path;
  int32_t slot = -1;
  Value value;
};

// A value initialStore gave a field of an object reachable that way (what a sweep can set).
struct InitRecord {
  std::vector<int32_t> path;
  int32_t cls = -1;
  int32_t slot = -1;
  Value value;
  SourceRange range;  // the argument or the initialiser
};

// Why an object the accelerator was asked to run went through the tree walk instead (the kernel
// report, Machine::kernelStats). The first five: no kernel ran at all; the rest: a kernel lane
// that failed before any effect.
enum class Fallback : uint8_t {
  EngineReference,   // Engine::Reference: the interpreter alone
  GuardSampling,     // a traversal recording guards for zero crossings (the solver semantics)
  Body2012,          // Traditional 2012's local expansion and immediate writes
  ForwardEuler,      // continuous writes deferred to the end of the traversal
  Collect,           // Reference 2014/2015's collect mode
  NotCompiled,       // the class body did not compile (KernelStat::stoppedAt says where, and why)
  FieldKind,         // a field held another kind (or vector length, or string) than compiled
  Reference,         // an object reference: not an object, dead, self, not a child, two names
  TimeStep,          // simulator.timeStep not a double
  WrittenElsewhere,  // a field another object wrote in this traversal (the conflict check)
  Conflict,          // a second continuous write with another value
  NanState,          // NaN or an infinity reaching a state variable
  NanPair,           // a sum or product of two NaNs (which one comes out is the tree walk's)
  NativeNan,         // native code's superset test: a NaN sum or product
  NoCase,            // a switch without a matching case
  IntRange,          // integer arithmetic leaving 32 bits (where it would wrap)
  Count
};
inline constexpr size_t kFallbackCount = static_cast<size_t>(Fallback::Count);
const char* fallbackText(Fallback f);
inline bool kernelTried(Fallback f) {
  return f >= Fallback::NotCompiled;
}

// One class and variant (discrete, continuous, derivatives) in the kernel report: the objects
// each path completed and those the tree walk ran, by reason.
struct KernelStat {
  std::string cls, variant;
  bool compiled = false;
  uint64_t batch = 0, threaded = 0, native = 0;  // completed as batch lanes, single objects
  uint64_t interpreted[kFallbackCount] = {};     // run by the tree walk, by reason
  std::string stoppedAt;                         // not compiled: "line:column: statement: why"
  size_t nativeBytes = 0;
  uint64_t fellBack() const;  // tree walk runs of a tried kernel (NotCompiled included)
  uint64_t kernelsOff() const;
};

class Machine {
 public:
  explicit Machine(const CompiledModel& m) : m_(&m) {}
  // Kernels keep pointers into their own register files and into the store.
  Machine(const Machine&) = delete;
  Machine& operator=(const Machine&) = delete;

  const CompiledModel& model() const { return *m_; }
  Store store;
  ExecConfig config;
  size_t maxLiveObjects = 10'000'000;  // RunLimits::maxLiveObjects
  // Depth of the object tree (#0.1.1.1 is 4 deep): an id is as long as its depth, so a chain
  // of objects each creating the next would need memory growing with the square of it.
  size_t maxObjectDepth = 1000;
  // The most values one vector built by the model may hold, nested vectors' values included
  // (`v = [v, v]` doubles it at every step while staying two long).
  size_t maxVectorLength = 1'000'000;
  const std::atomic<bool>* cancel = nullptr;
  std::vector<GuardSample>* guards = nullptr;
  std::vector<bool> pinned;  // per absolute slot: discrete writes ignored (CLI overrides)
  // The engine switches of EngineOptions, set by configure() (tests also set them directly).
  void configure(const EngineOptions& options);
  bool useKernels = true;  // run class bodies as kernels where they compile (kernel.h)
  // A single-object kernel is translated to native code (kernel_jit.h) once it has run this
  // many times; kNoJit: never.
  static constexpr uint64_t kNoJit = ~uint64_t{0};
  uint64_t jitThreshold = 200;
  bool kernelDump = false;                            // EngineOptions::kernelDump
  bool jitDump = false;                               // EngineOptions::jitDump
  std::function<void(const std::string&)> printSink;  // EngineOptions::print
  bool useBatches = true;  // siblings of one class run as lanes of one batch (tests: false)
  // Creation-time overrides and records (InitOverride, InitRecord); null: none. Read only by
  // initialStore; the overrides must outlive it.
  const std::vector<InitOverride>* initOverrides = nullptr;
  std::vector<InitRecord>* initRecords = nullptr;

  // Builds #0.0 and Main and runs Main's private section (7.3).
  void initialStore();

  // One traversal of the object tree (8.3) in the given phase.
  void traverse(Phase ph);

  // Discrete step bookkeeping (8.4).
  void beginDiscrete();
  std::vector<PendingWrite> pending;
  std::vector<uint32_t> terminated;
  std::vector<std::pair<uint32_t, uint32_t>> reparent;  // (object, new parent)
  bool created = false;

  // Continuous step bookkeeping (8.5).
  void beginContinuous();
  void applyDeferred();  // forward Euler: apply the collected writes
  std::vector<PendingWrite> deferred;

  // Collect mode (vm_collect.cpp).
  void beginCollect();
  std::vector<Collected> cAssigns, cEquations, cOdes;
  struct CollectedHypothesis {
    uint32_t obj;
    int32_t cls;
    uint32_t index;  // into ClassInfo::hypotheses
  };
  std::vector<CollectedHypothesis> cHyps;  // of every object visited
  std::vector<CollectedCreate> cCreates;
  std::vector<Value> envPool;
  // A SolveLinear statement (implicit, lagrange) active in this step, for one object: each of
  // its unknowns is a collected equation (with the inline ODEs of 2.4 below it) whose value is
  // that component of the system's solution on the store being evaluated. The solution is
  // computed once per store and bindings (memo valid while `epoch` is the machine's).
  struct CollectedSolve {
    const CStmt* stmt;
    uint64_t epoch = 0;
    bool busy = false;
    std::vector<double> u;
  };
  std::vector<CollectedSolve> cSolves;
  // The value of a collected statement's right side, evaluated after the traversal on the
  // current store (with substitution of the bound equations when bindings are on).
  Value evalCollected(const Collected& c);
  // Performs a collected creation (ids, initially sections, the target); returns the object.
  uint32_t performCreate(const CollectedCreate& c);
  // Writes a field with the type-change check of DIALECT-2015 2.7 item 4.
  void checkedWrite(uint32_t obj, int32_t slot, Value v, SourceRange r);
  // Reference 2015 equations as bindings (3.4): while bindingsOn, a read of a bound field
  // evaluates its equation (memoised until bindNewStore(), loops detected).
  void bindClear();
  void bindEquation(uint32_t obj, int32_t slot, uint32_t equation);  // into cEquations
  void bindValue(uint32_t obj, int32_t slot, Value v);
  void bindNewStore();  // the store changed: forget the memoised values
  bool bindingsOn = false;
  // Slots of x, x', ..., x^(n-1) of field `slot` (x^(n)) in class cls; kNoSlot where missing.
  const std::vector<int32_t>& lowerSlots(int32_t cls, int32_t slot);

  // The time for messages.
  double time() const { return store.slot(Store::kSimulator, kSimTime).asDouble(); }
  std::string describeObject(uint32_t obj) const;  // "#0.1 : Ball"
  std::string fieldName(uint32_t obj, int32_t slot) const;
  // Where the value of state variable `slot` of `obj` comes from, for NaN messages: the first
  // continuous equation of its class assigning the derivative of `slot` (x' = ...), else empty.
  SourceRange derivativeEquation(uint32_t obj, int32_t slot) const;

  void ensureScratch();  // size the per-slot tables to the store

  struct Num {
    double d;
    int32_t i;
    bool isInt;
  };
  // A short numeric vector held unboxed (the vector fast path; longer ones go generic).
  static constexpr uint32_t kVecMax = kVecFastMax;
  struct NumVec {
    uint32_t n;
    Num e[kVecMax];
  };

 private:
  const CompiledModel* m_;
  uint32_t self_ = 0;
  uint32_t selfBase_ = 0;
  uint32_t frame_ = 0;
  int32_t selfClass_ = 0;
  std::vector<Value> locals_;
  std::vector<std::pair<uint32_t, uint32_t>> stack_;  // traversal: (object, next child)
  GrowArray<uint32_t> stamp_, pendIndex_;             // pendIndex_: into pending, or kUnchanged
  static constexpr uint32_t kUnchanged = ~0u;         // written with the bits the field holds
  uint32_t epoch_ = 1;
  GrowArray<uint32_t> eStamp_;
  uint32_t eEpoch_ = 1;
  std::vector<std::pair<uint32_t, Value>> eSaved_;
  uint32_t visits_ = 0;
  int32_t curField_ = -1;  // slot of the field being assigned, for messages
  int createDepth_ = 0;    // nesting of create inside private initialisers
  // The path (InitOverride) of the object whose private section runs, while initialStore
  // builds objects reachable by one; initPathOn_ false elsewhere. createVia_: the slot whose
  // initialiser is the create about to run, or -1.
  std::vector<int32_t> initPath_;
  bool initPathOn_ = false;
  int32_t createVia_ = -1;
  // The private initialiser `node` of self's field `slot` (an override, or evaluated), recorded.
  Value runInit(int32_t slot, int32_t node);
  void recordInit(int32_t slot, const Value& v, SourceRange r);
  static constexpr int kMaxCreateDepth = 1000;

  void runBody(uint32_t obj, Phase ph);
  void runBodyGeneric(uint32_t obj, Phase ph);

  // Kernels (kernel.h, vm_kernel.cpp): per class and variant (discrete, continuous,
  // continuous without integration), compiled on first use.
  struct KernelSlot {
    enum : uint8_t { Untried, Ready, Off } state = Untried;
    Kernel k;
    std::vector<double> regs;  // regCount * lanes, constants filled in
    uint32_t lanes = 0;        // the stride regs was laid out for
    // Off: lanesFailed counts the objects the tree walk ran instead; offAt is the statement
    // that could not be compiled (empty: the appended integration).
    uint64_t lanesRun = 0, lanesFailed = 0;
    SourceRange offAt;
    std::string offWhy;  // what could not be compiled at offAt
    // The kernel report's detail: lanes completed by the batch, single-object (threaded) and
    // native paths, and the objects the tree walk ran, by reason.
    uint64_t batchLanes = 0, threadedLanes = 0, nativeLanes = 0;
    uint64_t fell[kFallbackCount] = {};
    // Compiled again with another object's shapes when most lanes fail a field's kind (a
    // vector holding integers the first sample did not have): at most twice.
    bool recompile = false;
    uint8_t recompiles = 0;
    uint64_t lanesAtCompile = 0, kindFailsAtCompile = 0;
    // The last single object's resolved fields, valid while the tree and its references
    // are unchanged.
    uint32_t cacheObj = kNoObject;
    uint64_t cacheVersion = 0;
    std::vector<uint32_t> cacheBases, cacheAbs, cacheObjs;
    const Value* cacheSlots = nullptr;  // store.slots.data() the pointers below point into
    struct Load1 {
      const Value* src;
      double* dst;
      uint32_t loc;
      KShape shape;
    };
    struct Store1 {
      Value* dst;
      const double* src;
      const double* dirty;  // nullptr: written on every run
      uint32_t abs, loc;
      bool overwrite;  // a Double the prologue checked: only the number changes
      bool stamp;      // an equation's write other objects' writes are checked against
      bool vec;
    };
    std::vector<Load1> loads1;    // vectors and strings
    std::vector<Store1> stores1;  // masked, fresh, vector or stamped stores
    std::vector<std::pair<const Value*, double*>> numLoads1;    // the common case: a number
    std::vector<std::pair<Value*, const double*>> overwrites1;  // a number, on every run
    std::vector<std::pair<Value*, const double*>> fresh1;       // the same, not loaded
    std::vector<uint32_t> stampChecks1;  // Store1 entries to check against the write stamps
    std::vector<std::pair<Value*, uint32_t>> treeStores1;  // built values: field, location
    // The native code's tables (kernel_jit.h, NativeArgs).
    std::vector<std::pair<const Value*, double*>> vecLoads1;
    std::vector<std::pair<const Value*, uint64_t>> bases1;   // base fields, the objects bound
    std::vector<std::pair<Value*, uint64_t>> nativeStores1;  // every store: field, absolute slot
    std::vector<std::pair<Value*, uint64_t>> nativePends1;   // every pend's field, absolute slot
    // The code with its register addresses resolved, for single objects (regs of stride 1).
    struct Bound {
      const void* label;
      double* d;
      const double* a;
      const double* b;
      const double* c;
      uintptr_t aux;  // Builtin, pend index, or the Bound index a Block jumps to
    };
    std::vector<Bound> bound;
    // Native code for the single-object path, once the kernel has run jitThreshold times.
    enum : uint8_t { JitUntried, JitReady, JitOff } jit = JitUntried;
    JitPlan plan;  // what the native code loads and stores itself (from bindSingle)
    std::unique_ptr<NativeKernel> native;
  };

 public:
  // Per class and variant: lanes run by kernels and lanes that fell back (tests, profiling,
  // acumen-cli run --stats); kernelReport is kernelStats as text.
  std::vector<KernelStat> kernelStats() const;
  std::string kernelReport() const;

 private:
  std::vector<KernelSlot> kernels_;
  std::vector<bool> contDynNames_, changedNames_;  // per name (compileKernel)
  std::vector<uint32_t> kAbs_, kObj_;              // per lane and location: absolute slot, object
  std::vector<uint32_t> kBaseObj_;                 // per lane and base
  std::vector<std::pair<uint32_t, uint32_t>> kPend_;  // (lane, pend) in execution order
  uint8_t kFailed_[kKernelLanes] = {};
  bool kernelPrologueSelf(const Kernel& k, double* R, const uint32_t* bases, uint32_t n,
                          uint32_t stride);
  bool kernelCommitSelf(const Kernel& k, const double* R, uint32_t n);
  Value* kLanePtr_[kKernelLanes] = {};  // a batch's lanes: their first slot
  Value* kFirst_ = nullptr;             // or the first lane's, the others kStride_ slots apart
  uint32_t kStride_ = 0;
  bool loadLoc(const Kernel& k, const KLoc& l, double* R, uint32_t stride, uint32_t lane,
               const Value& v);
  // The kernel for class `cls` in this phase under the current configuration, compiled on
  // first use with `sample`'s field shapes; nullptr when the tree walk must run it.
  bool kernelsOn() const {
    return useKernels && !guards && !config.body2012 && !config.immediateDiscrete &&
           !config.deferContinuous && !config.collect;
  }
  KernelSlot* kernelFor(int32_t cls, Phase ph, uint32_t sample) {
    if (!kernelsOn()) return nullptr;
    if (!kernels_.empty()) {
      KernelSlot& ks = kernels_[kernelIndex(cls, ph)];
      if (ks.state == KernelSlot::Ready && !ks.recompile) return &ks;
      if (ks.state == KernelSlot::Off) return nullptr;
    }
    return kernelCompile(cls, ph, sample);
  }
  KernelSlot* kernelCompile(int32_t cls, Phase ph, uint32_t sample);
  // kernels_ holds per class: discrete, continuous, continuous without integration.
  size_t kernelIndex(int32_t cls, Phase ph) const {
    size_t variant = ph == Phase::Discrete ? 0 : config.skipIntegration ? 2 : 1;
    return static_cast<size_t>(cls) * 3 + variant;
  }
  void runKernel1(KernelSlot& ks, uint32_t obj);
  uint32_t runNative(KernelSlot& ks);
  bool kernelSetup(KernelSlot& ks, uint32_t stride, uint32_t lanes);
  void runKernelFallback(KernelSlot& ks, uint32_t obj, Fallback why);
  Fallback kernelsOffReason() const;
  Fallback nativeFailure(KernelSlot& ks, uint32_t obj);
  void ensureKernelSlots();
  // Why lane `lane` of the code just run failed (its registers hold the values): the first
  // failing test in program order, skipping the blocks no lane of the n took.
  Fallback codeFailure(const Kernel& k, const double* R, uint32_t stride, uint32_t lane,
                       uint32_t n) const;
  Fallback kWhy_[kKernelLanes] = {};            // per lane of a batch: why its prologue failed
  Fallback prologueWhy_ = Fallback::FieldKind;  // set by kernelPrologue when it fails
  void runKernel(KernelSlot& ks, const uint32_t* objs, const uint32_t* bases, uint32_t n,
                 uint32_t stride);
  // Per parent: for each child, the length of the run of childless siblings of its class
  // starting there, and each child's first slot; rebuilt when the tree changes.
  struct SiblingRuns {
    uint64_t version = ~uint64_t{0};
    // From each child on: how many childless siblings of its class follow, counting itself,
    // and how many first slots lie at one constant stride (siblings created one after the
    // other), and that stride. The counts stop at kRunCap: a batch takes at most 64 lanes.
    static constexpr uint8_t kRunCap = 255;
    static_assert(kKernelLanes <= kRunCap);
    std::vector<uint8_t> runLen, evenLen;
    std::vector<uint32_t> bases, stride;
    // The stride of the n lanes from child `at` on, or 0 when they are not evenly spaced.
    uint32_t strideOf(uint32_t at, uint32_t n) const { return evenLen[at] >= n ? stride[at] : 0; }
  };
  std::unordered_map<uint32_t, SiblingRuns> runs_;
  // A traversal where every body ran as a kernel (nothing that could create, terminate or
  // move objects), recorded per kernel variant and replayed while the tree and the kernels'
  // states are unchanged: the same calls in the same order, without walking the tree.
  struct TraversalPlan {
    struct Step {
      KernelSlot* ks;
      uint32_t obj;  // a single object; or a batch of n at objs / bases (n > 1)
      uint32_t n;
      const uint32_t* objs;
      const uint32_t* bases;
      uint32_t stride;
    };
    bool valid = false;
    uint64_t version = 0, kernelsVersion = 0;
    std::vector<Step> steps;
  };
  TraversalPlan plans_[3];
  uint64_t kernelsVersion_ = 0;  // bumped when a kernel slot is compiled or turned off
  TraversalPlan* recording_ = nullptr;
  void runPlan(const TraversalPlan& plan);
  void visit(uint32_t obj, Phase ph);
  const SiblingRuns& siblingRuns(uint32_t parent);
  void sortPending(uint32_t n);
  bool kernelPrologue(const Kernel& k, double* R, uint32_t stride, uint32_t lane, uint32_t obj);
  bool kernelPrologue1(KernelSlot& ks, double* R, uint32_t obj, bool native);
  void bindSingle(KernelSlot& ks, double* R);
  bool kernelCommit1(KernelSlot& ks);
  void commitTrees1(KernelSlot& ks);  // the built values (KLoc::tree) of a single object
  void compileJit(KernelSlot& ks);
  static void nativePend(void* machine, uint32_t pend);
  JitPlan::Pend nativePendPlan(const KPend& p) const;
  static Value* nativeVecForWrite(Value* dst, uint32_t width);
  bool kernelCode1(KernelSlot& ks);  // one object, direct-threaded; true when the lane failed
  template <bool Exact>
  bool kernelCode(const Kernel& k, double* R, uint32_t n);
  bool batchCodeFast(const Kernel& k, double* R, uint32_t n);
  void batchCodeExact(const Kernel& k, double* R, uint32_t n);
  bool kernelCommit(const Kernel& k, const double* R, uint32_t stride, uint32_t lane);
  void kernelReplay(const Kernel& k, const double* R, uint32_t stride, uint32_t lane, size_t& next,
                    const uint32_t* abs, const uint32_t* objs);
  // Collect mode (vm_collect.cpp).
  void collectAssign(const CStmt& s, Phase ph);
  // The equation `c` (already known to be active in phase ph) and, in continuous steps, the
  // ODEs of its inline expansion (2.4).
  void collectEquation(const Collected& c, SourceRange targetRange, Phase ph);
  void collectSolve(const CStmt& s, Phase ph);
  double solveComponent(const Collected& c);  // the frame of c is set up
  uint64_t solveEpoch_ = 1;  // bumped by every write and binding change (CollectedSolve memo)
  void collectCreate(const CStmt& s);
  uint32_t snapshotEnv();
  Value readBound(uint32_t obj, int32_t slot);
  struct Binding {
    int32_t equation = -1;  // into cEquations, or -1: `fixed`
    Value fixed;
    Value memo;
    uint8_t state = 0;  // 0 not evaluated, 1 being evaluated, 2 memo holds the value
  };
  std::vector<Binding> bindings_;
  std::vector<uint32_t> bindStamp_, bindIdx_;
  uint32_t bindEpoch_ = 1;
  uint32_t frameTop_ = 0;
  std::vector<std::vector<std::vector<int32_t>>> lowerSlots_;  // per class, per slot
  void exec(const std::vector<CStmt>& ss, Phase ph);
  void execStmt(const CStmt& s, Phase ph);
  void execAssign(const CStmt& s, Phase ph);
  void execSolve(const CStmt& s);
  // The solution u (n = unknownSlots.size() values) of a SolveLinear on the current store.
  void solveSystem(const CStmt& s, double* u);
  // A constrained lagrange (issue 15): once per statement and object, at its first
  // evaluation, the initial values must satisfy the constraints and their gradients must be
  // independent. `a` is the matrix being solved (row stride kSolveMax + 1).
  void checkConstraints(const CStmt& s, const double* a, size_t n, size_t m);
  std::set<std::pair<const CStmt*, uint32_t>> constraintsChecked_;
  Value eval(int32_t node);
  // Unboxed fast paths for nodes flagged kNodeNumeric / kNodeCond. They return false (having
  // had no side effect) when a leaf is not of the expected kind; the caller then evaluates
  // the node generically, which also produces the right error message.
  bool evalNum(int32_t node, Num& out);
  bool evalCond(int32_t node, bool& out);
  bool condFast(int32_t node, bool& out);  // leaf comparisons inline, else evalCond
  // Nodes flagged kNodeVec: a number (returns 1, in s) or a numeric vector (returns 2, in v),
  // computed exactly as builtins.cpp does, without allocating; 0 (no side effect) otherwise.
  int evalAny(int32_t node, Num& s, NumVec& v);
  // A numeric expression compiled (on first use) to straight-line double code over a
  // register file: slot loads guarded to hold doubles, integer-only parts folded. evalNumRoot
  // runs it and falls back to evalNum when a guard fails (no side effects before that).
  bool evalNumRoot(int32_t node, Num& out);
  int32_t flatCompile(int32_t node);
  int32_t flatEmit(int32_t node, bool& isIntConst, Num& constVal);
  bool flatRun(int32_t prog, double& out);
  struct FlatOp {
    uint8_t op;
    uint8_t fn;
    uint32_t dst, a, b;
    int32_t x, y;
  };
  struct FlatProg {
    uint32_t begin, end, result;
  };
  std::vector<int32_t> flatOf_;  // per node: -2 not tried, -1 not compilable, else program
  std::vector<FlatProg> flatProgs_;
  std::vector<FlatOp> flatCode_;
  std::vector<double> flatRegs_;
  bool leafAny(const Value& x, Num& s, NumVec& v, int& kind);
  const Value& fieldRef(const Value& o, int32_t name, const Node& n, Value& tmp);
  Value evalGeneric(int32_t node);
  Value evalBinary(const Node& n);
  Value readField(const Value& o, int32_t name, const Node& n);
  Value createObject(const Node& n);
  // `via`: the slot of self whose private initialiser this create is (InitOverride paths), or -1.
  Value instantiate(int32_t cls, ValueVec args, SourceRange range, int32_t via = -1);
  int32_t createClass(const Node& n);
  uint32_t evalObject(int32_t node, bool checkAccess);
  void checkAccess(uint32_t obj);
  void checkAlive(uint32_t obj);
  int32_t slotIn(uint32_t obj, int32_t name);
  void discreteWrite(uint32_t obj, int32_t slot, Value v, SourceRange r);
  void continuousWrite(uint32_t obj, int32_t slot, Value v, SourceRange r);
  void integrate(uint32_t obj, int32_t slot, const Value& e, SourceRange r);
  void checkCancel();
  void setFrameFor(int32_t cls);
  [[noreturn]] void fail(const std::string& msg, SourceRange r);
  // Fails when a vector of these elements would exceed maxVectorLength values.
  void checkVectorSize(const ValueVec& elems, SourceRange r);
};

}  // namespace acumen
