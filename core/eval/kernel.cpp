// Kernel compilation: a phase body (CStmt/Node trees) to masked register code (kernel.h).
#include "core/eval/kernel.h"

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include "core/eval/builtins.h"

namespace acumen {

namespace {

// One element of a compiled value: a register, or an integer constant (kept as an integer,
// because integer arithmetic wraps and a stored integer stays an integer). `intReg`: a register
// holding an integer (an integer field, or integer arithmetic on one), as its exact double.
struct Elem {
  uint32_t reg = 0;
  bool isInt = false;
  int32_t i = 0;
  bool intReg = false;
  bool integer() const { return isInt || intReg; }
};

struct KVal {
  // Tree: a vector holding other than plain numbers (strings, vectors, integers ...), built at
  // commit from `t` (kernel.h, KTemplate): only written, never computed with.
  enum Kind : uint8_t { Bad, Num, Bool, Vec, Str, Tree } kind = Bad;
  std::vector<Elem> e;  // Num/Bool/Str: one; Vec: the elements
  int8_t constBool = -1;
  int32_t strIndex = -1;  // Str constant: index into Kernel::strings
  std::vector<KTItem> t;  // Tree
};

// The values of v, nested vectors' values included, as the tree walk counts them
// (max-vector-length): a scalar or an empty vector is one.
size_t leafCount(const Value& v) {
  if (!v.isVector() || v.size() == 0) return 1;
  size_t n = 0;
  for (const Value& e : v.elems()) n += leafCount(e);
  return n;
}

struct Unsupported {
  std::string why;
};

const char* nodeOpName(NodeOp op) {
  static const char* names[] = {
      "constant", "self field", "self",     "local variable", "field",     "operator",
      "and",      "or",         "negation", "call",           "index",     "vector",
      "range",    "sum",        "let",      "create",         "field test"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(NodeOp::HasField) + 1);
  return names[static_cast<size_t>(op)];
}

const char* stmtOpName(StmtOp op) {
  static const char* names[] = {
      "assignment", "assignment", "if",        "switch", "for",
      "create",     "create",     "terminate", "move",   "linear solve (lagrange, implicit)"};
  static_assert(sizeof(names) / sizeof(names[0]) == static_cast<size_t>(StmtOp::SolveLinear) + 1);
  return names[static_cast<size_t>(op)];
}

class KernelCompiler {
 public:
  KernelCompiler(const CompiledModel& m, int32_t cls, Phase ph, bool skip, const Store& st,
                 uint32_t sample, const std::vector<bool>& cdn, const std::vector<bool>& changed,
                 size_t maxVector)
      : m_(m),
        c_(m.classes[static_cast<size_t>(cls)]),
        st_(st),
        sample_(sample),
        cdn_(cdn),
        changedNames_(changed),
        maxVector_(maxVector) {
    k_.cls = cls;
    k_.phase = ph;
    k_.skipIntegration = skip;
  }

  // `at`: where compilation stopped, when it did (the innermost statement being compiled; empty
  // for the appended integration), for the kernel report.
  std::optional<Kernel> run(SourceRange* at, std::string* why) {
    try {
      const auto& body = c_.phaseBody[0][k_.phase == Phase::Continuous];
      // Self fields the class itself changes (an assignment in any phase, a state variable):
      // read as numbers even when they hold an integer at the sample (the initial `x'' := 0`
      // an equation replaces by a double). The others (parameters) keep their kind.
      changed_.assign(c_.fields.size(), false);
      forEachStmt(c_.body, [&](const CStmt& st) {
        if (st.op == StmtOp::AssignSelf) changed_[static_cast<size_t>(st.slot)] = true;
      });
      for (const Integration& in : c_.integrations) changed_[static_cast<size_t>(in.target)] = true;
      for (size_t f = 0; f < c_.fields.size(); ++f)
        if (c_.hasDerivative[f]) changed_[f] = true;
      stmts(body, kAlways);
      at_ = SourceRange{};
      if (k_.phase == Phase::Continuous && !k_.skipIntegration) integrations();
      finish();
    } catch (Unsupported& u) {
      if (at) *at = at_;
      if (why) *why = std::move(u.why);
      return std::nullopt;
    }
    return std::move(k_);
  }

 private:
  const CompiledModel& m_;
  const ClassInfo& c_;
  const Store& st_;
  uint32_t sample_;
  const std::vector<bool>& cdn_;
  const std::vector<bool>& changedNames_;  // per name: some class assigns or integrates it
  size_t maxVector_;
  Kernel k_;
  SourceRange at_;             // the statement being compiled
  std::vector<bool> changed_;  // per self slot: the class assigns it or integrates it
  std::map<uint64_t, uint32_t> consts_;
  std::map<std::tuple<int, int, uint32_t, uint32_t, uint32_t>, uint32_t> cse_;
  std::vector<std::vector<uint32_t>> cur_;  // per loc: current value (continuous phase)
  std::vector<uint32_t> dirty_;             // per loc: kNever / kAlways / mask register
  static constexpr uint32_t kNever = 0xfffffffeu;
  // An if or case body: its code is skipped when no lane takes it. Inside, values are computed
  // for every lane but only the masked lanes can have effects; the fields it writes are merged
  // (select by mask) after its end, so nothing computed inside is used when it was skipped.
  struct Saved {
    uint32_t loc;
    std::vector<uint32_t> cur;
    uint32_t dirty;
    size_t trees;  // KLoc::trees before the block
  };
  struct BlockCtx {
    uint32_t mask;
    std::vector<Saved> saved;
    std::map<std::tuple<int, int, uint32_t, uint32_t, uint32_t>, uint32_t> cse;
  };
  std::vector<BlockCtx> blocks_;

  void openBlock(uint32_t mask) {
    blocks_.push_back({mask, {}, cse_});
    effect(KOp::Block, mask);
  }
  void noteModified(uint32_t li) {
    for (BlockCtx& b : blocks_) {
      bool seen = false;
      for (const Saved& sv : b.saved) seen = seen || sv.loc == li;
      if (!seen) b.saved.push_back({li, cur_[li], dirty_[li], k_.locs[li].trees.size()});
    }
  }
  uint32_t dirtyReg(uint32_t d) { return d == kAlways ? konst(1.0) : d == kNever ? konst(0.0) : d; }
  void closeBlock() {
    effect(KOp::EndBlock, 0);
    BlockCtx b = std::move(blocks_.back());
    blocks_.pop_back();
    cse_ = std::move(b.cse);
    for (Saved& sv : b.saved) {
      if (k_.locs[sv.loc].tree) {
        // A built value's writes inside the block: their masks, computed inside, are taken
        // only where the block's mask is set (when the block is skipped they are stale).
        auto& trees = k_.locs[sv.loc].trees;
        for (size_t j = sv.trees; j < trees.size(); ++j)
          trees[j].second = emit(KOp::Select, dirtyReg(trees[j].second), konst(0.0), b.mask);
        if (sv.dirty != kAlways)
          dirty_[sv.loc] = emit(KOp::Select, dirtyReg(dirty_[sv.loc]), dirtyReg(sv.dirty), b.mask);
        continue;
      }
      std::vector<uint32_t> old = sv.cur;
      if (old.empty())
        for (const Elem& e : initial(sv.loc).e) old.push_back(e.reg);
      std::vector<uint32_t> now = cur_[sv.loc];
      if (old.size() != now.size()) unsupported("a field written with values of two shapes");
      for (size_t i = 0; i < now.size(); ++i) now[i] = emit(KOp::Select, now[i], old[i], b.mask);
      cur_[sv.loc] = now;
      if (sv.dirty != kAlways)
        dirty_[sv.loc] = emit(KOp::Select, dirtyReg(dirty_[sv.loc]), dirtyReg(sv.dirty), b.mask);
    }
  }

  [[noreturn]] static void unsupported(std::string why) { throw Unsupported{std::move(why)}; }
  const Node& node(int32_t i) const { return m_.nodes[static_cast<size_t>(i)]; }
  bool continuous() const { return k_.phase == Phase::Continuous; }

  uint32_t newReg() { return k_.regCount++; }
  uint32_t konst(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    auto it = consts_.find(bits);
    if (it != consts_.end()) return it->second;
    uint32_t r = newReg();
    k_.constRegs.push_back(v);
    k_.constRegIndex.push_back(r);
    consts_[bits] = r;
    return r;
  }
  // Is register r the constant v (bit for bit)?
  bool isConst(uint32_t r, double v) const {
    uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    auto it = consts_.find(bits);
    return it != consts_.end() && it->second == r;
  }
  uint32_t emit(KOp op, uint32_t a, uint32_t b = 0, uint32_t c = 0, uint8_t fn = 0) {
    // Identities that hold for every double, NaN, infinities and signed zeros included.
    if (op == KOp::Mul && isConst(b, 1.0)) return a;
    if (op == KOp::Mul && isConst(a, 1.0)) return b;
    if (op == KOp::Div && isConst(b, 1.0)) return a;
    if (op == KOp::Sub && isConst(b, 0.0)) return a;
    if (op == KOp::Add && isConst(b, -0.0)) return a;
    if (op == KOp::Add && isConst(a, -0.0)) return b;
    auto key = std::make_tuple(static_cast<int>(op), static_cast<int>(fn), a, b, c);
    auto it = cse_.find(key);
    if (it != cse_.end()) return it->second;
    uint32_t d = newReg();
    k_.code.push_back({op, fn, d, a, b, c});
    cse_[key] = d;
    return d;
  }
  void effect(KOp op, uint32_t a, uint32_t b = 0, uint32_t c = 0) {
    k_.code.push_back({op, 0, 0, a, b, c});
  }
  uint32_t reg(const Elem& e) { return e.isInt ? konst(static_cast<double>(e.i)) : e.reg; }
  uint32_t strId(const std::string& s) {
    for (size_t i = 0; i < k_.strings.size(); ++i)
      if (k_.strings[i] == s) return static_cast<uint32_t>(i);
    k_.strings.push_back(s);
    return static_cast<uint32_t>(k_.strings.size() - 1);
  }
  uint32_t maskAnd(uint32_t mask, uint32_t cond) {
    return mask == kAlways ? cond : emit(KOp::And, mask, cond);
  }

  // --- locations ---------------------------------------------------------------------------

  const Value* sampleValue(const KLoc& l) const {
    if (l.slot >= 0) return &st_.slot(sample_, l.slot);
    const Value& ref = st_.slot(sample_, k_.bases[static_cast<size_t>(l.base)].slot);
    if (!ref.isObject() || ref.objectIndex() >= st_.objects.size()) return nullptr;
    const ObjectRec& r = st_.objects[ref.objectIndex()];
    if (!r.alive) return nullptr;
    int32_t s = m_.classes[static_cast<size_t>(r.cls)].slotByName[static_cast<size_t>(l.name)];
    return s >= 0 ? &st_.slots[r.base + static_cast<uint32_t>(s)] : nullptr;
  }

  uint32_t locSelf(int32_t slot) {
    for (size_t i = 0; i < k_.locs.size(); ++i)
      if (k_.locs[i].slot == slot) return static_cast<uint32_t>(i);
    KLoc l;
    l.slot = slot;
    const Name& n = c_.fields[static_cast<size_t>(slot)];
    l.name = m_.nameId(n);
    l.stamp = l.name >= 0 && cdn_[static_cast<size_t>(l.name)];
    return addLoc(l);
  }
  uint32_t locDyn(int32_t baseNode, int32_t name, bool access) {
    const Node& b = node(baseNode);
    if (b.op != NodeOp::SelfSlot) unsupported("a field of an object not held in a field of self");
    int32_t bi = -1;
    for (size_t i = 0; i < k_.bases.size(); ++i)
      if (k_.bases[i].slot == b.a) bi = static_cast<int32_t>(i);
    if (bi < 0) {
      k_.bases.push_back({b.a, false});
      bi = static_cast<int32_t>(k_.bases.size() - 1);
    }
    k_.bases[static_cast<size_t>(bi)].access |= access;
    for (size_t i = 0; i < k_.locs.size(); ++i)
      if (k_.locs[i].base == bi && k_.locs[i].name == name) return static_cast<uint32_t>(i);
    KLoc l;
    l.base = bi;
    l.name = name;
    l.stamp = true;
    return addLoc(l);
  }
  uint32_t addLoc(const KLoc& l) {
    k_.locs.push_back(l);
    cur_.emplace_back();
    dirty_.push_back(kNever);
    return static_cast<uint32_t>(k_.locs.size() - 1);
  }

  // The value at the start of the body, loaded (and guarded) by the prologue.
  KVal initial(uint32_t li) {
    KLoc& l = k_.locs[li];
    if (!l.loaded) {
      const Value* v = sampleValue(l);
      if (!v) unsupported("a field the sample object lacks");
      const bool changed = l.slot >= 0 ? changed_[static_cast<size_t>(l.slot)]
                                       : l.name < 0 || changedNames_[static_cast<size_t>(l.name)];
      if (v->isInt() && cur_[li].empty() && !changed) {
        l.shape = KShape::Int;
        l.width = 1;
      } else if (v->isNumber()) {
        l.shape = KShape::Num;
        l.width = 1;
      } else if (v->isVector() && v->size() >= 1 && v->size() <= 64) {
        for (const Value& e : v->elems())
          if (!e.isNumber()) unsupported("a vector field holding other than numbers");
        // Integer elements (p = [0, 0, h]) are read as integers in a field this class does
        // not change (another object may write it: when the kinds it writes keep failing, the
        // kernel is compiled again with them, Machine::runKernelFallback).
        if (cur_[li].empty() && !changed)
          for (size_t e = 0; e < v->size(); ++e)
            if (v->elems()[e].isInt()) l.intElems |= uint64_t{1} << e;
        l.shape = KShape::Vec;
        l.width = static_cast<uint32_t>(v->size());
      } else if (v->isString()) {
        l.shape = KShape::Str;
        l.width = 1;
        strId(v->str());
      } else {
        unsupported("a field holding a boolean, a list, an object, an empty or long vector");
      }
      if (!cur_[li].empty() && cur_[li].size() != l.width)
        unsupported("a field written with values of two shapes");
      l.init = k_.regCount;
      k_.regCount += l.width;
      l.loaded = true;
    }
    KVal r;
    r.kind = l.shape == KShape::Vec ? KVal::Vec : l.shape == KShape::Str ? KVal::Str : KVal::Num;
    for (uint32_t i = 0; i < l.width; ++i)
      r.e.push_back({l.init + i, false, 0, l.shape == KShape::Int || ((l.intElems >> i) & 1)});
    return r;
  }
  KVal current(uint32_t li) {
    if (k_.locs[li].tree) unsupported("a read of a field the body writes as a built value");
    if (!continuous() || cur_[li].empty()) return initial(li);
    const KLoc& l = k_.locs[li];
    KVal r;
    r.kind = l.shape == KShape::Num ? KVal::Num : KVal::Vec;
    for (uint32_t reg : cur_[li]) r.e.push_back({reg, false, 0});
    return r;
  }

  // A continuous write (8.5: immediate, with the conflict check of a second write).
  void write(uint32_t li, const KVal& v, uint32_t mask) {
    bool plain = v.kind == KVal::Num || v.kind == KVal::Vec;
    for (const Elem& e : v.e) plain = plain && !e.integer();
    if (!plain) return writeTree(li, v, mask);  // strings, integers, booleans, nested vectors
    KLoc& l = k_.locs[li];
    if (l.tree) unsupported("a field written with values of two shapes");
    if (l.integrated) unsupported("a state variable written by an equation");
    KShape shape = v.kind == KVal::Num ? KShape::Num : KShape::Vec;
    uint32_t width = static_cast<uint32_t>(v.e.size());
    if (l.loaded || !cur_[li].empty()) {
      if (l.shape != shape || l.width != width)
        unsupported("a field written with values of two shapes");
    } else {
      l.shape = shape;
      l.width = width;
    }
    std::vector<uint32_t> regs;
    for (const Elem& e : v.e) regs.push_back(e.reg);
    if (dirty_[li] != kNever) {  // a second write: the values must agree (8.5)
      std::vector<uint32_t> old;
      for (const Elem& e : current(li).e) old.push_back(e.reg);
      uint32_t both = dirty_[li] == kAlways ? mask
                      : mask == kAlways     ? dirty_[li]
                                            : emit(KOp::And, mask, dirty_[li]);
      for (size_t i = 0; i < regs.size(); ++i) effect(KOp::FailNe, old[i], regs[i], both);
    }
    noteModified(li);
    cur_[li] = regs;
    if (mask == kAlways || dirty_[li] == kAlways)
      dirty_[li] = kAlways;
    else
      dirty_[li] = dirty_[li] == kNever ? mask : emit(KOp::Or, dirty_[li], mask);
    k_.locs[li].written = true;
  }

  // A continuous write of a value built at commit (KTemplate): a `_3D` scene, an integer, a
  // string or a boolean. The field is stored as the tree walk stores it (a new value); a second
  // write fails the lane where both are taken (the tree walk compares them, 8.5).
  void writeTree(uint32_t li, const KVal& v, uint32_t mask) {
    if (v.kind == KVal::Bad) unsupported("an equation writing a value the kernels do not build");
    KLoc& l = k_.locs[li];
    if (l.integrated) unsupported("a state variable written by an equation");
    if (!cur_[li].empty()) unsupported("a field written with values of two shapes");
    KTemplate t;
    items(t.items, v);
    if (t.items.size() > 4096) unsupported("a built value of more than 4096 parts");
    if (dirty_[li] != kNever) {
      uint32_t both = dirty_[li] == kAlways ? mask
                      : mask == kAlways     ? dirty_[li]
                                            : emit(KOp::And, mask, dirty_[li]);
      if (both == kAlways) unsupported("a field written twice");
      k_.code.push_back({KOp::FailIf, 2, 0, both, 0, 0});  // fn 2: a second write (report)
    }
    noteModified(li);
    k_.templates.push_back(std::move(t));
    l.trees.push_back({static_cast<uint32_t>(k_.templates.size() - 1), mask});
    l.tree = true;
    if (mask == kAlways || dirty_[li] == kAlways)
      dirty_[li] = kAlways;
    else
      dirty_[li] = dirty_[li] == kNever ? mask : emit(KOp::Or, dirty_[li], mask);
    l.written = true;
  }

  uint32_t valueId(Value v) {
    k_.values.push_back(std::move(v));
    return static_cast<uint32_t>(k_.values.size() - 1);
  }
  // v's items (KTItem), appended to out.
  void items(std::vector<KTItem>& out, const KVal& v) {
    auto elem = [&](const Elem& e) {
      if (e.isInt)
        out.push_back({KTItem::Const, valueId(Value::integer(e.i))});
      else
        out.push_back({e.intReg ? KTItem::Int : KTItem::Num, e.reg});
    };
    switch (v.kind) {
      case KVal::Num:
        elem(v.e[0]);
        return;
      case KVal::Bool:
        out.push_back({KTItem::Bool, v.e[0].reg});
        return;
      case KVal::Str:
        out.push_back({KTItem::Str, v.e[0].reg});
        return;
      case KVal::Vec:
        out.push_back({KTItem::Vec, static_cast<uint32_t>(v.e.size())});
        for (const Elem& e : v.e) elem(e);
        return;
      case KVal::Tree:
        out.insert(out.end(), v.t.begin(), v.t.end());
        return;
      default:
        unsupported("a value the kernels do not build");
    }
  }
  // The values of the item at t[pos] as leafCount counts them; pos moves past it.
  size_t leaves(const std::vector<KTItem>& t, size_t& pos) const {
    const KTItem& it = t[pos++];
    if (it.kind == KTItem::Const) return leafCount(k_.values[it.a]);
    if (it.kind != KTItem::Vec) return 1;
    if (it.a == 0) return 1;
    size_t n = 0;
    for (uint32_t j = 0; j < it.a; ++j) n += leaves(t, pos);
    return n;
  }
  size_t leavesOf(const KVal& v) const {
    if (v.kind == KVal::Vec) return v.e.size();
    if (v.kind != KVal::Tree) return 1;
    size_t pos = 0;
    return leaves(v.t, pos);
  }

  void pend(uint32_t li, const KVal& v, uint32_t mask, SourceRange range, int32_t constNode) {
    KPend p;
    p.loc = li;
    p.range = range;
    if (constNode >= 0) {  // any constant (a string, a boolean ...), stored as it is
      const Value& cv = m_.constants[static_cast<size_t>(node(constNode).a)];
      p.kind = cv.kind();
      p.constant = node(constNode).a;
      if (cv.isString()) strId(cv.str());  // the field may be loaded as one of our strings
    } else if (v.kind == KVal::Num || v.kind == KVal::Vec || v.kind == KVal::Bool) {
      p.kind = v.kind == KVal::Num   ? ValueKind::Double
               : v.kind == KVal::Vec ? ValueKind::Vector
                                     : ValueKind::Bool;
      for (const Elem& e : v.e) {
        if (e.intReg)
          unsupported("an integer parameter assigned discretely");  // (an integer register pended:
                                                                    // the tree walk)
        p.regs.push_back(e.reg);
        p.isInt.push_back(e.isInt);
        p.ints.push_back(e.i);
      }
    } else {
      unsupported(
          "a discrete assignment of another kind than a number, boolean, vector or constant");
    }
    k_.pends.push_back(std::move(p));
    effect(KOp::Pend, static_cast<uint32_t>(k_.pends.size() - 1), 0, mask);
  }

  // --- expressions -------------------------------------------------------------------------

  static KVal num(uint32_t reg) { return {KVal::Num, {{reg, false, 0}}, -1, -1, {}}; }
  KVal boolean(uint32_t reg) { return {KVal::Bool, {{reg, false, 0}}, -1, -1, {}}; }
  KVal boolConst(bool b) { return {KVal::Bool, {{konst(b ? 1.0 : 0.0), false, 0}}, b, -1, {}}; }

  KVal fromConst(const Value& v) {
    KVal r;
    if (v.isInt()) return {KVal::Num, {{0, true, v.asInt()}}, -1, -1, {}};
    if (v.isDouble()) return num(konst(v.asDouble()));
    if (v.isBool()) return boolConst(v.asBool());
    if (v.isString()) {
      uint32_t id = strId(v.str());
      return {KVal::Str,
              {{konst(static_cast<double>(id)), false, 0}},
              -1,
              static_cast<int32_t>(id),
              {}};
    }
    if (v.isVector()) {
      bool nums = v.size() >= 1 && v.size() <= 64;
      for (const Value& e : v.elems()) nums = nums && e.isNumber();
      if (!nums) {  // (strings, vectors, empty): only written, as the constant it is
        r.kind = KVal::Tree;
        r.t.push_back({KTItem::Const, valueId(v)});
        return r;
      }
      r.kind = KVal::Vec;
      for (const Value& e : v.elems()) {
        if (e.isInt())
          r.e.push_back({0, true, e.asInt()});
        else
          r.e.push_back({konst(e.asDouble()), false, 0});
      }
      return r;
    }
    unsupported("a constant of another kind than a number, boolean, string or vector");
  }

  KVal expr(int32_t ni) {
    const Node& n = node(ni);
    switch (n.op) {
      case NodeOp::Const:
        return fromConst(m_.constants[static_cast<size_t>(n.a)]);
      case NodeOp::SelfSlot:
        return current(locSelf(n.a));
      case NodeOp::FieldDyn:
        return current(locDyn(n.b, n.a, true));
      case NodeOp::Neg:
        return negate(expr(n.a));
      case NodeOp::Binary:
        return binary(static_cast<BinOp>(n.aux), expr(n.a), expr(n.b));
      case NodeOp::And:
      case NodeOp::Or: {
        // Both sides are computed: neither can fail or have an effect here (a guard that
        // would fail only makes the lane fall back to the tree walk).
        KVal a = expr(n.a), b = expr(n.b);
        if (a.kind != KVal::Bool || b.kind != KVal::Bool) unsupported("and/or of non-booleans");
        bool isAnd = n.op == NodeOp::And;
        if (a.constBool >= 0) return (a.constBool != 0) == isAnd ? b : a;
        return boolean(emit(isAnd ? KOp::And : KOp::Or, a.e[0].reg, b.e[0].reg));
      }
      case NodeOp::Call:
        return call(n);
      case NodeOp::Vector: {
        std::vector<KVal> es;
        bool nums = n.argCount >= 1 && n.argCount <= 64;
        size_t values = 0;  // as the tree walk's max-vector-length check counts them
        for (uint32_t i = 0; i < n.argCount; ++i) {
          es.push_back(expr(m_.argPool[n.argBegin + i]));
          nums = nums && es.back().kind == KVal::Num && !es.back().e[0].intReg;
          values += leavesOf(es.back());
        }
        k_.maxVectorValues = std::max<uint64_t>(k_.maxVectorValues, values);
        // (the tree walk fails there: "vector with more than N values")
        if (values > maxVector_) unsupported("a vector over the max-vector-length limit");
        KVal r;
        if (nums) {
          r.kind = KVal::Vec;
          for (const KVal& e : es) r.e.push_back(e.e[0]);
          return r;
        }
        r.kind = KVal::Tree;  // strings, vectors, integers ...: built at commit
        r.t.push_back({KTItem::Vec, n.argCount});
        for (const KVal& e : es) items(r.t, e);
        if (r.t.size() > 4096) unsupported("a built value of more than 4096 parts");
        return r;
      }
      default:
        unsupported(std::string("an expression the kernels do not compile: ") + nodeOpName(n.op));
    }
  }

  KVal foldInts(const Value& v) {
    if (v.isInt()) return {KVal::Num, {{0, true, v.asInt()}}, -1, -1, {}};
    if (v.isDouble()) return num(konst(v.asDouble()));
    if (v.isBool()) return boolConst(v.asBool());
    unsupported("a constant of another kind than a number or boolean");
  }

  KVal negate(const KVal& a) {
    if (a.kind == KVal::Num) {
      if (a.e[0].isInt) return foldInts(acumen::negate(Value::integer(a.e[0].i)));
      if (a.e[0].intReg) return intResult(emit(KOp::Neg, a.e[0].reg));
      return num(emit(KOp::Neg, a.e[0].reg));
    }
    if (a.kind == KVal::Vec) {  // element-wise, always doubles (FIX-9)
      KVal r;
      r.kind = KVal::Vec;
      for (const Elem& e : a.e) r.e.push_back({emit(KOp::Neg, reg(e)), false, 0});
      return r;
    }
    unsupported("negation of a non-number");
  }

  static bool arith(BinOp op) {
    return op == BinOp::Add || op == BinOp::Sub || op == BinOp::Mul || op == BinOp::Div;
  }
  static KOp arithOp(BinOp op) {
    switch (op) {
      case BinOp::Add:
        return KOp::Add;
      case BinOp::Sub:
        return KOp::Sub;
      case BinOp::Mul:
        return KOp::Mul;
      default:
        return KOp::Div;
    }
  }

  KVal binary(BinOp op, const KVal& a, const KVal& b) {
    if (a.kind == KVal::Num && b.kind == KVal::Num) return scalarBinary(op, a.e[0], b.e[0]);
    if (a.kind == KVal::Str || b.kind == KVal::Str) return stringCompare(op, a, b);
    if (a.kind == KVal::Vec || b.kind == KVal::Vec) {
      if ((a.kind != KVal::Vec && a.kind != KVal::Num) ||
          (b.kind != KVal::Vec && b.kind != KVal::Num) || !arith(op))
        unsupported("an operator on vectors other than + - * /");
      KOp o = arithOp(op);
      KVal r;
      r.kind = KVal::Vec;
      if (a.kind == KVal::Vec && b.kind == KVal::Vec) {  // only + and - (6.6)
        if (op != BinOp::Add && op != BinOp::Sub)
          unsupported("a product or quotient of two vectors");
        size_t n = std::min(a.e.size(), b.e.size());
        for (size_t i = 0; i < n; ++i) r.e.push_back({emit(o, reg(a.e[i]), reg(b.e[i])), false, 0});
      } else if (a.kind == KVal::Vec) {
        for (const Elem& e : a.e) r.e.push_back({emit(o, reg(e), reg(b.e[0])), false, 0});
      } else {
        for (const Elem& e : b.e) r.e.push_back({emit(o, reg(a.e[0]), reg(e)), false, 0});
      }
      return r;
    }
    unsupported("an operator on these kinds of operands");
  }

  KVal scalarBinary(BinOp op, const Elem& a, const Elem& b) {
    if (a.isInt && b.isInt) {
      try {
        return foldInts(binaryOp(op, Value::integer(a.i), Value::integer(b.i)));
      } catch (EvalError&) {
        unsupported("an integer operation that fails");
      }
    }
    uint32_t x = reg(a), y = reg(b);
    // Integer + - * integer is an integer (builtins.cpp's arith, wrapping at 32 bits): the
    // double operation on the exact operands gives the same value while it stays in range.
    if (a.integer() && b.integer() && (op == BinOp::Add || op == BinOp::Sub || op == BinOp::Mul))
      return intResult(emit(arithOp(op), x, y));
    switch (op) {
      case BinOp::Add:
      case BinOp::Sub:
      case BinOp::Mul:
      case BinOp::Div:
        return num(emit(arithOp(op), x, y));
      case BinOp::Pow:
        return num(emit(KOp::Pow, x, y));
      case BinOp::Lt:
        return boolean(emit(KOp::Lt, x, y));
      case BinOp::Gt:
        return boolean(emit(KOp::Gt, x, y));
      case BinOp::Le:
        return boolean(emit(KOp::Le, x, y));
      case BinOp::Ge:
        return boolean(emit(KOp::Ge, x, y));
      case BinOp::Eq:
      case BinOp::Neq:
        // Kind-sensitive (QUIRK-7): an integer is never equal to a double.
        if (a.integer() != b.integer()) return boolConst(op == BinOp::Neq);
        return boolean(emit(op == BinOp::Eq ? KOp::Eq : KOp::Ne, x, y));
      default:
        unsupported("an operator on numbers the kernels do not compile");
    }
  }

  // An integer register from a double operation on integers: the lane fails unless the value
  // is within 32 bits (where it equals the wrapped integer result, and the double is exact).
  KVal intResult(uint32_t r) {
    uint32_t low = emit(KOp::Lt, r, konst(-2147483648.0));
    uint32_t high = emit(KOp::Gt, r, konst(2147483647.0));
    const uint32_t out = emit(KOp::Or, low, high);
    k_.code.push_back({KOp::FailIf, 1, 0, out, 0, 0});  // fn 1: an integer range test (report)
    return {KVal::Num, {{r, false, 0, true}}, -1, -1, {}};
  }

  KVal stringCompare(BinOp op, const KVal& a, const KVal& b) {
    if (a.kind != KVal::Str || b.kind != KVal::Str)
      unsupported("a comparison of a string with another kind");
    if (op != BinOp::Eq && op != BinOp::Neq)
      unsupported("a string comparison other than == and !=");
    return boolean(emit(op == BinOp::Eq ? KOp::Eq : KOp::Ne, a.e[0].reg, b.e[0].reg));
  }

  KVal call(const Node& n) {
    auto f = static_cast<Builtin>(n.aux);
    if (static_cast<int>(n.argCount) != builtinArity(f))
      unsupported("a call with another number of arguments");
    std::vector<KVal> args;
    for (uint32_t i = 0; i < n.argCount; ++i) args.push_back(expr(m_.argPool[n.argBegin + i]));
    if (f == Builtin::Not) {
      if (args[0].kind != KVal::Bool) unsupported("not of a non-boolean");
      if (args[0].constBool >= 0) return boolConst(args[0].constBool == 0);
      return boolean(emit(KOp::Not, args[0].e[0].reg));
    }
    if (f == Builtin::Dot) {  // as builtins.cpp: s = 0.0; s = s + u_i * v_i
      if (args[0].kind != KVal::Vec || args[1].kind != KVal::Vec) unsupported("dot of non-vectors");
      uint32_t acc = konst(0.0);
      size_t len = std::min(args[0].e.size(), args[1].e.size());
      for (size_t i = 0; i < len; ++i)
        acc = emit(KOp::Add, acc, emit(KOp::Mul, reg(args[0].e[i]), reg(args[1].e[i])));
      return num(acc);
    }
    if (!builtinIsNumeric(f))
      unsupported(std::string("a function the kernels do not compile: ") + builtinName(f));
    bool anyIntReg = false;
    for (const KVal& a : args) {
      if (a.kind != KVal::Num) unsupported("a function of a non-number");
      anyIntReg = anyIntReg || a.e[0].intReg;
    }
    bool allInt = true;
    for (const KVal& a : args) allInt = allInt && a.e[0].isInt;
    if (allInt) {
      std::vector<Value> vs;
      for (const KVal& a : args) vs.push_back(Value::integer(a.e[0].i));
      try {
        return foldInts(callBuiltin(f, vs.data(), vs.size()));
      } catch (EvalError&) {
        unsupported("a function of integers that fails");
      }
    }
    if (anyIntReg && (f == Builtin::Atan2 || f == Builtin::Abs || !mathFunction(f)))
      unsupported("abs or atan2 of an integer parameter");  // (sin, cos ... take any number as its
                                                            // double, as scalarFn does)
    if (f == Builtin::Atan2) return num(emit(KOp::Atan2, reg(args[0].e[0]), reg(args[1].e[0])));
    if (args[0].e[0].isInt)
      unsupported(
          "a function of an integer constant");  // abs/signum ... of an integer: the tree walk
    if (f == Builtin::Abs) return num(emit(KOp::Abs, args[0].e[0].reg));
    if (!mathFunction(f))
      unsupported(std::string("a function the kernels do not compile: ") + builtinName(f));
    return num(emit(KOp::Math1, args[0].e[0].reg, 0, 0, static_cast<uint8_t>(f)));
  }

  uint32_t cond(int32_t ni, bool& known, bool& value) {
    KVal c = expr(ni);
    if (c.kind != KVal::Bool)
      unsupported("a condition that is not a boolean");  // the tree walk reports "not a boolean"
    known = c.constBool >= 0;
    value = c.constBool == 1;
    return c.e[0].reg;
  }

  // --- statements --------------------------------------------------------------------------

  void stmts(const std::vector<CStmt>& ss, uint32_t mask) {
    for (const CStmt& s : ss) stmt(s, mask);
  }
  void block(const std::vector<CStmt>& ss, uint32_t mask) {
    openBlock(mask);
    stmts(ss, mask);
    closeBlock();
  }

  void stmt(const CStmt& s, uint32_t mask) {
    at_ = s.range;
    switch (s.op) {
      case StmtOp::AssignSelf:
      case StmtOp::AssignDyn: {
        bool discrete = s.assign == AssignKind::Discrete;
        if (discrete != !continuous()) return;  // (phase bodies hold only this phase's kind)
        if (s.assign == AssignKind::EqI) unsupported("=[i] in the model");
        uint32_t li =
            s.op == StmtOp::AssignSelf ? locSelf(s.slot) : locDyn(s.obj, s.name, discrete);
        const Node& en = node(s.expr);
        if (discrete) {
          KVal v = en.op == NodeOp::Const ? KVal{} : expr(s.expr);
          pend(li, v, mask, s.range, en.op == NodeOp::Const ? s.expr : -1);
        } else {
          write(li, expr(s.expr), mask);
        }
        return;
      }
      case StmtOp::If: {
        bool known, value;
        uint32_t c = cond(s.expr, known, value);
        if (known) {
          stmts(value ? s.body : s.elseBody, mask);
          return;
        }
        if (!s.body.empty()) block(s.body, maskAnd(mask, c));
        if (!s.elseBody.empty()) block(s.elseBody, maskAnd(mask, emit(KOp::Not, c)));
        return;
      }
      case StmtOp::Switch: {
        KVal v = expr(s.expr);
        uint32_t none = mask == kAlways ? konst(1.0) : mask;  // lanes no case matched yet
        for (size_t i = 0; i < s.cases.size(); ++i) {
          KVal label = fromConst(m_.constants[static_cast<size_t>(s.caseLabels[i])]);
          // A label of another kind never matches (5.2); the tree walk compares the same way.
          KVal eq = (v.kind == KVal::Str) != (label.kind == KVal::Str)
                        ? boolConst(false)
                        : binary(BinOp::Eq, v, label);
          if (eq.kind != KVal::Bool) unsupported("a case label that cannot be compared");
          if (eq.constBool == 0) continue;
          uint32_t take = emit(KOp::And, none, eq.e[0].reg);
          if (!s.cases[i].empty()) block(s.cases[i], take);
          none = emit(KOp::And, none, emit(KOp::Not, eq.e[0].reg));
        }
        effect(KOp::FailIf, none);
        return;
      }
      default:
        unsupported(std::string("a statement the kernels do not compile: ") + stmtOpName(s.op));
    }
  }

  // The appended integration of 4.4: x := x + x'*h, in order, each reading the values so far.
  void integrations() {
    for (const Integration& in : c_.integrations) {
      uint32_t t = locSelf(in.target), s = locSelf(in.source);
      if (k_.locs[t].written)
        unsupported("a state variable written by an equation and integrated");  // an equation and
                                                                                // an integration:
                                                                                // the tree walk
      KVal cv = current(t), ev = current(s);
      for (const Elem& e : cv.e)
        if (e.intReg)
          unsupported("an integer state variable");  // an integer state variable: the tree walk
      if (cv.kind != ev.kind || cv.e.size() != ev.e.size() ||
          (cv.kind != KVal::Num && cv.kind != KVal::Vec))
        unsupported("a state variable and its derivative of different shapes");
      if (k_.hReg < 0) k_.hReg = static_cast<int32_t>(newReg());
      std::vector<uint32_t> out;
      for (size_t i = 0; i < cv.e.size(); ++i) {
        uint32_t y = newReg();
        k_.code.push_back(
            {KOp::Integrate, 0, y, reg(cv.e[i]), reg(ev.e[i]), static_cast<uint32_t>(k_.hReg)});
        out.push_back(y);
      }
      cur_[t] = out;
      dirty_[t] = kAlways;
      k_.locs[t].integrated = true;
    }
  }

  // Final values, then dead-code removal (conditions of empty branches, unused products).
  void finish() {
    for (const std::string& str : k_.strings) k_.stringValues.push_back(Value::string(str));
    for (size_t i = 0; i < k_.locs.size(); ++i) {
      KLoc& l = k_.locs[i];
      if (!l.written && !l.integrated) continue;
      l.final = cur_[i];
      l.dirty = dirty_[i];
      if (l.tree) {  // every register its values and masks read
        l.final.clear();
        for (const auto& [t, mask] : l.trees) {
          for (const KTItem& it : k_.templates[t].items)
            if (it.kind != KTItem::Const && it.kind != KTItem::Vec) l.final.push_back(it.a);
          if (mask != kAlways) l.final.push_back(mask);
        }
      }
      if (l.integrated && l.slot < 0) unsupported("an integration of another object's field");
    }
    for (size_t i = 0; i < k_.locs.size(); ++i) {
      if (k_.locs[i].loaded) k_.loadList.push_back(static_cast<uint32_t>(i));
      if (k_.locs[i].written || k_.locs[i].integrated)
        k_.storeList.push_back(static_cast<uint32_t>(i));
    }
    std::vector<bool> live(k_.regCount, false);
    for (const KLoc& l : k_.locs) {
      for (uint32_t r : l.final) live[r] = true;
      if ((l.written || l.integrated) && l.dirty != kAlways) live[l.dirty] = true;
    }
    for (const KPend& p : k_.pends)
      for (size_t e = 0; e < p.regs.size(); ++e)
        if (!p.isInt[e]) live[p.regs[e]] = true;  // an integer constant has no register
    std::vector<KInstr> kept;
    for (size_t i = k_.code.size(); i-- > 0;) {
      const KInstr& in = k_.code[i];
      bool isEffect = in.op == KOp::FailNe || in.op == KOp::FailIf || in.op == KOp::Pend ||
                      in.op == KOp::Integrate || in.op == KOp::Block || in.op == KOp::EndBlock;
      if (!isEffect && !live[in.d]) continue;
      kept.push_back(in);
      auto use = [&](uint32_t r) {
        if (r != kAlways && r < live.size()) live[r] = true;
      };
      switch (in.op) {
        case KOp::Pend:
          use(in.c);
          break;
        case KOp::Block:
          use(in.a);
          break;
        case KOp::EndBlock:
          break;
        case KOp::Integrate:
          use(in.a);
          use(in.b);
          use(in.c);
          break;
        case KOp::Neg:
        case KOp::Abs:
        case KOp::Math1:
        case KOp::Not:
        case KOp::FailIf:
          use(in.a);
          break;
        case KOp::Select:
        case KOp::FailNe:
          use(in.a);
          use(in.b);
          use(in.c);
          break;
        default:
          use(in.a);
          use(in.b);
      }
    }
    k_.code.assign(kept.rbegin(), kept.rend());
    std::vector<size_t> open;  // each Block jumps to its EndBlock
    for (size_t i = 0; i < k_.code.size(); ++i) {
      if (k_.code[i].op == KOp::Block) open.push_back(i);
      if (k_.code[i].op == KOp::EndBlock) {
        k_.code[open.back()].b = static_cast<uint32_t>(i);
        open.pop_back();
      }
    }
  }
};

}  // namespace

std::optional<Kernel> compileKernel(const CompiledModel& m, int32_t cls, Phase ph,
                                    bool skipIntegration, const Store& store, uint32_t sample,
                                    const std::vector<bool>& contDynNames,
                                    const std::vector<bool>& changedNames, SourceRange* at,
                                    std::string* why, size_t maxVectorLength) {
  const ClassInfo& c = m.classes[static_cast<size_t>(cls)];
  if (c.isSimulator) return std::nullopt;
  return KernelCompiler(m, cls, ph, skipIntegration, store, sample, contDynNames, changedNames,
                        maxVectorLength)
      .run(at, why);
}

std::string disassembleKernel(const CompiledModel& m, const Kernel& k) {
  static const char* names[] = {
      "add",    "sub",     "mul",     "div",  "pow",       "neg",   "abs",      "math", "atan2",
      "lt",     "gt",      "le",      "ge",   "eq",        "ne",    "and",      "or",   "not",
      "select", "fail-ne", "fail-if", "pend", "integrate", "block", "end-block"};
  const ClassInfo& c = m.classes[static_cast<size_t>(k.cls)];
  std::string out = "kernel " + c.name +
                    (k.phase == Phase::Discrete ? " discrete" : " continuous") +
                    (k.skipIntegration ? " (no integration)" : "") + "\n";
  for (size_t i = 0; i < k.constRegs.size(); ++i)
    out += "  r" + std::to_string(k.constRegIndex[i]) + " = " + formatDouble(k.constRegs[i]) + "\n";
  for (const KLoc& l : k.locs) {
    std::string name = l.name >= 0 ? m.nameStrings[static_cast<size_t>(l.name)] : "?";
    if (l.base >= 0)
      name = c.fields[static_cast<size_t>(k.bases[static_cast<size_t>(l.base)].slot)].str() + "." +
             name;
    out += "  loc " + name + (l.loaded ? " load r" + std::to_string(l.init) : "") +
           (l.shape == KShape::Int ? " int" : "") +
           (l.width > 1 ? " x" + std::to_string(l.width) : "") + (l.written ? " written" : "") +
           (l.integrated ? " integrated" : "") +
           (l.tree ? " built (" + std::to_string(l.trees.size()) + " writes)" : "") + "\n";
  }
  for (const KInstr& in : k.code)
    out += "  " + std::string(names[static_cast<int>(in.op)]) + " r" + std::to_string(in.d) +
           ", r" + std::to_string(in.a) + ", r" + std::to_string(in.b) + ", r" +
           std::to_string(in.c) + "\n";
  return out;
}

}  // namespace acumen
