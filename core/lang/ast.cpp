// AST helpers: operator spellings, deep copies and structural equality. Recursion here is
// safe because the parser bounds the depth of every tree it builds.
#include "core/lang/ast.h"

#include <cmath>

namespace acumen {

const char* binOpSpelling(BinOp op) {
  switch (op) {
    case BinOp::Or:
      return "||";
    case BinOp::And:
      return "&&";
    case BinOp::BitOr:
      return "|";
    case BinOp::BitAnd:
      return "&";
    case BinOp::Eq:
      return "==";
    case BinOp::Neq:
      return "~=";
    case BinOp::Lt:
      return "<";
    case BinOp::Gt:
      return ">";
    case BinOp::Le:
      return "<=";
    case BinOp::Ge:
      return ">=";
    case BinOp::Shl:
      return "<<";
    case BinOp::Shr:
      return ">>";
    case BinOp::Add:
      return "+";
    case BinOp::Sub:
      return "-";
    case BinOp::EAdd:
      return ".+";
    case BinOp::ESub:
      return ".-";
    case BinOp::Mul:
      return "*";
    case BinOp::Div:
      return "/";
    case BinOp::EMul:
      return ".*";
    case BinOp::EDiv:
      return "./";
    case BinOp::Mod:
      return "%";
    case BinOp::Pow:
      return "^";
    case BinOp::EPow:
      return ".^";
    case BinOp::PlusMinus:
      return "+/-";
  }
  return "?";
}

ExprPtr Expr::clone() const {
  auto c = std::make_unique<Expr>(kind, range);
  c->name = name;
  c->names = names;
  c->text = text;
  c->ival = ival;
  c->dval = dval;
  c->bval = bval;
  c->op = op;
  c->args.reserve(args.size());
  for (const ExprPtr& a : args) c->args.push_back(a ? a->clone() : nullptr);
  return c;
}

static std::vector<StmtPtr> cloneStmts(const std::vector<StmtPtr>& v) {
  std::vector<StmtPtr> out;
  out.reserve(v.size());
  for (const StmtPtr& s : v) out.push_back(s ? s->clone() : nullptr);
  return out;
}

StmtPtr Stmt::clone() const {
  auto c = std::make_unique<Stmt>(kind, range);
  c->assign = assign;
  c->name = name;
  c->names = names;
  c->nameRanges = nameRanges;
  c->exprs.reserve(exprs.size());
  for (const ExprPtr& e : exprs) c->exprs.push_back(e ? e->clone() : nullptr);
  c->body = cloneStmts(body);
  c->elseBody = cloneStmts(elseBody);
  c->hasElse = hasElse;
  c->text = text;
  c->dissipation = dissipation ? dissipation->clone() : nullptr;
  for (const ExprPtr& e : constraints) c->constraints.push_back(e ? e->clone() : nullptr);
  for (const SwitchCase& sc : cases) {
    SwitchCase d;
    d.range = sc.range;
    d.label = sc.label ? sc.label->clone() : nullptr;
    d.claim = sc.claim ? sc.claim->clone() : nullptr;
    d.body = cloneStmts(sc.body);
    c->cases.push_back(std::move(d));
  }
  return c;
}

static bool equalPtr(const ExprPtr& a, const ExprPtr& b) {
  if (!a || !b) return !a && !b;
  return equalExpr(*a, *b);
}

static bool equalStmts(const std::vector<StmtPtr>& a, const std::vector<StmtPtr>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (!a[i] || !b[i]) {
      if (a[i] || b[i]) return false;
      continue;
    }
    if (!equalStmt(*a[i], *b[i])) return false;
  }
  return true;
}

// Compares the fields that carry meaning for the kind; ranges and float spellings are ignored.
bool equalExpr(const Expr& a, const Expr& b) {
  if (a.kind != b.kind || a.args.size() != b.args.size()) return false;
  switch (a.kind) {
    case ExprKind::IntLit:
      if (a.ival != b.ival) return false;
      break;
    case ExprKind::FloatLit:
      // Bit-level comparison would call -0.0 and 0.0 different, which is what we want for a
      // literal; NaN cannot be written as a literal.
      if (a.dval != b.dval || std::signbit(a.dval) != std::signbit(b.dval)) return false;
      break;
    case ExprKind::StringLit:
      if (a.text != b.text) return false;
      break;
    case ExprKind::BoolLit:
      if (a.bval != b.bval) return false;
      break;
    case ExprKind::Binary:
      if (a.op != b.op) return false;
      break;
    case ExprKind::Let:
      if (a.names != b.names) return false;
      break;
    default:
      break;
  }
  if (a.name != b.name) return false;
  if (a.kind != ExprKind::FloatLit && a.kind != ExprKind::StringLit && a.text != b.text) {
    return false;  // e.g. the resolver's dynamic-create marker
  }
  for (size_t i = 0; i < a.args.size(); ++i) {
    if (!equalPtr(a.args[i], b.args[i])) return false;
  }
  return true;
}

bool equalStmt(const Stmt& a, const Stmt& b) {
  if (a.kind != b.kind || a.name != b.name || a.names != b.names || a.hasElse != b.hasElse)
    return false;
  if (a.kind == StmtKind::Assign && a.assign != b.assign) return false;
  if (a.text != b.text) return false;
  if (a.exprs.size() != b.exprs.size() || a.cases.size() != b.cases.size()) return false;
  for (size_t i = 0; i < a.exprs.size(); ++i) {
    if (!equalPtr(a.exprs[i], b.exprs[i])) return false;
  }
  if (!equalStmts(a.body, b.body) || !equalStmts(a.elseBody, b.elseBody)) return false;
  for (size_t i = 0; i < a.cases.size(); ++i) {
    const SwitchCase& x = a.cases[i];
    const SwitchCase& y = b.cases[i];
    if (!equalPtr(x.label, y.label) || !equalPtr(x.claim, y.claim) || !equalStmts(x.body, y.body))
      return false;
  }
  return true;
}

bool equalProgram(const Program& a, const Program& b) {
  // Models the user did not write (the 2015 Parameters model, included models) do not count.
  std::vector<const ClassDecl*> xs, ys;
  for (const ClassDecl& c : a.classes)
    if (!c.synthesized) xs.push_back(&c);
  for (const ClassDecl& c : b.classes)
    if (!c.synthesized) ys.push_back(&c);
  if (xs.size() != ys.size()) return false;
  for (size_t i = 0; i < xs.size(); ++i) {
    const ClassDecl& x = *xs[i];
    const ClassDecl& y = *ys[i];
    if (x.name != y.name || x.hasPrivate != y.hasPrivate || x.params.size() != y.params.size() ||
        x.privates.size() != y.privates.size())
      return false;
    for (size_t k = 0; k < x.params.size(); ++k) {
      if (x.params[k].name != y.params[k].name) return false;
    }
    for (size_t k = 0; k < x.privates.size(); ++k) {
      if (x.privates[k].name != y.privates[k].name ||
          !equalPtr(x.privates[k].value, y.privates[k].value))
        return false;
    }
    if (!equalStmts(x.body, y.body)) return false;
  }
  return true;
}

}  // namespace acumen
