// THE symbolic pass (EXT, spec 14.3): runs after parsing and before the resolver.
//
//  1. Every `partial(e, v)` / `dif(e, v)` and `ddt(e)` / `dif(e)` call (when no field or local
//     of that name makes it indexing, 4.2) is replaced by an ordinary expression: definitions
//     expanded, differentiated on the DAG, simplified, shared subexpressions bound by `let`.
//  2. Every `implicit` and `lagrange` statement becomes a StmtKind::SolveLinear (A row-major,
//     then b; the engine solves A u = -b), after the static checks: unknowns are distinct
//     declared scalar fields, as many equations as unknowns, each equation linear in them,
//     coordinates declared with two primes.
// Every error is a Diagnostic with a source range (Appendix B, EXT group).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/lang/ast.h"
#include "core/support/diagnostics.h"
#include "core/sym/expr.h"

namespace acumen {

bool expandSymbolic(Program& program, Diagnostics& diags);

namespace sym {

// One derived system, for `acumen-cli derive` and the IDE's "Derived equations" view:
// M u = f with M = A and f = -b (for lagrange, u = q'' and M(q) q'' = f(q, q')), all simplified
// (normal.h). The DAG nodes live in `graph`, which present.h prints in Acumen or LaTeX notation.
struct DerivedSystem {
  std::string className;
  SourceRange range;            // the implicit / lagrange statement
  bool lagrange = false;        // from `lagrange` (unknowns are the coordinates' q'')
  std::vector<Name> unknowns;   // u_1 .. u_n
  std::vector<ExprPtr> A;       // n*n, row-major
  std::vector<ExprPtr> b;       // n
  std::vector<ExprPtr> solved;  // u_j = solved[j] (Cramer on each coupled block of M), when
                                // no block has more than three unknowns
  std::shared_ptr<const Graph> graph;
  std::vector<NodeId> mass;     // n*n, row-major: M = A
  std::vector<NodeId> forcing;  // n: f = -b
  std::vector<NodeId> accel;    // u = M^-1 f, simplified, as `solved`; else empty
  // `subject to` (issue 15 item 4): the m constraints c_k(q). Then the last m unknowns are the
  // multipliers lambda_k and A = [[M, J^T], [J, 0]], f = [f; g] with J = dc/dq and
  // g = -J' q' (shown without the Baumgarte terms -2 w J q' - w^2 c that the engine adds,
  // w = kBaumgarteRate): `mass`, `forcing` and `accel` hold the whole system.
  std::vector<NodeId> constraints;
};

// Baumgarte stabilisation of `subject to` (issue 15 item 4): each constraint row is
// c'' + 2 w c' + w^2 c = 0 with w = kBaumgarteRate (1/s, critically damped), so a drift decays
// like exp(-w t); w h = 0.1 at the common time step 0.01 keeps Euler stable.
inline constexpr double kBaumgarteRate = 10.0;

struct ExpandOptions {
  size_t maxNodes = 100000;  // DAG budget per class: beyond it, ExpansionTooLarge
  bool share = true;         // bind shared subexpressions by let
  std::vector<DerivedSystem>* derived = nullptr;  // filled when not null
};

bool expandSymbolic(Program& program, Diagnostics& diags, const ExpandOptions& opts);

// The first place of a 2015-dialect program (before expandSymbolic) written in the 2016
// derivative notation (`(e)'`, `L'[q]`) or as an undirected equation (DIALECT-2015 6); nullopt
// when there is none. HEAD runs these only through BTA, i.e. under Reference 2015 (FIX-20).
std::optional<SourceRange> firstNotation2016(const Program& program);

}  // namespace sym
}  // namespace acumen
