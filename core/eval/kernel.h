// Kernels: one class's whole phase body compiled to straight-line register code over doubles,
// for the Traditional semantics' hot loop (ARCHITECTURE.md, "built for speed").
//
// A kernel is compiled on first use from the phase body (program.h) and the shapes of one
// object's fields at that moment (type feedback: a number, a vector of n numbers, a string).
// Control flow becomes masks (an `if` computes both branches' values and selects), so the code
// has no branches and runs over many objects at once: registers hold one double per lane, and
// sibling objects of one class without children run as lanes of one batch.
//
// A kernel never changes what a run computes. Every field it reads is guarded (a double, a
// vector of doubles of the compiled length, one of the kernel's strings); writes are kept in
// registers and committed only at the end; anything the kernel cannot do exactly as the tree
// walk does (an error, a conflict, NaN reaching a state variable, a field of another kind than
// compiled, integer arithmetic that would wrap) makes the
// lane fail before it has any effect, and the interpreter then runs that object as before. The
// results are bit-identical because every operation is the one builtins.cpp performs, in the
// same order (integer constants folded with binaryOp itself).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/eval/program.h"
#include "core/eval/store.h"

namespace acumen {

enum class KOp : uint8_t {
  Add,
  Sub,
  Mul,
  Div,
  Pow,
  Neg,
  Abs,
  Math1,
  Atan2,  // doubles, as builtins.cpp
  Lt,
  Gt,
  Le,
  Ge,
  Eq,
  Ne,  // 1.0 / 0.0
  And,
  Or,
  Not,        // on 1.0 / 0.0
  Select,     // d = c ? a : b
  FailNe,     // lane fails where c && !(a == b) (a conflicting second write)
  FailIf,     // lane fails where a (fn 0: a switch without a matching case; 1: integer range)
  Pend,       // discrete assignment pends[a] where mask c
  Integrate,  // d = a + b*h (h in register c), the lane failing where d is not finite
  Block,      // when no lane has mask a, jump to the EndBlock at instruction b
  EndBlock,
};

struct KInstr {
  KOp op;
  uint8_t fn = 0;  // Builtin for Math1
  uint32_t d = 0, a = 0, b = 0, c = 0;
};

// What a field holds, as far as a kernel is concerned. Int: an integer, read only (loaded as
// its exact double; arithmetic on it is checked to stay within 32 bits, where the wrapping of
// builtins.cpp and a double's result agree).
enum class KShape : uint8_t { Num, Vec, Str, Int };

// A value built at commit from registers and constants, as the tree walk builds it: a `_3D`
// scene (vectors of strings, numbers and vectors), an integer, a string or a boolean written by
// an equation. Items in pre-order; a Vec item is followed by its `a` elements.
struct KTItem {
  enum Kind : uint8_t {
    Num,    // a double register
    Int,    // a register holding an integer (its exact double)
    Bool,   // a register holding 0.0 / 1.0
    Str,    // a register holding a Kernel::strings index
    Const,  // Kernel::values[a]
    Vec,    // a vector of the next `a` items (each with its own elements)
  } kind = Num;
  uint32_t a = 0;
};
struct KTemplate {
  std::vector<KTItem> items;
};

// A field the kernel reads or writes: a slot of self, or field `name` of the object held in
// self's slot `base`.
struct KLoc {
  int32_t slot = -1;  // self slot; -1 for a field of another object
  int32_t base = -1;  // index into Kernel::bases
  int32_t name = -1;  // interned name (both kinds, for stamps and messages)
  KShape shape = KShape::Num;
  uint32_t width = 1;           // elements of a vector
  uint64_t intElems = 0;        // Vec: bit e set where element e is loaded as an integer
  uint32_t init = 0;            // first register of the loaded value (width registers)
  bool loaded = false;          // read (or selected) somewhere: loaded and guarded first
  bool written = false;         // continuous equation writes it (committed, stamped)
  bool integrated = false;      // the appended integration writes it (committed, no stamp)
  bool stamp = false;           // someone else may write it in the same traversal
  std::vector<uint32_t> final;  // registers holding the value at the end
  uint32_t dirty = 0;           // register: written on this lane (kAlways: on every lane)
  // Written as built values (KTemplate), not as registers: per write, the template and the
  // mask register of the lanes it is taken on (kAlways: every lane); a lane takes at most one
  // (a second write fails the lane: the tree walk compares the values). `final` then lists
  // every register the templates and masks read.
  bool tree = false;
  std::vector<std::pair<uint32_t, uint32_t>> trees;
};

// A discrete assignment: loc := value.
struct KPend {
  uint32_t loc;
  ValueKind kind;              // Int / Double / Bool / Vector / String
  std::vector<uint32_t> regs;  // element registers
  std::vector<int8_t> isInt;   // per element: an integer constant (value in `ints`)
  std::vector<int32_t> ints;
  int32_t constant = -1;  // a string constant: CompiledModel::constants index
  SourceRange range;
};

struct KBase {
  int32_t slot;         // self slot holding the object
  bool access = false;  // read or written discretely: must be self's child (7.7)
};

struct Kernel {
  int32_t cls = -1;
  Phase phase = Phase::Continuous;
  bool skipIntegration = false;
  std::vector<KInstr> code;
  std::vector<KLoc> locs;
  std::vector<KBase> bases;
  std::vector<KPend> pends;
  std::vector<double> constRegs;  // constant values, in registers constRegIndex
  std::vector<uint32_t> constRegIndex;
  std::vector<std::string> strings;  // Str registers hold an index into this
  std::vector<Value> stringValues;   // the same, as values (for KTItem::Str)
  std::vector<KTemplate> templates;  // built values (KLoc::trees)
  std::vector<Value> values;         // their constants (KTItem::Const)
  // The most values one vector literal of the body builds, nested vectors' values included
  // (the tree walk's max-vector-length check): a kernel over the limit is not used.
  uint64_t maxVectorValues = 0;
  uint32_t regCount = 0;
  int32_t hReg = -1;                          // register of simulator.timeStep (integrations)
  std::vector<uint32_t> loadList, storeList;  // locations loaded; written or integrated
  bool batchable() const { return bases.empty(); }
  bool hasTrees() const { return !templates.empty(); }
};

inline constexpr uint32_t kAlways = 0xffffffffu;  // KLoc::dirty: written on every lane
inline constexpr uint32_t kKernelLanes = 64;

// Compiles class `cls`'s body for `ph`, with field shapes taken from object `sample`; nullopt
// when the body uses anything the kernel does not do (the interpreter then runs it; `*at`, when
// given, is set to the innermost statement it could not compile, empty for the appended
// integration; `*why`, when given, to what it could not compile there, for the kernel report).
// `contDynNames[name]`: a continuous assignment somewhere writes `o.name` for another object;
// `changedNames[name]`: some class assigns a field of that name (in any phase, of itself or of
// another object) or integrates it (a field of another object holding an integer is read as
// an integer parameter only when no class changes a field of its name).
// A vector literal of more than `maxVectorLength` values is left to the tree walk (its error).
std::optional<Kernel> compileKernel(const CompiledModel& m, int32_t cls, Phase ph,
                                    bool skipIntegration, const Store& store, uint32_t sample,
                                    const std::vector<bool>& contDynNames,
                                    const std::vector<bool>& changedNames,
                                    SourceRange* at = nullptr, std::string* why = nullptr,
                                    size_t maxVectorLength = SIZE_MAX);

// A readable listing (tests and debugging).
std::string disassembleKernel(const CompiledModel& m, const Kernel& k);

}  // namespace acumen
