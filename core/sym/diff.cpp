// Forward-mode differentiation over the DAG.
#include "core/sym/diff.h"

#include <unordered_map>

#include "core/sym/simplify.h"

namespace acumen::sym {

namespace {

SymVal mapVal(const SymVal& v, const std::unordered_map<NodeId, NodeId>& d, bool& nonZero,
              const Graph& g) {
  if (!v.isVec) {
    NodeId r = d.at(v.node);
    nonZero = nonZero || !g.isConst(r, 0.0);
    return SymVal::scalar(r);
  }
  std::vector<SymVal> elems;
  for (const SymVal& e : v.elems) elems.push_back(mapVal(e, d, nonZero, g));
  return SymVal::vec(std::move(elems));
}

// Children of a Sum: body, collection[, filter].
NodeId partialOfSum(Graph& g, NodeId n, const std::unordered_map<NodeId, NodeId>& d,
                    DiffFailure* fail) {
  const ExtEntry& e = g.extEntry(n);
  bool depends = false;
  for (size_t i = 1; i < e.children.size(); ++i) mapVal(e.children[i], d, depends, g);
  if (depends) {
    if (fail) fail->node = n;
    return kNoNode;
  }
  bool nonZero = false;
  SymVal body = mapVal(e.children[0], d, nonZero, g);
  if (!nonZero) return g.constant(0, true);
  ExtEntry out;
  out.shape = copyShape(*e.shape);
  out.children.push_back(std::move(body));
  for (size_t i = 1; i < e.children.size(); ++i) out.children.push_back(e.children[i]);
  return g.ext(std::move(out));
}

}  // namespace

NodeId partial(Graph& g, NodeId root, NodeId var, DiffFailure* fail) {
  std::unordered_map<NodeId, NodeId> d;
  NodeId zero = g.constant(0, true);
  for (NodeId n : topoOrder(g, {root})) {
    const Node nd = g.node(n);  // copy: rules grow the node vector
    const OpInfo& info = opInfo(nd.op);
    if (info.arity == 0) {
      if (nd.op != Op::Ext) {
        d[n] = n == var ? g.constant(1, true) : zero;
        continue;
      }
      // An Ext node has no rule: fine while nothing below it depends on var. A sum over a
      // collection and filter independent of var is differentiated term by term.
      if (g.extEntry(n).shape->kind == ExprKind::Sum) {
        NodeId r = partialOfSum(g, n, d, fail);
        if (r == kNoNode) return kNoNode;
        d[n] = r;
        continue;
      }
      std::vector<NodeId> kids;
      for (const SymVal& c : g.extEntry(n).children) flatten(c, kids);
      for (NodeId k : kids) {
        if (!g.isConst(d.at(k), 0.0)) {
          if (fail) fail->node = n;
          return kNoNode;
        }
      }
      d[n] = zero;
      continue;
    }
    NodeId da[2] = {d.at(nd.a), info.arity == 2 ? d.at(nd.b) : zero};
    if (g.isConst(da[0], 0.0) && g.isConst(da[1], 0.0)) {
      d[n] = zero;
      continue;
    }
    if (!info.diff) {
      if (fail) fail->node = n;
      return kNoNode;
    }
    d[n] = info.diff(g, n, da);
  }
  return d.at(root);
}

bool partial(Graph& g, const SymVal& v, NodeId var, SymVal& out, DiffFailure* fail) {
  if (!v.isVec) {
    NodeId r = partial(g, v.node, var, fail);
    out = SymVal::scalar(r);
    return r != kNoNode;
  }
  std::vector<SymVal> elems(v.elems.size());
  for (size_t i = 0; i < v.elems.size(); ++i) {
    if (!partial(g, v.elems[i], var, elems[i], fail)) return false;
  }
  out = SymVal::vec(std::move(elems));
  return true;
}

NodeId totalDerivative(Graph& g, NodeId root, const RateFn& rate, DiffFailure* fail) {
  NodeId sum = g.constant(0, true);
  for (NodeId s : symbolsIn(g, root)) {
    NodeId r = kNoNode;
    if (!rate(s, r)) return kNoNode;
    if (r == kNoNode) continue;
    NodeId ds = partial(g, root, s, fail);
    if (ds == kNoNode) return kNoNode;
    sum = g.add(sum, g.mul(ds, r));
  }
  // Ext nodes that reach no symbol are constants; those that do were handled by partial().
  return sum;
}

bool totalDerivative(Graph& g, const SymVal& v, const RateFn& rate, SymVal& out,
                     DiffFailure* fail) {
  if (!v.isVec) {
    NodeId r = totalDerivative(g, v.node, rate, fail);
    out = SymVal::scalar(r);
    return r != kNoNode;
  }
  std::vector<SymVal> elems(v.elems.size());
  for (size_t i = 0; i < v.elems.size(); ++i) {
    if (!totalDerivative(g, v.elems[i], rate, elems[i], fail)) return false;
  }
  out = SymVal::vec(std::move(elems));
  return true;
}

}  // namespace acumen::sym
