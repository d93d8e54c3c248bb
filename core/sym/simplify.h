// Simplification of the DAG (spec 14.3: "constants are folded, 0 and 1 are removed, -(-u)
// becomes u"). The rules run inside Graph's constructors (add, mul, apply, ...), so every
// node is built simplified and hash-consing then shares equal subexpressions. This header adds
// the rewrites that walk an existing DAG.
#pragma once

#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/sym/expr.h"

namespace acumen::sym {

// `root` rebuilt with each node `k` of `repl` replaced by `repl[k]`, simplified on the way
// (for the constant term b_i: the unknowns replaced by 0). Walks into Ext children.
NodeId substitute(Graph& g, NodeId root, const std::unordered_map<NodeId, NodeId>& repl);
SymVal substitute(Graph& g, const SymVal& v, const std::unordered_map<NodeId, NodeId>& repl);

// Every node reachable from `roots` (through Ext children too), each once, children before
// parents.
std::vector<NodeId> topoOrder(const Graph& g, const std::vector<NodeId>& roots);

// The Sym leaves reachable from `root`, in increasing id order.
std::vector<NodeId> symbolsIn(const Graph& g, NodeId root);

// Does `root` reach any node of `leaves`?
bool reachesAny(const Graph& g, NodeId root, const std::unordered_set<NodeId>& leaves);

// The scalar roots of a value, flattened in element order.
void flatten(const SymVal& v, std::vector<NodeId>& out);

}  // namespace acumen::sym
