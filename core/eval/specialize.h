// Reference 2015's binding-time specialization (DIALECT-2015 6.2, HEAD's BTA.scala and
// Specialize.scala): the 2015 recorder runs the pass BTA before Reference 2015, so what that
// semantics runs is the model partially evaluated at load time. The part of it that can change
// a result:
//  * a field is *static* in a statement list when a directed equation of that list or of an
//    enclosing one (`N = 40`, `M = 2*N`, chains in any order) gives it a value known at load
//    time (a literal, or a vector of them);
//  * an operator (arithmetic, comparison, a built-in call, indexing, a range) whose operands
//    are all literals or static fields is evaluated at load time with the run-time evaluator,
//    so its value is the one the run would compute, and the expression becomes a literal.
// A static field standing alone (`create C(N)`) is not substituted, as in HEAD. Discrete
// assignments to a field of self keep their right side as written; hypotheses and `initially`
// are not touched. The effect is visible where Reference 2015 evaluates without its equation
// bindings: `if`/`match` conditions, `foreach` collections and `create` arguments at the step
// that creates an object (`foreach i in 0:(N-1) do create C(i/(N-1))` with `N = 40` always
// creates 40 objects). Everything else evaluates to the same values with or without it.
#pragma once

#include "core/lang/resolve.h"

namespace acumen {

// A copy of `program` (the classes' bodies deep-copied; the declarations shared).
ResolvedProgram cloneResolved(const ResolvedProgram& program);

// Specializes every class body of a 2015-dialect program in place; returns whether anything
// changed (then the specialized program is worth compiling separately).
bool specializeStatic(ResolvedProgram& program);

}  // namespace acumen
