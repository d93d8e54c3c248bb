// Printers of DAG nodes in Acumen and LaTeX notation, and the shared definitions of derive.
#include "core/sym/present.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/sym/emit.h"
#include "core/sym/simplify.h"

namespace acumen::sym {

namespace {

bool isDigits(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

const std::set<std::string>& greek() {
  static const std::set<std::string> kGreek = {
      "alpha", "beta",  "gamma",   "delta",    "epsilon",   "zeta",  "eta",     "theta",
      "iota",  "kappa", "lambda",  "mu",       "nu",        "xi",    "pi",      "rho",
      "sigma", "tau",   "upsilon", "phi",      "chi",       "psi",   "omega",   "Gamma",
      "Delta", "Theta", "Lambda",  "Xi",       "Pi",        "Sigma", "Upsilon", "Phi",
      "Psi",   "Omega", "varphi",  "vartheta", "varepsilon"};
  return kGreek;
}

std::string latexWord(const std::string& w) {
  if (greek().count(w)) return "\\" + w;
  if (w.size() <= 1) return w;
  std::string out;
  for (char c : w) out += c == '_' ? std::string("\\_") : std::string(1, c);
  return "\\mathrm{" + out + "}";
}

std::string number(double v, Notation nt) {
  if (v == std::nearbyint(v) && std::fabs(v) < 1e15) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  std::string s = formatNumber(v, false);
  if (nt == Notation::Acumen) return s;
  size_t e = s.find('e');
  if (e == std::string::npos) return s;
  int exp = std::stoi(s.substr(e + 1));
  return s.substr(0, e) + " \\cdot 10^{" + std::to_string(exp) + "}";
}

std::string latexFunction(Op op) {
  switch (op) {
    case Op::Sin:
      return "\\sin";
    case Op::Cos:
      return "\\cos";
    case Op::Tan:
      return "\\tan";
    case Op::Asin:
      return "\\arcsin";
    case Op::Acos:
      return "\\arccos";
    case Op::Atan:
      return "\\arctan";
    case Op::Sinh:
      return "\\sinh";
    case Op::Cosh:
      return "\\cosh";
    case Op::Tanh:
      return "\\tanh";
    case Op::Exp:
      return "\\exp";
    case Op::Log:
      return "\\ln";
    case Op::Log10:
      return "\\log_{10}";
    case Op::Signum:
      return "\\operatorname{sgn}";
    default:
      return std::string("\\operatorname{") + opInfo(op).name + "}";
  }
}

bool trigLike(Op op) {
  return op == Op::Sin || op == Op::Cos || op == Op::Tan || op == Op::Sinh || op == Op::Cosh ||
         op == Op::Tanh;
}

class Printer {
 public:
  Printer(const Graph& g, Notation nt, const std::unordered_map<NodeId, std::string>* names)
      : g_(g), nt_(nt), names_(names) {}

  std::string print(NodeId n) { return body(n); }

 private:
  bool latex() const { return nt_ == Notation::Latex; }

  const std::string* named(NodeId n) const {
    if (!names_) return nullptr;
    auto it = names_->find(n);
    return it == names_->end() ? nullptr : &it->second;
  }

  // -1*u (how the normal form rebuilds a negated sum) is printed as -u.
  bool minusOne(const Node& nd) const { return nd.op == Op::Mul && g_.isConst(nd.a, -1.0); }

  // Binding strength (3.4); a LaTeX fraction is atomic.
  int level(NodeId n) const {
    if (named(n)) return 16;
    const Node& nd = g_.node(n);
    switch (nd.op) {
      case Op::Add:
      case Op::Sub:
        return 10;
      case Op::Mul:
        return minusOne(nd) ? 14 : 11;
      case Op::Div:
        return latex() ? 16 : 11;
      case Op::Pow:
        return 12;
      case Op::Neg:
        return 14;
      case Op::Const:
        return nd.value < 0 ? 14 : 16;
      default:
        return 16;
    }
  }

  std::string paren(const std::string& s) const {
    return latex() ? "\\left(" + s + "\\right)" : "(" + s + ")";
  }

  // An operand that must bind at least as tightly as `need`; a negation on the right of a
  // binary operator is parenthesised too.
  std::string operand(NodeId n, int need, bool right) {
    int l = level(n);
    bool wrap = l < need || (right && l == 14);
    std::string s = body(n);
    return wrap ? paren(s) : s;
  }

  std::string negation(NodeId a) {
    int l = level(a);
    bool wrap = l < 11 || g_.node(a).op == Op::Pow || l == 14;
    std::string s = body(a);
    return "-" + (wrap ? paren(s) : s);
  }

  std::string body(NodeId n) {
    if (const std::string* nm = named(n)) return latex() ? latexWord(*nm) : *nm;
    const Node& nd = g_.node(n);
    switch (nd.op) {
      case Op::Const:
        return number(nd.value, nt_);
      case Op::Sym: {
        const Symbol& s = g_.symbolInfo(n);
        if (latex()) return latexName(s.name, s.index);
        return s.index < 0 ? s.name.str() : s.name.str() + "(" + std::to_string(s.index) + ")";
      }
      case Op::Local:
        return latex() ? latexWord(g_.localName(n)) : g_.localName(n);
      case Op::Ext: {
        EmitOptions eo;
        eo.share = false;
        std::string s = printExpr(*emitExpr(g_, SymVal::scalar(n), eo));
        return latex() ? "\\texttt{" + s + "}" : s;
      }
      case Op::Add:
      case Op::Sub:
        return operand(nd.a, 10, false) + (nd.op == Op::Add ? " + " : " - ") +
               operand(nd.b, 11, true);
      case Op::Mul: {
        if (minusOne(nd)) return negation(nd.b);
        std::string a = operand(nd.a, 11, false), b = operand(nd.b, 12, true);
        if (!latex()) return a + "*" + b;
        bool digit = !b.empty() && (std::isdigit(static_cast<unsigned char>(b[0])) != 0);
        return a + (digit ? " \\cdot " : " ") + b;
      }
      case Op::Div:
        if (latex()) return "\\frac{" + body(nd.a) + "}{" + body(nd.b) + "}";
        return operand(nd.a, 11, false) + "/" + operand(nd.b, 12, true);
      case Op::Pow: {
        if (latex()) {
          std::string e = body(nd.b);
          const Node& base = g_.node(nd.a);
          if (!named(nd.a) && trigLike(base.op)) {
            return latexFunction(base.op) + "^{" + e + "}(" + body(base.a) + ")";
          }
          return operand(nd.a, 15, false) + "^{" + e + "}";
        }
        return operand(nd.a, 15, false) + "^" + operand(nd.b, 15, true);
      }
      case Op::Neg:
        return negation(nd.a);
      default: {
        const OpInfo& info = opInfo(nd.op);
        if (latex()) {
          if (nd.op == Op::Sqrt) return "\\sqrt{" + body(nd.a) + "}";
          if (nd.op == Op::Cbrt) return "\\sqrt[3]{" + body(nd.a) + "}";
          if (nd.op == Op::Abs) return "\\left|" + body(nd.a) + "\\right|";
          std::string args = body(nd.a);
          if (info.arity == 2) args += ", " + body(nd.b);
          return latexFunction(nd.op) + "(" + args + ")";
        }
        std::string s = std::string(info.name) + "(" + body(nd.a);
        if (info.arity == 2) s += ", " + body(nd.b);
        return s + ")";
      }
    }
  }

  const Graph& g_;
  Notation nt_;
  const std::unordered_map<NodeId, std::string>* names_;
};

// Operations in the tree of `n` (shared nodes counted at every occurrence).
double treeCost(const Graph& g, NodeId n, std::unordered_map<NodeId, double>& memo) {
  auto it = memo.find(n);
  if (it != memo.end()) return it->second;
  const Node& nd = g.node(n);
  int arity = nd.op == Op::Ext ? 0 : opInfo(nd.op).arity;
  double c = arity == 0 ? 0 : 1;
  if (arity >= 1) c += treeCost(g, nd.a, memo);
  if (arity == 2) c += treeCost(g, nd.b, memo);
  return memo[n] = c;
}

std::string symbolWord(const Graph& g, NodeId s) {
  const Symbol& sym = g.symbolInfo(s);
  std::string w = sym.name.id + std::string(static_cast<size_t>(sym.name.primes), 'd');
  if (sym.index >= 0) w += std::to_string(sym.index);
  return w;
}

// Names of the shared subexpressions: function calls are named after the function and the
// symbols of their argument (cos_t1_t2), other sums and quotients w1, w2, ...
std::vector<std::pair<NodeId, std::string>> chooseDefinitions(const Graph& g,
                                                              const std::vector<NodeId>& roots) {
  std::vector<NodeId> order = topoOrder(g, roots);
  std::set<NodeId> rootSet(roots.begin(), roots.end());
  std::set<std::string> taken;
  for (NodeId n : order) {
    if (g.node(n).op == Op::Sym) taken.insert(g.symbolInfo(n).name.id);
  }
  std::unordered_map<NodeId, double> occ, cost;
  for (NodeId r : roots) occ[r] += 1;
  std::set<NodeId> chosen;
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    NodeId n = *it;
    const Node& nd = g.node(n);
    if (nd.op == Op::Ext) continue;
    int arity = opInfo(nd.op).arity;
    if (arity == 0) continue;
    double c = treeCost(g, n, cost), o = occ[n];
    bool candidate = nd.op != Op::Mul && nd.op != Op::Pow && nd.op != Op::Neg;
    bool name = candidate && !rootSet.count(n) && c >= 2 && (o - 1) * c >= 2;
    if (name) chosen.insert(n);
    double pass = name ? 1 : o;
    if (arity >= 1) occ[nd.a] += pass;
    if (arity == 2) occ[nd.b] += pass;
  }
  std::vector<std::pair<NodeId, std::string>> out;
  int counter = 0;
  for (NodeId n : order) {  // children first
    if (!chosen.count(n)) continue;
    const Node& nd = g.node(n);
    std::string name;
    if (opInfo(nd.op).isFunction) {
      name = opInfo(nd.op).name;
      std::vector<std::string> words;
      for (NodeId s : symbolsIn(g, n)) words.push_back(symbolWord(g, s));
      std::sort(words.begin(), words.end());
      for (const std::string& w : words) name += "_" + w;
    } else {
      name = "w" + std::to_string(++counter);
    }
    std::string base = name;
    for (int k = 2; taken.count(name); ++k) name = base + "_" + std::to_string(k);
    taken.insert(name);
    out.push_back({n, name});
  }
  return out;
}

// The roots present() prints with these options.
std::vector<NodeId> printedRoots(const DerivedSystem& d, const PresentOptions& options) {
  std::vector<NodeId> roots;
  if (options.matrix) {
    roots.insert(roots.end(), d.mass.begin(), d.mass.end());
    roots.insert(roots.end(), d.forcing.begin(), d.forcing.end());
    roots.insert(roots.end(), d.constraints.begin(), d.constraints.end());
  }
  if (options.solved) roots.insert(roots.end(), d.accel.begin(), d.accel.end());
  return roots;
}

// Operations of `n` written out as an operand, a named node being a leaf.
double namedTreeCost(const Graph& g, NodeId n, const std::set<NodeId>& named,
                     std::unordered_map<NodeId, double>& memo) {
  if (named.count(n)) return 0;
  auto it = memo.find(n);
  if (it != memo.end()) return it->second;
  const Node& nd = g.node(n);
  int arity = nd.op == Op::Ext ? 0 : opInfo(nd.op).arity;
  double c = arity == 0 ? 0 : 1;
  if (arity >= 1) c += namedTreeCost(g, nd.a, named, memo);
  if (arity == 2) c += namedTreeCost(g, nd.b, named, memo);
  return memo[n] = c;
}

std::string header(const DerivedSystem& d, const std::string& where) {
  std::string s = "class " + d.className + ", " + where + ": ";
  Blocks b(d);
  if (b.m > 0) {
    s += std::to_string(b.n) + (b.n == 1 ? " coordinate" : " coordinates") + " and " +
         std::to_string(b.m) + (b.m == 1 ? " constraint" : " constraints") + ", unknowns";
    for (size_t j = 0; j < b.N; ++j) s += (j ? ", " : " ") + d.unknowns[j].str();
    std::string w2 = formatNumber(2 * kBaumgarteRate, true),
                ww = formatNumber(kBaumgarteRate * kBaumgarteRate, true);
    return s +
           ":\n//   M(q) q'' + J(q)^T lambda = f(q, q'),  J(q) q'' = gamma(q, q') = -J' q'  (J = "
           "dc/dq;\n" +
           "//   the engine adds the Baumgarte terms -" + w2 + " J q' - " + ww +
           " c to gamma, so that " + "c'' + " + w2 + " c' + " + ww + " c = 0)";
  }
  size_t n = d.unknowns.size();
  s += std::to_string(n) + (n == 1 ? " equation" : " equations") + " linear in";
  for (size_t j = 0; j < n; ++j) s += (j ? ", " : " ") + d.unknowns[j].str();
  return s + (d.lagrange ? ", M(q) q'' = f(q, q')" : ", M u = f");
}

void printMatrix(std::ostream& os, const std::string& name,
                 const std::vector<std::vector<std::string>>& rows) {
  os << name << " = [";
  std::string indent(name.size() + 4, ' ');
  for (size_t i = 0; i < rows.size(); ++i) {
    os << (i ? ",\n" + indent + "[" : "[");
    for (size_t j = 0; j < rows[i].size(); ++j) os << (j ? ", " : "") << rows[i][j];
    os << "]";
  }
  os << "];\n";
}

void printVector(std::ostream& os, const std::string& name, const std::vector<std::string>& v,
                 size_t i0, size_t i1, bool last) {
  os << name << " = [";
  std::string indent(name.size() + 4, ' ');
  for (size_t i = i0; i < i1; ++i) os << (i > i0 ? ",\n" + indent : "") << v[i];
  os << "]" << (last ? "" : ";") << "\n";
}

std::string acumenListing(const DerivedSystem& d, const std::string& where,
                          const PresentOptions& po) {
  SystemText t = present(d, po);
  Blocks b(d);
  size_t n = d.unknowns.size();
  bool solvedToo = po.solved && !t.accel.empty();
  std::ostringstream os;
  os << "// " << header(d, where) << "\n";
  for (const Definition& def : t.definitions) os << def.name << " = " << def.text << ";\n";
  if (po.matrix) {
    if (b.m > 0) printVector(os, "c", t.constraints, 0, b.m, false);
    printMatrix(os, "M", b.sub(t.mass, 0, b.n, 0, b.n));
    if (b.m > 0) printMatrix(os, "J", b.sub(t.mass, b.n, b.N, 0, b.n));
    printVector(os, "f", t.forcing, 0, b.n, b.m == 0 && !solvedToo);
    if (b.m > 0) printVector(os, "gamma", t.forcing, b.n, b.N, !solvedToo);
  }
  if (solvedToo) {
    if (po.matrix) os << "// solved:\n";
    for (size_t j = 0; j < n; ++j)
      os << t.unknowns[j] << " = " << t.accel[j] << (j + 1 < n ? ";" : "") << "\n";
  } else if (po.solved && !po.matrix) {
    os << "// " << n << " unknowns: no closed form printed (a coupled block of more than 3)\n";
  }
  return os.str();
}

std::string latexMatrix(const std::vector<std::vector<std::string>>& rows) {
  std::string m = "\\begin{pmatrix} ";
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i) m += " \\\\ ";
    for (size_t j = 0; j < rows[i].size(); ++j) m += (j ? " & " : "") + rows[i][j];
  }
  return m + " \\end{pmatrix}";
}

std::vector<std::vector<std::string>> column(const std::vector<std::string>& v, size_t i0,
                                             size_t i1) {
  std::vector<std::vector<std::string>> out;
  for (size_t i = i0; i < i1; ++i) out.push_back({v[i]});
  return out;
}

std::string latexListing(const DerivedSystem& d, const std::string& where,
                         const PresentOptions& po) {
  SystemText t = present(d, po);
  Blocks b(d);
  std::string h = header(d, where);
  for (size_t p = h.find('\n'); p != std::string::npos; p = h.find('\n', p + 1))
    h.replace(p, 3, "\n% ");
  std::ostringstream os;
  os << "% " << h << "\n\\begin{align*}\n";
  std::vector<std::string> lines;
  for (const Definition& def : t.definitions)
    lines.push_back(latexWord(def.name) + " &= " + def.text);
  if (po.matrix) {
    if (b.m > 0) lines.push_back("c &= " + latexMatrix(column(t.constraints, 0, b.m)) + " = 0");
    lines.push_back("M &= " + latexMatrix(b.sub(t.mass, 0, b.n, 0, b.n)));
    if (b.m > 0) lines.push_back("J &= " + latexMatrix(b.sub(t.mass, b.n, b.N, 0, b.n)));
    lines.push_back("f &= " + latexMatrix(column(t.forcing, 0, b.n)));
    if (b.m > 0) lines.push_back("\\gamma &= " + latexMatrix(column(t.forcing, b.n, b.N)));
  }
  if (po.solved) {
    for (size_t j = 0; j < t.accel.size(); ++j)
      lines.push_back(t.unknowns[j] + " &= " + t.accel[j]);
  }
  for (size_t k = 0; k < lines.size(); ++k)
    os << "  " << lines[k] << (k + 1 < lines.size() ? " \\\\" : "") << "\n";
  os << "\\end{align*}\n";
  return os.str();
}

}  // namespace

std::string latexName(const Name& name, int index) {
  std::string base = name.id, sub;
  size_t us = base.find('_');
  if (us != std::string::npos && us > 0) {
    sub = base.substr(us + 1);
    base = base.substr(0, us);
  } else {
    size_t d = base.size();
    while (d > 1 && std::isdigit(static_cast<unsigned char>(base[d - 1]))) --d;
    sub = base.substr(d);
    base = base.substr(0, d);
  }
  std::string tex = latexWord(base);
  switch (name.primes) {
    case 0:
      break;
    case 1:
      tex = "\\dot{" + tex + "}";
      break;
    case 2:
      tex = "\\ddot{" + tex + "}";
      break;
    case 3:
      tex = "\\dddot{" + tex + "}";
      break;
    default:
      tex += "^{(" + std::to_string(name.primes) + ")}";
  }
  std::string subTex = sub.empty() ? "" : isDigits(sub) ? sub : latexWord(sub);
  if (index >= 0) subTex += (subTex.empty() ? "" : ",") + std::to_string(index);
  return subTex.empty() ? tex : tex + "_{" + subTex + "}";
}

std::string formatNode(const Graph& g, NodeId n, Notation notation) {
  return Printer(g, notation, nullptr).print(n);
}

SystemText present(const DerivedSystem& d, const PresentOptions& options) {
  SystemText out;
  for (const Name& u : d.unknowns) {
    out.unknowns.push_back(options.notation == Notation::Latex ? latexName(u) : u.str());
  }
  if (!d.graph) return out;
  const Graph& g = *d.graph;
  std::vector<NodeId> roots = printedRoots(d, options);
  std::unordered_map<NodeId, std::string> names;
  if (options.share) {
    for (auto& [n, name] : chooseDefinitions(g, roots)) {
      // Printed with the definitions chosen so far (those of its own subexpressions).
      out.definitions.push_back(Definition{name, Printer(g, options.notation, &names).print(n)});
      names[n] = name;
    }
  }
  Printer p(g, options.notation, &names);
  if (options.matrix) {
    for (NodeId n : d.mass) out.mass.push_back(p.print(n));
    for (NodeId n : d.forcing) out.forcing.push_back(p.print(n));
    for (NodeId n : d.constraints) out.constraints.push_back(p.print(n));
  }
  if (options.solved) {
    for (NodeId n : d.accel) out.accel.push_back(p.print(n));
  }
  return out;
}

double printedOperations(const DerivedSystem& d, const PresentOptions& options) {
  if (!d.graph) return 0;
  const Graph& g = *d.graph;
  std::vector<NodeId> roots = printedRoots(d, options);
  std::set<NodeId> named;
  std::unordered_map<NodeId, double> memo;
  double total = 0;
  if (options.share) {
    for (auto& [n, name] : chooseDefinitions(g, roots)) named.insert(n);
    for (NodeId n : named) {  // each definition's right side, written once
      const Node& nd = g.node(n);
      int arity = nd.op == Op::Ext ? 0 : opInfo(nd.op).arity;
      total += arity == 0 ? 0 : 1;
      if (arity >= 1) total += namedTreeCost(g, nd.a, named, memo);
      if (arity == 2) total += namedTreeCost(g, nd.b, named, memo);
    }
  }
  for (NodeId r : roots) total += namedTreeCost(g, r, named, memo);
  return total;
}

std::string listing(const DerivedSystem& d, const std::string& where,
                    const PresentOptions& options) {
  return options.notation == Notation::Latex ? latexListing(d, where, options)
                                             : acumenListing(d, where, options);
}

}  // namespace acumen::sym
