// Test helpers for the symbolic stage: parse + expand a program, and a small numeric evaluator
// of the plain AST the pass emits (numbers, + - * / ^, unary minus, math calls, let, self.x),
// so that derived equations can be compared with hand-derived ones at given states.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/lang/ast.h"
#include "core/lang/parser.h"
#include "core/sym/expand.h"
#include "core/sym/expr.h"

namespace acumen::symtest {

using Env = std::map<std::string, double>;  // field name with primes -> value

inline double evalExpr(const Expr& e, const Env& env, std::vector<Env>& lets) {
  switch (e.kind) {
    case ExprKind::IntLit:
      return e.ival;
    case ExprKind::FloatLit:
      return e.dval;
    case ExprKind::Var: {
      for (auto it = lets.rbegin(); it != lets.rend(); ++it) {
        auto f = it->find(e.name.str());
        if (f != it->end()) return f->second;
      }
      if (e.name.str() == "pi") return std::numbers::pi;
      auto f = env.find(e.name.str());
      if (f == env.end()) throw std::runtime_error("unbound " + e.name.str());
      return f->second;
    }
    case ExprKind::Field: {
      if (e.args[0]->kind != ExprKind::Var || e.args[0]->name.id != "self") {
        throw std::runtime_error("field of another object");
      }
      return env.at(e.name.str());
    }
    case ExprKind::Neg:
      return -evalExpr(*e.args[0], env, lets);
    case ExprKind::Binary: {
      double a = evalExpr(*e.args[0], env, lets), b = evalExpr(*e.args[1], env, lets);
      switch (e.op) {
        case BinOp::Add:
          return a + b;
        case BinOp::Sub:
          return a - b;
        case BinOp::Mul:
          return a * b;
        case BinOp::Div:
          return a / b;
        case BinOp::Pow:
          return std::pow(a, b);
        default:
          throw std::runtime_error("operator not in the evaluator");
      }
    }
    case ExprKind::Call: {
      std::vector<double> x;
      for (const ExprPtr& a : e.args) x.push_back(evalExpr(*a, env, lets));
      sym::Op op = sym::functionOp(e.name.id, static_cast<int>(x.size()));
      if (op == sym::Op::Count) throw std::runtime_error("function " + e.name.id);
      return sym::opInfo(op).eval(x.data());
    }
    case ExprKind::Let: {
      Env frame;
      for (size_t i = 0; i < e.names.size(); ++i) {
        frame[e.names[i].str()] = evalExpr(*e.args[i], env, lets);
      }
      lets.push_back(std::move(frame));
      double v = evalExpr(*e.args.back(), env, lets);
      lets.pop_back();
      return v;
    }
    default:
      throw std::runtime_error("expression kind not in the evaluator");
  }
}

inline double evalExpr(const Expr& e, const Env& env) {
  std::vector<Env> lets;
  return evalExpr(e, env, lets);
}

// Nodes of an AST (a size measure).
inline size_t countNodes(const Expr& e) {
  size_t n = 1;
  for (const ExprPtr& a : e.args) n += a ? countNodes(*a) : 0;
  return n;
}

struct Expanded {
  SourceFile file;
  Diagnostics diags;
  Program program;
  std::vector<sym::DerivedSystem> derived;
  bool ok = false;

  const ClassDecl* cls(const std::string& name) const {
    for (const ClassDecl& c : program.classes) {
      if (c.name == name) return &c;
    }
    return nullptr;
  }
  // The first SolveLinear statement at the top level of class `name`.
  const Stmt* solve(const std::string& name) const {
    const ClassDecl* c = cls(name);
    if (!c) return nullptr;
    for (const StmtPtr& s : c->body) {
      if (s->kind == StmtKind::SolveLinear) return s.get();
    }
    return nullptr;
  }
  // The right side of the top-level continuous assignment to `field` in class `name`.
  const Expr* rhs(const std::string& name, const std::string& field) const {
    const ClassDecl* c = cls(name);
    if (!c) return nullptr;
    for (const StmtPtr& s : c->body) {
      if (s->kind == StmtKind::Assign && s->exprs[0]->kind == ExprKind::Var &&
          s->exprs[0]->name.str() == field) {
        return s->exprs[1].get();
      }
    }
    return nullptr;
  }
  std::string messages() const {
    std::string s;
    for (const Diagnostic& d : diags.all()) s += renderDiagnostic(file, d) + "\n";
    return s;
  }
  bool has(DiagKind k) const {
    for (const Diagnostic& d : diags.all()) {
      if (d.kind == k) return true;
    }
    return false;
  }
  const Diagnostic* first(DiagKind k) const {
    for (const Diagnostic& d : diags.all()) {
      if (d.kind == k) return &d;
    }
    return nullptr;
  }
};

inline std::unique_ptr<Expanded> expand(const std::string& text, sym::ExpandOptions opts = {}) {
  auto r = std::make_unique<Expanded>();
  r->file = SourceFile("test.acm", text);
  ParseResult pr = parseProgram(r->file, r->diags);
  EXPECT_TRUE(pr.ok()) << r->messages();
  r->program = std::move(pr.program);
  opts.derived = &r->derived;
  r->ok = sym::expandSymbolic(r->program, r->diags, opts);
  return r;
}

}  // namespace acumen::symtest
