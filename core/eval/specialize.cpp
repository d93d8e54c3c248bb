// Reference 2015's binding-time specialization; see specialize.h for what it does and why.
#include "core/eval/specialize.h"

#include <map>
#include <optional>

#include "core/eval/builtins.h"
#include "core/eval/value.h"

namespace acumen {

namespace {

using Env = std::map<Name, Value>;  // the static fields of self in scope and their values

bool isSelf(const Expr& e) {
  return e.kind == ExprKind::Var && e.name == Name{"self", 0};
}

// `self.f` (not indexed).
bool isSelfField(const Expr& e) {
  return e.kind == ExprKind::Field && e.args.size() == 1 && isSelf(*e.args[0]);
}

std::optional<Value> literalValue(const Expr& e) {
  switch (e.kind) {
    case ExprKind::IntLit:
      return Value::integer(e.ival);
    case ExprKind::FloatLit:
      return Value::real(e.dval);
    case ExprKind::StringLit:
      return Value::string(e.text);
    case ExprKind::BoolLit:
      return Value::boolean(e.bval);
    default:
      return std::nullopt;
  }
}

// The value an operand has at load time: a literal, a static field of self, or a vector of
// such operands (HEAD inlines the definitions of the operands, Specialize.inline).
std::optional<Value> staticValue(const Expr& e, const Env& env) {
  if (auto v = literalValue(e)) return v;
  if (isSelfField(e)) {
    auto it = env.find(e.name);
    if (it != env.end()) return it->second;
    return std::nullopt;
  }
  if (e.kind == ExprKind::Vector) {
    ValueVec elems;
    for (const ExprPtr& a : e.args) {
      auto v = staticValue(*a, env);
      if (!v) return std::nullopt;
      elems.push_back(std::move(*v));
    }
    return Value::vector(std::move(elems));
  }
  return std::nullopt;
}

bool mentionsField(const Expr& e) {
  if (isSelfField(e)) return true;
  if (e.kind != ExprKind::Vector) return false;
  for (const ExprPtr& a : e.args)
    if (mentionsField(*a)) return true;
  return false;
}

// A load-time value as an expression; nullopt for values no literal can write.
ExprPtr toExpr(const Value& v, SourceRange r) {
  ExprPtr e;
  switch (v.kind()) {
    case ValueKind::Int:
      e = std::make_unique<Expr>(ExprKind::IntLit, r);
      e->ival = v.asInt();
      return e;
    case ValueKind::Double:
      e = std::make_unique<Expr>(ExprKind::FloatLit, r);
      e->dval = v.asDouble();
      return e;
    case ValueKind::Bool:
      e = std::make_unique<Expr>(ExprKind::BoolLit, r);
      e->bval = v.asBool();
      return e;
    case ValueKind::String:
      e = std::make_unique<Expr>(ExprKind::StringLit, r);
      e->text = v.str();
      return e;
    case ValueKind::Vector:
      e = std::make_unique<Expr>(ExprKind::Vector, r);
      for (const Value& x : v.elems()) {
        ExprPtr c = toExpr(x, r);
        if (!c) return nullptr;
        e->args.push_back(std::move(c));
      }
      return e;
    default:
      return nullptr;
  }
}

// The operator of `e` applied to load-time operands, as the interpreter applies it
// (core/eval/vm.cpp); nullopt when `e` is no operator or the operation fails (the run then
// reports the error where it happens).
std::optional<Value> applyOperator(const Expr& e, const std::vector<Value>& ops) {
  constexpr OpRules rules = OpRules::Acumen2015;
  try {
    switch (e.kind) {
      case ExprKind::Neg:
        if (ops[0].isDouble()) return Value::real(-ops[0].asDouble());
        return negate(ops[0], rules);
      case ExprKind::Binary:
        if (e.op == BinOp::And || e.op == BinOp::Or) {
          if (!ops[0].isBool() || !ops[1].isBool()) return std::nullopt;
          return ops[0].asBool() == (e.op == BinOp::Or) ? ops[0] : ops[1];
        }
        return binaryOp(e.op, ops[0], ops[1], rules);
      case ExprKind::Range:
        // a : b, or a : step : b (ExprKind::Range)
        return ops.size() == 3 ? rangeValue(ops[0], &ops[1], ops[2])
                               : rangeValue(ops[0], nullptr, ops[1]);
      case ExprKind::Call: {
        if (e.name.id == kIndexCall) return indexPath(ops[0], ops.data() + 1, ops.size() - 1);
        auto f = findBuiltin(e.name.id);
        if (!f || *f == Builtin::Print || ops.empty()) return std::nullopt;
        return callBuiltin(*f, ops.data(), ops.size());
      }
      default:
        return std::nullopt;
    }
  } catch (EvalError&) {
    return std::nullopt;
  }
}

bool isOperator(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Neg:
    case ExprKind::Binary:
    case ExprKind::Range:
      return true;
    case ExprKind::Call:
      return !e.args.empty();
    default:
      return false;
  }
}

class Specializer {
 public:
  bool changed = false;

  void list(std::vector<StmtPtr>& body, Env env) {
    collectStatic(body, env);
    for (StmtPtr& s : body) stmt(*s, env);
  }

 private:
  // The operands' load-time values, or nullopt when one of them is dynamic.
  // `usesEnv` tells whether a static field was among them: folding literals alone changes
  // no value, so only that counts as a change.
  std::optional<std::vector<Value>> operands(const Expr& e, const Env& env, bool& usesEnv) {
    std::vector<Value> ops;
    for (const ExprPtr& a : e.args) {
      auto v = staticValue(*a, env);
      if (!v) return std::nullopt;
      if (mentionsField(*a)) usesEnv = true;
      ops.push_back(std::move(*v));
    }
    return ops;
  }

  // The value of `e` at load time without rewriting it (for the fixed point of definitions).
  std::optional<Value> evaluate(const Expr& e, const Env& env) {
    if (auto v = staticValue(e, env)) return v;
    if (!isOperator(e)) {
      if (e.kind != ExprKind::Vector) return std::nullopt;
      ValueVec elems;
      for (const ExprPtr& a : e.args) {
        auto v = evaluate(*a, env);
        if (!v) return std::nullopt;
        elems.push_back(std::move(*v));
      }
      return Value::vector(std::move(elems));
    }
    std::vector<Value> ops;
    for (const ExprPtr& a : e.args) {
      auto v = evaluate(*a, env);
      if (!v) return std::nullopt;
      ops.push_back(std::move(*v));
    }
    return applyOperator(e, ops);
  }

  static bool isDirected(const Stmt& s) {
    return s.kind == StmtKind::Assign && s.assign == AssignKind::EqT && isSelfField(*s.exprs[0]);
  }

  // The directed equations of this list with a load-time value, added to `env` in dependence
  // order (HEAD sorts them topologically; a fixed point gives the same values).
  void collectStatic(const std::vector<StmtPtr>& body, Env& env) {
    for (bool grew = true; grew;) {
      grew = false;
      for (const StmtPtr& s : body) {
        if (!isDirected(*s) || env.count(s->exprs[0]->name)) continue;
        if (auto v = evaluate(*s->exprs[1], env)) {
          env.emplace(s->exprs[0]->name, std::move(*v));
          grew = true;
        }
      }
    }
  }

  void expr(ExprPtr& e, const Env& env) {
    for (ExprPtr& a : e->args) expr(a, env);
    if (!isOperator(*e)) return;
    bool usesEnv = false;
    auto ops = operands(*e, env, usesEnv);
    if (!ops) return;
    auto v = applyOperator(*e, *ops);
    if (!v) return;
    ExprPtr lit = toExpr(*v, e->range);
    if (!lit) return;
    e = std::move(lit);
    changed = changed || usesEnv;
  }

  // The index expressions of a target `self.x(i)` / `o.x(i)` (HEAD evaluates them without
  // the equations' bindings).
  void targetIndices(Expr& t, const Env& env) {
    if ((t.kind == ExprKind::Call && t.name.id == kIndexCall) || t.kind == ExprKind::Field)
      for (size_t i = 1; i < t.args.size(); ++i) expr(t.args[i], env);
  }

  void stmt(Stmt& s, const Env& env) {
    switch (s.kind) {
      case StmtKind::Assign:
        targetIndices(*s.exprs[0], env);
        // 6.2 step 4: a discrete assignment to a plain name keeps its right side as written.
        if (s.assign == AssignKind::Discrete && isSelfField(*s.exprs[0])) return;
        expr(s.exprs[1], env);
        return;
      case StmtKind::If:
        expr(s.exprs[0], env);
        list(s.body, env);
        list(s.elseBody, env);
        return;
      case StmtKind::Switch:
        expr(s.exprs[0], env);
        for (SwitchCase& c : s.cases) list(c.body, env);
        return;
      case StmtKind::For:
        expr(s.exprs[0], env);
        list(s.body, env);
        return;
      case StmtKind::Create: {
        Expr& c = *s.exprs[0];
        for (size_t i = c.text == kDynamicCreate ? 1 : 0; i < c.args.size(); ++i)
          expr(c.args[i], env);
        return;
      }
      default:  // terminate, move, solve, claims, hypotheses: as written
        return;
    }
  }
};

}  // namespace

ResolvedProgram cloneResolved(const ResolvedProgram& program) {
  ResolvedProgram out;
  out.mainClass = program.mainClass;
  out.dialect = program.dialect;
  auto cloneAll = [](const std::vector<StmtPtr>& in) {
    std::vector<StmtPtr> c;
    c.reserve(in.size());
    for (const StmtPtr& s : in) c.push_back(s->clone());
    return c;
  };
  for (const ResolvedClass& rc : program.classes) {
    ResolvedClass c;
    c.decl = rc.decl;
    c.name = rc.name;
    c.fields = rc.fields;
    c.fieldRanges = rc.fieldRanges;
    c.paramCount = rc.paramCount;
    for (const ResolvedInit& i : rc.inits)  // a literal stays shared with the program
      c.inits.push_back({i.slot, i.range, i.value ? i.value->clone() : nullptr, i.literal});
    c.body = cloneAll(rc.body);
    c.body2012 = cloneAll(rc.body2012);
    c.integrations = rc.integrations;
    c.hypotheses = cloneAll(rc.hypotheses);
    out.classes.push_back(std::move(c));
  }
  return out;
}

bool specializeStatic(ResolvedProgram& program) {
  if (program.dialect != Dialect::Acumen2015) return false;
  Specializer sp;
  for (ResolvedClass& c : program.classes) sp.list(c.body, {});
  return sp.changed;
}

}  // namespace acumen
