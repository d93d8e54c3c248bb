// The symbolic pass: AST -> DAG (definitions expanded), differentiation, linear extraction,
// DAG -> AST. One Graph per class, so every expansion in a class shares its nodes.
#include "core/sym/expand.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/lang/functions.h"
#include "core/lang/resolve.h"
#include "core/support/limits.h"
#include "core/sym/diff.h"
#include "core/sym/emit.h"
#include "core/sym/expr.h"
#include "core/sym/normal.h"
#include "core/sym/simplify.h"

namespace acumen {
namespace sym {

namespace {

bool isDiffName(const std::string& id) {
  return id == "partial" || id == "ddt" || id == "dif";
}

// Is this call the EXT operator (as opposed to a call of something else)? Arity decides
// between the two meanings of `dif`.
bool isPartialCall(const Expr& e) {
  return e.kind == ExprKind::Call && e.name.primes == 0 && e.args.size() == 2 &&
         (e.name.id == "partial" || e.name.id == "dif");
}
bool isDdtCall(const Expr& e) {
  return e.kind == ExprKind::Call && e.name.primes == 0 && e.args.size() == 1 &&
         (e.name.id == "ddt" || e.name.id == "dif");
}
// Written in the 2016 notation (e)', L'[q] (DIALECT-2015 6.1): never indexing.
bool isNotation2016(const Expr& e) {
  return e.kind == ExprKind::Call && e.text == kDerivativeNotation;
}

// An equation whose left side is not a name, a field or an indexed name (DIALECT-2015 6.2 step
// 5): `m*x'' + k*x = 0`, `L'[t']' - L'[t] = torque`, `A * trans(v) + = b`. The symbolic pass
// solves the undirected equations of one statement list together.
// Only 2015-dialect programs (`v2015`) have them: a 2013 assignment to anything but a name is the
// resolver's FIX-4 error.
bool isUndirected(const Stmt& st, bool v2015) {
  if (!v2015) return false;
  if (st.kind != StmtKind::Assign || st.exprs.size() != 2) return false;
  if (st.assign != AssignKind::Continuous && st.assign != AssignKind::Discrete) return false;
  const Expr& t = *st.exprs[0];
  switch (t.kind) {
    case ExprKind::Var:
    case ExprKind::Field:
      return false;
    case ExprKind::Call:
      // v(i) is an element (directed); a built-in function of something is not.
      if (isNotation2016(t)) return true;
      if (t.name.id == kIndexCall)
        return t.args.empty() ||
               (t.args[0]->kind != ExprKind::Var && t.args[0]->kind != ExprKind::Field);
      return t.name.primes == 0 && findFunction(t.name.id) != nullptr;
    default:
      return true;
  }
}

std::optional<std::vector<double>> colour(const std::string& id) {
  static const std::map<std::string, std::vector<double>> kColours = {
      {"red", {1, 0, 0}},   {"green", {0, 1, 0}},  {"blue", {0, 0, 1}}, {"white", {1, 1, 1}},
      {"black", {0, 0, 0}}, {"yellow", {1, 1, 0}}, {"cyan", {0, 1, 1}}, {"magenta", {1, 0, 1}},
  };
  auto it = kColours.find(id);
  if (it == kColours.end()) return std::nullopt;
  return it->second;
}

Name primed(const Name& n, int more = 1) {
  return Name{n.id, n.primes + more};
}

class ClassExpander {
 public:
  ClassExpander(const std::set<std::string>& classNames, ClassDecl& cls, Diagnostics& diags,
                const ExpandOptions& opts, bool v2015)
      : v2015_(v2015),
        classNames_(classNames),
        cls_(cls),
        diags_(diags),
        opts_(opts),
        graph_(std::make_shared<Graph>(opts.maxNodes)),
        g_(*graph_),
        simp_(g_) {}

  static bool needsExpansion(const ClassDecl& cls, bool v2015);
  void run();

 private:
  // ---- facts about the class
  void collectFacts();
  void countAssignments(const std::vector<StmtPtr>& body, bool topLevel);
  std::optional<Name> targetName(const Expr& target) const;

  // ---- AST -> DAG
  bool convert(const Expr& e, SymVal& out);
  bool lookupName(const Expr& e, const Name& n, bool viaSelf, SymVal& out);
  bool fieldValue(const Name& n, SourceRange use, SymVal& out);
  bool expandDefinition(const Name& w, SourceRange use, SymVal& out);
  bool convertBinary(const Expr& e, SymVal& out);
  bool convertCall(const Expr& e, SymVal& out);
  bool convertIndexing(const Expr& e, SymVal& out);
  bool convertChildren(const Expr& e, std::vector<SymVal>& kids);
  SymVal makeExt(const Expr& e, std::vector<SymVal> kids, bool otherObject = false,
                 int emitCount = -1);
  bool isLocal(const Name& n) const;

  // ---- operators
  bool partialOf(const Expr& call, SymVal& out);
  bool ddtOf(const Expr& call, SymVal& out);
  bool ddtValue(const SymVal& v, SourceRange range, SymVal& out, bool strict = false);
  bool coordinateOf(const Expr& arg, Name& out);
  bool coordinatesOf(const Expr& call, std::vector<Name>& out, bool& vector);
  void reportDiffFailure(const DiffFailure& f, SourceRange range);
  bool checkBudget(SourceRange range);

  // ---- rewriting the class body
  void rewriteStmts(std::vector<StmtPtr>& body);
  // ---- the 2016 equations (DIALECT-2015 6.2, 6.5)
  std::optional<std::vector<ExprPtr>> staticElements(const Expr& coll);
  void unrollStatic(std::vector<StmtPtr>& body);
  std::set<Name> directedIn(const std::vector<StmtPtr>& body) const;
  void variablesOf(NodeId root, std::vector<Name>& out, std::set<NodeId>& seen) const;
  void solveUndirected(std::vector<StmtPtr>& body, bool discrete);
  bool solveGroup(const std::vector<StmtPtr>& body, const std::vector<size_t>& at, bool discrete,
                  std::vector<StmtPtr>& out);
  std::vector<Name> unknownsOf(const std::vector<StmtPtr>& body,
                               const std::vector<NodeId>& residuals, bool discrete) const;
  bool checkSolvable(const std::vector<Name>& unknowns, const std::vector<NodeId>& r,
                     const std::vector<SourceRange>& rRange, SourceRange where);
  bool linearize(const std::vector<Name>& unknowns, const std::vector<NodeId>& r,
                 const std::vector<SourceRange>& rRange, const SourceRange* budgetAt,
                 const std::function<std::string(size_t, size_t)>& nonLinear,
                 std::vector<NodeId>& A, std::vector<NodeId>& b);
  bool solveLinearSymbolic(const std::vector<Name>& unknowns, const std::vector<NodeId>& r,
                           const std::vector<SourceRange>& rRange, std::vector<NodeId>& sol);
  void rewriteStmt(StmtPtr& st);
  void rewriteExpr(ExprPtr& e);
  bool replaceCall(ExprPtr& e);
  void beginSite();
  ExprPtr emit(const SymVal& v, SourceRange range);
  bool expandImplicit(Stmt& st);
  bool expandLagrange(Stmt& st);
  bool buildSolve(Stmt& st, const std::vector<Name>& unknowns, const std::vector<SymVal>& residuals,
                  const std::vector<SourceRange>& eqRanges,
                  const std::vector<NodeId>& constraints = {},
                  const std::vector<SourceRange>& constraintRanges = {},
                  const std::vector<NodeId>& plainRows = {});
  bool constraintRows(const Stmt& st, std::vector<NodeId>& c, std::vector<SourceRange>& ranges);
  bool constrain(Stmt& st, std::vector<SymVal>& residuals, std::vector<Name>& unknowns,
                 std::vector<NodeId>& c, std::vector<SourceRange>& cRanges,
                 std::vector<SourceRange>& eqRanges, std::vector<NodeId>& plainRows);
  Name multiplierField(size_t k, SourceRange range);
  bool checkUnknowns(const Stmt& st, const std::vector<Name>& unknowns,
                     const std::vector<SourceRange>& ranges);
  void recordDerived(const Stmt& st, const std::vector<Name>& unknowns,
                     const std::vector<NodeId>& A, const std::vector<NodeId>& b,
                     const std::vector<NodeId>& constraints);
  void checkPrivateInits();

  const bool v2015_;  // a 2015-dialect program: undirected equations exist
  const std::set<std::string>& classNames_;
  ClassDecl& cls_;
  Diagnostics& diags_;
  const ExpandOptions& opts_;
  std::shared_ptr<Graph> graph_;  // shared with the DerivedSystems, which print from it
  Graph& g_;
  Simplifier simp_;

  std::set<Name> fields_;
  std::set<Name> params_;
  std::map<Name, int> shape_;         // vector length of fields initialised with a vector literal
  std::map<Name, int> contAssigned_;  // number of continuous assignments (implicit unknowns too)
  // Copies: rewriting replaces the partial calls inside the body's own right sides.
  std::map<Name, ExprPtr> definitions_;
  std::map<Name, SourceRange> definitionRanges_;
  std::string tempPrefix_ = "_t";

  // Conversion state: scopes of the expression being converted (innermost last).
  std::vector<std::map<Name, SymVal>> scopes_;
  std::optional<Name> exclude_;  // the variable of the enclosing partial: never expanded
  std::map<std::pair<std::optional<Name>, Name>, SymVal> defCache_;
  std::vector<Name> defStack_;
  std::set<Name> cycleReported_;
  bool budgetReported_ = false;

  // Rewriting state: locals at the current point of the class body.
  std::vector<Name> siteLocals_;
  // The directed variables of each enclosing statement list (innermost last).
  std::vector<std::set<Name>> directedStack_;
  bool staticEval_ = false;  // evaluating a foreach collection: length() of known vectors folds
};

// ------------------------------------------------------------------ facts

bool hasSymbolic(const Expr& e) {
  if (e.kind == ExprKind::Call && e.name.primes == 0 && isDiffName(e.name.id)) return true;
  for (const ExprPtr& a : e.args) {
    if (a && hasSymbolic(*a)) return true;
  }
  return false;
}

bool hasSymbolic(const std::vector<StmtPtr>& body, bool v2015) {
  for (const StmtPtr& st : body) {
    if (st->kind == StmtKind::Implicit || st->kind == StmtKind::Lagrange) return true;
    if (isUndirected(*st, v2015)) return true;
    for (const ExprPtr& e : st->exprs) {
      if (e && hasSymbolic(*e)) return true;
    }
    if (hasSymbolic(st->body, v2015) || hasSymbolic(st->elseBody, v2015)) return true;
    for (const SwitchCase& c : st->cases) {
      if (hasSymbolic(c.body, v2015) || (c.claim && hasSymbolic(*c.claim))) return true;
    }
  }
  return false;
}

bool ClassExpander::needsExpansion(const ClassDecl& cls, bool v2015) {
  if (hasSymbolic(cls.body, v2015)) return true;
  for (const PrivateInit& p : cls.privates) {
    if (p.value && hasSymbolic(*p.value)) return true;
  }
  return false;
}

std::optional<Name> ClassExpander::targetName(const Expr& t) const {
  if (t.kind == ExprKind::Var) return t.name;
  if (t.kind == ExprKind::Field && t.args.size() == 1 && t.args[0]->kind == ExprKind::Var &&
      t.args[0]->name == Name{"self", 0}) {
    return t.name;
  }
  return std::nullopt;
}

void ClassExpander::countAssignments(const std::vector<StmtPtr>& body, bool topLevel) {
  for (const StmtPtr& st : body) {
    switch (st->kind) {
      case StmtKind::Assign: {
        if (st->assign == AssignKind::Discrete || st->exprs.size() < 2) break;
        std::optional<Name> n = targetName(*st->exprs[0]);
        if (!n) break;
        if (++contAssigned_[*n] == 1 && topLevel && st->assign == AssignKind::Continuous) {
          definitions_[*n] = copyExpr(*st->exprs[1]);
          definitionRanges_[*n] = st->range;
        }
        break;
      }
      case StmtKind::Implicit:
        for (const Name& n : st->names) contAssigned_[n]++;
        break;
      case StmtKind::Lagrange:
        for (const Name& n : st->names) contAssigned_[primed(n, 2)]++;
        break;
      default:
        break;
    }
    countAssignments(st->body, false);
    countAssignments(st->elseBody, false);
    for (const SwitchCase& c : st->cases) countAssignments(c.body, false);
  }
}

void ClassExpander::collectFacts() {
  for (const Param& p : cls_.params) {
    fields_.insert(p.name);
    params_.insert(p.name);
  }
  for (const PrivateInit& p : cls_.privates) {
    fields_.insert(p.name);
    if (p.value && p.value->kind == ExprKind::Vector) {
      bool flat = true;
      for (const ExprPtr& a : p.value->args) flat = flat && a->kind != ExprKind::Vector;
      if (flat) shape_[p.name] = static_cast<int>(p.value->args.size());
    }
  }
  for (const char* implicitField : {"className", "parent", "children"}) {
    fields_.insert(Name{implicitField, 0});
  }
  countAssignments(cls_.body, true);
  // A definition: exactly one continuous assignment, at the top level, no declared derivative.
  for (auto it = definitions_.begin(); it != definitions_.end();) {
    const Name& n = it->first;
    if (contAssigned_[n] != 1 || fields_.count(primed(n)) || !fields_.count(n)) {
      it = definitions_.erase(it);
    } else {
      ++it;
    }
  }
  // Temporaries must not capture a name of the class.
  auto clashes = [&](const std::string& prefix) {
    for (const Name& f : fields_) {
      if (f.id.rfind(prefix, 0) == 0) return true;
    }
    return false;
  };
  while (clashes(tempPrefix_)) tempPrefix_ += "_";
}

// ------------------------------------------------------------------ AST -> DAG

bool ClassExpander::isLocal(const Name& n) const {
  for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
    if (it->count(n)) return true;
  }
  return false;
}

SymVal ClassExpander::makeExt(const Expr& e, std::vector<SymVal> kids, bool otherObject,
                              int emitCount) {
  ExtEntry entry;
  entry.shape = copyShape(e);
  entry.children = std::move(kids);
  entry.otherObjectField = otherObject;
  entry.emitCount = emitCount;
  return SymVal::scalar(g_.ext(std::move(entry)));
}

bool ClassExpander::convertChildren(const Expr& e, std::vector<SymVal>& kids) {
  for (const ExprPtr& a : e.args) {
    if (!a) continue;
    SymVal v;
    if (!convert(*a, v)) return false;
    kids.push_back(std::move(v));
  }
  return true;
}

bool ClassExpander::expandDefinition(const Name& w, SourceRange use, SymVal& out) {
  auto key = std::make_pair(exclude_, w);
  auto cached = defCache_.find(key);
  if (cached != defCache_.end()) {
    out = cached->second;
    return true;
  }
  for (size_t i = 0; i < defStack_.size(); ++i) {
    if (defStack_[i] != w) continue;
    if (cycleReported_.insert(w).second) {
      Diagnostic d;
      d.kind = DiagKind::DefinitionCycle;
      d.range = definitionRanges_[w];
      d.message = "definition cycle through " + w.str();
      for (size_t j = i; j < defStack_.size(); ++j) {
        const Name& next = j + 1 < defStack_.size() ? defStack_[j + 1] : w;
        d.notes.push_back(DiagNote{definitionRanges_[defStack_[j]],
                                   defStack_[j].str() + " is defined using " + next.str()});
      }
      diags_.add(std::move(d));
    }
    (void)use;
    return false;
  }
  defStack_.push_back(w);
  std::vector<std::map<Name, SymVal>> saved;
  saved.swap(scopes_);  // the right side of a definition sees the class's top-level scope
  bool ok = convert(*definitions_.at(w), out);
  scopes_.swap(saved);
  defStack_.pop_back();
  if (!ok) return false;
  defCache_[key] = out;
  return true;
}

bool ClassExpander::fieldValue(const Name& n, SourceRange use, SymVal& out) {
  if (definitions_.count(n) && n != exclude_) return expandDefinition(n, use, out);
  auto s = shape_.find(n);
  if (s != shape_.end()) {
    std::vector<SymVal> elems;
    for (int k = 0; k < s->second; ++k) elems.push_back(SymVal::scalar(g_.symbol(n, k)));
    out = SymVal::vec(std::move(elems));
    return true;
  }
  out = SymVal::scalar(g_.symbol(n));
  return true;
}

// Name resolution of spec 4.1, inside the expression being differentiated.
bool ClassExpander::lookupName(const Expr& e, const Name& n, bool viaSelf, SymVal& out) {
  if (!viaSelf) {
    for (auto it = scopes_.rbegin(); it != scopes_.rend(); ++it) {
      auto f = it->find(n);
      if (f != it->end()) {
        out = f->second;
        return true;
      }
    }
    if (n == Name{"self", 0} || (n.primes == 0 && classNames_.count(n.id))) {
      out = makeExt(e, {});  // an object or a class value (QUIRK-6: class names win)
      return true;
    }
  }
  if (fields_.count(n)) return fieldValue(n, e.range, out);
  if (!viaSelf && n.primes == 0) {
    if (n.id == "pi") {
      out = SymVal::scalar(g_.constant(std::numbers::pi));
      return true;
    }
    if (auto c = colour(n.id)) {
      std::vector<SymVal> elems;
      for (double x : *c) elems.push_back(SymVal::scalar(g_.constant(x)));
      out = SymVal::vec(std::move(elems));
      return true;
    }
  }
  out = makeExt(e, {});  // undeclared: the resolver reports it
  return true;
}

// Element-wise application with the broadcasting of 6.4/6.6 (FIX-9) and QUIRK-8 truncation.
bool elementwise(Graph& g, Op op, const SymVal& a, const SymVal& b, SymVal& out) {
  if (!a.isVec && !b.isVec) {
    out = SymVal::scalar(g.apply(op, a.node, b.node));
    return true;
  }
  std::vector<SymVal> elems;
  if (a.isVec && b.isVec) {
    size_t n = std::min(a.elems.size(), b.elems.size());
    for (size_t i = 0; i < n; ++i) {
      SymVal r;
      if (!elementwise(g, op, a.elems[i], b.elems[i], r)) return false;
      elems.push_back(std::move(r));
    }
  } else {
    const SymVal& v = a.isVec ? a : b;
    for (const SymVal& x : v.elems) {
      SymVal r;
      if (!elementwise(g, op, a.isVec ? x : a, a.isVec ? b : x, r)) return false;
      elems.push_back(std::move(r));
    }
  }
  out = SymVal::vec(std::move(elems));
  return true;
}

SymVal mapUnary(Graph& g, Op op, const SymVal& v) {
  if (!v.isVec) return SymVal::scalar(g.apply(op, v.node));
  std::vector<SymVal> elems;
  for (const SymVal& x : v.elems) elems.push_back(mapUnary(g, op, x));
  return SymVal::vec(std::move(elems));
}

bool allScalar(const SymVal& v) {
  if (!v.isVec) return false;
  for (const SymVal& x : v.elems) {
    if (x.isVec) return false;
  }
  return true;
}

NodeId dotNodes(Graph& g, const SymVal& u, const SymVal& v) {
  NodeId s = g.constant(0, true);
  size_t n = std::min(u.elems.size(), v.elems.size());
  for (size_t i = 0; i < n; ++i) s = g.add(s, g.mul(u.elems[i].node, v.elems[i].node));
  return s;
}

// Matrices as the evaluator reads them (core/eval/builtins.cpp toMatrix / fromMatrix, HEAD's
// SymbolicCommon): a vector of vectors is a matrix of rows, a flat vector one row; a result of
// one row is a flat vector.
bool isMatrixVal(const SymVal& v) {
  if (!v.isVec || v.elems.empty()) return false;
  for (const SymVal& r : v.elems) {
    if (!allScalar(r)) return false;
  }
  return true;
}

std::optional<std::vector<std::vector<NodeId>>> rowsOf(const SymVal& v) {
  std::vector<std::vector<NodeId>> m;
  if (isMatrixVal(v)) {
    for (const SymVal& r : v.elems) {
      m.emplace_back();
      for (const SymVal& x : r.elems) m.back().push_back(x.node);
    }
  } else if (allScalar(v) && !v.elems.empty()) {
    m.emplace_back();
    for (const SymVal& x : v.elems) m.back().push_back(x.node);
  } else {
    return std::nullopt;
  }
  for (const auto& r : m) {
    if (r.size() != m[0].size()) return std::nullopt;
  }
  return m;
}

SymVal fromRows(const std::vector<std::vector<NodeId>>& m) {
  auto row = [](const std::vector<NodeId>& r) {
    std::vector<SymVal> out;
    for (NodeId x : r) out.push_back(SymVal::scalar(x));
    return SymVal::vec(std::move(out));
  };
  if (m.size() == 1) return row(m[0]);
  std::vector<SymVal> rows;
  for (const auto& r : m) rows.push_back(row(r));
  return SymVal::vec(std::move(rows));
}

std::optional<SymVal> matrixProduct(Graph& g, const SymVal& a, const SymVal& b) {
  auto x = rowsOf(a), y = rowsOf(b);
  if (!x || !y || (*x)[0].size() != y->size()) return std::nullopt;
  std::vector<std::vector<NodeId>> r(x->size(), std::vector<NodeId>((*y)[0].size()));
  for (size_t i = 0; i < x->size(); ++i) {
    for (size_t j = 0; j < (*y)[0].size(); ++j) {
      NodeId s = g.mul((*x)[i][0], (*y)[0][j]);
      for (size_t l = 1; l < y->size(); ++l) s = g.add(s, g.mul((*x)[i][l], (*y)[l][j]));
      r[i][j] = s;
    }
  }
  return fromRows(r);
}

std::optional<SymVal> transposed(const SymVal& v) {
  auto m = rowsOf(v);
  if (!m) return std::nullopt;
  std::vector<std::vector<NodeId>> t((*m)[0].size(), std::vector<NodeId>(m->size()));
  for (size_t i = 0; i < m->size(); ++i) {
    for (size_t j = 0; j < (*m)[i].size(); ++j) t[j][i] = (*m)[i][j];
  }
  return fromRows(t);
}

bool ClassExpander::convertBinary(const Expr& e, SymVal& out) {
  SymVal a, b;
  if (!convert(*e.args[0], a) || !convert(*e.args[1], b)) return false;
  Op op = Op::Count;
  bool vecVec = false;  // defined on two vectors, element by element
  switch (e.op) {
    case BinOp::Add:
    case BinOp::EAdd:
      op = Op::Add, vecVec = true;
      break;
    case BinOp::Sub:
    case BinOp::ESub:
      op = Op::Sub, vecVec = true;
      break;
    case BinOp::Mul:
      op = Op::Mul;
      break;
    case BinOp::EMul:
      op = Op::Mul, vecVec = true;
      break;
    case BinOp::Div:
      op = Op::Div;
      break;
    case BinOp::EDiv:
      op = Op::Div, vecVec = true;
      break;
    case BinOp::Pow:
      op = Op::Pow;
      break;
    case BinOp::EPow:
      op = Op::Pow, vecVec = true;
      break;
    default:
      break;
  }
  // `^` on a vector, `*` and `/` of two vectors: not element-wise in 2013 (an error there, a
  // matrix product later), so left to the evaluator.
  if (e.op == BinOp::Mul && a.isVec && b.isVec && (isMatrixVal(a) || isMatrixVal(b))) {
    std::optional<SymVal> p = matrixProduct(g_, a, b);
    if (p) {
      out = std::move(*p);
      return true;
    }
  }
  bool plainPowOnVector = e.op == BinOp::Pow && (a.isVec || b.isVec);
  if (op == Op::Count || (a.isVec && b.isVec && !vecVec) || plainPowOnVector) {
    out = makeExt(e, {std::move(a), std::move(b)});
    return true;
  }
  return elementwise(g_, op, a, b, out);
}

// v(i, j): element access with constant indices is differentiable (14.3: u(k)).
bool ClassExpander::convertIndexing(const Expr& e, SymVal& out) {
  SymVal base;
  Expr nameExpr(ExprKind::Var, e.range);
  nameExpr.name = e.name;
  if (!lookupName(nameExpr, e.name, false, base)) return false;
  bool plainField = !isLocal(e.name) && fields_.count(e.name) &&
                    !(definitions_.count(e.name) && e.name != exclude_);
  std::vector<SymVal> idx;
  for (const ExprPtr& a : e.args) {
    SymVal v;
    if (!convert(*a, v)) return false;
    idx.push_back(std::move(v));
  }
  SymVal cur = base;
  bool constantPath = true;
  for (const SymVal& i : idx) {
    bool k = !i.isVec && g_.isConst(i.node) && g_.node(i.node).isInt;
    if (!k) {
      constantPath = false;
      break;
    }
    auto kv = static_cast<long long>(g_.node(i.node).value);
    if (cur.isVec && kv >= 0 && kv < static_cast<long long>(cur.elems.size())) {
      SymVal next = cur.elems[static_cast<size_t>(kv)];
      cur = std::move(next);
      continue;
    }
    if (!cur.isVec && g_.node(cur.node).op == Op::Sym && g_.symbolInfo(cur.node).index < 0 &&
        kv >= 0) {
      cur = SymVal::scalar(g_.symbol(g_.symbolInfo(cur.node).name, static_cast<int>(kv)));
      continue;
    }
    constantPath = false;
    break;
  }
  if (constantPath) {
    out = std::move(cur);
    return true;
  }
  // A variable index: only a plain field or a local can be indexed by name in the output.
  bool byName =
      plainField || (isLocal(e.name) && !base.isVec && g_.node(base.node).op == Op::Local);
  if (!byName) {
    diags_.error(DiagKind::CannotDifferentiate, e.range,
                 "cannot differentiate " + e.name.str() +
                     "(...): an expanded vector can only be indexed by a constant");
    return false;
  }
  int count = static_cast<int>(idx.size());
  idx.push_back(std::move(base));  // a dependency reached by name
  out = makeExt(e, std::move(idx), false, count);
  return true;
}

bool ClassExpander::convertCall(const Expr& e, SymVal& out) {
  bool notation = isNotation2016(e);
  if (!notation && (isLocal(e.name) || fields_.count(e.name))) return convertIndexing(e, out);
  if (isPartialCall(e)) return partialOf(e, out);
  if (isDdtCall(e)) return ddtOf(e, out);
  std::vector<SymVal> args;
  if (!convertChildren(e, args)) return false;
  const std::string& f = e.name.primes == 0 ? e.name.id : std::string();
  if (f == "length" && args.size() == 1 && args[0].isVec && staticEval_) {
    out = SymVal::scalar(g_.constant(static_cast<double>(args[0].elems.size()), true));
    return true;
  }
  if (f == "trans" && args.size() == 1 && args[0].isVec) {
    std::optional<SymVal> t = transposed(args[0]);
    if (t) {
      out = std::move(*t);
      return true;
    }
  }
  Op op = functionOp(f, static_cast<int>(args.size()));
  if (op != Op::Count && op != Op::Signum) {
    if (args.size() == 1) {
      out = mapUnary(g_, op, args[0]);
      return true;
    }
    if (!args[0].isVec && !args[1].isVec) {
      out = SymVal::scalar(g_.apply(op, args[0].node, args[1].node));
      return true;
    }
  }
  if (f == "dot" && args.size() == 2 && allScalar(args[0]) && allScalar(args[1])) {
    out = SymVal::scalar(dotNodes(g_, args[0], args[1]));
    return true;
  }
  if (f == "norm" && args.size() == 1 && allScalar(args[0])) {
    out = SymVal::scalar(g_.apply(Op::Sqrt, dotNodes(g_, args[0], args[0])));
    return true;
  }
  if (f == "cross" && args.size() == 2 && allScalar(args[0]) && allScalar(args[1]) &&
      args[0].elems.size() == 3 && args[1].elems.size() == 3) {
    auto c = [&](size_t i) { return args[0].elems[i].node; };
    auto d = [&](size_t i) { return args[1].elems[i].node; };
    auto comp = [&](size_t i, size_t j) {
      return SymVal::scalar(g_.sub(g_.mul(c(i), d(j)), g_.mul(c(j), d(i))));
    };
    out = SymVal::vec({comp(1, 2), comp(2, 0), comp(0, 1)});
    return true;
  }
  out = makeExt(e, std::move(args));
  return true;
}

bool ClassExpander::convert(const Expr& e, SymVal& out) {
  if (g_.overflowed()) {
    out = SymVal::scalar(0);
    return true;  // the caller reports the exhausted budget once
  }
  switch (e.kind) {
    case ExprKind::IntLit:
      out = SymVal::scalar(g_.constant(e.ival, true));
      return true;
    case ExprKind::FloatLit:
      out = SymVal::scalar(g_.constant(e.dval, false));
      return true;
    case ExprKind::Var:
      return lookupName(e, e.name, false, out);
    case ExprKind::Field: {
      const Expr& obj = *e.args[0];
      if (obj.kind == ExprKind::Var && obj.name == Name{"self", 0} && !isLocal(obj.name)) {
        return lookupName(e, e.name, true, out);
      }
      std::vector<SymVal> kids;
      if (!convertChildren(e, kids)) return false;
      out = makeExt(e, std::move(kids), true);
      return true;
    }
    case ExprKind::Neg: {
      SymVal a;
      if (!convert(*e.args[0], a)) return false;
      out = mapUnary(g_, Op::Neg, a);
      return true;
    }
    case ExprKind::Binary:
      return convertBinary(e, out);
    case ExprKind::Call:
      return convertCall(e, out);
    case ExprKind::Vector: {
      std::vector<SymVal> elems;
      if (!convertChildren(e, elems)) return false;
      out = SymVal::vec(std::move(elems));
      return true;
    }
    case ExprKind::Let: {
      // Expanded: the right sides in the outer scope (6.7), then the body sees them all.
      std::map<Name, SymVal> frame;
      for (size_t i = 0; i < e.names.size(); ++i) {
        SymVal v;
        if (!convert(*e.args[i], v)) return false;
        frame[e.names[i]] = std::move(v);
      }
      scopes_.push_back(std::move(frame));
      bool ok = convert(*e.args.back(), out);
      scopes_.pop_back();
      return ok;
    }
    case ExprKind::Sum: {
      // Kept as a sum: body, collection[, filter]; the index is a local leaf.
      std::vector<SymVal> kids(1);
      SymVal coll;
      if (!convert(*e.args[1], coll)) return false;
      scopes_.push_back({{e.name, SymVal::scalar(g_.local(e.name.str()))}});
      bool ok = convert(*e.args[0], kids[0]);
      kids.push_back(std::move(coll));
      if (ok && e.args.size() > 2 && e.args[2]) {
        SymVal filter;
        ok = convert(*e.args[2], filter);
        kids.push_back(std::move(filter));
      }
      scopes_.pop_back();
      if (!ok) return false;
      out = makeExt(e, std::move(kids));
      return true;
    }
    default: {
      std::vector<SymVal> kids;
      if (!convertChildren(e, kids)) return false;
      out = makeExt(e, std::move(kids));
      return true;
    }
  }
}

// ------------------------------------------------------------------ operators

bool ClassExpander::checkBudget(SourceRange range) {
  if (!g_.overflowed()) return true;
  if (!budgetReported_) {
    budgetReported_ = true;
    diags_.error(DiagKind::ExpansionTooLarge, range,
                 "symbolic expansion too large: more than " + std::to_string(g_.maxNodes()) +
                     " expression nodes in class " + cls_.name + " (" +
                     limitSetting("max-expansion-nodes") + ")");
  }
  return false;
}

void ClassExpander::reportDiffFailure(const DiffFailure& f, SourceRange range) {
  if (f.node == kNoNode) return;  // already reported
  SourceRange where = range;
  if (g_.node(f.node).op == Op::Ext) where = g_.extEntry(f.node).shape->range;
  EmitOptions eo;
  eo.range = where;
  eo.share = false;
  std::string text = printExpr(*emitExpr(g_, SymVal::scalar(f.node), eo));
  Diagnostic d;
  d.kind = DiagKind::CannotDifferentiate;
  d.range = where;
  d.message = "cannot differentiate " + text;
  if (!(where == range)) d.notes.push_back(DiagNote{range, "in this derivative"});
  diags_.add(std::move(d));
}

// The variable of partial(e, v): a field of self, possibly primed.
bool ClassExpander::coordinateOf(const Expr& arg, Name& out) {
  std::optional<Name> n;
  if (arg.kind == ExprKind::Var && !isLocal(arg.name)) n = arg.name;
  if (arg.kind == ExprKind::Field) n = targetName(arg);
  if (!n || !fields_.count(*n)) {
    diags_.error(DiagKind::CannotDifferentiate, arg.range,
                 "cannot differentiate with respect to " + printExpr(arg) +
                     ": it must be a field of class " + cls_.name);
    return false;
  }
  if (shape_.count(*n)) {
    diags_.error(DiagKind::CannotDifferentiate, arg.range,
                 "cannot differentiate with respect to the vector " + n->str() +
                     ": the variable must be a scalar field");
    return false;
  }
  out = *n;
  return true;
}

// The variables of L'[v] (DIALECT-2015 6.1): `v` may be any expression that the pass reduces
// to a field of self (`q(i)` with q = (x, y) and i unrolled, `(q(i))'`), or to a vector of
// such fields, which gives the vector of the partials.
bool ClassExpander::coordinatesOf(const Expr& call, std::vector<Name>& out, bool& vector) {
  const Expr& arg = *call.args[1];
  vector = false;
  bool plain = (arg.kind == ExprKind::Var && !isLocal(arg.name) &&
                !(definitions_.count(arg.name) && arg.name != exclude_)) ||
               arg.kind == ExprKind::Field;
  if (!isNotation2016(call) || plain) {
    Name n;
    if (!coordinateOf(arg, n)) return false;
    out.push_back(n);
    return true;
  }
  SymVal v;
  if (!convert(arg, v) || !checkBudget(arg.range)) return false;
  auto leaf = [&](const SymVal& x, Name& n) {
    if (x.isVec || g_.node(x.node).op != Op::Sym || g_.symbolInfo(x.node).index >= 0) return false;
    n = g_.symbolInfo(x.node).name;
    return fields_.count(n) > 0;
  };
  Name n;
  if (leaf(v, n)) {
    out.push_back(n);
    return true;
  }
  bool ok = v.isVec && !v.elems.empty();
  for (const SymVal& x : v.elems) {
    ok = ok && leaf(x, n);
    if (ok) out.push_back(n);
  }
  if (ok) {
    vector = true;
    return true;
  }
  EmitOptions eo;
  eo.range = arg.range;
  eo.share = false;
  std::string written = printExpr(arg), value = printExpr(*emitExpr(g_, v, eo));
  diags_.error(DiagKind::CannotDifferentiate, arg.range,
               written + " is not a variable for partial differentiation (" +
                   (value == written ? "" : "it is " + value + "; ") + "write a field of " +
                   cls_.name + ", e.g. x or x')");
  return false;
}

bool ClassExpander::partialOf(const Expr& call, SymVal& out) {
  std::vector<Name> vs;
  bool vector = false;
  if (!coordinatesOf(call, vs, vector)) return false;
  std::vector<SymVal> parts;
  for (const Name& v : vs) {
    std::optional<Name> saved = exclude_;
    exclude_ = v;
    SymVal e;
    bool ok = convert(*call.args[0], e);
    exclude_ = saved;
    if (!ok || !checkBudget(call.range)) return false;
    DiffFailure fail;
    SymVal d;
    if (!partial(g_, e, g_.symbol(v), d, &fail)) {
      if (checkBudget(call.range)) reportDiffFailure(fail, call.range);
      return false;
    }
    parts.push_back(std::move(d));
  }
  out = vector ? SymVal::vec(std::move(parts)) : std::move(parts[0]);
  return checkBudget(call.range);
}

// `strict` (the 2016 notation, SD.td): every variable has a time derivative, so an undeclared
// one is an error rather than a constant.
bool ClassExpander::ddtValue(const SymVal& v, SourceRange range, SymVal& out, bool strict) {
  std::vector<NodeId> roots;
  flatten(v, roots);
  for (NodeId n : topoOrder(g_, roots)) {
    if (g_.node(n).op == Op::Ext && g_.extEntry(n).otherObjectField) {
      const Expr& shape = *g_.extEntry(n).shape;
      EmitOptions eo;
      eo.range = shape.range;
      eo.share = false;
      diags_.error(DiagKind::TimeDerivativeUnknown, shape.range,
                   "time derivative of " + printExpr(*emitExpr(g_, SymVal::scalar(n), eo)) +
                       " unknown: ddt cannot differentiate a field of another object");
      return false;
    }
  }
  RateFn rate = [&](NodeId s, NodeId& r) {
    const Symbol& sym = g_.symbolInfo(s);
    Name next = primed(sym.name);
    if (fields_.count(next)) {
      r = g_.symbol(next, sym.index);
      return true;
    }
    if (strict) {
      diags_.error(DiagKind::TimeDerivativeUnknown, range,
                   "time derivative of " + sym.name.str() + " unknown: " + next.str() +
                       " is not declared (declare it in 'initially')");
      return false;
    }
    if (contAssigned_.count(sym.name)) {
      diags_.error(DiagKind::TimeDerivativeUnknown, range,
                   "time derivative of " + sym.name.str() + " unknown: " + next.str() +
                       " is not declared, but " + sym.name.str() + " is assigned continuously");
      return false;
    }
    r = kNoNode;  // changes only discretely, or never: a constant
    return true;
  };
  DiffFailure fail;
  if (!totalDerivative(g_, v, rate, out, &fail)) {
    if (checkBudget(range)) reportDiffFailure(fail, range);
    return false;
  }
  return checkBudget(range);
}

bool ClassExpander::ddtOf(const Expr& call, SymVal& out) {
  SymVal e;
  if (!convert(*call.args[0], e) || !checkBudget(call.range)) return false;
  return ddtValue(e, call.range, out, isNotation2016(call));
}

// ------------------------------------------------------------------ rewriting

void ClassExpander::beginSite() {
  scopes_.clear();
  std::map<Name, SymVal> frame;
  for (const Name& n : siteLocals_) frame[n] = SymVal::scalar(g_.local(n.str()));
  scopes_.push_back(std::move(frame));
  exclude_.reset();
}

ExprPtr ClassExpander::emit(const SymVal& v, SourceRange range) {
  EmitOptions eo;
  eo.range = range;
  eo.share = opts_.share;
  eo.tempPrefix = tempPrefix_;
  std::vector<Name> locals = siteLocals_;
  eo.shadowed = [locals](const Name& n) {
    for (const Name& l : locals) {
      if (l == n) return true;
    }
    return false;
  };
  bool tooLarge = false;
  eo.tooLarge = &tooLarge;
  ExprPtr out = emitExpr(g_, v, eo);
  if (tooLarge && !budgetReported_) {
    budgetReported_ = true;
    diags_.error(DiagKind::ExpansionTooLarge, range,
                 std::string("symbolic expansion too large: the derived expression ") +
                     (opts_.share ? "nests too deeply" : "has more than 2000000 nodes") +
                     " in class " + cls_.name);
  }
  return out;
}

bool ClassExpander::replaceCall(ExprPtr& e) {
  beginSite();
  SymVal v;
  bool ok = isPartialCall(*e) ? partialOf(*e, v) : ddtOf(*e, v);
  if (!ok) return false;
  e = emit(simp_.simplify(v), e->range);
  return true;
}

void ClassExpander::rewriteExpr(ExprPtr& e) {
  if (!e) return;
  bool named = std::find(siteLocals_.begin(), siteLocals_.end(), e->name) != siteLocals_.end() ||
               fields_.count(e->name);
  if ((isPartialCall(*e) || isDdtCall(*e)) && (!named || isNotation2016(*e))) {
    replaceCall(e);
    return;
  }
  switch (e->kind) {
    case ExprKind::Let: {
      for (size_t i = 0; i + 1 < e->args.size(); ++i) rewriteExpr(e->args[i]);
      size_t mark = siteLocals_.size();
      for (const Name& n : e->names) siteLocals_.push_back(n);
      rewriteExpr(e->args.back());
      siteLocals_.resize(mark);
      return;
    }
    case ExprKind::Sum: {
      rewriteExpr(e->args[1]);
      siteLocals_.push_back(e->name);
      rewriteExpr(e->args[0]);
      if (e->args.size() > 2) rewriteExpr(e->args[2]);
      siteLocals_.pop_back();
      return;
    }
    default:
      for (ExprPtr& a : e->args) rewriteExpr(a);
  }
}

void ClassExpander::rewriteStmts(std::vector<StmtPtr>& body) {
  unrollStatic(body);
  directedStack_.push_back(directedIn(body));
  solveUndirected(body, false);
  solveUndirected(body, true);
  for (StmtPtr& st : body) rewriteStmt(st);
  directedStack_.pop_back();
}

// ------------------------------------------------------------------ the 2016 equations

bool hasNotation2016(const Expr& e) {
  if (isNotation2016(e)) return true;
  for (const ExprPtr& a : e.args) {
    if (a && hasNotation2016(*a)) return true;
  }
  return false;
}

// Does a statement list hold what only an unrolled foreach can give (6.2 step 4): undirected
// equations, or derivatives in the 2016 notation (whose variable may name the loop index)?
bool needsUnrolling(const std::vector<StmtPtr>& body, bool v2015) {
  for (const StmtPtr& st : body) {
    if (isUndirected(*st, v2015)) return true;
    for (const ExprPtr& e : st->exprs) {
      if (e && hasNotation2016(*e)) return true;
    }
    if (needsUnrolling(st->body, v2015) || needsUnrolling(st->elseBody, v2015)) return true;
    for (const SwitchCase& c : st->cases) {
      if (needsUnrolling(c.body, v2015)) return true;
    }
  }
  return false;
}

bool hasUndirected(const std::vector<StmtPtr>& body, bool v2015) {
  for (const StmtPtr& st : body) {
    if (isUndirected(*st, v2015) || hasUndirected(st->body, v2015) ||
        hasUndirected(st->elseBody, v2015))
      return true;
    for (const SwitchCase& c : st->cases) {
      if (hasUndirected(c.body, v2015)) return true;
    }
  }
  return false;
}

// `e` with every free occurrence of the variable `n` replaced by a copy of `value`.
void substituteVar(ExprPtr& e, const Name& n, const Expr& value) {
  if (!e) return;
  if (e->kind == ExprKind::Var && e->name == n) {
    SourceRange r = e->range;
    e = value.clone();
    e->range = r;
    return;
  }
  if (e->kind == ExprKind::Let) {
    for (size_t i = 0; i + 1 < e->args.size(); ++i) substituteVar(e->args[i], n, value);
    if (std::find(e->names.begin(), e->names.end(), n) == e->names.end())
      substituteVar(e->args.back(), n, value);
    return;
  }
  if (e->kind == ExprKind::Sum) {
    substituteVar(e->args[1], n, value);
    if (e->name == n) return;
    substituteVar(e->args[0], n, value);
    if (e->args.size() > 2) substituteVar(e->args[2], n, value);
    return;
  }
  for (ExprPtr& a : e->args) substituteVar(a, n, value);
}

void substituteVar(std::vector<StmtPtr>& body, const Name& n, const Expr& value) {
  for (StmtPtr& st : body) {
    for (ExprPtr& e : st->exprs) substituteVar(e, n, value);
    if (st->kind == StmtKind::For && st->name == n) continue;
    substituteVar(st->body, n, value);
    substituteVar(st->elseBody, n, value);
    for (SwitchCase& c : st->cases) {
      substituteVar(c.claim, n, value);
      substituteVar(c.body, n, value);
    }
  }
}

// The elements of a foreach collection known when the model is loaded: a range with constant
// bounds (`0 : length(q) - 1` with q defined as a vector of known length) or a vector literal.
std::optional<std::vector<ExprPtr>> ClassExpander::staticElements(const Expr& coll) {
  auto constInt = [&](const Expr& x) -> std::optional<int64_t> {
    beginSite();
    staticEval_ = true;
    SymVal v;
    bool ok = convert(x, v);
    staticEval_ = false;
    if (!ok || v.isVec || !g_.isConst(v.node) || !g_.node(v.node).isInt) return std::nullopt;
    return static_cast<int64_t>(g_.node(v.node).value);
  };
  std::vector<ExprPtr> out;
  if (coll.kind == ExprKind::Range) {
    auto lo = constInt(*coll.args[0]);
    auto hi = constInt(*coll.args.back());
    std::optional<int64_t> step = coll.args.size() == 3 ? constInt(*coll.args[1]) : 1;
    if (!lo || !hi || !step || *step == 0) return std::nullopt;
    int64_t count = *step > 0 ? (*hi >= *lo ? (*hi - *lo) / *step + 1 : 0)
                              : (*lo >= *hi ? (*lo - *hi) / -*step + 1 : 0);
    if (count > 1000) return std::nullopt;
    for (int64_t k = 0; k < count; ++k) {
      auto lit = std::make_unique<Expr>(ExprKind::IntLit, coll.range);
      lit->ival = static_cast<int32_t>(*lo + k * *step);
      out.push_back(std::move(lit));
    }
    return out;
  }
  if (coll.kind == ExprKind::Vector) {
    for (const ExprPtr& a : coll.args) out.push_back(a->clone());
    return out;
  }
  return std::nullopt;
}

// 6.2 step 4: a foreach over a static collection whose body needs it is replaced by one copy of
// its body per element, the loop variable replaced by the element.
void ClassExpander::unrollStatic(std::vector<StmtPtr>& body) {
  for (size_t i = 0; i < body.size(); ++i) {
    Stmt& st = *body[i];
    if (st.kind != StmtKind::For || !needsUnrolling(st.body, v2015_)) continue;
    std::optional<std::vector<ExprPtr>> elems = staticElements(*st.exprs[0]);
    if (!elems) {
      if (!hasUndirected(st.body, v2015_)) continue;
      diags_.error(DiagKind::UnknownsEquationsMismatch, st.exprs[0]->range,
                   "the collection of a foreach that holds implicit equations must be known "
                   "when the model is loaded (a range with constant bounds, e.g. 0 : "
                   "length(q) - 1 with q defined as a vector, or a vector written out)");
      body.erase(body.begin() + static_cast<std::ptrdiff_t>(i));
      --i;
      continue;
    }
    std::vector<StmtPtr> copies;
    for (const ExprPtr& v : *elems) {
      for (const StmtPtr& s : st.body) {
        std::vector<StmtPtr> one;
        one.push_back(s->clone());
        substituteVar(one, st.name, *v);
        copies.push_back(std::move(one[0]));
      }
    }
    body.erase(body.begin() + static_cast<std::ptrdiff_t>(i));
    body.insert(body.begin() + static_cast<std::ptrdiff_t>(i),
                std::make_move_iterator(copies.begin()), std::make_move_iterator(copies.end()));
    --i;  // the copies may hold foreach loops of their own
  }
}

// The variables a statement list defines by directed equations, with their lower derivatives
// (BTA.getDirectedVars); an `if` contributes those both of its branches define.
std::set<Name> ClassExpander::directedIn(const std::vector<StmtPtr>& body) const {
  std::set<Name> out;
  for (const StmtPtr& st : body) {
    if (st->kind == StmtKind::Assign && st->assign == AssignKind::Continuous &&
        st->exprs.size() == 2) {
      if (std::optional<Name> n = targetName(*st->exprs[0])) {
        for (int p = 0; p <= n->primes; ++p) out.insert(Name{n->id, p});
      }
    } else if (st->kind == StmtKind::If) {
      std::set<Name> a = directedIn(st->body), b = directedIn(st->elseBody);
      for (const Name& n : a) {
        if (b.count(n)) out.insert(n);
      }
    }
  }
  return out;
}

// The fields a residual reads, in order of first use; fields of other objects do not count
// (Specialization.findVars: o.f is no variable).
void ClassExpander::variablesOf(NodeId root, std::vector<Name>& out, std::set<NodeId>& seen) const {
  std::vector<NodeId> stack{root};
  std::vector<NodeId> order;
  while (!stack.empty()) {
    NodeId n = stack.back();
    stack.pop_back();
    if (!seen.insert(n).second) continue;
    const Node& nd = g_.node(n);
    if (nd.op == Op::Sym) {
      const Name& f = g_.symbolInfo(n).name;
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
      continue;
    }
    if (nd.op == Op::Ext) {
      if (g_.extEntry(n).otherObjectField) continue;
      std::vector<NodeId> kids;
      for (const SymVal& c : g_.extEntry(n).children) flatten(c, kids);
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.push_back(*it);
      continue;
    }
    int arity = opInfo(nd.op).arity;
    if (arity == 2) stack.push_back(nd.b);
    if (arity >= 1) stack.push_back(nd.a);
  }
}

// 6.5: the undirected equations of one statement list (continuous, or the discrete assignments
// to something that is not a name) solved together for their unknowns, symbolically, and
// replaced by directed equations u = e (assignments u + = e) at the place of the first. So
// every semantics runs them as equations it already knows.
void ClassExpander::solveUndirected(std::vector<StmtPtr>& body, bool discrete) {
  std::vector<size_t> at;
  for (size_t i = 0; i < body.size(); ++i) {
    if (isUndirected(*body[i], v2015_) && (body[i]->assign == AssignKind::Discrete) == discrete)
      at.push_back(i);
  }
  if (at.empty()) return;
  std::vector<StmtPtr> out;
  bool solved = solveGroup(body, at, discrete, out);
  // On an error the equations go too, so that no later stage reports them again.
  for (size_t k = at.size(); k-- > 1;)
    body.erase(body.begin() + static_cast<std::ptrdiff_t>(at[k]));
  body.erase(body.begin() + static_cast<std::ptrdiff_t>(at[0]));
  if (!solved) return;
  body.insert(body.begin() + static_cast<std::ptrdiff_t>(at[0]),
              std::make_move_iterator(out.begin()), std::make_move_iterator(out.end()));
}

bool ClassExpander::solveGroup(const std::vector<StmtPtr>& body, const std::vector<size_t>& at,
                               bool discrete, std::vector<StmtPtr>& out) {
  beginSite();
  std::vector<NodeId> r;
  std::vector<SourceRange> rRange;
  for (size_t i : at) {
    const Stmt& st = *body[i];
    SymVal lhs, rhs, d;
    if (!convert(*st.exprs[0], lhs) || !convert(*st.exprs[1], rhs) || !checkBudget(st.range))
      return false;
    elementwise(g_, Op::Sub, lhs, rhs, d);
    size_t before = r.size();
    flatten(d, r);
    rRange.insert(rRange.end(), r.size() - before, st.range);
  }
  std::vector<Name> unknowns = unknownsOf(body, r, discrete);
  SourceRange where = body[at[0]]->range;
  if (!checkSolvable(unknowns, r, rRange, where)) return false;
  std::vector<NodeId> sol;
  if (!solveLinearSymbolic(unknowns, r, rRange, sol)) return false;
  for (size_t j = 0; j < unknowns.size(); ++j) {
    auto a = std::make_unique<Stmt>(StmtKind::Assign, where);
    a->assign = discrete ? AssignKind::Discrete : AssignKind::Continuous;
    auto t = std::make_unique<Expr>(ExprKind::Var, where);
    t->name = unknowns[j];
    a->exprs.push_back(std::move(t));
    a->exprs.push_back(emit(SymVal::scalar(sol[j]), where));
    out.push_back(std::move(a));
    if (!discrete) contAssigned_[unknowns[j]]++;
  }
  return checkBudget(where);
}

// The unknowns (BTA.gaussianElimination): the variables of the equations that no directed
// equation in scope defines (with its lower derivatives), of each family the one with the most
// primes. In the discrete phase the lower derivatives of a directed variable are unknowns too,
// and the names this list assigns discretely are known.
std::vector<Name> ClassExpander::unknownsOf(const std::vector<StmtPtr>& body,
                                            const std::vector<NodeId>& residuals,
                                            bool discrete) const {
  std::vector<Name> vars;
  std::set<NodeId> seen;
  for (NodeId n : residuals) variablesOf(n, vars, seen);
  std::set<Name> directed;
  for (const std::set<Name>& s : directedStack_) directed.insert(s.begin(), s.end());
  std::set<Name> known;
  if (!discrete) {
    known = directed;
  } else {
    for (const Name& d : directed) {
      if (!directed.count(Name{d.id, d.primes + 1})) known.insert(d);
    }
    for (const StmtPtr& st : body) {
      if (st->kind != StmtKind::Assign || st->assign != AssignKind::Discrete) continue;
      if (std::optional<Name> n = targetName(*st->exprs[0])) {
        for (int p = 0; p <= n->primes; ++p) known.insert(Name{n->id, p});
      }
    }
  }
  std::vector<Name> out;
  for (const Name& v : vars) {
    if (known.count(v)) continue;
    bool higher = false;
    for (const Name& w : vars) higher = higher || (w.id == v.id && w.primes > v.primes);
    if (!higher) out.push_back(v);
  }
  return out;
}

bool ClassExpander::checkSolvable(const std::vector<Name>& unknowns, const std::vector<NodeId>& r,
                                  const std::vector<SourceRange>& rRange, SourceRange where) {
  std::string names;
  for (const Name& u : unknowns) names += (names.empty() ? "" : ", ") + u.str();
  if (unknowns.size() != r.size()) {
    Diagnostic d;
    d.kind = DiagKind::UnknownsEquationsMismatch;
    d.range = where;
    d.message = "found " + std::to_string(r.size()) + (r.size() == 1 ? " equation" : " equations") +
                " and " + std::to_string(unknowns.size()) +
                (unknowns.size() == 1 ? " unknown" : " unknowns") +
                (unknowns.empty() ? "" : " (" + names + ")") +
                ": the unknowns of implicit equations are the variables no directed equation "
                "defines, of each the highest derivative" +
                (unknowns.size() > r.size() && !unknowns.empty()
                     ? "; give a known variable its value by an equation, e.g. " +
                           unknowns.back().str() + " = 2"
                     : std::string());
    for (size_t i = 1; i < rRange.size(); ++i) {
      if (!(rRange[i] == rRange[i - 1]))
        d.notes.push_back({rRange[i], "equation of the same list"});
    }
    diags_.add(std::move(d));
    return false;
  }
  bool ok = true;
  for (const Name& u : unknowns) {
    if (!fields_.count(u)) {
      diags_.error(DiagKind::BadCoordinate, where,
                   "the unknown " + u.str() + " of these equations is not a field of model " +
                       cls_.name + " (declare it in 'initially')");
      ok = false;
    } else if (shape_.count(u)) {
      diags_.error(DiagKind::BadCoordinate, where,
                   "the unknown " + u.str() +
                       " is a vector; only scalar unknowns are supported (write one equation "
                       "per element)");
      ok = false;
    }
  }
  return ok;
}

// The residuals r as A u + b, A = dr/du row-major and b = r at u = 0, each simplified. A
// coefficient that still holds an unknown is reported (nonLinear(i, j) words it): the system
// is not linear. The budget is checked at *budgetAt, or at each equation when it is null.
bool ClassExpander::linearize(const std::vector<Name>& unknowns, const std::vector<NodeId>& r,
                              const std::vector<SourceRange>& rRange, const SourceRange* budgetAt,
                              const std::function<std::string(size_t, size_t)>& nonLinear,
                              std::vector<NodeId>& A, std::vector<NodeId>& b) {
  const size_t n = unknowns.size();
  std::vector<NodeId> u;
  std::unordered_set<NodeId> unknownSet;
  std::unordered_map<NodeId, NodeId> toZero;
  for (const Name& name : unknowns) {
    u.push_back(g_.symbol(name));
    unknownSet.insert(u.back());
    toZero[u.back()] = g_.constant(0, true);
  }
  A.assign(n * n, kNoNode);
  b.assign(n, kNoNode);
  bool ok = true;
  for (size_t i = 0; i < n; ++i) {
    const SourceRange& at = budgetAt ? *budgetAt : rRange[i];
    for (size_t j = 0; j < n; ++j) {
      DiffFailure fail;
      NodeId a = partial(g_, r[i], u[j], &fail);
      if (a == kNoNode) {
        if (checkBudget(at)) reportDiffFailure(fail, rRange[i]);
        return false;
      }
      a = simp_.simplify(a);  // the linearity check is syntactic after simplification
      if (!checkBudget(at)) return false;
      if (reachesAny(g_, a, unknownSet)) {
        diags_.error(DiagKind::NotLinear, rRange[i], nonLinear(i, j));
        ok = false;
      }
      A[i * n + j] = a;
    }
    b[i] = simp_.simplify(substitute(g_, r[i], toZero));
  }
  return ok && checkBudget(budgetAt ? *budgetAt : rRange[0]);
}

// A u + b = 0 solved symbolically by Gaussian elimination (GE.run): pivots chosen by structure,
// the largest constant when the column's candidates are all constants, else the first entry
// that is not the constant 0. Each coefficient must be free of the unknowns (linearity).
bool ClassExpander::solveLinearSymbolic(const std::vector<Name>& unknowns,
                                        const std::vector<NodeId>& r,
                                        const std::vector<SourceRange>& rRange,
                                        std::vector<NodeId>& sol) {
  const size_t n = unknowns.size();
  std::vector<NodeId> A, b;
  if (!linearize(
          unknowns, r, rRange, nullptr,
          [&](size_t, size_t j) {
            return "Non-linear equations: this equation is not linear in " + unknowns[j].str();
          },
          A, b))
    return false;
  auto a = [&](size_t i, size_t j) -> NodeId& { return A[i * n + j]; };
  std::vector<size_t> row(n);  // row[p]: the equation that became row p
  for (size_t i = 0; i < n; ++i) row[i] = i;
  for (size_t p = 0; p < n; ++p) {
    size_t piv = n;
    bool allConst = true;
    for (size_t i = p; i < n; ++i) allConst = allConst && g_.isConst(a(i, p));
    for (size_t i = p; i < n; ++i) {
      if (g_.isConst(a(i, p), 0.0)) continue;
      if (piv == n) piv = i;
      if (allConst && std::fabs(g_.node(a(i, p)).value) > std::fabs(g_.node(a(piv, p)).value))
        piv = i;
    }
    if (piv == n) {
      diags_.error(
          DiagKind::NotLinear, rRange[row[p]],
          "Matrix is singular can't be solved: no equation left determines " + unknowns[p].str());
      return false;
    }
    std::swap_ranges(A.begin() + p * n, A.begin() + (p + 1) * n, A.begin() + piv * n);
    std::swap(b[p], b[piv]);
    std::swap(row[p], row[piv]);
    for (size_t i = p + 1; i < n; ++i) {
      if (g_.isConst(a(i, p), 0.0)) continue;
      NodeId f = g_.div(a(i, p), a(p, p));
      for (size_t k = p + 1; k < n; ++k) a(i, k) = g_.sub(a(i, k), g_.mul(f, a(p, k)));
      b[i] = g_.sub(b[i], g_.mul(f, b[p]));
      a(i, p) = g_.constant(0, true);
    }
  }
  std::vector<NodeId> x(n);
  for (size_t i = n; i-- > 0;) {
    NodeId acc = g_.neg(b[i]);
    for (size_t k = i + 1; k < n; ++k) acc = g_.sub(acc, g_.mul(a(i, k), x[k]));
    x[i] = g_.div(acc, a(i, i));
  }
  sol = x;
  return checkBudget(rRange[0]);
}

void ClassExpander::rewriteStmt(StmtPtr& st) {
  switch (st->kind) {
    case StmtKind::Implicit:
      expandImplicit(*st);
      return;
    case StmtKind::Lagrange:
      expandLagrange(*st);
      return;
    case StmtKind::For: {
      rewriteExpr(st->exprs[0]);
      siteLocals_.push_back(st->name);
      rewriteStmts(st->body);
      siteLocals_.pop_back();
      return;
    }
    default:
      break;
  }
  for (ExprPtr& e : st->exprs) rewriteExpr(e);
  rewriteStmts(st->body);
  rewriteStmts(st->elseBody);
  for (SwitchCase& c : st->cases) {
    rewriteExpr(c.claim);
    rewriteStmts(c.body);
  }
}

bool ClassExpander::checkUnknowns(const Stmt& st, const std::vector<Name>& unknowns,
                                  const std::vector<SourceRange>& ranges) {
  bool ok = true;
  for (size_t j = 0; j < unknowns.size(); ++j) {
    SourceRange r = j < ranges.size() ? ranges[j] : st.range;
    const Name& u = unknowns[j];
    if (!fields_.count(u)) {
      diags_.error(DiagKind::BadCoordinate, r,
                   "unknown " + u.str() + " is not a field of class " + cls_.name);
      ok = false;
    } else if (shape_.count(u)) {
      diags_.error(DiagKind::BadCoordinate, r,
                   "unknown " + u.str() + " is a vector; only scalar unknowns are supported");
      ok = false;
    }
    for (size_t k = 0; k < j; ++k) {
      if (unknowns[k] == u) {
        diags_.error(DiagKind::BadCoordinate, r, "unknown " + u.str() + " is listed twice");
        ok = false;
      }
    }
  }
  return ok;
}

bool ClassExpander::expandImplicit(Stmt& st) {
  if (!checkUnknowns(st, st.names, st.nameRanges)) return false;
  beginSite();
  std::vector<SymVal> residuals;
  std::vector<SourceRange> eqRanges;
  for (size_t i = 0; i + 1 < st.exprs.size(); i += 2) {
    SymVal lhs, rhs, r;
    if (!convert(*st.exprs[i], lhs) || !convert(*st.exprs[i + 1], rhs)) return false;
    if (!checkBudget(st.range)) return false;
    elementwise(g_, Op::Sub, lhs, rhs, r);
    residuals.push_back(std::move(r));
    eqRanges.push_back(SourceRange::cover(st.exprs[i]->range, st.exprs[i + 1]->range));
  }
  return buildSolve(st, st.names, residuals, eqRanges);
}

bool ClassExpander::expandLagrange(Stmt& st) {
  bool ok = true;
  for (size_t j = 0; j < st.names.size(); ++j) {
    SourceRange r = j < st.nameRanges.size() ? st.nameRanges[j] : st.range;
    const Name& q = st.names[j];
    if (q.primes != 0) {
      diags_.error(DiagKind::BadCoordinate, r,
                   "coordinate " + q.str() + " must be written without primes");
      ok = false;
      continue;
    }
    for (int p = 0; p <= 2; ++p) {
      if (!fields_.count(primed(q, p))) {
        diags_.error(DiagKind::BadCoordinate, r,
                     "coordinate " + q.str() + " must be declared with " + q.str() + ", " +
                         primed(q).str() + " and " + primed(q, 2).str() + " (" +
                         primed(q, p).str() + " is not declared)");
        ok = false;
        break;
      }
    }
  }
  size_t forces = st.exprs.size() - 1;
  if (forces != 0 && forces != st.names.size()) {
    diags_.error(DiagKind::UnknownsEquationsMismatch, st.range,
                 std::to_string(st.names.size()) +
                     (st.names.size() == 1 ? " coordinate but " : " coordinates but ") +
                     std::to_string(forces) + (forces == 1 ? " force" : " forces"));
    ok = false;
  }
  std::vector<Name> unknowns;
  for (const Name& q : st.names) unknowns.push_back(primed(q, 2));
  if (!ok || !checkUnknowns(st, unknowns, st.nameRanges)) return false;

  beginSite();
  SymVal L;
  if (!convert(*st.exprs[0], L) || !checkBudget(st.range)) return false;
  if (L.isVec) {
    diags_.error(DiagKind::CannotDifferentiate, st.exprs[0]->range,
                 "the Lagrangian " + printExpr(*st.exprs[0]) + " is a vector, not a number");
    return false;
  }
  SymVal R;
  if (st.dissipation) {
    if (!convert(*st.dissipation, R) || !checkBudget(st.range)) return false;
    if (R.isVec) {
      diags_.error(
          DiagKind::CannotDifferentiate, st.dissipation->range,
          "the dissipation function " + printExpr(*st.dissipation) + " is a vector, not a number");
      return false;
    }
  }
  // d/dt (dL/dq') - dL/dq [+ dR/dq'] = Q, for each coordinate q.
  std::vector<SymVal> residuals;
  std::vector<SourceRange> eqRanges;
  for (size_t j = 0; j < st.names.size(); ++j) {
    const Name& q = st.names[j];
    DiffFailure fail;
    SymVal dq, dqdot, ddt;
    if (!partial(g_, L, g_.symbol(primed(q)), dqdot, &fail) ||
        !partial(g_, L, g_.symbol(q), dq, &fail)) {
      if (checkBudget(st.range)) reportDiffFailure(fail, st.exprs[0]->range);
      return false;
    }
    if (!checkBudget(st.range) || !ddtValue(dqdot, st.range, ddt)) return false;
    NodeId r = g_.sub(ddt.node, dq.node);
    if (st.dissipation) {
      // Rayleigh: the generalised force -dR/dq' joins the left side as +dR/dq'.
      SymVal dR;
      if (!partial(g_, R, g_.symbol(primed(q)), dR, &fail)) {
        if (checkBudget(st.range)) reportDiffFailure(fail, st.dissipation->range);
        return false;
      }
      r = g_.add(r, dR.node);
    }
    SourceRange eqRange = j < st.nameRanges.size() ? st.nameRanges[j] : st.range;
    if (forces) {
      SymVal Q;
      if (!convert(*st.exprs[1 + j], Q)) return false;
      if (Q.isVec) {
        diags_.error(DiagKind::UnknownsEquationsMismatch, st.exprs[1 + j]->range,
                     "the force for " + q.str() + " is a vector, not a number");
        return false;
      }
      r = g_.sub(r, Q.node);
      eqRange = st.exprs[1 + j]->range;
    }
    residuals.push_back(SymVal::scalar(r));
    eqRanges.push_back(eqRange);
  }
  if (st.constraints.empty()) return buildSolve(st, unknowns, residuals, eqRanges);
  std::vector<NodeId> c;
  std::vector<SourceRange> cRanges;
  std::vector<NodeId> plainRows;
  if (!constrain(st, residuals, unknowns, c, cRanges, eqRanges, plainRows)) return false;
  return buildSolve(st, unknowns, residuals, eqRanges, c, cRanges, plainRows);
}

// The constraints c_k(q) of `subject to`, one per scalar (a vector counts element by element),
// checked: differentiable, depending on some coordinate, on no velocity, at most n of them.
bool ClassExpander::constraintRows(const Stmt& st, std::vector<NodeId>& c,
                                   std::vector<SourceRange>& ranges) {
  for (const ExprPtr& e : st.constraints) {
    SymVal v;
    if (!convert(*e, v) || !checkBudget(st.range)) return false;
    size_t before = c.size();
    flatten(v, c);
    ranges.insert(ranges.end(), c.size() - before, e->range);
  }
  bool ok = true;
  for (size_t k = 0; k < c.size(); ++k) {
    bool depends = false;
    for (const Name& q : st.names) {
      DiffFailure fail;
      NodeId dq = partial(g_, c[k], g_.symbol(q), &fail);
      NodeId dv = dq == kNoNode ? kNoNode : partial(g_, c[k], g_.symbol(primed(q)), &fail);
      if (dv == kNoNode) {
        if (checkBudget(st.range)) reportDiffFailure(fail, ranges[k]);
        return false;
      }
      if (!g_.isConst(simp_.simplify(dv), 0.0)) {
        diags_.error(DiagKind::NotLinear, ranges[k],
                     "constraint " + std::to_string(k + 1) + " depends on the velocity " +
                         primed(q).str() +
                         ": only holonomic constraints c(q) = 0 of the coordinates are supported");
        ok = false;
      }
      depends = depends || !g_.isConst(simp_.simplify(dq), 0.0);
    }
    if (!depends) {
      std::string qs;
      for (const Name& q : st.names) qs += (qs.empty() ? "" : ", ") + q.str();
      diags_.error(DiagKind::NotLinear, ranges[k],
                   "constraint " + std::to_string(k + 1) + " does not depend on any coordinate (" +
                       qs + ")");
      ok = false;
    }
  }
  if (c.size() > st.names.size()) {
    diags_.error(DiagKind::UnknownsEquationsMismatch,
                 SourceRange::cover(st.constraints.front()->range, st.constraints.back()->range),
                 std::to_string(c.size()) + " constraints but only " +
                     std::to_string(st.names.size()) +
                     (st.names.size() == 1 ? " coordinate" : " coordinates") +
                     ": at most one constraint per coordinate");
    ok = false;
  }
  return ok;
}

// The field that receives multiplier k: lambda1, lambda2, ...; declared by the pass (starting
// at 0) unless the class declares it, and then not assigned anywhere else.
Name ClassExpander::multiplierField(size_t k, SourceRange range) {
  Name n{"lambda" + std::to_string(k + 1), 0};
  if (contAssigned_.count(n)) {
    diags_.error(DiagKind::BadCoordinate, range,
                 n.str() + " receives the multiplier of constraint " + std::to_string(k + 1) +
                     " and cannot be assigned elsewhere");
  } else if (!fields_.count(n)) {
    PrivateInit p;
    p.name = n;
    p.range = range;
    p.nameRange = range;
    p.value = std::make_unique<Expr>(ExprKind::FloatLit, range);
    p.value->dval = 0.0;
    p.value->text = "0.0";
    cls_.privates.push_back(std::move(p));
    fields_.insert(n);
  }
  return n;
}

// Lagrange multipliers (issue 15 item 4). With J = dc/dq the rows become
//   M q'' + J^T lambda = f                                    (one per coordinate)
//   c'' + 2 w c' + w^2 c = 0, i.e. J q'' = -J' q' - 2 w J q' - w^2 c   (one per constraint)
// a linear system in (q'', lambda) that the engine solves like any implicit one (index 1).
// The second row is Baumgarte's stabilisation, critically damped with w = kBaumgarteRate: a
// drift of the constraint decays like exp(-w t) instead of growing. Exactly on the
// constraint (c = c' = 0) it is the plain index-1 row, so the dynamics are unchanged.
constexpr double kBaumgarte = kBaumgarteRate;

bool ClassExpander::constrain(Stmt& st, std::vector<SymVal>& residuals, std::vector<Name>& unknowns,
                              std::vector<NodeId>& c, std::vector<SourceRange>& cRanges,
                              std::vector<SourceRange>& eqRanges, std::vector<NodeId>& plainRows) {
  if (!constraintRows(st, c, cRanges)) return false;
  size_t n = st.names.size(), m = c.size();
  std::vector<Name> lambdas;
  for (size_t k = 0; k < m; ++k) lambdas.push_back(multiplierField(k, cRanges[k]));
  if (!checkUnknowns(st, lambdas, cRanges)) return false;
  NodeId w = g_.constant(kBaumgarte), w2 = g_.constant(kBaumgarte * kBaumgarte);
  for (size_t k = 0; k < m; ++k) {
    NodeId lam = g_.symbol(lambdas[k]);
    for (size_t i = 0; i < n; ++i) {
      DiffFailure fail;
      NodeId J = simp_.simplify(partial(g_, c[k], g_.symbol(st.names[i]), &fail));
      residuals[i] = SymVal::scalar(g_.add(residuals[i].node, g_.mul(J, lam)));
    }
    SymVal cd, cdd;
    if (!ddtValue(SymVal::scalar(c[k]), cRanges[k], cd) || !ddtValue(cd, cRanges[k], cdd))
      return false;
    NodeId row = g_.add(cdd.node,
                        g_.add(g_.mul(g_.mul(g_.constant(2, true), w), cd.node), g_.mul(w2, c[k])));
    residuals.push_back(SymVal::scalar(row));
    plainRows.push_back(cdd.node);
    eqRanges.push_back(cRanges[k]);
    unknowns.push_back(lambdas[k]);
  }
  return checkBudget(st.range);
}

bool ClassExpander::buildSolve(Stmt& st, const std::vector<Name>& unknowns,
                               const std::vector<SymVal>& residuals,
                               const std::vector<SourceRange>& eqRanges,
                               const std::vector<NodeId>& constraints,
                               const std::vector<SourceRange>& constraintRanges,
                               const std::vector<NodeId>& plainRows) {
  std::vector<NodeId> r;
  std::vector<SourceRange> rRange;
  for (size_t i = 0; i < residuals.size(); ++i) {
    size_t before = r.size();
    flatten(residuals[i], r);
    rRange.insert(rRange.end(), r.size() - before, eqRanges[i]);
  }
  size_t n = unknowns.size(), m = r.size();
  if (m != n) {
    diags_.error(DiagKind::UnknownsEquationsMismatch, st.range,
                 std::to_string(n) + (n == 1 ? " unknown" : " unknowns") + " but " +
                     std::to_string(m) + (m == 1 ? " equation" : " equations"));
    return false;
  }
  std::vector<NodeId> A, b;
  if (!linearize(
          unknowns, r, rRange, &st.range,
          [&](size_t i, size_t j) {
            return "equation " + std::to_string(i + 1) + " is not linear in " + unknowns[j].str();
          },
          A, b))
    return false;

  auto out = std::make_unique<Stmt>(StmtKind::SolveLinear, st.range);
  out->names = unknowns;
  out->nameRanges = st.nameRanges;
  for (size_t k = 0; k < n * n; ++k)
    out->exprs.push_back(emit(SymVal::scalar(A[k]), rRange[k / n]));
  for (size_t k = 0; k < n; ++k) out->exprs.push_back(emit(SymVal::scalar(b[k]), rRange[k]));
  // Constrained lagrange: the residuals c_k follow b, then their rates, so that the engine can
  // check the initial values and name a redundant constraint at its position (the last m unknowns
  // are the multipliers, the last m rows the constraint rows). Then their time derivatives c_k' =
  // J_k q', so that inconsistent initial velocities are reported too (Baumgarte would pull them
  // onto the constraint, but not without changing the energy).
  std::vector<NodeId> cs;
  for (size_t k = 0; k < constraints.size(); ++k) {
    cs.push_back(simp_.simplify(constraints[k]));
    out->exprs.push_back(emit(SymVal::scalar(cs.back()), constraintRanges[k]));
  }
  for (size_t k = 0; k < constraints.size(); ++k) {
    SymVal cd;
    if (!ddtValue(SymVal::scalar(constraints[k]), constraintRanges[k], cd)) return false;
    out->exprs.push_back(emit(SymVal::scalar(simp_.simplify(cd.node)), constraintRanges[k]));
  }
  if (!checkBudget(st.range)) return false;
  if (opts_.derived) {
    // Shown without the Baumgarte terms (J q'' = -J' q', exact on the constraint), so that
    // the printed system is the textbook one; the engine evaluates the stabilised rows.
    std::vector<NodeId> shown = b;
    std::unordered_map<NodeId, NodeId> toZero;
    for (const Name& name : unknowns) toZero[g_.symbol(name)] = g_.constant(0, true);
    for (size_t k = 0; k < plainRows.size(); ++k)
      shown[n - plainRows.size() + k] = simp_.simplify(substitute(g_, plainRows[k], toZero));
    recordDerived(st, unknowns, A, shown, cs);
  }
  st = std::move(*out);
  return true;
}

NodeId det(Graph& g, const std::vector<NodeId>& m, size_t n) {
  if (n == 1) return m[0];
  if (n == 2) return g.sub(g.mul(m[0], m[3]), g.mul(m[1], m[2]));
  NodeId s = g.constant(0, true);
  for (size_t j = 0; j < n; ++j) {
    std::vector<NodeId> minor;
    for (size_t i = 1; i < n; ++i) {
      for (size_t k = 0; k < n; ++k) {
        if (k != j) minor.push_back(m[i * n + k]);
      }
    }
    NodeId t = g.mul(m[j], det(g, minor, n - 1));
    s = j % 2 ? g.sub(s, t) : g.add(s, t);
  }
  return s;
}

void ClassExpander::recordDerived(const Stmt& st, const std::vector<Name>& unknowns,
                                  const std::vector<NodeId>& A, const std::vector<NodeId>& b,
                                  const std::vector<NodeId>& constraints) {
  DerivedSystem d;
  d.constraints = constraints;
  d.className = cls_.name;
  d.range = st.range;
  d.lagrange = st.kind == StmtKind::Lagrange;
  d.unknowns = unknowns;
  d.graph = graph_;
  d.mass = A;
  size_t n = unknowns.size();
  for (NodeId a : A) d.A.push_back(emit(SymVal::scalar(a), st.range));
  for (NodeId x : b) {
    d.b.push_back(emit(SymVal::scalar(x), st.range));
    d.forcing.push_back(simp_.simplify(g_.neg(x)));
  }
  // The coupled blocks of M (indices connected by nonzero entries), each solved by Cramer's
  // rule when it has at most three unknowns; each determinant is simplified before the
  // quotient so that common factors of numerator and denominator cancel.
  std::vector<size_t> block(n);
  for (size_t i = 0; i < n; ++i) block[i] = i;
  auto root = [&](size_t i) {
    while (block[i] != i) i = block[i];
    return i;
  };
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (!g_.isConst(A[i * n + j], 0.0)) block[root(i)] = root(j);
    }
  }
  std::map<size_t, std::vector<size_t>> blocks;
  for (size_t i = 0; i < n; ++i) blocks[root(i)].push_back(i);
  bool small = true;
  for (const auto& [r, idx] : blocks) small = small && idx.size() <= 3;
  if (small) {
    std::vector<NodeId> accel(n);
    for (const auto& [r, idx] : blocks) {
      size_t k = idx.size();
      std::vector<NodeId> Ab;
      for (size_t i : idx) {
        for (size_t j : idx) Ab.push_back(A[i * n + j]);
      }
      NodeId D = simp_.simplify(det(g_, Ab, k));
      for (size_t c = 0; c < k; ++c) {
        std::vector<NodeId> Ac = Ab;
        for (size_t i = 0; i < k; ++i) Ac[i * k + c] = d.forcing[idx[i]];
        accel[idx[c]] = simp_.simplify(g_.div(simp_.simplify(det(g_, Ac, k)), D));
      }
    }
    if (g_.overflowed()) return;
    for (NodeId uj : accel) {
      d.accel.push_back(uj);
      d.solved.push_back(emit(SymVal::scalar(uj), st.range));
    }
  }
  opts_.derived->push_back(std::move(d));
}

void ClassExpander::checkPrivateInits() {
  for (PrivateInit& p : cls_.privates) {
    if (!p.value || !hasSymbolic(*p.value)) continue;
    // Only parameters are in scope there (4.1): a parameter named partial makes it indexing.
    std::function<void(const Expr&)> find = [&](const Expr& e) {
      if ((isPartialCall(e) || isDdtCall(e)) && !params_.count(e.name)) {
        diags_.error(DiagKind::CannotDifferentiate, e.range,
                     e.name.id + " cannot be used in a private initialiser (only in the body)");
        return;
      }
      for (const ExprPtr& a : e.args) {
        if (a) find(*a);
      }
    };
    find(*p.value);
  }
}

void ClassExpander::run() {
  collectFacts();
  checkPrivateInits();
  rewriteStmts(cls_.body);
}

}  // namespace

bool expandSymbolic(Program& program, Diagnostics& diags, const ExpandOptions& opts) {
  size_t before = diags.errorCount();
  std::set<std::string> classNames;
  for (const ClassDecl& c : program.classes) classNames.insert(c.name);
  const bool v2015 = program.dialect == Dialect::Acumen2015;
  for (ClassDecl& c : program.classes) {
    if (!ClassExpander::needsExpansion(c, v2015)) continue;
    ClassExpander(classNames, c, diags, opts, v2015).run();
  }
  return diags.errorCount() == before;
}

namespace {

std::optional<SourceRange> notation2016In(const Expr& e) {
  if (isNotation2016(e)) return e.range;
  for (const ExprPtr& a : e.args)
    if (a)
      if (auto r = notation2016In(*a)) return r;
  return std::nullopt;
}

std::optional<SourceRange> notation2016In(const std::vector<StmtPtr>& body) {
  for (const StmtPtr& s : body) {
    if (isUndirected(*s, true)) return s->exprs[0]->range;
    for (const ExprPtr& e : s->exprs)
      if (e)
        if (auto r = notation2016In(*e)) return r;
    for (const auto* b : {&s->body, &s->elseBody})
      if (auto r = notation2016In(*b)) return r;
    for (const SwitchCase& c : s->cases)
      if (auto r = notation2016In(c.body)) return r;
  }
  return std::nullopt;
}

}  // namespace

std::optional<SourceRange> firstNotation2016(const Program& program) {
  if (program.dialect != Dialect::Acumen2015) return std::nullopt;
  for (const ClassDecl& c : program.classes)
    if (auto r = notation2016In(c.body)) return r;
  return std::nullopt;
}

}  // namespace sym

bool expandSymbolic(Program& program, Diagnostics& diags) {
  return sym::expandSymbolic(program, diags, sym::ExpandOptions{});
}

}  // namespace acumen
