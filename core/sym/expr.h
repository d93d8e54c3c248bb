// The symbolic expression DAG (EXT, spec 14.3): hash-consed scalar nodes, one operator table.
//
// Every node is a scalar. Vectors live one level up, in SymVal (a scalar node or a vector of
// SymVals), so that vector rules (element-wise, dot, cross, norm) reduce to scalar ones.
// Identical nodes are created once (hash-consing), so shared subexpressions are shared by
// construction and a derivative never copies what it can point to.
//
// The operator table keeps, per operator, its spelling, its numeric evaluation and its
// derivative rule side by side (CasADi style): adding an operator means one table row.
//
// Constructors simplify as they build (simplify.cpp): constants fold, 0 and 1 disappear,
// -(-u) becomes u. The graph has a node budget; past it, construction stops growing the graph
// and `overflowed()` turns true, so a runaway expansion ends in ExpansionTooLarge, not in
// memory exhaustion.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/lang/ast.h"

namespace acumen::sym {

using NodeId = uint32_t;
inline constexpr NodeId kNoNode = UINT32_MAX;

enum class Op : uint8_t {
  // leaves
  Const,  // value (isInt: came from an integer literal or integer folding)
  Sym,    // a field of self, or element `index` of one (ref = symbol number)
  Local,  // a for/sum variable (ref = local number): independent of every field
  Ext,    // anything the DAG cannot model (ref = ext number): children in the ext entry
  // arithmetic
  Add,
  Sub,
  Mul,
  Div,
  Neg,
  Pow,
  // functions of 6.4/6.5 with a derivative rule
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Atan2,
  Sinh,
  Cosh,
  Tanh,
  Exp,
  Log,
  Log10,
  Sqrt,
  Cbrt,
  Abs,
  Signum,
  ToRadians,
  ToDegrees,
  Count,
};

class Graph;

// Derivative rule: d(node) from the node and its arguments' derivatives `da` (forward mode).
// Returns kNoNode when the operator has no rule (the caller reports CannotDifferentiate).
using DiffRule = NodeId (*)(Graph& g, NodeId node, const NodeId* da);
using EvalRule = double (*)(const double* args);

struct OpInfo {
  const char* name;  // Acumen spelling: operator symbol or function name
  int arity;         // 0 for leaves
  bool isFunction;   // printed as name(args) rather than infix
  EvalRule eval;     // null for leaves
  DiffRule diff;     // null when not differentiable
};

const OpInfo& opInfo(Op op);
// Shortest round-trip Acumen spelling of a number (doubles always carry a decimal point).
std::string formatNumber(double v, bool isInt);
// The Op of a one- or two-argument math function named `name` (sin, atan2, ...), or Op::Count.
Op functionOp(const std::string& name, int arity);

struct Node {
  Op op = Op::Const;
  bool isInt = false;
  NodeId a = kNoNode, b = kNoNode;  // arguments (arity 1 or 2)
  int32_t ref = 0;                  // Sym/Local/Ext: table index
  double value = 0.0;               // Const
};

// A field of self (`name`), or element `index` of a vector field (index >= 0).
struct Symbol {
  Name name;
  int index = -1;
};

struct SymVal;

// A deep copy of an AST expression (independent of ast.cpp's clone()).
ExprPtr copyExpr(const Expr& e);
// A copy of `e` without its arguments (the template of an Ext node).
ExprPtr copyShape(const Expr& e);

// A node the DAG does not understand (a comparison, floor, a string, o.f, a class name ...):
// kept as an AST template whose arguments are replaced by `children` when emitted.
// `shape` owns a copy of the node with empty args.
struct ExtEntry {
  ExprPtr shape;
  std::vector<SymVal> children;
  bool otherObjectField = false;  // o.f with o not self: has no time derivative (14.3)
  // Only the first `emitCount` children are the node's arguments; the rest are dependencies
  // the emitted node reaches by name (the vector field `v` of `v(i)` with a variable `i`).
  // -1: all children are arguments.
  int emitCount = -1;
};

// A scalar node or a vector of values.
struct SymVal {
  NodeId node = kNoNode;
  std::vector<SymVal> elems;
  bool isVec = false;

  static SymVal scalar(NodeId n) { return SymVal{n, {}, false}; }
  static SymVal vec(std::vector<SymVal> e) { return SymVal{kNoNode, std::move(e), true}; }
};

class Graph {
 public:
  explicit Graph(size_t maxNodes = 500000);

  // --- leaves
  NodeId constant(double v, bool isInt = false);
  NodeId symbol(const Name& name, int index = -1);
  NodeId local(const std::string& name);
  NodeId ext(ExtEntry entry);  // never shared: each call makes a new node

  // --- simplifying constructors (simplify.cpp)
  NodeId add(NodeId a, NodeId b);
  NodeId sub(NodeId a, NodeId b);
  NodeId mul(NodeId a, NodeId b);
  NodeId div(NodeId a, NodeId b);
  NodeId neg(NodeId a);
  NodeId pow(NodeId a, NodeId b);
  NodeId apply(Op op, NodeId a, NodeId b = kNoNode);  // any operator, simplified

  // Hash-consed construction without simplification.
  NodeId make(Op op, NodeId a, NodeId b = kNoNode, bool isInt = false);

  const Node& node(NodeId id) const { return nodes_[id]; }
  size_t size() const { return nodes_.size(); }
  bool overflowed() const { return overflowed_; }
  size_t maxNodes() const { return maxNodes_; }

  const Symbol& symbolInfo(NodeId id) const { return symbols_[static_cast<size_t>(node(id).ref)]; }
  const std::string& localName(NodeId id) const {
    return locals_[static_cast<size_t>(node(id).ref)];
  }
  const ExtEntry& extEntry(NodeId id) const { return exts_[static_cast<size_t>(node(id).ref)]; }

  bool isConst(NodeId id) const { return node(id).op == Op::Const; }
  bool isConst(NodeId id, double v) const { return isConst(id) && node(id).value == v; }

  // Numeric value; `leaf` supplies the value of every Sym, Local and Ext node.
  double eval(NodeId id, const std::function<double(NodeId)>& leaf) const;

  // Acumen-notation text of a node (fully parenthesised where precedence needs it); for
  // diagnostics, tests and `acumen-cli derive` of single expressions.
  std::string str(NodeId id) const;

 private:
  struct Key {
    Op op;
    bool isInt;
    NodeId a, b;
    int32_t ref;
    uint64_t bits;
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  NodeId intern(const Node& n);
  NodeId simplifyUnary(Op op, NodeId a);
  NodeId factorOut(Op op, NodeId a, NodeId b);

  std::vector<Node> nodes_;
  std::unordered_map<Key, NodeId, KeyHash> index_;
  std::vector<Symbol> symbols_;
  std::map<std::pair<Name, int>, int32_t> symbolIndex_;
  std::vector<std::string> locals_;
  std::map<std::string, int32_t> localIndex_;
  std::vector<ExtEntry> exts_;
  size_t maxNodes_;
  bool overflowed_ = false;
};

}  // namespace acumen::sym
