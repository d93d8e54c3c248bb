// Resolver: AST -> ResolvedProgram (spec 4.1 to 4.6 and the static errors of 4.8, with FIX-3,
// FIX-4, FIX-5, FIX-6, FIX-11 and FIX-16). Every error carries a source range.
//
// The output is a desugared copy of each class body, still in AST form, in which:
//  * a variable that is a field is written `self.x` (ExprKind::Field over Var "self");
//  * a class name used as a value is ExprKind::TypeOf; a constant (pi, red, ...) is a literal;
//  * indexing `v(i, j)` is a Call named kIndexCall with args {v, i, j} (4.2);
//  * `create c(...)` through a variable holding a class name is an ExprKind::Create whose
//    `text` is kDynamicCreate and whose args[0] is the class expression;
//  * intervals are `(a + b) / 2`, `m +/- r` is `m`, claims are dropped (4.6);
//  * `=` is `=[t]` (4.4), and simulator parameters of other semantics are deleted (4.5);
//  * the appended integration of 4.4 is listed separately (ResolvedClass::integrations), while
//    the 2012 local expansion is written into body2012 as `=[i]` statements (spec 9).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "core/lang/ast.h"
#include "core/support/diagnostics.h"

namespace acumen {

inline constexpr const char* kIndexCall = "()";
inline constexpr const char* kDynamicCreate = "dynamic";
// `text` of a `partial`/`ddt` Call written in the 2016 derivative notation (DIALECT-2015 6.1:
// `(e)'`, `L'[q]`): always the symbolic operator, even where a field of that name is in scope.
inline constexpr const char* kDerivativeNotation = "'";

struct ResolvedInit {
  int slot;  // field slot written by this initialiser
  SourceRange range;
  ExprPtr value;  // desugared; may be a Create expression; null when `literal` is set
  // A literal tree (numbers, strings, booleans and vectors of them) is its own desugared form:
  // it is read from the program, which outlives the ResolvedProgram (as ResolvedClass::decl
  // does), instead of copied, so a 10^5-entry `_3D` literal is held once, not twice.
  const Expr* literal = nullptr;
  const Expr& expr() const { return value ? *value : *literal; }
};

// One step of an appended integration chain: fields[target] =[i] fields[source].
struct Integration {
  int target;
  int source;
  SourceRange range;  // the declaration of the source
};

struct ResolvedClass {
  const ClassDecl* decl = nullptr;
  std::string name;
  std::vector<Name> fields;  // slot order: parameters, then private variables
  std::vector<SourceRange> fieldRanges;
  size_t paramCount = 0;
  std::vector<ResolvedInit> inits;        // declaration order
  std::vector<StmtPtr> body;              // top-level expansion (Traditional, 4.4)
  std::vector<StmtPtr> body2012;          // local expansion (Traditional 2012, spec 9)
  std::vector<Integration> integrations;  // appended after `body`, in this order (4.4)
  // 2015 `hypothesis` statements (StmtKind::Hypothesis, predicate resolved), in text order; not
  // part of `body`, so the semantics that ignore them (traditional) need do nothing.
  std::vector<StmtPtr> hypotheses;

  int slotOf(const Name& n) const;  // -1 when not a field
};

struct ResolvedProgram {
  std::vector<ResolvedClass> classes;
  int mainClass = -1;
  Dialect dialect = Dialect::Acumen2013;        // of the main file: its operator rules (builtins.h)
  int classIndex(std::string_view name) const;  // -1 when not declared
};

// Runs passes 4.1 to 4.6 and the checks of 4.8. Returns false when an error was reported.
bool resolve(const Program& program, Diagnostics& diags, ResolvedProgram& out);

// The number of names the resolver has compared or hashed so far, over all runs (a work
// measure for the scaling test: per class it must not grow with the number of classes).
uint64_t resolveWorkCounter();

// The static checks Reference 2014 and 2015 make before a run (DIALECT-2015 2.1, 2.6, 5.1,
// 7.2): hypotheses only at the top level of a model body, and no continuous assignment to a
// simulator parameter in Main. Returns false when an error was reported. (Traditional makes
// neither check; the semantics that need it call this after resolve().)
bool checkReferenceRules(const Program& program, Diagnostics& diags);

// The 2015 constructs that only Reference 2015 runs: the field test `a?f` (FIX-27) and
// `create f.g()` in `initially` (FIX-21), each a positioned "not supported by this semantics"
// error. The pipeline makes this check for every other semantics (Semantics::runs2015Only).
bool checkReference2015Only(const Program& program, Diagnostics& diags);
// The built-in function names (core/lang/functions.h; FIX-3 reports calls of any other name).
bool isKnownFunction(std::string_view name);

// The simulator parameters that only the enclosure semantics knows (4.5).
bool isEnclosureOnlyParameter(std::string_view name);
// The ones HEAD's CleanParameters also deletes from 2015 files (DIALECT-2015 2.6, QUIRK-20).
bool isEnclosureOnlyParameter2015(std::string_view name);

}  // namespace acumen
