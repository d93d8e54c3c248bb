// Partial and total time derivatives on the DAG (spec 14.3).
//
// Forward mode: one walk over the DAG below the root, children first, each node's derivative
// built once by its operator's rule (the table in expr.cpp), so shared subexpressions are
// differentiated once and their derivatives are shared too.
#pragma once

#include <functional>

#include "core/sym/expr.h"

namespace acumen::sym {

// Where differentiation stopped: a node that depends on the variable but has no rule (an Ext
// node such as a comparison or floor, or signum).
struct DiffFailure {
  NodeId node = kNoNode;
};

// d root / d var, where var is a Sym leaf. kNoNode (and *fail set) when some node on the way
// depends on var and cannot be differentiated. A node that does not depend on var has
// derivative 0 whatever its operator.
NodeId partial(Graph& g, NodeId root, NodeId var, DiffFailure* fail);
// Element by element.
bool partial(Graph& g, const SymVal& v, NodeId var, SymVal& out, DiffFailure* fail);

// The rate of change of one symbol: set `rate` to the node of its time derivative, or to
// kNoNode when it is constant; return false to stop (the callback reported an error).
using RateFn = std::function<bool(NodeId sym, NodeId& rate)>;

// Total time derivative: the sum over the Sym leaves s of root of (d root / d s) * rate(s).
// Returns kNoNode when the callback refused a symbol (fail->node stays kNoNode) or a partial
// derivative failed (fail->node set).
NodeId totalDerivative(Graph& g, NodeId root, const RateFn& rate, DiffFailure* fail);
bool totalDerivative(Graph& g, const SymVal& v, const RateFn& rate, SymVal& out, DiffFailure* fail);

}  // namespace acumen::sym
