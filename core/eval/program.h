// The compiled model: each class compiled once into a flat program over field slots
// (compact tree-walking over pre-resolved slot indices). Immutable once built; shared by every
// simulation of the model. The mutable side is eval/store.h and eval/vm.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/eval/builtins.h"
#include "core/eval/value.h"
#include "core/lang/ast.h"
#include "core/lang/resolve.h"
#include "core/support/source.h"

namespace acumen {

enum class Phase : uint8_t { Discrete, Continuous };

// Expression nodes. Operands are indices into CompiledModel::nodes (a, b, c) or into
// CompiledModel::argPool (argBegin .. argBegin + argCount).
enum class NodeOp : uint8_t {
  Const,     // constants[a]
  SelfSlot,  // field slot a of self
  Self,      // a reference to self
  Local,     // locals[a] (for, let, sum variables)
  FieldDyn,  // field name a of the object nodes[b] evaluates to (7.7 access rules)
  Binary,    // binop(aux) of nodes a, b
  And,       // a && b
  Or,        // a || b
  Neg,       // - a
  Call,      // builtin(aux) of args
  Index,     // nodes[a] indexed by each arg in turn
  Vector,    // [args]
  Range,     // a : b, or a : c : b when c >= 0
  Sum,       // sum nodes[a] for locals[d] in nodes[b] if nodes[c] (c < 0: no guard)
  Let,       // args are the bindings (written to locals[d + i]); body nodes[a]
  Create,    // create class d (or the class nodes[c] evaluates to, when d < 0) with args
  HasField,  // 2015 `o?f`: whether the object nodes[b] has the field of interned name a
};

// A node whose value is a number whenever its leaves are (arithmetic over numbers), or a
// boolean built from such comparisons: the interpreter evaluates these without boxing.
// kNodeVec: a number or a vector of numbers whenever its leaves are (vector arithmetic of 6.6,
// vector literals), evaluated unboxed for short vectors.
enum : uint8_t { kNodeNumeric = 1, kNodeCond = 2, kNodeVec = 4 };
inline constexpr uint32_t kVecFastMax = 16;  // longest vector of the kNodeVec fast path

struct Node {
  NodeOp op = NodeOp::Const;
  uint8_t aux = 0;  // BinOp or Builtin
  int32_t a = -1, b = -1, c = -1, d = -1;
  uint32_t argBegin = 0, argCount = 0;
  int32_t guardAtom = -1;  // comparisons in if/switch conditions: index of the guard atom
  uint8_t flags = 0;       // kNodeNumeric / kNodeCond: eligible for the unboxed fast paths
  SourceRange range;
};

enum class StmtOp : uint8_t {
  AssignSelf,    // self slot `slot` (kind assign) := / =[t] / =[i] nodes[expr]
  AssignDyn,     // field name `name` of object nodes[obj]
  If,            // cond: body (then) / elseBody
  Switch,        // subject; cases (labels in constants[caseLabels[i]])
  For,           // collection; loop variable locals[local]
  CreateStmt,    // nodes[expr] is a Create node, result dropped
  CreateAssign,  // target (self slot or dynamic) := nodes[expr] (a Create node): written at once
  Terminate,     // nodes[expr]
  Move,          // nodes[obj].name moves to nodes[expr]
  SolveLinear,   // n unknowns in self slots `unknownSlots`; nodes args: A row-major, b, then
                 // m constraints c and m rates c' (constrained lagrange: the last m unknowns
                 // are the multipliers)
};

struct CStmt {
  StmtOp op;
  AssignKind assign = AssignKind::Discrete;
  int32_t slot = -1;   // AssignSelf, CreateAssign with a self target
  int32_t name = -1;   // AssignDyn, Move, CreateAssign with a dynamic target: interned name id
  int32_t obj = -1;    // node of the target object (AssignDyn, Move, dynamic CreateAssign)
  int32_t expr = -1;   // value / condition / subject / collection / terminated object
  int32_t local = -1;  // For
  SourceRange range;
  SourceRange targetRange;
  std::vector<CStmt> body, elseBody;
  std::vector<int32_t> caseLabels;  // Switch: constant indices
  std::vector<SourceRange> caseRanges;
  std::vector<std::vector<CStmt>> cases;  // Switch
  std::vector<int32_t> unknownSlots;      // SolveLinear
  std::vector<int32_t> coeffs;            // SolveLinear: n*n + n (+ 2m constraint) nodes
};

// Calls f on every statement of `body` and of the bodies nested in it, in source order.
template <class F>
void forEachStmt(const std::vector<CStmt>& body, F&& f) {
  for (const CStmt& s : body) {
    f(s);
    forEachStmt(s.body, f);
    forEachStmt(s.elseBody, f);
    for (const auto& c : s.cases) forEachStmt(c, f);
  }
}

// Where a field's value lives: a slot of the object, or one of the implicit fields.
enum : int32_t { kNoSlot = -1, kSlotClassName = -2, kSlotParent = -3, kSlotChildren = -4 };

// Name id -> slot of one class: open addressing over the class's own names (its fields and
// the three implicit ones), so the table follows the class's size, not the model's (a table of
// every name per class made 20 000 one-field classes take 1.6 GB). Any id, even one the class
// does not know or a negative one, looks up kNoSlot.
class SlotTable {
 public:
  void build(const std::vector<std::pair<int32_t, int32_t>>& nameSlot) {
    size_t cap = 8;
    while (cap < 2 * nameSlot.size()) cap *= 2;
    keys_.assign(cap, -1);
    slots_.assign(cap, kNoSlot);
    mask_ = static_cast<uint32_t>(cap - 1);
    for (const auto& [name, slot] : nameSlot) {
      uint32_t h = static_cast<uint32_t>(name) & mask_;
      while (keys_[h] != -1 && keys_[h] != name) h = (h + 1) & mask_;
      keys_[h] = name;
      slots_[h] = slot;
    }
  }
  int32_t operator[](size_t name) const {
    if (keys_.empty() || name > static_cast<size_t>(INT32_MAX)) return kNoSlot;
    for (uint32_t h = static_cast<uint32_t>(name) & mask_;; h = (h + 1) & mask_) {
      if (keys_[h] == static_cast<int32_t>(name)) return slots_[h];
      if (keys_[h] == -1) return kNoSlot;
    }
  }
  size_t capacity() const { return keys_.size(); }  // entries (at most 2 x names, at least 8)

 private:
  std::vector<int32_t> keys_, slots_;  // -1: an empty entry
  uint32_t mask_ = 0;
};

struct RowField {
  int32_t name;  // interned name id
  int32_t slot;  // a slot, or kSlotClassName
};

// A `hypothesis "name" e` of a class body (DIALECT-2015 5.1): the predicate and every field
// access `o.f` it makes (the counterexample), in order of first occurrence.
struct HypothesisInfo {
  std::string name;
  bool named = false;
  int32_t node = -1;
  SourceRange range;
  std::vector<int32_t> dots;
  std::vector<std::string> dotText;  // "x" for a field of self, else "self.b.x"
};

struct ClassInfo {
  std::string name;
  const std::string* internedName = nullptr;  // for Value::className
  std::vector<Name> fields;                   // slot order
  std::vector<SourceRange> fieldRanges;
  size_t paramCount = 0;
  std::vector<std::pair<int32_t, int32_t>> inits;  // (slot, node), declaration order
  std::vector<SourceRange> initRanges;
  std::vector<CStmt> body;      // Traditional (top-level expansion, 4.4)
  std::vector<CStmt> body2012;  // Traditional 2012 (local expansion)
  // The same bodies without the statements that do nothing in one phase (an assignment of the
  // other kind, create/terminate/move in the continuous phase, SolveLinear in the discrete
  // one); if/switch/for stay, with their bodies filtered, since their conditions are still
  // evaluated. Indexed [body2012][continuous]; what the interpreter runs.
  std::vector<CStmt> phaseBody[2][2];
  std::vector<Integration> integrations;   // appended after body, in order (4.4)
  std::vector<HypothesisInfo> hypotheses;  // Reference 2014/2015 only; traditional ignores them
  SlotTable slotByName;                    // interned name id -> slot or kNoSlot / kSlot*
  std::vector<RowField> rowFields;         // fields of an output row, in name order (8.11, 11.9)
  std::vector<bool> hasDerivative;         // per slot: is it integrated (x with x' declared)
  uint32_t localCount = 0;                 // locals needed by this class's code
  SourceRange range;
  bool isSimulator = false;
};

// The simulator object's field slots (7.4).
enum SimSlot : int32_t {
  kSimTime,
  kSimTimeStep,
  kSimEndTime,
  kSimResultType,
  kSimOutputRows,
  kSimContinuousSkip,
  kSimExpects,
  kSimObserves,
  kSimRelTol,
  kSimAbsTol,
  kSimMethod,            // Reference 2014/2015: the integrator (DIALECT-2015 3.5)
  kSimHypothesisReport,  // Reference 2014/2015: the report filter (IDE only)
  kSimSlotCount,
  kSimParameters = kSimSlotCount,  // 2015 files only: the class name Parameters (2.6)
};

struct CompiledModel {
  CompiledModel() = default;
  CompiledModel(CompiledModel&&) = default;
  CompiledModel& operator=(CompiledModel&&) = default;
  CompiledModel(const CompiledModel&) = delete;
  CompiledModel& operator=(const CompiledModel&) = delete;

  std::shared_ptr<const SourceFile> source;
  std::vector<ClassInfo> classes;  // the simulator class is last
  int32_t mainClass = -1;
  int32_t simulatorClass = -1;
  std::vector<Node> nodes;
  std::vector<int32_t> argPool;
  std::vector<Value> constants;
  std::vector<Name> names;  // interned field names
  std::vector<std::string> nameStrings;
  uint32_t guardAtomCount = 0;
  // The operator rules of the main file's dialect (builtins.h): matrices and slicing in 2015.
  OpRules rules = OpRules::Acumen2013;
  std::vector<std::unique_ptr<std::string>> classNameStore;
  // The same program after Reference 2015's binding-time specialization (specialize.h), with
  // the same classes and slots; null when it would change nothing. Semantics that ask for it
  // (Semantics::specialized) run this one.
  std::shared_ptr<const CompiledModel> specialized;
  int32_t nameId(const Name& n) const;  // -1 when the name never occurs in the model
  int32_t classIndex(const std::string& name) const;
};

// ResolvedProgram -> CompiledModel. Cannot fail: every static error was reported by resolve().
CompiledModel compileProgram(const ResolvedProgram& program, std::shared_ptr<const SourceFile> src);

// A readable listing of one class's program (for debugging and tests).
std::string disassemble(const CompiledModel& m, int32_t classIndex);

}  // namespace acumen
