// The operator table (evaluation and derivative rule side by side) and the hash-consed graph.
#include "core/sym/expr.h"

#include "core/eval/builtins.h"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <numbers>

namespace acumen::sym {

namespace {

// ---- derivative rules: `n` is the node, `da` its arguments' derivatives (spec 14.3).
using G = Graph;
NodeId arg0(const G& g, NodeId n) {
  return g.node(n).a;
}
NodeId arg1(const G& g, NodeId n) {
  return g.node(n).b;
}
NodeId c(G& g, double v) {
  return g.constant(v, false);
}
NodeId ci(G& g, int v) {
  return g.constant(v, true);
}
NodeId sq(G& g, NodeId x) {
  return g.mul(x, x);
}

NodeId dAdd(G& g, NodeId, const NodeId* da) {
  return g.add(da[0], da[1]);
}
NodeId dSub(G& g, NodeId, const NodeId* da) {
  return g.sub(da[0], da[1]);
}
NodeId dNeg(G& g, NodeId, const NodeId* da) {
  return g.neg(da[0]);
}
NodeId dMul(G& g, NodeId n, const NodeId* da) {
  return g.add(g.mul(da[0], arg1(g, n)), g.mul(arg0(g, n), da[1]));
}
// (u/w)' = (u' - (u/w) w') / w: reuses the quotient node instead of squaring w.
NodeId dDiv(G& g, NodeId n, const NodeId* da) {
  return g.div(g.sub(da[0], g.mul(n, da[1])), arg1(g, n));
}
// u^w: w independent of v gives w u^(w-1) u'; otherwise u^w (w' log u + w u'/u).
NodeId dPow(G& g, NodeId n, const NodeId* da) {
  NodeId u = arg0(g, n), w = arg1(g, n);
  if (g.isConst(da[1], 0.0)) {
    return g.mul(g.mul(w, g.pow(u, g.sub(w, ci(g, 1)))), da[0]);
  }
  NodeId inner = g.add(g.mul(da[1], g.apply(Op::Log, u)), g.div(g.mul(w, da[0]), u));
  return g.mul(n, inner);
}
NodeId dSin(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.apply(Op::Cos, arg0(g, n)), da[0]);
}
NodeId dCos(G& g, NodeId n, const NodeId* da) {
  return g.neg(g.mul(g.apply(Op::Sin, arg0(g, n)), da[0]));
}
NodeId dTan(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.add(ci(g, 1), sq(g, n)), da[0]);
}
NodeId dAsin(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], g.apply(Op::Sqrt, g.sub(ci(g, 1), sq(g, arg0(g, n)))));
}
NodeId dAcos(G& g, NodeId n, const NodeId* da) {
  return g.neg(dAsin(g, n, da));
}
NodeId dAtan(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], g.add(ci(g, 1), sq(g, arg0(g, n))));
}
// atan2(y, x)' = (x y' - y x') / (x^2 + y^2)
NodeId dAtan2(G& g, NodeId n, const NodeId* da) {
  NodeId y = arg0(g, n), x = arg1(g, n);
  return g.div(g.sub(g.mul(x, da[0]), g.mul(y, da[1])), g.add(sq(g, x), sq(g, y)));
}
NodeId dSinh(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.apply(Op::Cosh, arg0(g, n)), da[0]);
}
NodeId dCosh(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.apply(Op::Sinh, arg0(g, n)), da[0]);
}
NodeId dTanh(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.sub(ci(g, 1), sq(g, n)), da[0]);
}
NodeId dExp(G& g, NodeId n, const NodeId* da) {
  return g.mul(n, da[0]);
}
NodeId dLog(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], arg0(g, n));
}
NodeId dLog10(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], g.mul(arg0(g, n), c(g, std::numbers::ln10)));
}
NodeId dSqrt(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], g.mul(ci(g, 2), n));
}
NodeId dCbrt(G& g, NodeId n, const NodeId* da) {
  return g.div(da[0], g.mul(ci(g, 3), sq(g, n)));
}
NodeId dAbs(G& g, NodeId n, const NodeId* da) {
  return g.mul(g.apply(Op::Signum, arg0(g, n)), da[0]);
}
NodeId dToRadians(G& g, NodeId, const NodeId* da) {
  return g.mul(c(g, std::numbers::pi / 180.0), da[0]);
}
NodeId dToDegrees(G& g, NodeId, const NodeId* da) {
  return g.mul(c(g, 180.0 / std::numbers::pi), da[0]);
}

// Constant folding must give the engine's bits, so the functions whose formula is ours (not
// the C library's) are evaluated by the engine's own built-ins.
double signum(double x) {
  return mathDouble(Builtin::Signum, x);
}

// One row per Op, in enum order.
const std::array<OpInfo, static_cast<size_t>(Op::Count)> kOps = {{
    {"const", 0, false, nullptr, nullptr},
    {"sym", 0, false, nullptr, nullptr},
    {"local", 0, false, nullptr, nullptr},
    {"ext", 0, false, nullptr, nullptr},
    {"+", 2, false, [](const double* x) { return x[0] + x[1]; }, dAdd},
    {"-", 2, false, [](const double* x) { return x[0] - x[1]; }, dSub},
    {"*", 2, false, [](const double* x) { return x[0] * x[1]; }, dMul},
    {"/", 2, false, [](const double* x) { return x[0] / x[1]; }, dDiv},
    {"-", 1, false, [](const double* x) { return -x[0]; }, dNeg},
    {"^", 2, false, [](const double* x) { return std::pow(x[0], x[1]); }, dPow},
    {"sin", 1, true, [](const double* x) { return std::sin(x[0]); }, dSin},
    {"cos", 1, true, [](const double* x) { return std::cos(x[0]); }, dCos},
    {"tan", 1, true, [](const double* x) { return std::tan(x[0]); }, dTan},
    {"asin", 1, true, [](const double* x) { return std::asin(x[0]); }, dAsin},
    {"acos", 1, true, [](const double* x) { return std::acos(x[0]); }, dAcos},
    {"atan", 1, true, [](const double* x) { return std::atan(x[0]); }, dAtan},
    {"atan2", 2, true, [](const double* x) { return std::atan2(x[0], x[1]); }, dAtan2},
    {"sinh", 1, true, [](const double* x) { return std::sinh(x[0]); }, dSinh},
    {"cosh", 1, true, [](const double* x) { return std::cosh(x[0]); }, dCosh},
    {"tanh", 1, true, [](const double* x) { return std::tanh(x[0]); }, dTanh},
    {"exp", 1, true, [](const double* x) { return std::exp(x[0]); }, dExp},
    {"log", 1, true, [](const double* x) { return std::log(x[0]); }, dLog},
    {"log10", 1, true, [](const double* x) { return std::log10(x[0]); }, dLog10},
    {"sqrt", 1, true, [](const double* x) { return std::sqrt(x[0]); }, dSqrt},
    {"cbrt", 1, true, [](const double* x) { return std::cbrt(x[0]); }, dCbrt},
    {"abs", 1, true, [](const double* x) { return std::fabs(x[0]); }, dAbs},
    {"signum", 1, true, [](const double* x) { return signum(x[0]); }, nullptr},
    {"toRadians", 1, true, [](const double* x) { return mathDouble(Builtin::ToRadians, x[0]); },
     dToRadians},
    {"toDegrees", 1, true, [](const double* x) { return mathDouble(Builtin::ToDegrees, x[0]); },
     dToDegrees},
}};

}  // namespace

const OpInfo& opInfo(Op op) {
  return kOps[static_cast<size_t>(op)];
}

Op functionOp(const std::string& name, int arity) {
  for (size_t i = static_cast<size_t>(Op::Sin); i < kOps.size(); ++i) {
    if (kOps[i].arity == arity && name == kOps[i].name) return static_cast<Op>(i);
  }
  return Op::Count;
}

size_t Graph::KeyHash::operator()(const Key& k) const {
  uint64_t h = static_cast<uint64_t>(k.op) * 0x9E3779B97F4A7C15ull;
  auto mix = [&h](uint64_t v) { h ^= v + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2); };
  mix(k.isInt);
  mix(k.a);
  mix(k.b);
  mix(static_cast<uint32_t>(k.ref));
  mix(k.bits);
  return static_cast<size_t>(h);
}

Graph::Graph(size_t maxNodes) : maxNodes_(maxNodes) {
  nodes_.reserve(1024);
  constant(0.0, true);  // node 0: the value returned once the budget is exhausted
}

NodeId Graph::intern(const Node& n) {
  Key key{n.op, n.isInt, n.a, n.b, n.ref, std::bit_cast<uint64_t>(n.value)};
  if (n.op != Op::Ext) {
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
  }
  if (nodes_.size() >= maxNodes_) {
    overflowed_ = true;
    return 0;
  }
  auto id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(n);
  if (n.op != Op::Ext) index_.emplace(key, id);
  return id;
}

NodeId Graph::constant(double v, bool isInt) {
  Node n;
  n.op = Op::Const;
  n.value = v == 0.0 ? 0.0 : v;  // one zero: -0.0 and 0.0 share a node
  n.isInt = isInt && std::nearbyint(v) == v && std::fabs(v) <= 2147483647.0;
  return intern(n);
}

NodeId Graph::symbol(const Name& name, int index) {
  auto key = std::make_pair(name, index);
  auto it = symbolIndex_.find(key);
  int32_t ref;
  if (it == symbolIndex_.end()) {
    ref = static_cast<int32_t>(symbols_.size());
    symbols_.push_back(Symbol{name, index});
    symbolIndex_.emplace(key, ref);
  } else {
    ref = it->second;
  }
  Node n;
  n.op = Op::Sym;
  n.ref = ref;
  return intern(n);
}

NodeId Graph::local(const std::string& name) {
  auto it = localIndex_.find(name);
  int32_t ref;
  if (it == localIndex_.end()) {
    ref = static_cast<int32_t>(locals_.size());
    locals_.push_back(name);
    localIndex_.emplace(name, ref);
  } else {
    ref = it->second;
  }
  Node n;
  n.op = Op::Local;
  n.ref = ref;
  return intern(n);
}

NodeId Graph::ext(ExtEntry entry) {
  Node n;
  n.op = Op::Ext;
  n.ref = static_cast<int32_t>(exts_.size());
  NodeId id = intern(n);
  if (id != 0) exts_.push_back(std::move(entry));
  return id;
}

NodeId Graph::make(Op op, NodeId a, NodeId b, bool isInt) {
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  n.isInt = isInt;
  return intern(n);
}

double Graph::eval(NodeId id, const std::function<double(NodeId)>& leaf) const {
  // Iterative post-order over the reachable sub-DAG, each node computed once.
  std::unordered_map<NodeId, double> memo;
  std::vector<std::pair<NodeId, bool>> stack{{id, false}};
  while (!stack.empty()) {
    auto [n, expanded] = stack.back();
    stack.pop_back();
    if (memo.count(n)) continue;
    const Node& nd = node(n);
    const OpInfo& info = opInfo(nd.op);
    if (info.arity == 0) {
      memo[n] = nd.op == Op::Const ? nd.value : leaf(n);
      continue;
    }
    if (!expanded) {
      stack.push_back({n, true});
      stack.push_back({nd.a, false});
      if (info.arity == 2) stack.push_back({nd.b, false});
      continue;
    }
    double args[2] = {memo[nd.a], info.arity == 2 ? memo[nd.b] : 0.0};
    memo[n] = info.eval(args);
  }
  return memo[id];
}

namespace {

// Binding strength in Acumen's grammar (3.4): higher binds tighter.
int precedence(Op op) {
  switch (op) {
    case Op::Add:
    case Op::Sub:
      return 10;
    case Op::Mul:
    case Op::Div:
      return 11;
    case Op::Pow:
      return 12;
    case Op::Neg:
      return 14;
    default:
      return 16;
  }
}

}  // namespace

std::string Graph::str(NodeId id) const {
  const Node& n = node(id);
  switch (n.op) {
    case Op::Const: {
      std::string s = formatNumber(n.value, n.isInt);
      return n.value < 0 ? "(" + s + ")" : s;
    }
    case Op::Sym: {
      const Symbol& s = symbolInfo(id);
      return s.index < 0 ? s.name.str() : s.name.str() + "(" + std::to_string(s.index) + ")";
    }
    case Op::Local:
      return localName(id);
    case Op::Ext:
      return "<" + std::string(opInfo(n.op).name) + std::to_string(n.ref) + ">";
    default:
      break;
  }
  const OpInfo& info = opInfo(n.op);
  if (info.isFunction) {
    std::string s = std::string(info.name) + "(" + str(n.a);
    if (info.arity == 2) s += ", " + str(n.b);
    return s + ")";
  }
  int p = precedence(n.op);
  auto operand = [&](NodeId x, bool right) {
    int q = precedence(node(x).op);
    // Left-associative levels: a right operand at the same level needs parentheses.
    bool paren = q < p || (right && q == p) || (n.op == Op::Pow && node(x).op == Op::Neg);
    std::string s = str(x);
    return paren ? "(" + s + ")" : s;
  };
  if (n.op == Op::Neg) {
    int q = precedence(node(n.a).op);
    std::string s = str(n.a);
    return q >= 14 ? "-" + s : "-(" + s + ")";
  }
  return operand(n.a, false) + info.name + operand(n.b, true);
}

ExprPtr copyShape(const Expr& e) {
  auto out = std::make_unique<Expr>(e.kind, e.range);
  out->name = e.name;
  out->names = e.names;
  out->text = e.text;
  out->ival = e.ival;
  out->dval = e.dval;
  out->bval = e.bval;
  out->op = e.op;
  return out;
}

ExprPtr copyExpr(const Expr& e) {
  ExprPtr out = copyShape(e);
  for (const ExprPtr& a : e.args) out->args.push_back(a ? copyExpr(*a) : nullptr);
  return out;
}

// Shortest round-trip spelling that Acumen reads back as the same kind: doubles always carry a
// decimal point, also before an exponent (QUIRK-1: `1e5` is not a number in Acumen).
std::string formatNumber(double v, bool isInt) {
  if (isInt) return std::to_string(static_cast<long long>(v));
  if (std::isnan(v)) return "(0.0/0.0)";
  if (std::isinf(v)) return v > 0 ? "(1.0/0.0)" : "(-1.0/0.0)";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  size_t e = s.find_first_of("eE");
  std::string mant = e == std::string::npos ? s : s.substr(0, e);
  std::string exp = e == std::string::npos ? "" : s.substr(e);
  if (mant.find('.') == std::string::npos) mant += ".0";
  return mant + exp;
}

}  // namespace acumen::sym
