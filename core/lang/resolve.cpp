// Name resolution (4.1, 4.2), assignment-target checks (4.3), derivative expansion (4.4, and
// the 2012 local rule of spec 9), simulator-parameter filtering (4.5), intervals and claims
// (4.6), and the static errors of 4.8.
#include "core/lang/resolve.h"

#include <algorithm>
#include <atomic>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/lang/functions.h"

namespace acumen {

namespace {

// Names compared or hashed by all resolver runs (resolveWorkCounter).
std::atomic<uint64_t> gWork{0};

const char* const kEnclosureParams[] = {"bigDecimalDigits",
                                        "startTime",
                                        "initialPicardPadding",
                                        "picardImprovements",
                                        "maxPicardIterations",
                                        "maxEventTreeSize",
                                        "minTimeStep",
                                        "minSolverStep",
                                        "minLocalizationStep",
                                        "maxTimeStep",
                                        "minComputationImprovement",
                                        "splittingDegree",
                                        "maxIterations"};

// DIALECT-2015 2.6: the longer list CleanParameters deletes at HEAD (2015 files only).
const char* const kEnclosureParams2015[] = {"dynSetType",
                                            "reorganization",
                                            "orderOfIntegration",
                                            "maxBranches",
                                            "maxIterationsPerBranch",
                                            "mergeBranches",
                                            "intersectWithGuardBeforeReset",
                                            "disableContraction"};

const char* const kConstants[] = {"pi",    "red",    "green", "blue",   "white",
                                  "black", "yellow", "cyan",  "magenta"};

// Numbers, strings, booleans and vectors of them: expr() would return an exact copy.
bool isLiteralTree(const Expr& e) {
  switch (e.kind) {
    case ExprKind::IntLit:
    case ExprKind::FloatLit:
    case ExprKind::StringLit:
    case ExprKind::BoolLit:
      return true;
    case ExprKind::Vector:
      for (const ExprPtr& a : e.args)
        if (!isLiteralTree(*a)) return false;
      return true;
    default:
      return false;
  }
}

ExprPtr mk(ExprKind k, SourceRange r) {
  return std::make_unique<Expr>(k, r);
}

ExprPtr selfExpr(SourceRange r) {
  auto e = mk(ExprKind::Var, r);
  e->name = {"self", 0};
  return e;
}

ExprPtr selfField(const Name& n, SourceRange r) {
  auto e = mk(ExprKind::Field, r);
  e->name = n;
  e->args.push_back(selfExpr(r));
  return e;
}

ExprPtr constantExpr(const std::string& id, SourceRange r) {
  if (id == "pi") {
    auto e = mk(ExprKind::FloatLit, r);
    e->dval = 3.141592653589793;
    e->text = "pi";
    return e;
  }
  double c[3] = {0, 0, 0};
  if (id == "red")
    c[0] = 1;
  else if (id == "green")
    c[1] = 1;
  else if (id == "blue")
    c[2] = 1;
  else if (id == "white")
    c[0] = c[1] = c[2] = 1;
  else if (id == "yellow")
    c[0] = c[1] = 1;
  else if (id == "cyan")
    c[1] = c[2] = 1;
  else if (id == "magenta")
    c[0] = c[2] = 1;
  auto v = mk(ExprKind::Vector, r);
  for (double x : c) {
    auto f = mk(ExprKind::FloatLit, r);
    f->dval = x;
    f->text = x == 0 ? "0.0" : "1.0";
    v->args.push_back(std::move(f));
  }
  return v;
}

class Resolver {
 public:
  Resolver(const Program& p, Diagnostics& d, ResolvedProgram& out)
      : prog_(p), diags_(d), out_(out) {}

  bool run() {
    size_t before = diags_.errorCount();
    collectClasses();
    for (size_t i = 0; i < prog_.classes.size(); ++i) declareFields(i);
    checkMain();
    for (size_t i = 0; i < out_.classes.size(); ++i) resolveClass(i);
    gWork.fetch_add(work_, std::memory_order_relaxed);
    return diags_.errorCount() == before;
  }

 private:
  // A call of a built-in function (core/lang/functions.h): known in this file's dialect, with
  // a number of arguments it accepts (FIX-3 and a static arity check: a wrong count is found
  // before the run, not when the branch first runs).
  void checkCall(const Expr& e) {
    const FunctionInfo* f = e.name.primes == 0 ? findFunction(e.name.id) : nullptr;
    if (!f) {
      error(DiagKind::UnknownFunction, e.range, "unknown function " + e.name.str());
      return;
    }
    if (f->only2015 && prog_.dialect == Dialect::Acumen2013) {
      error(DiagKind::UnknownFunction, e.range,
            "unknown function " + e.name.str() + " (the 2013 dialect has no " + e.name.str() +
                "; it came with the 2015 dialect `model ... initially ... always`)");
      return;
    }
    size_t n = e.args.size();
    if (n < f->minArgs || n > f->maxArgs) {
      std::string want = f->minArgs == f->maxArgs ? std::to_string(f->minArgs)
                         : f->maxArgs == 255
                             ? "at least " + std::to_string(f->minArgs)
                             : std::to_string(f->minArgs) + " or " + std::to_string(f->maxArgs);
      error(DiagKind::UnknownFunction, e.range,
            "function " + e.name.str() + " takes " + want + " argument" +
                (f->maxArgs == 1 ? "" : "s") + ", not " + std::to_string(n));
    }
  }

  const Program& prog_;
  Diagnostics& diags_;
  ResolvedProgram& out_;
  // Hashed, not ordered: a model may have tens of thousands of classes, and every variable
  // reference asks whether its identifier is a class name (4.1 rule 1).
  std::unordered_map<std::string, int> classIndex_;
  // Per class, a hashed slot index when the class has many fields (slotOf is a linear scan).
  std::vector<std::unordered_map<std::string, std::vector<std::pair<int, int>>>> bigSlots_;
  // Continuous assignments of the resolved body that the 2012 local rule expands (spec 9).
  std::unordered_set<const Stmt*> local2012_;
  uint64_t work_ = 0;
  // Per-class resolution state.
  ResolvedClass* cls_ = nullptr;
  size_t clsIndex_ = 0;
  bool initScope_ = false;  // private initialisers see only the parameters
  bool inMain_ = false;
  bool filterSimulator_ = true;
  std::vector<Name> locals_;

  void error(DiagKind k, SourceRange r, std::string msg) { diags_.error(k, r, std::move(msg)); }

  static constexpr size_t kBigClass = 16;  // fields; above it, slot lookups are hashed

  int findClass(const std::string& id) {
    ++work_;
    auto it = classIndex_.find(id);
    return it == classIndex_.end() ? -1 : it->second;
  }

  int slot(size_t cls, const Name& n) {
    const ResolvedClass& rc = out_.classes[cls];
    if (rc.fields.size() <= kBigClass) {
      work_ += rc.fields.size();
      return rc.slotOf(n);
    }
    ++work_;
    auto it = bigSlots_[cls].find(n.id);
    if (it == bigSlots_[cls].end()) return -1;
    for (const auto& [primes, s] : it->second)
      if (primes == n.primes) return s;
    return -1;
  }

  void addField(size_t cls, const Name& n, SourceRange r) {
    ResolvedClass& rc = out_.classes[cls];
    rc.fields.push_back(n);
    rc.fieldRanges.push_back(r);
    if (rc.fields.size() == kBigClass + 1) {
      for (size_t i = 0; i < rc.fields.size(); ++i)
        bigSlots_[cls][rc.fields[i].id].push_back({rc.fields[i].primes, static_cast<int>(i)});
    } else if (rc.fields.size() > kBigClass + 1) {
      bigSlots_[cls][n.id].push_back({n.primes, static_cast<int>(rc.fields.size() - 1)});
    }
  }

  void collectClasses() {
    classIndex_.reserve(prog_.classes.size());
    out_.classes.reserve(prog_.classes.size());
    for (const ClassDecl& c : prog_.classes) {
      if (findClass(c.name) >= 0) {
        diags_.error(DiagKind::DuplicateClass, c.nameRange, "class " + c.name + " defined twice");
        continue;
      }
      classIndex_[c.name] = static_cast<int>(out_.classes.size());
      ResolvedClass rc;
      rc.decl = &c;
      rc.name = c.name;
      out_.classes.push_back(std::move(rc));
    }
    bigSlots_.resize(out_.classes.size());
    out_.mainClass = findClass("Main");
  }

  void declareFields(size_t declIndex) {
    const ClassDecl& c = prog_.classes[declIndex];
    int ci = findClass(c.name);
    if (ci < 0 || out_.classes[static_cast<size_t>(ci)].decl != &c) return;
    const size_t cls = static_cast<size_t>(ci);
    ResolvedClass& rc = out_.classes[cls];
    bool addingPrivates = false;
    auto add = [&](const Name& n, SourceRange r) {
      if (n.id == "className" || n.id == "parent" || n.id == "children") {
        if (n.primes == 0) {
          diags_.error(DiagKind::DuplicateDeclaration, r,
                       n.str() + " is an implicit field and cannot be declared");
          return;
        }
      }
      int existing = slot(cls, n);
      if (existing >= 0 && addingPrivates && static_cast<size_t>(existing) < rc.paramCount) {
        // Issue 12 item 7 / DIALECT-2015 2.3: 2013 and HEAD let a private variable shadow a
        // parameter, and the private's initial value wins. Keep that, with a warning.
        Diagnostic d{Severity::Warning,
                     DiagKind::ShadowedParameter,
                     r,
                     n.str() + " is also a parameter of " + c.name +
                         "; the initial value given here replaces the argument",
                     {{rc.fieldRanges[static_cast<size_t>(existing)], "the parameter"}}};
        diags_.add(std::move(d));
        return;
      }
      if (existing >= 0 && addingPrivates && prog_.dialect == Dialect::Acumen2015) {
        // HEAD adds the initial values to the object in order, so the last one counts (the
        // 2015 corpus has `initially r = 0, ..., r = 0`). Keep that, with a warning.
        Diagnostic d{Severity::Warning,
                     DiagKind::DuplicateDeclaration,
                     r,
                     n.str() + " declared twice in 'initially'; the last initial value counts",
                     {{rc.fieldRanges[static_cast<size_t>(existing)], "first declared here"}}};
        diags_.add(std::move(d));
        return;
      }
      if (existing >= 0) {
        diags_.error(DiagKind::DuplicateDeclaration, r, n.str() + " declared twice");
        return;
      }
      addField(cls, n, r);
    };
    for (const Param& p : c.params) add(p.name, p.range);
    rc.paramCount = rc.fields.size();
    addingPrivates = true;
    for (const PrivateInit& pi : c.privates) add(pi.name, pi.nameRange);
    // FIX-5: every lower derivative of a declared variable must be declared.
    for (size_t i = 0; i < rc.fields.size(); ++i) {
      const Name& n = rc.fields[i];
      if (n.primes == 0) continue;
      Name lower{n.id, n.primes - 1};
      if (slot(cls, lower) < 0)
        diags_.error(DiagKind::MissingLowerDerivative, rc.fieldRanges[i],
                     n.str() + " declared without " + lower.str());
    }
  }

  void checkMain() {
    if (out_.mainClass < 0) {
      diags_.error(DiagKind::NoMain, SourceRange{0, 0}, "no class Main");
      return;
    }
    const ClassDecl& m = *out_.classes[out_.mainClass].decl;
    if (m.params.size() != 1)
      diags_.error(
          DiagKind::MainArity, m.nameRange,
          std::string(prog_.dialect == Dialect::Acumen2015 ? "Main takes" : "Main must have") +
              " exactly one parameter (it has " + std::to_string(m.params.size()) + ")");
  }

  bool isLocal(const Name& n) {
    if (n.id == "self" && n.primes == 0) return true;
    work_ += locals_.size();
    return std::find(locals_.begin(), locals_.end(), n) != locals_.end();
  }

  bool isField(const Name& n) {
    int s = slot(clsIndex_, n);
    if (s < 0)
      return n.primes == 0 && !initScope_ &&
             (n.id == "className" || n.id == "parent" || n.id == "children");
    return !initScope_ || static_cast<size_t>(s) < cls_->paramCount;
  }

  // --- expressions ---------------------------------------------------------------------

  ExprPtr var(const Expr& e) {
    const Name& n = e.name;
    if (isLocal(n)) {
      auto v = mk(ExprKind::Var, e.range);
      v->name = n;
      return v;
    }
    if (findClass(n.id) >= 0) {
      if (n.primes > 0)
        error(DiagKind::PrimesAfterClassName, e.range, "primes after the class name " + n.id);
      auto t = mk(ExprKind::TypeOf, e.range);
      t->name = {n.id, 0};
      return t;
    }
    if (isField(n)) return selfField(n, e.range);
    if (std::find(std::begin(kConstants), std::end(kConstants), n.id) != std::end(kConstants))
      return constantExpr(n.id, e.range);
    error(DiagKind::UndeclaredVariable, e.range, "variable " + n.str() + " not declared");
    auto v = mk(ExprKind::Var, e.range);
    v->name = n;
    return v;
  }

  void args(const Expr& e, Expr& out, size_t from = 0) {
    if (e.args.size() > from) out.args.reserve(out.args.size() + e.args.size() - from);
    for (size_t i = from; i < e.args.size(); ++i) out.args.push_back(expr(*e.args[i]));
  }

  ExprPtr createExpr(const Expr& e) {
    auto out = mk(ExprKind::Create, e.range);
    out->name = e.name;
    if (e.text == kDynamicCreate) {  // 2015: create f.g(...), the model held by a field
      // In `initially` only Reference 2015 can (FIX-21, checkReference2015Only).
      out->text = kDynamicCreate;
      args(e, *out);
      return out;
    }
    const Name cn{e.name.id, 0};
    const int ci = findClass(e.name.id);
    if (ci < 0 && (isLocal(cn) || isField(cn))) {
      out->text = kDynamicCreate;
      Expr v(ExprKind::Var, e.range);
      v.name = cn;
      out->args.push_back(var(v));
      args(e, *out);
      return out;
    }
    if (ci < 0) {
      error(DiagKind::UndefinedClass, e.range, "class " + e.name.id + " not defined");
    } else {
      const ResolvedClass& c = out_.classes[static_cast<size_t>(ci)];
      if (c.paramCount != e.args.size() && c.decl->params.size() == c.paramCount)
        error(DiagKind::CreateArity, e.range,
              std::string(e.args.size() > c.paramCount ? "too many" : "not enough") +
                  " arguments to create " + c.name + " (expected " + std::to_string(c.paramCount) +
                  ", got " + std::to_string(e.args.size()) + ")");
    }
    args(e, *out);
    return out;
  }

  ExprPtr expr(const Expr& e) {
    switch (e.kind) {
      case ExprKind::IntLit:
      case ExprKind::FloatLit:
      case ExprKind::StringLit:
      case ExprKind::BoolLit: {
        auto c = mk(e.kind, e.range);
        c->ival = e.ival;
        c->dval = e.dval;
        c->bval = e.bval;
        c->text = e.text;
        return c;
      }
      case ExprKind::Var:
        return var(e);
      case ExprKind::Call: {
        if (e.name.id == kIndexCall) {  // 2015: indexing any expression, e.g. a.p(0)
          auto out = mk(ExprKind::Call, e.range);
          out->name = e.name;
          args(e, *out);
          return out;
        }
        if (isLocal(e.name) || isField(e.name)) {
          auto out = mk(ExprKind::Call, e.range);
          out->name = {kIndexCall, 0};
          Expr base(ExprKind::Var, e.range);
          base.name = e.name;
          out->args.push_back(var(base));
          args(e, *out);
          return out;
        }
        checkCall(e);
        auto out = mk(ExprKind::Call, e.range);
        out->name = e.name;
        args(e, *out);
        return out;
      }
      case ExprKind::Interval: {
        // [a .. b] -> (a + b) / 2 (4.6)
        auto sum = mk(ExprKind::Binary, e.range);
        sum->op = BinOp::Add;
        args(e, *sum);
        auto two = mk(ExprKind::IntLit, e.range);
        two->ival = 2;
        auto div = mk(ExprKind::Binary, e.range);
        div->op = BinOp::Div;
        div->args.push_back(std::move(sum));
        div->args.push_back(std::move(two));
        return div;
      }
      case ExprKind::TypeOf: {
        if (findClass(e.name.id) < 0)
          error(DiagKind::UndefinedClass, e.range, "class " + e.name.id + " not defined");
        auto t = mk(ExprKind::TypeOf, e.range);
        t->name = {e.name.id, 0};
        return t;
      }
      case ExprKind::Binary:
        if (e.op == BinOp::PlusMinus) return expr(*e.args[0]);  // m +/- r -> m (4.6)
        [[fallthrough]];
      case ExprKind::Vector:
      case ExprKind::Field:
      case ExprKind::Neg:
      case ExprKind::Range: {
        auto out = mk(e.kind, e.range);
        out->name = e.name;
        out->op = e.op;
        args(e, *out);
        return out;
      }
      case ExprKind::Sum: {
        // sum args[0] for name in args[1] [if args[2]]: the collection is in the outer scope.
        auto out = mk(ExprKind::Sum, e.range);
        out->name = e.name;
        ExprPtr coll = expr(*e.args[1]);
        locals_.push_back(e.name);
        out->args.push_back(expr(*e.args[0]));
        out->args.push_back(std::move(coll));
        if (e.args.size() > 2) out->args.push_back(expr(*e.args[2]));
        locals_.pop_back();
        return out;
      }
      case ExprKind::Let: {
        auto out = mk(ExprKind::Let, e.range);
        out->names = e.names;
        for (size_t i = 0; i + 1 < e.args.size(); ++i) out->args.push_back(expr(*e.args[i]));
        for (const Name& n : e.names) locals_.push_back(n);
        out->args.push_back(expr(*e.args.back()));
        locals_.resize(locals_.size() - e.names.size());
        return out;
      }
      case ExprKind::Create:
        return createExpr(e);
      case ExprKind::HasField: {  // only Reference 2015 has it (FIX-27, checkReference2015Only)
        auto out = mk(ExprKind::HasField, e.range);
        out->name = e.name;
        args(e, *out);
        return out;
      }
    }
    return mk(ExprKind::IntLit, e.range);
  }

  // --- statements ----------------------------------------------------------------------

  bool isSimulatorParam(const Expr& target, std::string* param) {
    if (!inMain_ || target.kind != ExprKind::Field) return false;
    const Expr& o = *target.args[0];
    // `simulator.p`, or `(self).simulator.p` as the 2015 files HEAD prints are written.
    bool viaSelf = o.kind == ExprKind::Field && o.args[0]->kind == ExprKind::Var &&
                   o.args[0]->name == Name{"self", 0};
    if (viaSelf) {
      if (slot(clsIndex_, o.name) != 0) return false;
    } else {
      if (o.kind != ExprKind::Var || isLocal(o.name)) return false;
      if (slot(clsIndex_, o.name) != 0) return false;
    }
    *param = target.name.str();
    return true;
  }

  void stmts(const std::vector<StmtPtr>& in, std::vector<StmtPtr>& out) {
    out.reserve(out.size() + in.size());
    for (const StmtPtr& s : in) stmt(*s, out);
  }

  static StmtPtr increment(const Expr& target, int primes, SourceRange r) {
    // target_obj.f^(primes-1) =[i] target_obj.f^(primes)
    auto s = std::make_unique<Stmt>(StmtKind::Assign, r);
    s->assign = AssignKind::EqI;
    auto lhs = mk(ExprKind::Field, r);
    lhs->name = {target.name.id, primes - 1};
    lhs->args.push_back(cloneTree(*target.args[0]));
    auto rhs = mk(ExprKind::Field, r);
    rhs->name = {target.name.id, primes};
    rhs->args.push_back(cloneTree(*target.args[0]));
    s->exprs.push_back(std::move(lhs));
    s->exprs.push_back(std::move(rhs));
    return s;
  }

  static ExprPtr cloneTree(const Expr& e) {
    auto c = mk(e.kind, e.range);
    c->name = e.name;
    c->names = e.names;
    c->text = e.text;
    c->ival = e.ival;
    c->dval = e.dval;
    c->bval = e.bval;
    c->op = e.op;
    for (const ExprPtr& a : e.args) c->args.push_back(cloneTree(*a));
    return c;
  }

  void assign(const Stmt& s, std::vector<StmtPtr>& out) {
    std::string param;
    if (s.assign == AssignKind::Discrete && filterSimulator_ &&
        isSimulatorParam(*s.exprs[0], &param) &&
        (isEnclosureOnlyParameter(param) ||
         (prog_.dialect == Dialect::Acumen2015 && isEnclosureOnlyParameter2015(param))))
      return;  // 4.5: meant for another semantics
    auto a = std::make_unique<Stmt>(StmtKind::Assign, s.range);
    a->assign = s.assign == AssignKind::Continuous ? AssignKind::EqT : s.assign;
    ExprPtr target = expr(*s.exprs[0]);
    if (target->kind != ExprKind::Field) {
      bool cont = s.assign != AssignKind::Discrete;
      error(cont ? DiagKind::ContinuousTargetNotField : DiagKind::DiscreteTargetNotField,
            s.exprs[0]->range,
            std::string("target of a ") + (cont ? "continuous" : "discrete") +
                " assignment is not a field");
    }
    if (s.assign == AssignKind::Continuous && target->kind == ExprKind::Field &&
        target->name.primes > 0)
      local2012_.insert(a.get());
    a->exprs.push_back(std::move(target));
    a->exprs.push_back(expr(*s.exprs[1]));
    out.push_back(std::move(a));
  }

  // The 2012 body (spec 9) is the resolved body with the increments of each continuous
  // assignment to a derivative placed right after it: a copy, not a second resolution.
  void copy2012(const std::vector<StmtPtr>& in, std::vector<StmtPtr>& out) const {
    for (const StmtPtr& s : in) {
      if (s->kind == StmtKind::Assign) {
        out.push_back(s->clone());
        if (!local2012_.count(s.get())) continue;
        const Expr& t = *out.back()->exprs[0];
        for (int k = t.name.primes; k >= 1; --k) out.push_back(increment(t, k, s->range));
        continue;
      }
      if (local2012_.empty() || (s->body.empty() && s->elseBody.empty() && s->cases.empty())) {
        out.push_back(s->clone());
        continue;
      }
      auto n = std::make_unique<Stmt>(s->kind, s->range);
      n->assign = s->assign;
      n->name = s->name;
      n->names = s->names;
      n->nameRanges = s->nameRanges;
      n->hasElse = s->hasElse;
      for (const ExprPtr& e : s->exprs) n->exprs.push_back(e ? e->clone() : nullptr);
      copy2012(s->body, n->body);
      copy2012(s->elseBody, n->elseBody);
      for (const SwitchCase& c : s->cases) {
        SwitchCase nc;
        nc.range = c.range;
        if (c.label) nc.label = c.label->clone();
        if (c.claim) nc.claim = c.claim->clone();
        copy2012(c.body, nc.body);
        n->cases.push_back(std::move(nc));
      }
      out.push_back(std::move(n));
    }
  }

  size_t firstSlot(size_t cls, const std::string& id) {
    const ResolvedClass& rc = out_.classes[cls];
    if (rc.fields.size() > kBigClass) {
      ++work_;
      return static_cast<size_t>(bigSlots_[cls][id].front().second);
    }
    size_t i = 0;
    while (rc.fields[i].id != id) ++i;
    work_ += i + 1;
    return i;
  }

  // The most primes among the declarations of `id` in class `cls`.
  int topPrimes(size_t cls, const std::string& id) {
    const ResolvedClass& rc = out_.classes[cls];
    int top = -1;
    if (rc.fields.size() > kBigClass) {
      ++work_;
      for (const auto& [primes, s] : bigSlots_[cls][id]) top = std::max(top, primes);
      return top;
    }
    work_ += rc.fields.size();
    for (const Name& m : rc.fields)
      if (m.id == id) top = std::max(top, m.primes);
    return top;
  }

  void stmt(const Stmt& s, std::vector<StmtPtr>& out) {
    switch (s.kind) {
      case StmtKind::Assign:
        assign(s, out);
        return;
      case StmtKind::If: {
        auto n = std::make_unique<Stmt>(StmtKind::If, s.range);
        n->exprs.push_back(expr(*s.exprs[0]));
        stmts(s.body, n->body);
        n->hasElse = s.hasElse;
        stmts(s.elseBody, n->elseBody);
        out.push_back(std::move(n));
        return;
      }
      case StmtKind::Switch: {
        auto n = std::make_unique<Stmt>(StmtKind::Switch, s.range);
        n->exprs.push_back(expr(*s.exprs[0]));
        bool tupleSubject = s.exprs[0]->kind == ExprKind::Vector;
        bool reported = false;
        for (const SwitchCase& c : s.cases) {
          SwitchCase nc;
          nc.range = c.range;
          // QUIRK-22 / FIX-22: HEAD compares tuple labels only with a subject written as a
          // tuple (anything else is an internal error there).
          if (c.label->kind == ExprKind::Vector && !tupleSubject && !reported) {
            reported = true;
            error(DiagKind::NotSupported, s.exprs[0]->range,
                  "the subject of a match on tuples must be written as a tuple, e.g. match (a, b) "
                  "with [...] (FIX-22)");
          }
          nc.label = expr(*c.label);  // claims are ignored (4.6)
          stmts(c.body, nc.body);
          n->cases.push_back(std::move(nc));
        }
        out.push_back(std::move(n));
        return;
      }
      case StmtKind::For: {
        auto n = std::make_unique<Stmt>(StmtKind::For, s.range);
        n->name = s.name;
        n->exprs.push_back(expr(*s.exprs[0]));
        locals_.push_back(s.name);
        stmts(s.body, n->body);
        locals_.pop_back();
        out.push_back(std::move(n));
        return;
      }
      case StmtKind::Create:
      case StmtKind::Terminate:
      case StmtKind::Move: {
        auto n = std::make_unique<Stmt>(s.kind, s.range);
        for (const ExprPtr& e : s.exprs) n->exprs.push_back(expr(*e));
        if (s.kind == StmtKind::Move && n->exprs[0]->kind != ExprKind::Field)
          error(DiagKind::Other, s.exprs[0]->range, "move must have the form move o.x p");
        out.push_back(std::move(n));
        return;
      }
      case StmtKind::SolveLinear: {
        auto n = std::make_unique<Stmt>(s.kind, s.range);
        n->names = s.names;
        n->nameRanges = s.nameRanges;
        for (size_t i = 0; i < s.names.size(); ++i)
          if (slot(clsIndex_, s.names[i]) < 0)
            error(DiagKind::UndeclaredVariable, i < s.nameRanges.size() ? s.nameRanges[i] : s.range,
                  "variable " + s.names[i].str() + " not declared");
        for (const ExprPtr& e : s.exprs) n->exprs.push_back(expr(*e));
        out.push_back(std::move(n));
        return;
      }
      case StmtKind::Claim:
        expr(*s.exprs[0]);  // checked for names, then ignored by every semantics (2.2)
        return;
      case StmtKind::Hypothesis: {
        // Not part of the body: traditional ignores hypotheses (2.7 item 6); the semantics
        // that evaluate them read ResolvedClass::hypotheses.
        auto n = std::make_unique<Stmt>(s.kind, s.range);
        n->text = s.text;
        n->hasElse = s.hasElse;
        n->exprs.push_back(expr(*s.exprs[0]));
        cls_->hypotheses.push_back(std::move(n));
        return;
      }
      case StmtKind::Implicit:
      case StmtKind::Lagrange:
        error(DiagKind::Other, s.range,
              "implicit and lagrange need the symbolic pass, which did not rewrite this statement");
        return;
    }
  }

  bool assignsSimulatorItself(const std::vector<StmtPtr>& ss) {
    for (const StmtPtr& s : ss) {
      if (s->kind == StmtKind::Assign && s->exprs[0]->kind == ExprKind::Var &&
          slot(clsIndex_, s->exprs[0]->name) == 0)
        return true;
      if (assignsSimulatorItself(s->body) || assignsSimulatorItself(s->elseBody)) return true;
      for (const SwitchCase& c : s->cases)
        if (assignsSimulatorItself(c.body)) return true;
    }
    return false;
  }

  void resolveClass(size_t cls) {
    ResolvedClass& rc = out_.classes[cls];
    cls_ = &rc;
    clsIndex_ = cls;
    local2012_.clear();
    const ClassDecl& c = *rc.decl;
    inMain_ = &rc == &out_.classes[static_cast<size_t>(std::max(out_.mainClass, 0))] &&
              out_.mainClass >= 0 && !rc.fields.empty();
    filterSimulator_ = true;
    if (inMain_ && assignsSimulatorItself(c.body)) {
      filterSimulator_ = false;
      diags_.warning(
          DiagKind::SimulatorAssigned, c.nameRange,
          "assignment to the simulator itself turns off the filtering of simulator parameters");
    }
    initScope_ = true;
    for (const PrivateInit& pi : c.privates) {
      ResolvedInit ri{slot(cls, pi.name), pi.range, nullptr};
      if (isLiteralTree(*pi.value))
        ri.literal = pi.value.get();
      else
        ri.value = expr(*pi.value);
      rc.inits.push_back(std::move(ri));
    }
    initScope_ = false;
    stmts(c.body, rc.body);
    copy2012(rc.body, rc.body2012);
    // 4.4: for each identifier, the chain of its most-primed declaration, highest first.
    for (size_t i = 0; i < rc.fields.size(); ++i) {
      const Name& n = rc.fields[i];
      if (firstSlot(cls, n.id) != i) continue;  // once per identifier, in declaration order
      for (int k = topPrimes(cls, n.id); k >= 1; --k) {
        int tgt = slot(cls, {n.id, k - 1});
        int src = slot(cls, {n.id, k});
        if (tgt < 0 || src < 0) continue;  // FIX-5 already reported it
        rc.integrations.push_back({tgt, src, rc.fieldRanges[static_cast<size_t>(src)]});
      }
    }
  }
};

}  // namespace

int ResolvedClass::slotOf(const Name& n) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i] == n) return static_cast<int>(i);
  return -1;
}

int ResolvedProgram::classIndex(std::string_view name) const {
  for (size_t i = 0; i < classes.size(); ++i)
    if (classes[i].name == name) return static_cast<int>(i);
  return -1;
}

uint64_t resolveWorkCounter() {
  return gWork.load(std::memory_order_relaxed);
}

bool isKnownFunction(std::string_view name) {
  return findFunction(name) != nullptr;
}

bool isEnclosureOnlyParameter(std::string_view name) {
  return std::find(std::begin(kEnclosureParams), std::end(kEnclosureParams), name) !=
         std::end(kEnclosureParams);
}

bool isEnclosureOnlyParameter2015(std::string_view name) {
  return std::find(std::begin(kEnclosureParams2015), std::end(kEnclosureParams2015), name) !=
         std::end(kEnclosureParams2015);
}

namespace {

void referenceRules(const std::vector<StmtPtr>& ss, bool top, const Param* simulator,
                    Diagnostics& diags) {
  for (const StmtPtr& s : ss) {
    if (s->kind == StmtKind::Hypothesis && !top)
      diags.error(DiagKind::SemanticsRule, s->exprs[0]->range,
                  "Hypothesis statements are only allowed at the top level of models.");
    if (simulator && s->kind == StmtKind::Assign && s->assign == AssignKind::Continuous) {
      const Expr& t = *s->exprs[0];
      const Expr* o = t.kind == ExprKind::Field ? t.args[0].get() : nullptr;
      bool isSim =
          o && ((o->kind == ExprKind::Var && o->name == simulator->name) ||
                (o->kind == ExprKind::Field && o->name == simulator->name &&
                 o->args[0]->kind == ExprKind::Var && o->args[0]->name == Name{"self", 0}));
      if (isSim)
        diags.error(DiagKind::SemanticsRule, s->exprs[1]->range,
                    "Only discrete assignments to simulator parameters are allowed.");
    }
    referenceRules(s->body, false, simulator, diags);
    referenceRules(s->elseBody, false, simulator, diags);
    for (const SwitchCase& c : s->cases) referenceRules(c.body, false, simulator, diags);
  }
}

// FIX-21 and FIX-27: the constructs only Reference 2015 runs, each a positioned error.
void only2015(const Expr& e, bool init, Diagnostics& diags) {
  if (e.kind == ExprKind::HasField)
    diags.error(DiagKind::NotSupported, e.range,
                "the field test '?' is not supported by this semantics (FIX-27; Reference "
                "2015 only: run with --semantics reference-2015)");
  if (init && e.kind == ExprKind::Create && e.text == kDynamicCreate)
    diags.error(DiagKind::NotSupported, e.range,
                "create of a model held in a field is not supported in 'initially' by this "
                "semantics (FIX-21; Reference 2015 only: run with --semantics reference-2015)");
  for (const ExprPtr& a : e.args)
    if (a) only2015(*a, init, diags);
}

void only2015(const std::vector<StmtPtr>& ss, Diagnostics& diags) {
  for (const StmtPtr& s : ss) {
    for (const ExprPtr& e : s->exprs)
      if (e) only2015(*e, false, diags);
    only2015(s->body, diags);
    only2015(s->elseBody, diags);
    for (const SwitchCase& c : s->cases) only2015(c.body, diags);
  }
}

}  // namespace

bool checkReference2015Only(const Program& program, Diagnostics& diags) {
  size_t before = diags.errorCount();
  if (program.dialect != Dialect::Acumen2015) return true;
  for (const ClassDecl& c : program.classes) {
    for (const PrivateInit& pi : c.privates)
      if (pi.value) only2015(*pi.value, true, diags);
    only2015(c.body, diags);
  }
  return diags.errorCount() == before;
}

bool checkReferenceRules(const Program& program, Diagnostics& diags) {
  size_t before = diags.errorCount();
  for (const ClassDecl& c : program.classes) {
    const Param* sim = c.name == "Main" && c.params.size() == 1 ? &c.params[0] : nullptr;
    referenceRules(c.body, true, sim, diags);
  }
  return diags.errorCount() == before;
}

bool resolve(const Program& program, Diagnostics& diags, ResolvedProgram& out) {
  out = ResolvedProgram{};
  out.dialect = program.dialect;
  return Resolver(program, diags, out).run();
}

}  // namespace acumen
