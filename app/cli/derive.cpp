// acumen-cli derive FILE: runs the symbolic pass (spec 14.3) and prints, for every `implicit`
// and `lagrange` statement, the derived system M u = f (for lagrange M(q) q'' = f(q, q')),
// simplified, and the solved unknowns where every coupled block of M has at most three; in
// Acumen notation with shared subexpressions as named definitions, as LaTeX (--latex) or as
// JSON strings for tools (--json). With `subject to` the system is shown as its blocks M, J,
// f and gamma (M q'' + J^T lambda = f, J q'' = gamma). The text comes from core/sym/present.h.
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"
#include "core/sym/emit.h"
#include "core/sym/expand.h"
#include "core/sym/expr.h"
#include "core/sym/present.h"

namespace acumen::cli {
namespace {

constexpr const char* kDeriveHelp =
    "Usage: acumen-cli derive [OPTIONS] FILE\n"
    "\n"
    "Prints the equations that the symbolic pass derives from each 'implicit' and 'lagrange'\n"
    "statement of an Acumen model (spec 14.3), simplified: the mass matrix M and the forcing\n"
    "vector f of M u = f (for lagrange M(q) q'' = f(q, q')) and the solved unknowns u = M^-1 f\n"
    "when no coupled block of M has more than three. Subexpressions that occur more than once\n"
    "are printed once as named definitions. With 'subject to' constraints c(q) = 0 the system\n"
    "is M q'' + J^T lambda = f, J q'' = gamma (J = dc/dq, Baumgarte-stabilised gamma), printed\n"
    "as c, M, J, f and gamma; the multipliers lambda1.. are fields of the class.\n"
    "\n"
    "Options:\n"
    "  --matrix     print only M and f, not the solved form\n"
    "  --solved     print only the solved form\n"
    "  --latex      print LaTeX (amsmath: align*, pmatrix) instead of Acumen notation\n"
    "  --json       print JSON: per system the class, position, unknowns, and M, f and the\n"
    "               solved form as strings in Acumen notation (written out in full)\n"
    "  --no-share   write shared subexpressions out in full instead of naming them\n"
    "  --help       show this help\n"
    "\n"
    "Exit status: 0 ok, 1 error in the model, 2 usage error.\n";

struct Format {
  bool matrix = true, solved = true, latex = false, json = false, share = true;
};

// The blocks of a derived system: for `subject to`, A = [[M, J^T], [J, 0]] and the right
// side [f; gamma] are shown as M, J, f and gamma (the J^T block is J transposed).
struct Blocks {
  size_t N = 0, n = 0, m = 0;  // all unknowns, coordinates, constraints
  explicit Blocks(const sym::DerivedSystem& d)
      : N(d.unknowns.size()),
        n(d.unknowns.size() - d.constraints.size()),
        m(d.constraints.size()) {}
  // Rows [r0, r1) and columns [c0, c1) of the row-major N*N strings.
  std::vector<std::vector<std::string>> sub(const std::vector<std::string>& a, size_t r0, size_t r1,
                                            size_t c0, size_t c1) const {
    std::vector<std::vector<std::string>> out;
    for (size_t i = r0; i < r1; ++i) {
      out.emplace_back(a.begin() + static_cast<long>(i * N + c0),
                       a.begin() + static_cast<long>(i * N + c1));
    }
    return out;
  }
};

std::string header(const SourceFile& src, const sym::DerivedSystem& d) {
  LineCol lc = src.lineCol(d.range.begin);
  std::string s = "class " + d.className + ", " + src.name() + ":" + std::to_string(lc.line) + ":" +
                  std::to_string(lc.column) + ": ";
  Blocks b(d);
  if (b.m > 0) {
    s += std::to_string(b.n) + (b.n == 1 ? " coordinate" : " coordinates") + " and " +
         std::to_string(b.m) + (b.m == 1 ? " constraint" : " constraints") + ", unknowns";
    for (size_t j = 0; j < b.N; ++j) s += (j ? ", " : " ") + d.unknowns[j].str();
    std::string w2 = sym::formatNumber(2 * sym::kBaumgarteRate, true),
                ww = sym::formatNumber(sym::kBaumgarteRate * sym::kBaumgarteRate, true);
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

void printMatrix(const std::string& name, const std::vector<std::vector<std::string>>& rows) {
  std::cout << name << " = [";
  std::string indent(name.size() + 4, ' ');
  for (size_t i = 0; i < rows.size(); ++i) {
    std::cout << (i ? ",\n" + indent + "[" : "[");
    for (size_t j = 0; j < rows[i].size(); ++j) std::cout << (j ? ", " : "") << rows[i][j];
    std::cout << "]";
  }
  std::cout << "];\n";
}

void printVector(const std::string& name, const std::vector<std::string>& v, size_t i0, size_t i1,
                 bool last) {
  std::cout << name << " = [";
  std::string indent(name.size() + 4, ' ');
  for (size_t i = i0; i < i1; ++i) std::cout << (i > i0 ? ",\n" + indent : "") << v[i];
  std::cout << "]" << (last ? "" : ";") << "\n";
}

void printAcumen(const SourceFile& src, const sym::DerivedSystem& d, const Format& f) {
  sym::PresentOptions po;
  po.share = f.share;
  po.matrix = f.matrix;
  po.solved = f.solved;
  sym::SystemText t = sym::present(d, po);
  Blocks b(d);
  size_t n = d.unknowns.size();
  bool solvedToo = f.solved && !t.accel.empty();
  std::cout << "// " << header(src, d) << "\n";
  for (const sym::Definition& def : t.definitions)
    std::cout << def.name << " = " << def.text << ";\n";
  if (f.matrix) {
    if (b.m > 0) printVector("c", t.constraints, 0, b.m, false);
    printMatrix("M", b.sub(t.mass, 0, b.n, 0, b.n));
    if (b.m > 0) printMatrix("J", b.sub(t.mass, b.n, b.N, 0, b.n));
    printVector("f", t.forcing, 0, b.n, b.m == 0 && !solvedToo);
    if (b.m > 0) printVector("gamma", t.forcing, b.n, b.N, !solvedToo);
  }
  if (solvedToo) {
    if (f.matrix) std::cout << "// solved:\n";
    for (size_t j = 0; j < n; ++j)
      std::cout << t.unknowns[j] << " = " << t.accel[j] << (j + 1 < n ? ";" : "") << "\n";
  } else if (f.solved && !f.matrix) {
    std::cout << "// " << n
              << " unknowns: no closed form printed (a coupled block of more than 3)\n";
  }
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

void printLatex(const SourceFile& src, const sym::DerivedSystem& d, const Format& f) {
  sym::PresentOptions po;
  po.notation = sym::Notation::Latex;
  po.share = false;  // a formula is read whole
  po.matrix = f.matrix;
  po.solved = f.solved;
  sym::SystemText t = sym::present(d, po);
  Blocks b(d);
  std::string h = header(src, d);
  for (size_t p = h.find('\n'); p != std::string::npos; p = h.find('\n', p + 1))
    h.replace(p, 3, "\n% ");
  std::cout << "% " << h << "\n\\begin{align*}\n";
  std::vector<std::string> lines;
  if (f.matrix) {
    if (b.m > 0) lines.push_back("c &= " + latexMatrix(column(t.constraints, 0, b.m)) + " = 0");
    lines.push_back("M &= " + latexMatrix(b.sub(t.mass, 0, b.n, 0, b.n)));
    if (b.m > 0) lines.push_back("J &= " + latexMatrix(b.sub(t.mass, b.n, b.N, 0, b.n)));
    lines.push_back("f &= " + latexMatrix(column(t.forcing, 0, b.n)));
    if (b.m > 0) lines.push_back("\\gamma &= " + latexMatrix(column(t.forcing, b.n, b.N)));
  }
  if (f.solved) {
    for (size_t j = 0; j < t.accel.size(); ++j)
      lines.push_back(t.unknowns[j] + " &= " + t.accel[j]);
  }
  for (size_t k = 0; k < lines.size(); ++k)
    std::cout << "  " << lines[k] << (k + 1 < lines.size() ? " \\\\" : "") << "\n";
  std::cout << "\\end{align*}\n";
}

nlohmann::json toJson(const SourceFile& src, const sym::DerivedSystem& d) {
  sym::PresentOptions po;
  po.share = false;  // self-contained strings for tools
  sym::SystemText t = sym::present(d, po);
  Blocks b(d);
  LineCol lc = src.lineCol(d.range.begin);
  nlohmann::json j;
  j["class"] = d.className;
  j["line"] = lc.line;
  j["column"] = lc.column;
  j["kind"] = d.lagrange ? "lagrange" : "implicit";
  j["unknowns"] = t.unknowns;
  j["M"] = b.sub(t.mass, 0, b.n, 0, b.n);
  j["f"] = std::vector<std::string>(t.forcing.begin(), t.forcing.begin() + static_cast<long>(b.n));
  if (b.m > 0) {
    // M q'' + J^T lambda = f, J q'' = gamma; the multipliers are the last m unknowns.
    j["constraints"] = t.constraints;
    j["J"] = b.sub(t.mass, b.n, b.N, 0, b.n);
    j["gamma"] =
        std::vector<std::string>(t.forcing.begin() + static_cast<long>(b.n), t.forcing.end());
    j["baumgarteRate"] = sym::kBaumgarteRate;  // c'' + 2 w c' + w^2 c = 0
  }
  j["solved"] = t.accel.empty() ? nlohmann::json(nullptr) : nlohmann::json(t.accel);
  return j;
}

int runDerive(const std::vector<std::string>& args) {
  Format fmt;
  FrontEndOptions opts;
  opts.collectDerived = true;
  std::string file;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kDeriveHelp;
      return 0;
    } else if (a == "--matrix") {
      fmt.solved = false;
    } else if (a == "--solved") {
      fmt.matrix = false;
    } else if (a == "--latex") {
      fmt.latex = true;
    } else if (a == "--json") {
      fmt.json = true;
    } else if (a == "--no-share") {
      fmt.share = false;
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("derive: unknown option '" + a + "'");
    } else if (!file.empty()) {
      return usageError("derive: one file at a time");
    } else {
      file = a;
    }
  }
  if (file.empty()) return usageError("derive: no input file");
  if (fmt.latex && fmt.json) return usageError("derive: --latex and --json exclude each other");
  if (!fmt.matrix && !fmt.solved)
    return usageError("derive: --matrix and --solved exclude each other");
  auto loaded = std::make_shared<SourceFile>();
  if (int rc = loadModelFile(file, *loaded)) return rc;

  // The whole front end, as `check` runs it: a model with a static error derives nothing.
  CheckedProgram checked = check(loaded, opts);
  std::cerr << checked.rendered();
  if (!checked.ok()) return 1;
  const SourceFile& src = *checked.file;
  const std::vector<sym::DerivedSystem>& derived = checked.derived;
  if (fmt.json) {
    nlohmann::json out;
    out["file"] = src.name();
    out["systems"] = nlohmann::json::array();
    for (const sym::DerivedSystem& d : derived) out["systems"].push_back(toJson(src, d));
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  if (derived.empty()) {
    std::cout << (fmt.latex ? "% " : "// ") << src.name()
              << ": no implicit or lagrange statement\n";
    return 0;
  }
  for (size_t k = 0; k < derived.size(); ++k) {
    if (k) std::cout << "\n";
    if (fmt.latex) {
      printLatex(src, derived[k], fmt);
    } else {
      printAcumen(src, derived[k], fmt);
    }
  }
  return 0;
}

const RegisterCommand kDerive{
    Command{"derive",
            "derive FILE       print the simplified equations derived from implicit/lagrange (EXT)",
            runDerive}};

}  // namespace
}  // namespace acumen::cli
