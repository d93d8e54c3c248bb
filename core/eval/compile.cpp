// Compiler: ResolvedProgram -> CompiledModel. Every name is turned into a slot index, a local
// index or an interned field-name id, so the interpreter never looks a string up.
#include <algorithm>
#include <map>
#include <set>
#include <sstream>

#include "core/eval/program.h"
#include "core/eval/specialize.h"

namespace acumen {

int32_t CompiledModel::nameId(const Name& n) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return static_cast<int32_t>(i);
  return -1;
}

int32_t CompiledModel::classIndex(const std::string& name) const {
  for (size_t i = 0; i < classes.size(); ++i)
    if (classes[i].name == name) return static_cast<int32_t>(i);
  return -1;
}

namespace {

class Compiler {
 public:
  Compiler(const ResolvedProgram& p, CompiledModel& m) : prog_(p), m_(m) {}

  void run() {
    for (const ResolvedClass& rc : prog_.classes) addClass(rc);
    addSimulator();
    m_.mainClass = prog_.mainClass;
    for (const char* s : {"className", "parent", "children"}) intern({s, 0});
    for (size_t i = 0; i < prog_.classes.size(); ++i) compileClass(prog_.classes[i], m_.classes[i]);
    for (ClassInfo& c : m_.classes) finishClass(c);
  }

 private:
  const ResolvedProgram& prog_;
  CompiledModel& m_;
  std::map<Name, int32_t> nameIds_;
  ClassInfo* cls_ = nullptr;
  // cls_'s field -> slot: a class can have 10^5 fields, so no linear search per reference.
  std::map<Name, int32_t> fieldSlots_;
  std::vector<std::pair<Name, int32_t>> scope_;
  uint32_t nextLocal_ = 0;

  int32_t intern(const Name& n) {
    auto it = nameIds_.find(n);
    if (it != nameIds_.end()) return it->second;
    auto id = static_cast<int32_t>(m_.names.size());
    m_.names.push_back(n);
    m_.nameStrings.push_back(n.str());
    nameIds_[n] = id;
    return id;
  }

  void addClass(const ResolvedClass& rc) {
    ClassInfo c;
    c.name = rc.name;
    m_.classNameStore.push_back(std::make_unique<std::string>(rc.name));
    c.internedName = m_.classNameStore.back().get();
    c.fields = rc.fields;
    c.fieldRanges = rc.fieldRanges;
    c.paramCount = rc.paramCount;
    c.integrations = rc.integrations;
    c.range = rc.decl ? rc.decl->range : SourceRange{};
    for (const Name& n : c.fields) intern(n);
    m_.classes.push_back(std::move(c));
  }

  void addSimulator() {
    ClassInfo c;
    c.name = "Simulator";
    m_.classNameStore.push_back(std::make_unique<std::string>("Simulator"));
    c.internedName = m_.classNameStore.back().get();
    // relTol, absTol (EXT): the error control of the solver semantics (core/sim/README.md);
    // method, hypothesisReport: the integrator and report filter of Reference 2014/2015
    // (DIALECT-2015 2.6; Traditional ignores them).
    for (const char* f :
         {"time", "timeStep", "endTime", "resultType", "outputRows", "continuousSkip", "expects",
          "observes", "relTol", "absTol", "method", "hypothesisReport"}) {
      c.fields.push_back({f, 0});
      c.fieldRanges.push_back({});
      intern({f, 0});
    }
    // 2015 files: `parameters` holds the class name Parameters (DIALECT-2015 1.4, 2.6), so
    // `create simulator.parameters()` creates the model HEAD appends to every file.
    if (prog_.dialect == Dialect::Acumen2015) {
      c.fields.push_back({"parameters", 0});
      c.fieldRanges.push_back({});
      intern({"parameters", 0});
    }
    c.paramCount = 0;
    c.isSimulator = true;
    m_.simulatorClass = static_cast<int32_t>(m_.classes.size());
    m_.classes.push_back(std::move(c));
  }

  int32_t addNode(Node n) {
    m_.nodes.push_back(n);
    return static_cast<int32_t>(m_.nodes.size() - 1);
  }
  int32_t constant(Value v, SourceRange r) {
    m_.constants.push_back(std::move(v));
    Node n;
    n.op = NodeOp::Const;
    n.a = static_cast<int32_t>(m_.constants.size() - 1);
    n.range = r;
    return addNode(n);
  }
  void setArgs(Node& n, const std::vector<int32_t>& args) {
    n.argBegin = static_cast<uint32_t>(m_.argPool.size());
    n.argCount = static_cast<uint32_t>(args.size());
    m_.argPool.insert(m_.argPool.end(), args.begin(), args.end());
  }
  uint32_t allocLocal() {
    uint32_t l = nextLocal_++;
    cls_->localCount = std::max(cls_->localCount, nextLocal_);
    return l;
  }

  static Value literal(const Expr& e) {
    switch (e.kind) {
      case ExprKind::IntLit:
        return Value::integer(e.ival);
      case ExprKind::FloatLit:
        return Value::real(e.dval);
      case ExprKind::StringLit:
        return Value::string(e.text);
      case ExprKind::BoolLit:
        return Value::boolean(e.bval);
      case ExprKind::Neg: {
        Value v = literal(*e.args[0]);
        return v.isInt() ? Value::integer(-v.asInt()) : Value::real(-v.asDouble());
      }
      case ExprKind::Vector: {  // a tuple label (DIALECT-2015 3.1)
        ValueVec elems;
        for (const ExprPtr& a : e.args) elems.push_back(literal(*a));
        return Value::vector(std::move(elems));
      }
      default:
        return Value();
    }
  }

  int32_t classValue(const std::string& name, SourceRange r) {
    int32_t ci = m_.classIndex(name);
    if (ci < 0) return constant(Value(), r);
    return constant(Value::className(m_.classes[static_cast<size_t>(ci)].internedName), r);
  }

  bool isSelf(const Expr& e) const {
    if (e.kind != ExprKind::Var || e.name.id != "self" || e.name.primes != 0) return false;
    for (auto it = scope_.rbegin(); it != scope_.rend(); ++it)
      if (it->first == e.name) return false;
    return true;
  }

  std::vector<int32_t> exprs(const std::vector<ExprPtr>& es, size_t from = 0) {
    std::vector<int32_t> out;
    for (size_t i = from; i < es.size(); ++i) out.push_back(expr(*es[i]));
    return out;
  }

  int32_t expr(const Expr& e, bool guard = false) {
    Node n;
    n.range = e.range;
    switch (e.kind) {
      case ExprKind::IntLit:
      case ExprKind::FloatLit:
      case ExprKind::StringLit:
      case ExprKind::BoolLit:
        return constant(literal(e), e.range);
      case ExprKind::Var: {
        for (auto it = scope_.rbegin(); it != scope_.rend(); ++it)
          if (it->first == e.name) {
            n.op = NodeOp::Local;
            n.a = it->second;
            return addNode(n);
          }
        n.op = NodeOp::Self;  // `self` (anything else was rejected by the resolver)
        return addNode(n);
      }
      case ExprKind::TypeOf:
        return classValue(e.name.id, e.range);
      case ExprKind::Field: {
        if (isSelf(*e.args[0])) {
          auto it = fieldSlots_.find(e.name);
          if (it != fieldSlots_.end()) {
            n.op = NodeOp::SelfSlot;
            n.a = it->second;
            return addNode(n);
          }
        }
        int32_t obj = expr(*e.args[0]);
        n.op = NodeOp::FieldDyn;
        n.a = intern(e.name);
        n.b = obj;
        return addNode(n);
      }
      case ExprKind::Call: {
        if (e.name.id == kIndexCall) {
          n.op = NodeOp::Index;
          n.a = expr(*e.args[0]);
          setArgs(n, exprs(e.args, 1));
          return addNode(n);
        }
        auto f = findBuiltin(e.name.id);
        n.op = NodeOp::Call;
        n.aux = static_cast<uint8_t>(f ? *f : Builtin::Not);
        std::vector<int32_t> as;
        for (const ExprPtr& a : e.args) as.push_back(expr(*a, guard && f == Builtin::Not));
        setArgs(n, as);
        return addNode(n);
      }
      case ExprKind::Vector: {
        bool allConst = true;
        for (const ExprPtr& a : e.args)
          if (a->kind != ExprKind::IntLit && a->kind != ExprKind::FloatLit &&
              a->kind != ExprKind::StringLit && a->kind != ExprKind::BoolLit)
            allConst = false;
        if (allConst) {  // a literal vector is built once
          ValueVec v;
          for (const ExprPtr& a : e.args) v.push_back(literal(*a));
          return constant(Value::vector(std::move(v)), e.range);
        }
        n.op = NodeOp::Vector;
        setArgs(n, exprs(e.args));
        return addNode(n);
      }
      case ExprKind::Neg:
        n.op = NodeOp::Neg;
        n.a = expr(*e.args[0]);
        return addNode(n);
      case ExprKind::Binary:
        if (e.op == BinOp::And || e.op == BinOp::Or) {
          n.op = e.op == BinOp::And ? NodeOp::And : NodeOp::Or;
          n.a = expr(*e.args[0], guard);
          n.b = expr(*e.args[1], guard);
          return addNode(n);
        }
        n.op = NodeOp::Binary;
        n.aux = static_cast<uint8_t>(e.op);
        n.a = expr(*e.args[0]);
        n.b = expr(*e.args[1]);
        if (guard &&
            (e.op == BinOp::Lt || e.op == BinOp::Gt || e.op == BinOp::Le || e.op == BinOp::Ge))
          n.guardAtom = static_cast<int32_t>(m_.guardAtomCount++);
        return addNode(n);
      case ExprKind::Range:
        n.op = NodeOp::Range;
        n.a = expr(*e.args[0]);
        if (e.args.size() == 3) {
          n.c = expr(*e.args[1]);
          n.b = expr(*e.args[2]);
        } else {
          n.b = expr(*e.args[1]);
        }
        return addNode(n);
      case ExprKind::Sum: {
        n.op = NodeOp::Sum;
        n.b = expr(*e.args[1]);
        uint32_t saved = nextLocal_;
        n.d = static_cast<int32_t>(allocLocal());
        scope_.push_back({e.name, n.d});
        n.a = expr(*e.args[0]);
        if (e.args.size() > 2) n.c = expr(*e.args[2]);
        scope_.pop_back();
        nextLocal_ = saved;
        return addNode(n);
      }
      case ExprKind::Let: {
        n.op = NodeOp::Let;
        std::vector<int32_t> binds;
        for (size_t i = 0; i + 1 < e.args.size(); ++i) binds.push_back(expr(*e.args[i]));
        setArgs(n, binds);
        uint32_t saved = nextLocal_;
        n.d = static_cast<int32_t>(nextLocal_);
        for (const Name& nm : e.names) scope_.push_back({nm, static_cast<int32_t>(allocLocal())});
        n.a = expr(*e.args.back());
        scope_.resize(scope_.size() - e.names.size());
        nextLocal_ = saved;
        return addNode(n);
      }
      case ExprKind::Create: {
        n.op = NodeOp::Create;
        if (e.text == kDynamicCreate) {
          n.c = expr(*e.args[0]);
          n.d = -1;
          setArgs(n, exprs(e.args, 1));
        } else {
          n.d = m_.classIndex(e.name.id);
          setArgs(n, exprs(e.args));
        }
        return addNode(n);
      }
      case ExprKind::HasField:  // 2015 `a?f` (Reference 2015 only, DIALECT-2015 5.4)
        n.op = NodeOp::HasField;
        n.a = intern(e.name);
        n.b = expr(*e.args[0]);
        return addNode(n);
      case ExprKind::Interval:
        break;  // removed by the resolver
    }
    return constant(Value(), e.range);
  }

  void target(const Expr& t, CStmt& s) {
    s.targetRange = t.range;
    if (t.kind == ExprKind::Field && isSelf(*t.args[0])) {
      auto it = fieldSlots_.find(t.name);
      if (it != fieldSlots_.end()) {
        s.slot = it->second;
        return;
      }
    }
    if (t.kind == ExprKind::Field) {
      s.obj = expr(*t.args[0]);
      s.name = intern(t.name);
    } else {
      s.obj = expr(t);  // rejected statically; kept so the program stays well formed
      s.name = intern({"?", 0});
    }
  }

  void stmts(const std::vector<StmtPtr>& in, std::vector<CStmt>& out) {
    for (const StmtPtr& s : in) out.push_back(stmt(*s));
  }

  CStmt stmt(const Stmt& s) {
    CStmt c{};
    c.range = s.range;
    switch (s.kind) {
      case StmtKind::Assign: {
        c.assign = s.assign;
        target(*s.exprs[0], c);
        bool create = s.exprs[1]->kind == ExprKind::Create && s.assign == AssignKind::Discrete;
        c.op = create ? StmtOp::CreateAssign : c.slot >= 0 ? StmtOp::AssignSelf : StmtOp::AssignDyn;
        c.expr = expr(*s.exprs[1]);
        return c;
      }
      case StmtKind::If:
        c.op = StmtOp::If;
        c.expr = expr(*s.exprs[0], true);
        stmts(s.body, c.body);
        stmts(s.elseBody, c.elseBody);
        return c;
      case StmtKind::Switch:
        c.op = StmtOp::Switch;
        c.expr = expr(*s.exprs[0], true);
        for (const SwitchCase& k : s.cases) {
          m_.constants.push_back(literal(*k.label));
          c.caseLabels.push_back(static_cast<int32_t>(m_.constants.size() - 1));
          c.caseRanges.push_back(k.range);
          c.cases.emplace_back();
          stmts(k.body, c.cases.back());
        }
        return c;
      case StmtKind::For: {
        c.op = StmtOp::For;
        c.expr = expr(*s.exprs[0]);
        uint32_t saved = nextLocal_;
        c.local = static_cast<int32_t>(allocLocal());
        scope_.push_back({s.name, c.local});
        stmts(s.body, c.body);
        scope_.pop_back();
        nextLocal_ = saved;
        return c;
      }
      case StmtKind::Create:
        c.op = StmtOp::CreateStmt;
        c.expr = expr(*s.exprs[0]);
        return c;
      case StmtKind::Terminate:
        c.op = StmtOp::Terminate;
        c.expr = expr(*s.exprs[0]);
        return c;
      case StmtKind::Move:
        c.op = StmtOp::Move;
        if (s.exprs[0]->kind == ExprKind::Field) {
          c.obj = expr(*s.exprs[0]->args[0]);
          c.name = intern(s.exprs[0]->name);
        }
        c.expr = expr(*s.exprs[1]);
        return c;
      case StmtKind::SolveLinear:
        c.op = StmtOp::SolveLinear;
        for (const Name& n : s.names) {
          auto it = fieldSlots_.find(n);
          c.unknownSlots.push_back(
              it != fieldSlots_.end() ? it->second : static_cast<int32_t>(cls_->fields.size()));
        }
        for (const ExprPtr& e : s.exprs) c.coeffs.push_back(expr(*e));
        return c;
      default:
        c.op = StmtOp::CreateStmt;  // Implicit/Lagrange never reach here (resolver error)
        c.expr = constant(Value(), s.range);
        return c;
    }
  }

  void compileClass(const ResolvedClass& rc, ClassInfo& c) {
    cls_ = &c;
    fieldSlots_.clear();
    for (size_t i = 0; i < c.fields.size(); ++i)
      fieldSlots_.emplace(c.fields[i], static_cast<int32_t>(i));
    scope_.clear();
    nextLocal_ = 0;
    for (const ResolvedInit& ri : rc.inits) {
      c.inits.push_back({ri.slot, expr(ri.expr())});
      c.initRanges.push_back(ri.range);
    }
    stmts(rc.body, c.body);
    stmts(rc.body2012, c.body2012);
    for (const StmtPtr& h : rc.hypotheses) hypothesis(*h, c);
    for (int cont = 0; cont < 2; ++cont) {
      c.phaseBody[0][cont] = forPhase(c.body, cont == 1);
      c.phaseBody[1][cont] = forPhase(c.body2012, cont == 1);
    }
  }

  // A 2015 `hypothesis` (DIALECT-2015 5.1): its predicate, and the fields it reads (`x`, or
  // `self.b.x` through another object), whose values the report shows.
  void hypothesis(const Stmt& h, ClassInfo& c) {
    HypothesisInfo hi;
    hi.name = h.text;
    hi.named = h.hasElse;
    hi.range = h.range;
    hi.node = expr(*h.exprs[0]);
    dots(*h.exprs[0], hi);
    c.hypotheses.push_back(std::move(hi));
  }

  std::string fieldPath(const Expr& e) const {
    if (e.kind != ExprKind::Field) return "self";
    return fieldPath(*e.args[0]) + "." + e.name.str();
  }

  void dots(const Expr& e, HypothesisInfo& hi) {
    if (e.kind == ExprKind::Field) {
      std::string text = isSelf(*e.args[0]) ? e.name.str() : fieldPath(e);
      for (const std::string& t : hi.dotText)
        if (t == text) return;
      hi.dots.push_back(expr(e));
      hi.dotText.push_back(std::move(text));
      return;
    }
    for (const ExprPtr& a : e.args)
      if (a) dots(*a, hi);
  }

  // Drops exactly the statements Machine::execStmt returns from at once in this phase.
  static std::vector<CStmt> forPhase(const std::vector<CStmt>& ss, bool continuous) {
    std::vector<CStmt> out;
    for (const CStmt& s : ss) {
      switch (s.op) {
        case StmtOp::AssignSelf:
        case StmtOp::AssignDyn:
          if ((s.assign == AssignKind::Discrete) == continuous) continue;
          break;
        case StmtOp::CreateStmt:
        case StmtOp::CreateAssign:
        case StmtOp::Terminate:
        case StmtOp::Move:
          if (continuous) continue;
          break;
        case StmtOp::SolveLinear:
          if (!continuous) continue;
          break;
        default:
          break;
      }
      out.push_back(s);
      CStmt& c = out.back();
      c.body = forPhase(s.body, continuous);
      c.elseBody = forPhase(s.elseBody, continuous);
      for (auto& k : c.cases) k = forPhase(k, continuous);
    }
    return out;
  }

  void finishClass(ClassInfo& c) {
    std::vector<std::pair<int32_t, int32_t>> nameSlot;
    nameSlot.reserve(c.fields.size() + 3);
    for (size_t i = 0; i < c.fields.size(); ++i)
      nameSlot.emplace_back(intern(c.fields[i]), static_cast<int32_t>(i));
    nameSlot.emplace_back(intern({"className", 0}), kSlotClassName);
    nameSlot.emplace_back(intern({"parent", 0}), kSlotParent);
    nameSlot.emplace_back(intern({"children", 0}), kSlotChildren);
    c.slotByName.build(nameSlot);
    c.hasDerivative.assign(c.fields.size(), false);
    std::set<Name> names(c.fields.begin(), c.fields.end());
    for (size_t i = 0; i < c.fields.size(); ++i)
      c.hasDerivative[i] = names.count(Name{c.fields[i].id, c.fields[i].primes + 1}) > 0;
    std::vector<std::pair<Name, RowField>> rf;
    if (c.isSimulator) {
      for (int s : {kSimEndTime, kSimExpects, kSimObserves, kSimResultType, kSimTime})
        rf.push_back(
            {c.fields[static_cast<size_t>(s)], {intern(c.fields[static_cast<size_t>(s)]), s}});
    } else {
      for (size_t i = 0; i < c.fields.size(); ++i)
        rf.push_back({c.fields[i], {intern(c.fields[i]), static_cast<int32_t>(i)}});
    }
    rf.push_back({{"className", 0}, {intern({"className", 0}), kSlotClassName}});
    std::sort(rf.begin(), rf.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (auto& p : rf) c.rowFields.push_back(p.second);
  }
};

// Operands are compiled before their node, so one forward pass sees every child's flags.
void markFastPaths(CompiledModel& m) {
  auto flag = [&](int32_t i, uint8_t f) {
    return i >= 0 && (m.nodes[static_cast<size_t>(i)].flags & f);
  };
  for (Node& n : m.nodes) {
    switch (n.op) {
      case NodeOp::Const: {
        const Value& v = m.constants[static_cast<size_t>(n.a)];
        if (v.isNumber()) n.flags = kNodeNumeric;
        if (v.isBool()) n.flags = kNodeCond;
        if (v.isVector()) {
          bool nums = v.size() <= kVecFastMax;
          for (const Value& e : v.elems()) nums = nums && e.isNumber();
          if (nums) n.flags = kNodeVec;
        }
        break;
      }
      case NodeOp::SelfSlot:
      case NodeOp::Local:
      case NodeOp::FieldDyn:
        n.flags = kNodeNumeric | kNodeCond | kNodeVec;
        break;
      case NodeOp::Vector: {
        bool nums = n.argCount <= kVecFastMax;
        for (uint32_t i = 0; i < n.argCount; ++i)
          nums = nums && flag(m.argPool[n.argBegin + i], kNodeNumeric);
        if (nums) n.flags = kNodeVec;
        break;
      }
      case NodeOp::Neg:
        if (flag(n.a, kNodeNumeric)) n.flags = kNodeNumeric;
        if (flag(n.a, kNodeVec)) n.flags |= kNodeVec;
        break;
      case NodeOp::Binary: {
        auto op = static_cast<BinOp>(n.aux);
        bool arith = op == BinOp::Add || op == BinOp::Sub || op == BinOp::Mul || op == BinOp::Div;
        auto any = [&](int32_t i) { return flag(i, kNodeNumeric) || flag(i, kNodeVec); };
        if (arith && any(n.a) && any(n.b) && (flag(n.a, kNodeVec) || flag(n.b, kNodeVec)))
          n.flags = kNodeVec;
        bool num = flag(n.a, kNodeNumeric) && flag(n.b, kNodeNumeric);
        if (!num) break;
        if (op == BinOp::Add || op == BinOp::Sub || op == BinOp::Mul || op == BinOp::Div ||
            op == BinOp::Pow)
          n.flags |= kNodeNumeric;
        if (op == BinOp::Lt || op == BinOp::Gt || op == BinOp::Le || op == BinOp::Ge ||
            op == BinOp::Eq || op == BinOp::Neq)
          n.flags = kNodeCond;
        break;
      }
      case NodeOp::And:
      case NodeOp::Or:
        if (flag(n.a, kNodeCond) && flag(n.b, kNodeCond)) n.flags = kNodeCond;
        break;
      case NodeOp::Call: {
        auto f = static_cast<Builtin>(n.aux);
        if (f == Builtin::Dot) {  // dot of two numeric vectors: a double
          if (n.argCount == 2 && flag(m.argPool[n.argBegin], kNodeVec) &&
              flag(m.argPool[n.argBegin + 1], kNodeVec))
            n.flags = kNodeNumeric;
          break;
        }
        bool args = true;
        for (uint32_t i = 0; i < n.argCount; ++i)
          args =
              args && flag(m.argPool[n.argBegin + i], f == Builtin::Not ? kNodeCond : kNodeNumeric);
        if (!args || static_cast<int>(n.argCount) != builtinArity(f)) break;
        if (f == Builtin::Not)
          n.flags = kNodeCond;
        else if (builtinIsNumeric(f))
          n.flags = kNodeNumeric;
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace

CompiledModel compileProgram(const ResolvedProgram& program,
                             std::shared_ptr<const SourceFile> src) {
  CompiledModel m;
  m.source = std::move(src);
  m.rules = program.dialect == Dialect::Acumen2015 ? OpRules::Acumen2015 : OpRules::Acumen2013;
  Compiler(program, m).run();
  markFastPaths(m);
  // Reference 2015 runs the program as HEAD's recorder does, after BTA (specialize.h).
  if (program.dialect == Dialect::Acumen2015) {
    ResolvedProgram bta = cloneResolved(program);
    if (specializeStatic(bta)) {
      auto sm = std::make_shared<CompiledModel>();
      sm->source = m.source;
      sm->rules = m.rules;
      Compiler(bta, *sm).run();
      markFastPaths(*sm);
      m.specialized = std::move(sm);
    }
  }
  return m;
}

static void dumpStmts(const CompiledModel& m, const std::vector<CStmt>& ss, int depth,
                      std::ostream& o) {
  static const char* ops[] = {"assign-self",   "assign-dyn", "if",   "switch",      "for", "create",
                              "create-assign", "terminate",  "move", "solve-linear"};
  static const char* kinds[] = {":=", "=", "=[t]", "=[i]"};
  for (const CStmt& s : ss) {
    o << std::string(static_cast<size_t>(depth) * 2, ' ') << ops[static_cast<int>(s.op)];
    if (s.op == StmtOp::AssignSelf || s.op == StmtOp::AssignDyn || s.op == StmtOp::CreateAssign)
      o << " " << kinds[static_cast<int>(s.assign)];
    if (s.slot >= 0) o << " slot " << s.slot;
    if (s.name >= 0) o << " ." << m.nameStrings[static_cast<size_t>(s.name)];
    if (s.expr >= 0) o << " node " << s.expr;
    o << "\n";
    dumpStmts(m, s.body, depth + 1, o);
    if (!s.elseBody.empty()) {
      o << std::string(static_cast<size_t>(depth) * 2, ' ') << "else\n";
      dumpStmts(m, s.elseBody, depth + 1, o);
    }
    for (size_t i = 0; i < s.cases.size(); ++i) {
      o << std::string(static_cast<size_t>(depth) * 2, ' ') << "case "
        << formatValue(m.constants[static_cast<size_t>(s.caseLabels[i])]) << "\n";
      dumpStmts(m, s.cases[i], depth + 1, o);
    }
  }
}

std::string disassemble(const CompiledModel& m, int32_t classIndex) {
  const ClassInfo& c = m.classes[static_cast<size_t>(classIndex)];
  std::ostringstream o;
  o << "class " << c.name << " (" << c.fields.size() << " slots, " << c.localCount << " locals)\n";
  for (size_t i = 0; i < c.fields.size(); ++i)
    o << "  slot " << i << ": " << c.fields[i].str() << "\n";
  dumpStmts(m, c.body, 1, o);
  for (const Integration& in : c.integrations)
    o << "  integrate slot " << in.target << " += slot " << in.source << " * h\n";
  return o.str();
}

}  // namespace acumen
