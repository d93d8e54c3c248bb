// The Traditional engine's building blocks (spec 8), exposed so that other semantics can be
// written in separate files from them (core/sim/README.md):
//  (a) the continuous state: every field with a declared derivative (continuousState);
//  (b) a derivative evaluation: Traditional's continuous traversal with the integrated
//      variables read from a given stage state and no integration writes (evalDerivatives);
//  (c) Traditional's discrete step (discreteStep) and its whole continuous step;
//  (d) the guard atoms of if/switch conditions (comparisons), sampled at a given state, for
//      zero-crossing detection (evalGuards);
//  (e) registration: semantics.h.
// Every function returns StepStatus::Error with state.error set on a run-time error of the
// model, and StepStatus::Cancelled when the state's cancellation flag was seen.
#pragma once

#include <vector>

#include "core/sim/semantics.h"

namespace acumen::sim {

// (c) One discrete step of 8.4 (sets resultType to @Discrete or @FixedPoint; FIX-13 bound).
StepStatus discreteStep(const CompiledModel& m, State& s);
// One continuous step of 8.5: immediate writes in pre-order, appended integration, time + h.
StepStatus continuousStep(const CompiledModel& m, State& s);

// (a) One scalar of the continuous state: field `slot` of `object` (element `element` of a
// vector field, or -1 for a number), whose time derivative is field `derivSlot`.
struct ContinuousVar {
  uint32_t object;
  int32_t slot;
  int32_t derivSlot;
  int32_t element;
};
// Every field x^(k) whose x^(k+1) is declared, of every live object, in traversal order.
// Recompute it after each discrete phase (objects and vector lengths may change).
void continuousState(const CompiledModel& m, const State& s, std::vector<ContinuousVar>& out);
void readContinuous(const State& s, const std::vector<ContinuousVar>& vars, double* y);
// Writes y into the state variables (as doubles).
void writeContinuous(State& s, const std::vector<ContinuousVar>& vars, const double* y);

// (b) Sets time and the state variables from (t, y), runs the continuous traversal with no
// integration writes (algebraic equations and highest derivatives are computed in Traditional's
// order), and reads dydt from the derivative fields. The store is left holding the stage
// values; restore it with writeContinuous/setTime before the real update.
StepStatus evalDerivatives(const CompiledModel& m, State& s, const std::vector<ContinuousVar>& vars,
                           double t, const double* y, double* dydt);

// (d) Runs the same traversal as evalDerivatives and returns every comparison atom of an
// if/switch condition that was evaluated, as lhs - rhs with its (object, atom) key. An event
// happens where one of them changes sign between two states.
StepStatus evalGuards(const CompiledModel& m, State& s, const std::vector<ContinuousVar>& vars,
                      double t, const double* y, std::vector<GuardSample>& out);

// Ends a continuous step made by a solver: resultType := @Continuous, time := t.
void finishContinuousStep(State& s, double t);

// Turns an exception-free error report into state.error (for semantics written outside).
void setError(State& s, const RuntimeError& e);

}  // namespace acumen::sim
