// The normal form (sums of terms over atoms), its reductions and the factored rebuild.
#include "core/sym/normal.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "core/sym/simplify.h"

namespace acumen::sym {

namespace {

struct Factor {
  NodeId atom;
  int exp;
  bool operator==(const Factor&) const = default;
};

struct Term {
  double coef = 1;
  bool isInt = true;
  std::vector<Factor> f;  // sorted by atom order, no zero exponents
};

using Poly = std::vector<Term>;  // sorted by monomial, no zero coefficients, no equal monomials

// Thrown when an expansion exceeds the term budget: the caller keeps the original node.
struct TooLarge {};

bool isOdd(Op op) {
  switch (op) {
    case Op::Sin:
    case Op::Tan:
    case Op::Asin:
    case Op::Atan:
    case Op::Sinh:
    case Op::Tanh:
    case Op::Cbrt:
    case Op::ToRadians:
    case Op::ToDegrees:
      return true;
    default:
      return false;
  }
}

bool isEven(Op op) {
  return op == Op::Cos || op == Op::Cosh || op == Op::Abs;
}

}  // namespace

struct Simplifier::Impl {
  Graph& g;
  size_t maxTerms;
  size_t work = 0;  // terms created by the current simplify call, against 50 * maxTerms
  std::unordered_map<NodeId, Poly> memo;
  std::unordered_map<NodeId, std::string> keys;

  Impl(Graph& graph, size_t budget) : g(graph), maxTerms(budget) {}

  // ---- canonical order of atoms: symbols by name, then locals, functions, the rest.
  const std::string& key(NodeId n) {
    auto it = keys.find(n);
    if (it != keys.end()) return it->second;
    const Node& nd = g.node(n);
    std::string k;
    switch (nd.op) {
      case Op::Sym: {
        const Symbol& s = g.symbolInfo(n);
        k = "1" + s.name.id + std::string(static_cast<size_t>(s.name.primes), '\'');
        if (s.index >= 0) k += "(" + std::to_string(s.index) + ")";
        break;
      }
      case Op::Local:
        k = "2" + g.localName(n);
        break;
      case Op::Ext:
        k = "5" + std::to_string(1000000000 + nd.ref);
        break;
      default:
        k = (opInfo(nd.op).isFunction ? "3" : "4") + g.str(n);
        break;
    }
    return keys.emplace(n, std::move(k)).first->second;
  }

  int cmpAtom(NodeId a, NodeId b) {
    if (a == b) return 0;
    int c = key(a).compare(key(b));
    if (c != 0) return c;
    return a < b ? -1 : 1;
  }

  int cmpMono(const std::vector<Factor>& a, const std::vector<Factor>& b) {
    size_t n = std::min(a.size(), b.size());
    for (size_t i = 0; i < n; ++i) {
      if (int c = cmpAtom(a[i].atom, b[i].atom)) return c;
      if (a[i].exp != b[i].exp) return a[i].exp > b[i].exp ? -1 : 1;
    }
    if (a.size() == b.size()) return 0;
    return a.size() > b.size() ? -1 : 1;
  }

  void budget(size_t n) const {
    if (n > maxTerms) throw TooLarge{};
  }

  // ---- polynomial arithmetic
  static Poly constant(double v, bool isInt) {
    if (v == 0.0) return {};
    return {Term{v, isInt, {}}};
  }
  static Poly atomPoly(NodeId atom, int exp = 1) { return {Term{1, true, {Factor{atom, exp}}}}; }

  // Sorts and merges equal monomials.
  Poly canon(std::vector<Term> ts) {
    work += ts.size() + 1;
    if (work > 50 * maxTerms) throw TooLarge{};
    std::sort(ts.begin(), ts.end(),
              [&](const Term& a, const Term& b) { return cmpMono(a.f, b.f) < 0; });
    Poly out;
    for (Term& t : ts) {
      if (!out.empty() && cmpMono(out.back().f, t.f) == 0) {
        out.back().coef += t.coef;
        out.back().isInt = out.back().isInt && t.isInt;
        continue;
      }
      out.push_back(std::move(t));
    }
    std::erase_if(out, [](const Term& t) { return t.coef == 0.0; });
    return out;
  }

  Poly add(const Poly& a, const Poly& b) {
    std::vector<Term> ts(a);
    ts.insert(ts.end(), b.begin(), b.end());
    return canon(std::move(ts));
  }

  static Poly scale(Poly p, double c, bool isInt) {
    for (Term& t : p) {
      t.coef *= c;
      t.isInt = t.isInt && isInt;
    }
    return p;
  }

  Term mulTerm(const Term& a, const Term& b) {
    Term t;
    t.coef = a.coef * b.coef;
    t.isInt = a.isInt && b.isInt;
    size_t i = 0, j = 0;
    while (i < a.f.size() || j < b.f.size()) {
      int c = i == a.f.size() ? 1 : j == b.f.size() ? -1 : cmpAtom(a.f[i].atom, b.f[j].atom);
      if (c < 0) {
        t.f.push_back(a.f[i++]);
      } else if (c > 0) {
        t.f.push_back(b.f[j++]);
      } else {
        int e = a.f[i].exp + b.f[j].exp;
        if (e != 0) t.f.push_back(Factor{a.f[i].atom, e});
        ++i, ++j;
      }
    }
    return t;
  }

  Poly mul(const Poly& a, const Poly& b) {
    budget(a.size() * b.size());
    std::vector<Term> ts;
    ts.reserve(a.size() * b.size());
    for (const Term& x : a) {
      for (const Term& y : b) ts.push_back(mulTerm(x, y));
    }
    return canon(std::move(ts));
  }

  static Term invert(const Term& t) {
    Term r;
    r.coef = 1.0 / t.coef;
    r.isInt = false;
    for (const Factor& f : t.f) r.f.push_back(Factor{f.atom, -f.exp});
    return r;
  }

  // The common factor of all terms: atoms present in every term with exponents of one sign
  // (the smallest magnitude), and a numeric factor (the sign when all are negative, times the
  // smallest magnitude when every other coefficient is an integer multiple of it).
  Term content(const Poly& p) {
    Term c;
    if (p.empty()) return c;
    for (const Factor& f0 : p[0].f) {
      int e = f0.exp;
      bool everywhere = true;
      for (size_t i = 1; i < p.size() && everywhere; ++i) {
        auto it = std::find_if(p[i].f.begin(), p[i].f.end(),
                               [&](const Factor& f) { return f.atom == f0.atom; });
        if (it == p[i].f.end() || (it->exp > 0) != (e > 0)) {
          everywhere = false;
        } else {
          e = e > 0 ? std::min(e, it->exp) : std::max(e, it->exp);
        }
      }
      if (everywhere) c.f.push_back(Factor{f0.atom, e});
    }
    bool allNeg = true, allInt = true;
    double least = INFINITY;
    for (const Term& t : p) {
      allNeg = allNeg && t.coef < 0;
      allInt = allInt && t.isInt;
      least = std::min(least, std::fabs(t.coef));
    }
    bool multiples = std::isfinite(least) && least > 0;
    for (const Term& t : p) {
      double q = std::fabs(t.coef) / least;
      multiples = multiples && q == std::nearbyint(q) && q * least == std::fabs(t.coef);
    }
    c.coef = (allNeg ? -1.0 : 1.0) * (multiples ? least : 1.0);
    c.isInt = allInt;
    return c;
  }

  // p divided by one of its factors (exact: exponents subtract, coefficients divide).
  Poly divideExact(const Poly& p, const Term& c) {
    Term inv = invert(c);
    Poly out;
    for (const Term& t : p) {
      Term q = mulTerm(t, inv);
      q.coef = t.coef / c.coef;
      q.isInt = t.isInt && c.isInt;
      out.push_back(std::move(q));
    }
    return canon(std::move(out));
  }

  // ---- normal form of a node
  const Poly& normalize(NodeId root) {
    for (NodeId n : topoOrder(g, {root})) {
      if (memo.count(n)) continue;
      Poly p = convert(n);
      memo.emplace(n, std::move(p));
    }
    return memo.at(root);
  }

  Poly convert(NodeId n) {
    const Node nd = g.node(n);  // copy: building grows the node vector
    switch (nd.op) {
      case Op::Const:
        return constant(nd.value, nd.isInt);
      case Op::Sym:
      case Op::Local:
      case Op::Ext:
        return atomPoly(n);
      case Op::Add:
        return add(memo.at(nd.a), memo.at(nd.b));
      case Op::Sub:
        return add(memo.at(nd.a), scale(memo.at(nd.b), -1, true));
      case Op::Neg:
        return scale(memo.at(nd.a), -1, true);
      case Op::Mul:
        return mul(memo.at(nd.a), memo.at(nd.b));
      case Op::Div:
        return divide(memo.at(nd.a), memo.at(nd.b));
      case Op::Pow:
        return power(memo.at(nd.a), memo.at(nd.b));
      default:
        return function(nd.op, nd.a, nd.b);
    }
  }

  static bool isConstant(const Poly& p) { return p.empty() || (p.size() == 1 && p[0].f.empty()); }
  static double valueOf(const Poly& p) { return p.empty() ? 0.0 : p[0].coef; }

  // a == k*b for a number k.
  static bool proportional(const Poly& a, const Poly& b, double& k) {
    if (a.size() != b.size() || a.empty()) return false;
    k = a[0].coef / b[0].coef;
    for (size_t i = 0; i < a.size(); ++i) {
      if (!(a[i].f == b[i].f)) return false;
      double want = k * b[i].coef;
      if (std::fabs(a[i].coef - want) > 1e-15 * std::fabs(want)) return false;
    }
    return true;
  }

  Poly divide(const Poly& a, const Poly& b0) {
    if (b0.empty()) return atomPoly(g.make(Op::Div, build(a), g.constant(0, true)));
    if (a.empty()) return {};
    Poly b = reduceTrig(b0);
    if (b.size() == 1) return mul(a, {invert(b[0])});
    Term c = content(b);
    c.coef = b[0].coef;  // the denominator's first coefficient becomes 1
    Poly q = divideExact(b, c);
    Poly ar = reduceTrig(a);
    double k;
    if (proportional(ar, q, k)) return {mulTerm(Term{k, false, {}}, invert(c))};
    Poly r = mul(ar, {invert(c)});
    return mul(r, atomPoly(build(q), -1));
  }

  Poly power(const Poly& base, const Poly& e) {
    if (isConstant(e)) {
      double k = valueOf(e);
      if (k == 0.0) return constant(1.0, false);
      bool integral = k == std::nearbyint(k) && std::fabs(k) <= 64;
      if (integral && base.empty()) {
        if (k > 0) return {};
      } else if (integral && base.size() == 1) {
        const Term& t = base[0];
        Term r;
        r.coef = std::pow(t.coef, k);
        r.isInt = false;
        for (const Factor& f : t.f) r.f.push_back(Factor{f.atom, f.exp * static_cast<int>(k)});
        if (r.coef == 0.0) return {};
        return {r};
      } else if (integral && k > 0 && k <= 4 && base.size() <= 8) {
        Poly r = base;
        for (int i = 1; i < static_cast<int>(k); ++i) r = mul(r, base);
        return r;
      } else if (integral) {
        Term c = content(base);
        c.coef = base[0].coef;
        Poly q = divideExact(base, c);
        Poly r = power({c}, e);
        return mul(r, atomPoly(build(q), static_cast<int>(k)));
      }
    }
    if (isConstant(base) && isConstant(e)) {
      return constant(std::pow(valueOf(base), valueOf(e)), false);
    }
    return atomPoly(g.make(Op::Pow, build(base), build(e)));
  }

  Poly function(Op op, NodeId a, NodeId b) {
    const OpInfo& info = opInfo(op);
    const Poly& pa = memo.at(a);
    if (info.arity == 2) {
      const Poly& pb = memo.at(b);
      if (isConstant(pa) && isConstant(pb)) {
        NodeId c = g.apply(op, g.constant(valueOf(pa)), g.constant(valueOf(pb)));
        return constant(g.node(c).value, false);
      }
      return atomPoly(g.make(op, build(pa), build(pb)));
    }
    if (isConstant(pa)) {
      NodeId c = g.apply(op, g.constant(valueOf(pa), pa.empty() || pa[0].isInt));
      if (g.isConst(c)) return constant(g.node(c).value, g.node(c).isInt);
    }
    Poly arg = pa;
    bool flip = false;
    if ((isOdd(op) || isEven(op)) && !arg.empty() && arg[0].coef < 0) {
      arg = scale(std::move(arg), -1, true);
      flip = isOdd(op);
    }
    NodeId atom = g.apply(op, build(arg));
    Poly r = g.isConst(atom) ? constant(g.node(atom).value, g.node(atom).isInt) : atomPoly(atom);
    return flip ? scale(std::move(r), -1, true) : r;
  }

  // ---- Pythagorean identities
  // s^k (k >= 2) replaced by s^(k mod 2) * (base + sign*c^2)^(k div 2) in every term.
  Poly replaceSquares(const Poly& p, NodeId s, NodeId c, double base, double sign) {
    Poly repl = canon({Term{base, true, {}}, Term{sign, true, {Factor{c, 2}}}});
    std::vector<Term> out;
    for (const Term& t : p) {
      auto it = std::find_if(t.f.begin(), t.f.end(), [&](const Factor& f) { return f.atom == s; });
      if (it == t.f.end() || it->exp < 2) {
        out.push_back(t);
        continue;
      }
      int k = it->exp;
      Term rest = t;
      rest.f.erase(rest.f.begin() + (it - t.f.begin()));
      if (k % 2) rest = mulTerm(rest, Term{1, true, {Factor{s, 1}}});
      Poly part = {rest};
      for (int i = 0; i < k / 2; ++i) part = mul(part, repl);
      out.insert(out.end(), part.begin(), part.end());
      budget(out.size());
    }
    return canon(std::move(out));
  }

  static size_t cost(const Poly& p) {
    size_t c = 0;
    for (const Term& t : p) {
      for (const Factor& f : t.f) c += static_cast<size_t>(std::abs(f.exp));
    }
    return p.size() * 1000 + c;
  }

  Poly reduceTrig(Poly p) {
    for (int pass = 0; pass < 4; ++pass) {
      // Angles with a squared sine or cosine (circular or hyperbolic).
      std::vector<std::pair<NodeId, NodeId>> pairs;  // (sin-like, cos-like)
      std::unordered_set<NodeId> seen;
      for (const Term& t : p) {
        for (const Factor& f : t.f) {
          if (f.exp < 2) continue;
          const Node& nd = g.node(f.atom);
          Op partner = nd.op == Op::Sin    ? Op::Cos
                       : nd.op == Op::Cos  ? Op::Sin
                       : nd.op == Op::Sinh ? Op::Cosh
                       : nd.op == Op::Cosh ? Op::Sinh
                                           : Op::Count;
          if (partner == Op::Count) continue;
          NodeId other = g.make(partner, nd.a);
          bool sinLike = nd.op == Op::Sin || nd.op == Op::Sinh;
          NodeId s = sinLike ? f.atom : other, c = sinLike ? other : f.atom;
          if (seen.insert(s).second) pairs.push_back({s, c});
        }
      }
      if (pairs.empty()) return p;
      std::sort(pairs.begin(), pairs.end(),
                [&](const auto& x, const auto& y) { return cmpAtom(x.first, y.first) < 0; });
      bool changed = false;
      for (auto [s, c] : pairs) {
        bool hyper = g.node(s).op == Op::Sinh;
        // sin^2 = 1 - cos^2, cos^2 = 1 - sin^2; sinh^2 = cosh^2 - 1, cosh^2 = 1 + sinh^2.
        Poly a = hyper ? replaceSquares(p, s, c, -1, 1) : replaceSquares(p, s, c, 1, -1);
        Poly b = hyper ? replaceSquares(p, c, s, 1, 1) : replaceSquares(p, c, s, 1, -1);
        size_t cp = cost(p), ca = cost(a), cb = cost(b);
        if (ca < cp && ca <= cb) {
          p = std::move(a);
          changed = true;
        } else if (cb < cp) {
          p = std::move(b);
          changed = true;
        }
      }
      if (!changed) break;
    }
    return p;
  }

  // ---- rebuilding: (node of the magnitude, negative?)
  struct Signed {
    NodeId node;
    bool neg;
  };

  NodeId powerNode(NodeId atom, int e) {
    return e == 1 ? atom : g.make(Op::Pow, atom, g.constant(e, true));
  }

  NodeId product(const std::vector<NodeId>& fs) {
    NodeId r = kNoNode;
    for (NodeId f : fs) r = r == kNoNode ? f : g.make(Op::Mul, r, f);
    return r;
  }

  Signed buildTerm(const Term& t) {
    std::vector<NodeId> num, den;
    double c = std::fabs(t.coef);
    bool intCoef = t.isInt && c == std::nearbyint(c);
    double recip = 1.0 / c;
    bool divideBy =
        !intCoef && c != 1.0 && recip == std::nearbyint(recip) && recip <= 1e6 && 1.0 / recip == c;
    if (c != 1.0 && !divideBy) num.push_back(g.constant(c, intCoef));
    if (divideBy) den.push_back(g.constant(recip, true));
    for (const Factor& f : t.f)
      (f.exp > 0 ? num : den).push_back(powerNode(f.atom, std::abs(f.exp)));
    NodeId n = num.empty() ? g.constant(1, t.isInt && den.empty()) : product(num);
    if (!den.empty()) n = g.make(Op::Div, n, product(den));
    return {n, t.coef < 0};
  }

  static int degree(const Term& t) {
    int d = 0;
    for (const Factor& f : t.f) d += f.exp > 0 ? f.exp : 0;
    return d;
  }

  Signed sumOf(std::vector<Signed> parts) {
    // A positive summand first, so that the sum does not start with a minus.
    auto first = std::find_if(parts.begin(), parts.end(), [](const Signed& s) { return !s.neg; });
    if (first == parts.end()) {
      for (Signed& s : parts) s.neg = false;
      Signed r = sumOf(std::move(parts));
      return {r.node, true};
    }
    std::rotate(parts.begin(), first, first + 1);
    NodeId r = parts[0].node;
    for (size_t i = 1; i < parts.size(); ++i)
      r = g.make(parts[i].neg ? Op::Sub : Op::Add, r, parts[i].node);
    return {r, false};
  }

  Signed buildSigned(const Poly& p) {
    if (p.empty()) return {g.constant(0, true), false};
    if (p.size() == 1) return buildTerm(p[0]);
    // Over a common denominator: the largest negative power of each atom among the terms.
    Term den;
    for (const Term& t : p) {
      for (const Factor& f : t.f) {
        if (f.exp >= 0) continue;
        auto it = std::find_if(den.f.begin(), den.f.end(),
                               [&](const Factor& d) { return d.atom == f.atom; });
        if (it == den.f.end()) {
          den.f.push_back(Factor{f.atom, -f.exp});
        } else {
          it->exp = std::max(it->exp, -f.exp);
        }
      }
    }
    if (!den.f.empty()) {
      std::sort(den.f.begin(), den.f.end(),
                [&](const Factor& x, const Factor& y) { return cmpAtom(x.atom, y.atom) < 0; });
      Poly num;
      for (const Term& t : p) num.push_back(mulTerm(t, den));
      Signed ns = buildSigned(canon(std::move(num)));
      Signed ds = buildTerm(den);
      return {g.make(Op::Div, ns.node, ds.node), ns.neg};
    }
    Term c = content(p);
    if (!c.f.empty() || c.coef != 1.0) {
      Signed inner = buildSigned(divideExact(p, c));
      Term mag = c;
      mag.coef = std::fabs(c.coef);
      std::vector<NodeId> fs;
      Signed head = buildTerm(mag);
      NodeId node;
      if (g.node(head.node).op == Op::Div) {
        // c = num/den: num*(inner)/den
        const Node& h = g.node(head.node);
        NodeId num = g.isConst(h.a, 1.0) ? inner.node : g.make(Op::Mul, h.a, inner.node);
        node = g.make(Op::Div, num, h.b);
      } else if (g.isConst(head.node, 1.0)) {
        node = inner.node;  // the content is -1: only the sign moves out
      } else {
        node = g.make(Op::Mul, head.node, inner.node);
      }
      return {node, (c.coef < 0) != inner.neg};
    }
    // Horner: factor the group of terms sharing the most valuable common monomial.
    NodeId best = kNoNode;
    long bestScore = 0;
    std::vector<NodeId> atoms;
    for (const Term& t : p) {
      for (const Factor& f : t.f) {
        if (f.exp > 0) atoms.push_back(f.atom);
      }
    }
    std::sort(atoms.begin(), atoms.end());
    atoms.erase(std::unique(atoms.begin(), atoms.end()), atoms.end());
    for (NodeId a : atoms) {
      Poly group;
      for (const Term& t : p) {
        for (const Factor& f : t.f) {
          if (f.atom == a && f.exp > 0) group.push_back(t);
        }
      }
      if (group.size() < 2) continue;
      Term gc = content(group);
      long score = static_cast<long>(group.size() - 1) * degree(gc);
      if (score > bestScore || (score == bestScore && best != kNoNode && cmpAtom(a, best) < 0)) {
        best = a;
        bestScore = score;
      }
    }
    if (best == kNoNode) {
      std::vector<Signed> parts;
      for (const Term& t : p) parts.push_back(buildTerm(t));
      return sumOf(std::move(parts));
    }
    Poly group, rest;
    for (const Term& t : p) {
      bool has = std::any_of(t.f.begin(), t.f.end(),
                             [&](const Factor& f) { return f.atom == best && f.exp > 0; });
      (has ? group : rest).push_back(t);
    }
    std::vector<Signed> parts;
    bool groupFirst = rest.empty() || cmpMono(group[0].f, rest[0].f) <= 0;
    Signed gs = buildSigned(group);
    Signed rs = buildSigned(rest);
    if (groupFirst) {
      parts = {gs, rs};
    } else {
      parts = {rs, gs};
    }
    return sumOf(std::move(parts));
  }

  NodeId build(const Poly& p) {
    Signed s = buildSigned(reduceTrig(p));
    return s.neg ? g.make(Op::Neg, s.node) : s.node;
  }
};

Simplifier::Simplifier(Graph& g, size_t maxTerms) : impl_(new Impl(g, maxTerms)) {}

Simplifier::~Simplifier() {
  delete impl_;
}

NodeId Simplifier::simplify(NodeId root) {
  if (impl_->g.overflowed()) return root;
  impl_->work = 0;
  try {
    Poly p = impl_->normalize(root);
    NodeId r = impl_->build(p);
    return impl_->g.overflowed() ? root : r;
  } catch (const TooLarge&) {
    impl_->memo.clear();
    return root;
  }
}

SymVal Simplifier::simplify(const SymVal& v) {
  if (!v.isVec) return SymVal::scalar(simplify(v.node));
  std::vector<SymVal> elems;
  for (const SymVal& e : v.elems) elems.push_back(simplify(e));
  return SymVal::vec(std::move(elems));
}

size_t operationCount(const Graph& g, const std::vector<NodeId>& roots) {
  size_t n = 0;
  for (NodeId id : topoOrder(g, roots)) {
    const Node& nd = g.node(id);
    if (opInfo(nd.op).arity > 0) ++n;
  }
  return n;
}

}  // namespace acumen::sym
