// DAG -> plain AST (Binary, Neg, Call, Var, Field, literals, Let), with shared subexpressions
// bound once by `let` (spec 6.7: let right sides see the outer scope only, so bindings are
// grouped into nested lets by depth: a binding only refers to those of outer lets).
#pragma once

#include <functional>
#include <string>

#include "core/lang/ast.h"
#include "core/sym/expr.h"

namespace acumen::sym {

struct EmitOptions {
  SourceRange range;  // every emitted node gets this range (the construct it came from)
  // True when a local name at the emission site hides the field: emit self.name then.
  std::function<bool(const Name&)> shadowed;
  std::string tempPrefix = "_t";  // let-bound temporaries are _t1, _t2, ...
  bool share = true;              // bind nodes used more than once by `let`
  // Set when the output would nest more than 400 lets deep, or (without sharing) exceed two
  // million nodes; the result is then a placeholder 0. Null: no limit.
  bool* tooLarge = nullptr;
};

ExprPtr emitExpr(const Graph& g, const SymVal& v, const EmitOptions& opts);

// Acumen notation of an AST expression, parenthesised only where the grammar needs it (3.4)
// and around negative literals. Used by `acumen-cli derive` and for naming sub-expressions in
// diagnostics.
std::string printExpr(const Expr& e);

}  // namespace acumen::sym
