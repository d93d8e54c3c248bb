// Simplifying constructors of Graph and the rewrites over an existing DAG.
#include "core/sym/simplify.h"

#include <algorithm>
#include <cmath>

namespace acumen::sym {

namespace {

bool bothInt(const Graph& g, NodeId a, NodeId b) {
  return g.node(a).isInt && g.node(b).isInt;
}

}  // namespace

// p*t + q*t -> (p+q)*t (likewise -, and t + q*t): collects like terms such as
// a'*s - b'*s and 2*x + 3*x. Returns kNoNode when the two terms share no factor.
NodeId Graph::factorOut(Op op, NodeId a, NodeId b) {
  auto isMul = [&](NodeId n) { return node(n).op == Op::Mul; };
  auto one = [&] { return constant(1, true); };
  if (isMul(a) && isMul(b)) {
    NodeId fa[2] = {node(a).a, node(a).b}, fb[2] = {node(b).a, node(b).b};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        if (fa[i] == fb[j]) return mul(apply(op, fa[1 - i], fb[1 - j]), fa[i]);
      }
    }
  }
  if (isMul(a) && (node(a).a == b || node(a).b == b)) {
    NodeId other = node(a).a == b ? node(a).b : node(a).a;
    return mul(apply(op, other, one()), b);
  }
  if (isMul(b) && (node(b).a == a || node(b).b == a)) {
    NodeId other = node(b).a == a ? node(b).b : node(b).a;
    return mul(apply(op, one(), other), a);
  }
  return kNoNode;
}

NodeId Graph::add(NodeId a, NodeId b) {
  if (isConst(a) && isConst(b))
    return constant(node(a).value + node(b).value, bothInt(*this, a, b));
  if (isConst(a, 0.0)) return b;
  if (isConst(b, 0.0)) return a;
  if (node(b).op == Op::Neg) return sub(a, node(b).a);
  if (node(a).op == Op::Neg) return sub(b, node(a).a);
  if (a == b) return mul(constant(2, true), a);
  if (NodeId f = factorOut(Op::Add, a, b); f != kNoNode) return f;
  if (a > b) std::swap(a, b);  // canonical order of a commutative operator: more sharing
  return make(Op::Add, a, b);
}

NodeId Graph::sub(NodeId a, NodeId b) {
  if (isConst(a) && isConst(b))
    return constant(node(a).value - node(b).value, bothInt(*this, a, b));
  if (isConst(b, 0.0)) return a;
  if (isConst(a, 0.0)) return neg(b);
  if (a == b) return constant(0, bothInt(*this, a, b));
  if (node(b).op == Op::Neg) return add(a, node(b).a);
  if (NodeId f = factorOut(Op::Sub, a, b); f != kNoNode) return f;
  // Canonical sign: of x-y and y-x only the one with the smaller first id is built, the other
  // is its negation, so cos(a-b) and cos(b-a) share a node.
  if (!isConst(a) && !isConst(b) && a > b) return make(Op::Neg, make(Op::Sub, b, a));
  return make(Op::Sub, a, b);
}

NodeId Graph::mul(NodeId a, NodeId b) {
  if (isConst(b) && !isConst(a)) std::swap(a, b);  // a constant factor goes first
  if (isConst(a) && isConst(b))
    return constant(node(a).value * node(b).value, bothInt(*this, a, b));
  if (isConst(a, 0.0)) return a;
  if (isConst(a, 1.0)) return b;
  if (isConst(a, -1.0)) return neg(b);
  if (node(a).op == Op::Neg) return neg(mul(node(a).a, b));
  if (node(b).op == Op::Neg) return neg(mul(a, node(b).a));
  if (isConst(a) && node(b).op == Op::Mul && isConst(node(b).a)) {
    return mul(constant(node(a).value * node(node(b).a).value, bothInt(*this, a, node(b).a)),
               node(b).b);
  }
  // Constant factors move to the front of a product, where they fold: x*(2*y) -> 2*(x*y).
  if (!isConst(a) && node(a).op == Op::Mul && isConst(node(a).a)) {
    return mul(node(a).a, mul(node(a).b, b));
  }
  if (!isConst(a) && node(b).op == Op::Mul && isConst(node(b).a)) {
    return mul(node(b).a, mul(a, node(b).b));
  }
  if (!isConst(a) && a > b) std::swap(a, b);
  return make(Op::Mul, a, b);
}

NodeId Graph::div(NodeId a, NodeId b) {
  if (isConst(a) && isConst(b)) return constant(node(a).value / node(b).value, false);
  if (isConst(a, 0.0) && !isConst(b, 0.0)) return a;
  if (isConst(b, 1.0)) return a;
  if (isConst(b, -1.0)) return neg(a);
  if (a == b) return constant(1, false);
  if (node(a).op == Op::Neg) return neg(div(node(a).a, b));
  if (node(b).op == Op::Neg) return neg(div(a, node(b).a));
  return make(Op::Div, a, b);
}

NodeId Graph::neg(NodeId a) {
  if (isConst(a)) return constant(-node(a).value, node(a).isInt);
  if (node(a).op == Op::Neg) return node(a).a;  // -(-u) -> u
  if (node(a).op == Op::Sub) {
    // -(x-y) -> y-x, unless y-x is not canonical (then the negation is the canonical form).
    NodeId x = node(a).a, y = node(a).b;
    if (isConst(x) || isConst(y) || y < x) return make(Op::Sub, y, x);
  }
  return make(Op::Neg, a);
}

NodeId Graph::pow(NodeId a, NodeId b) {
  if (isConst(a) && isConst(b)) return constant(std::pow(node(a).value, node(b).value), false);
  if (isConst(b, 0.0)) return constant(1.0, false);
  if (isConst(b, 1.0)) return a;
  if (isConst(a, 1.0)) return constant(1.0, false);
  return make(Op::Pow, a, b);
}

NodeId Graph::simplifyUnary(Op op, NodeId a) {
  // Even and odd functions: cos(-x) = cos(x), sin(-x) = -sin(x), so cos(a-b) and cos(b-a)
  // become one node.
  if (node(a).op == Op::Neg) {
    NodeId x = node(a).a;
    switch (op) {
      case Op::Cos:
      case Op::Cosh:
      case Op::Abs:
        return apply(op, x);
      case Op::Sin:
      case Op::Tan:
      case Op::Asin:
      case Op::Atan:
      case Op::Sinh:
      case Op::Tanh:
      case Op::Cbrt:
      case Op::Signum:
      case Op::ToRadians:
      case Op::ToDegrees:
        return neg(apply(op, x));
      default:
        break;
    }
  }
  if (op == Op::Abs && node(a).op == Op::Abs) return a;
  return make(op, a);
}

NodeId Graph::apply(Op op, NodeId a, NodeId b) {
  switch (op) {
    case Op::Add:
      return add(a, b);
    case Op::Sub:
      return sub(a, b);
    case Op::Mul:
      return mul(a, b);
    case Op::Div:
      return div(a, b);
    case Op::Neg:
      return neg(a);
    case Op::Pow:
      return pow(a, b);
    default:
      break;
  }
  const OpInfo& info = opInfo(op);
  bool constArgs = isConst(a) && (info.arity == 1 || isConst(b));
  if (constArgs && info.eval) {
    double args[2] = {node(a).value, info.arity == 2 ? node(b).value : 0.0};
    bool keepsInt = op == Op::Abs && node(a).isInt;  // abs keeps the kind (6.5)
    return constant(info.eval(args), keepsInt);
  }
  if (info.arity == 1) return simplifyUnary(op, a);
  return make(op, a, b);
}

void flatten(const SymVal& v, std::vector<NodeId>& out) {
  if (!v.isVec) {
    out.push_back(v.node);
    return;
  }
  for (const SymVal& e : v.elems) flatten(e, out);
}

std::vector<NodeId> topoOrder(const Graph& g, const std::vector<NodeId>& roots) {
  std::vector<NodeId> order;
  std::unordered_set<NodeId> seen;
  std::vector<std::pair<NodeId, bool>> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, false});
  while (!stack.empty()) {
    auto [n, expanded] = stack.back();
    stack.pop_back();
    if (expanded) {
      order.push_back(n);
      continue;
    }
    if (!seen.insert(n).second) continue;
    stack.push_back({n, true});
    const Node& nd = g.node(n);
    if (nd.op == Op::Ext) {
      std::vector<NodeId> kids;
      for (const SymVal& c : g.extEntry(n).children) flatten(c, kids);
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back({*it, false});
      continue;
    }
    int arity = opInfo(nd.op).arity;
    if (arity == 2) stack.push_back({nd.b, false});
    if (arity >= 1) stack.push_back({nd.a, false});
  }
  return order;
}

std::vector<NodeId> symbolsIn(const Graph& g, NodeId root) {
  std::vector<NodeId> out;
  for (NodeId n : topoOrder(g, {root})) {
    if (g.node(n).op == Op::Sym) out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool reachesAny(const Graph& g, NodeId root, const std::unordered_set<NodeId>& leaves) {
  for (NodeId n : topoOrder(g, {root})) {
    if (leaves.count(n)) return true;
  }
  return false;
}

namespace {

SymVal substituteVal(Graph& g, const SymVal& v, std::unordered_map<NodeId, NodeId>& memo);

NodeId substituteNode(Graph& g, NodeId root, std::unordered_map<NodeId, NodeId>& memo) {
  for (NodeId n : topoOrder(g, {root})) {
    if (memo.count(n)) continue;
    const Node nd = g.node(n);  // copy: construction below may grow the node vector
    if (nd.op == Op::Ext) {
      ExtEntry e;
      e.shape = copyShape(*g.extEntry(n).shape);
      e.otherObjectField = g.extEntry(n).otherObjectField;
      e.emitCount = g.extEntry(n).emitCount;
      bool changed = false;
      for (const SymVal& c : g.extEntry(n).children) {
        e.children.push_back(substituteVal(g, c, memo));
        std::vector<NodeId> before, after;
        flatten(c, before);
        flatten(e.children.back(), after);
        changed = changed || before != after;
      }
      memo[n] = changed ? g.ext(std::move(e)) : n;
      continue;
    }
    int arity = opInfo(nd.op).arity;
    if (arity == 0) {
      memo[n] = n;
      continue;
    }
    NodeId a = memo.at(nd.a);
    NodeId b = arity == 2 ? memo.at(nd.b) : kNoNode;
    memo[n] = (a == nd.a && b == nd.b) ? n : g.apply(nd.op, a, b);
  }
  return memo.at(root);
}

SymVal substituteVal(Graph& g, const SymVal& v, std::unordered_map<NodeId, NodeId>& memo) {
  if (!v.isVec) return SymVal::scalar(substituteNode(g, v.node, memo));
  std::vector<SymVal> elems;
  for (const SymVal& e : v.elems) elems.push_back(substituteVal(g, e, memo));
  return SymVal::vec(std::move(elems));
}

}  // namespace

NodeId substitute(Graph& g, NodeId root, const std::unordered_map<NodeId, NodeId>& repl) {
  std::unordered_map<NodeId, NodeId> memo(repl.begin(), repl.end());
  return substituteNode(g, root, memo);
}

SymVal substitute(Graph& g, const SymVal& v, const std::unordered_map<NodeId, NodeId>& repl) {
  std::unordered_map<NodeId, NodeId> memo(repl.begin(), repl.end());
  return substituteVal(g, v, memo);
}

}  // namespace acumen::sym
