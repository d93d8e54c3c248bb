// DAG -> AST with let-bound shared subexpressions, and the Acumen printer.
#include "core/sym/emit.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "core/lang/parser.h"
#include "core/sym/simplify.h"

namespace acumen::sym {

namespace {

ExprPtr mk(ExprKind k, SourceRange r) {
  return std::make_unique<Expr>(k, r);
}

// A local's name kept as text with primes ("i'") back into a Name.
Name nameOf(const std::string& s) {
  size_t p = s.find('\'');
  if (p == std::string::npos) return Name{s, 0};
  return Name{s.substr(0, p), static_cast<int>(s.size() - p)};
}

class Emitter {
 public:
  Emitter(const Graph& g, const EmitOptions& o) : g_(g), o_(o) {}

  ExprPtr run(const SymVal& v) {
    std::vector<NodeId> roots;
    flatten(v, roots);
    if (o_.share) {
      chooseShared(roots);
    } else {
      checkTreeSize(roots);
    }
    if (o_.tooLarge && (levels_.size() > kMaxLetNesting || treeTooLarge_)) {
      *o_.tooLarge = true;
      auto zero = mk(ExprKind::IntLit, o_.range);
      return zero;
    }
    ExprPtr body = value(v);
    // Wrap from the deepest level outwards: level-1 bindings are the outermost let.
    for (auto it = levels_.rbegin(); it != levels_.rend(); ++it) {
      auto let = mk(ExprKind::Let, o_.range);
      for (NodeId n : it->second) {
        let->names.push_back(Name{tempName_.at(n), 0});
        let->args.push_back(build(n));
      }
      let->args.push_back(std::move(body));
      body = std::move(let);
    }
    return body;
  }

 private:
  bool isLeafLike(NodeId n) const {
    const Node& nd = g_.node(n);
    if (opInfo(nd.op).arity == 0 && nd.op != Op::Ext) return true;
    return nd.op == Op::Neg && opInfo(g_.node(nd.a).op).arity == 0 && g_.node(nd.a).op != Op::Ext;
  }

  void children(NodeId n, std::vector<NodeId>& out) const {
    const Node& nd = g_.node(n);
    if (nd.op == Op::Ext) {
      for (const SymVal& c : g_.extEntry(n).children) flatten(c, out);
      return;
    }
    int arity = opInfo(nd.op).arity;
    if (arity >= 1) out.push_back(nd.a);
    if (arity == 2) out.push_back(nd.b);
  }

  // Nodes used more than once become temporaries; a temporary's level is one more than the
  // deepest temporary below it.
  void chooseShared(const std::vector<NodeId>& roots) {
    std::vector<NodeId> order = topoOrder(g_, roots);
    std::unordered_map<NodeId, int> uses;
    std::vector<NodeId> kids;
    for (NodeId n : order) {
      kids.clear();
      children(n, kids);
      for (NodeId k : kids) uses[k]++;
    }
    for (NodeId r : roots) uses[r]++;
    std::unordered_map<NodeId, int> below;   // deepest temporary level at or below a node
    std::unordered_map<NodeId, int> height;  // nesting of the node's inline expression
    // A node that reads a local (a sum index) cannot move out of the sum that binds it.
    std::unordered_set<NodeId> readsLocal;
    int counter = 0;
    for (NodeId n : order) {
      kids.clear();
      children(n, kids);
      int h = 0, depth = 1;
      bool local = g_.node(n).op == Op::Local;
      for (NodeId k : kids) {
        h = std::max(h, below[k]);
        depth = std::max(depth, 1 + (tempName_.count(k) ? 1 : height[k]));
        local = local || readsLocal.count(k) > 0;
      }
      height[n] = depth;
      if (local) readsLocal.insert(n);
      // Long chains are cut into temporaries too, so that no emitted expression nests deeper
      // than kMaxInline: the passes after this one recurse over the tree.
      bool deep = depth > kMaxInline && !isLeafLike(n);
      if ((uses[n] >= 2 || deep) && !isLeafLike(n) && !local) {
        int level = h + 1;
        levels_[level].push_back(n);
        tempName_[n] = o_.tempPrefix + std::to_string(++counter);
        below[n] = level;
      } else {
        below[n] = h;
      }
    }
  }

  // Without sharing the output is a tree: its size can be exponential in the DAG's.
  void checkTreeSize(const std::vector<NodeId>& roots) {
    std::unordered_map<NodeId, double> size;
    std::vector<NodeId> kids;
    double total = 0;
    for (NodeId n : topoOrder(g_, roots)) {
      kids.clear();
      children(n, kids);
      double s = 1;
      for (NodeId k : kids) s += size[k];
      size[n] = s;
    }
    for (NodeId r : roots) total += size[r];
    treeTooLarge_ = total > kMaxTreeNodes;
  }

  ExprPtr value(const SymVal& v) {
    if (!v.isVec) return ref(v.node);
    auto vec = mk(ExprKind::Vector, o_.range);
    for (const SymVal& e : v.elems) vec->args.push_back(value(e));
    return vec;
  }

  // A use of a node: the temporary if it has one, else the node itself.
  ExprPtr ref(NodeId n) {
    auto it = tempName_.find(n);
    if (it != tempName_.end()) {
      auto var = mk(ExprKind::Var, o_.range);
      var->name = Name{it->second, 0};
      return var;
    }
    return build(n);
  }

  ExprPtr fieldRef(const Name& name) {
    if (o_.shadowed && o_.shadowed(name)) {
      auto self = mk(ExprKind::Var, o_.range);
      self->name = Name{"self", 0};
      auto f = mk(ExprKind::Field, o_.range);
      f->name = name;
      f->args.push_back(std::move(self));
      return f;
    }
    auto var = mk(ExprKind::Var, o_.range);
    var->name = name;
    return var;
  }

  ExprPtr constant(const Node& nd) {
    if (nd.isInt) {
      auto lit = mk(ExprKind::IntLit, o_.range);
      lit->ival = static_cast<int32_t>(nd.value);
      return lit;
    }
    auto lit = mk(ExprKind::FloatLit, o_.range);
    lit->dval = nd.value;
    lit->text = formatNumber(nd.value, false);
    return lit;
  }

  ExprPtr build(NodeId n) {
    const Node& nd = g_.node(n);
    switch (nd.op) {
      case Op::Const:
        return constant(nd);
      case Op::Sym: {
        const Symbol& s = g_.symbolInfo(n);
        if (s.index < 0) return fieldRef(s.name);
        auto idx = mk(ExprKind::IntLit, o_.range);
        idx->ival = s.index;
        if (o_.shadowed && o_.shadowed(s.name)) {
          // A hidden vector field: let _e = self.v in _e(k) end.
          auto let = mk(ExprKind::Let, o_.range);
          let->names.push_back(Name{o_.tempPrefix + "e", 0});
          let->args.push_back(fieldRef(s.name));
          auto call = mk(ExprKind::Call, o_.range);
          call->name = let->names[0];
          call->args.push_back(std::move(idx));
          let->args.push_back(std::move(call));
          return let;
        }
        auto call = mk(ExprKind::Call, o_.range);
        call->name = s.name;
        call->args.push_back(std::move(idx));
        return call;
      }
      case Op::Local: {
        auto var = mk(ExprKind::Var, o_.range);
        var->name = nameOf(g_.localName(n));
        return var;
      }
      case Op::Ext: {
        const ExtEntry& e = g_.extEntry(n);
        ExprPtr out = copyShape(*e.shape);
        size_t count = e.emitCount < 0 ? e.children.size() : static_cast<size_t>(e.emitCount);
        for (size_t i = 0; i < count; ++i) out->args.push_back(value(e.children[i]));
        return out;
      }
      case Op::Neg: {
        auto neg = mk(ExprKind::Neg, o_.range);
        neg->args.push_back(ref(nd.a));
        return neg;
      }
      case Op::Add:
      case Op::Sub:
      case Op::Mul:
      case Op::Div:
      case Op::Pow: {
        auto bin = mk(ExprKind::Binary, o_.range);
        bin->op = nd.op == Op::Add   ? BinOp::Add
                  : nd.op == Op::Sub ? BinOp::Sub
                  : nd.op == Op::Mul ? BinOp::Mul
                  : nd.op == Op::Div ? BinOp::Div
                                     : BinOp::Pow;
        bin->args.push_back(ref(nd.a));
        bin->args.push_back(ref(nd.b));
        return bin;
      }
      default: {
        const OpInfo& info = opInfo(nd.op);
        auto call = mk(ExprKind::Call, o_.range);
        call->name = Name{info.name, 0};
        call->args.push_back(ref(nd.a));
        if (info.arity == 2) call->args.push_back(ref(nd.b));
        return call;
      }
    }
  }

  static constexpr int kMaxInline = 64;
  static constexpr size_t kMaxLetNesting = 400;
  static constexpr double kMaxTreeNodes = 2e6;

  const Graph& g_;
  const EmitOptions& o_;
  bool treeTooLarge_ = false;
  std::map<int, std::vector<NodeId>> levels_;
  std::unordered_map<NodeId, std::string> tempName_;
};

// ---- printer

bool negativeLiteral(const Expr& e) {
  return (e.kind == ExprKind::IntLit && e.ival < 0) ||
         (e.kind == ExprKind::FloatLit && (e.dval < 0 || (e.dval == 0 && std::signbit(e.dval))));
}

int prec(const Expr& e) {
  switch (e.kind) {
    case ExprKind::Binary:
      return binaryOpLevel(e.op);
    case ExprKind::Neg:
      return 14;
    case ExprKind::Field:
      return 15;
    case ExprKind::Range:
      return 9;
    case ExprKind::Let:
    case ExprKind::Sum:
      return 1;
    case ExprKind::IntLit:
    case ExprKind::FloatLit:
      return negativeLiteral(e) ? 14 : 16;
    default:
      return 16;
  }
}

std::string print(const Expr& e);

std::string operand(const Expr& e, int need) {
  std::string s = print(e);
  return prec(e) < need ? "(" + s + ")" : s;
}

std::string list(const std::vector<ExprPtr>& args, size_t from, size_t to) {
  std::string s;
  for (size_t i = from; i < to; ++i) {
    if (i > from) s += ", ";
    s += print(*args[i]);
  }
  return s;
}

std::string print(const Expr& e) {
  switch (e.kind) {
    case ExprKind::IntLit:
      return std::to_string(e.ival);
    case ExprKind::FloatLit:
      return e.text.empty() ? formatNumber(e.dval, false) : e.text;
    case ExprKind::StringLit:
      return "\"" + e.text + "\"";
    case ExprKind::BoolLit:
      return e.bval ? "true" : "false";
    case ExprKind::Var:
      return e.name.str();
    case ExprKind::Call:
      return e.name.str() + "(" + list(e.args, 0, e.args.size()) + ")";
    case ExprKind::Vector:
      return "[" + list(e.args, 0, e.args.size()) + "]";
    case ExprKind::Interval:
      return "[" + print(*e.args[0]) + " .. " + print(*e.args[1]) + "]";
    case ExprKind::TypeOf:
      return "type(" + e.name.id + ")";
    case ExprKind::Field:
      return operand(*e.args[0], 16) + "." + e.name.str();
    case ExprKind::Neg:
      return "-" + operand(*e.args[0], 15);
    case ExprKind::Binary: {
      int p = binaryOpLevel(e.op);
      int leftNeed = p;
      // Unary minus binds tighter than ^ (QUIRK-3), so (-x)^2 prints with its parentheses
      // for the reader, although -x^2 would parse the same.
      if (e.op == BinOp::Pow || e.op == BinOp::EPow) leftNeed = 15;
      return operand(*e.args[0], leftNeed) + " " + binOpSpelling(e.op) + " " +
             operand(*e.args[1], p + 1);
    }
    case ExprKind::Range: {
      std::string s = operand(*e.args[0], 10) + ":" + operand(*e.args[1], 11);
      if (e.args.size() > 2) s += ":" + operand(*e.args[2], 11);
      return s;
    }
    case ExprKind::Sum: {
      std::string s =
          "sum " + print(*e.args[0]) + " for " + e.name.str() + " in " + operand(*e.args[1], 2);
      if (e.args.size() > 2 && e.args[2]) s += " if " + operand(*e.args[2], 2);
      return s;
    }
    case ExprKind::Let: {
      std::string s = "let ";
      for (size_t i = 0; i < e.names.size(); ++i) {
        if (i) s += "; ";
        s += e.names[i].str() + " = " + print(*e.args[i]);
      }
      return s + " in " + print(*e.args.back()) + " end";
    }
    case ExprKind::Create:
      return "create " + e.name.id + "(" + list(e.args, 0, e.args.size()) + ")";
    case ExprKind::HasField:  // 2015 `a?f`
      return print(*e.args[0]) + "?" + e.name.str();
  }
  return "?";
}

}  // namespace

ExprPtr emitExpr(const Graph& g, const SymVal& v, const EmitOptions& opts) {
  return Emitter(g, opts).run(v);
}

std::string printExpr(const Expr& e) {
  return print(e);
}

}  // namespace acumen::sym
