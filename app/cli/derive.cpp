// acumen-cli derive FILE: runs the symbolic pass (spec 14.3) and prints, for every `implicit`
// and `lagrange` statement, the derived equations in Acumen notation: the linear system as an
// `implicit` block (A u + b = 0, row by row) and, for up to three unknowns, the solved form
// u = -A^-1 b as explicit continuous assignments (Cramer's rule).
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"
#include "core/sym/emit.h"

namespace acumen::cli {
namespace {

constexpr const char* kDeriveHelp =
    "Usage: acumen-cli derive [OPTIONS] FILE\n"
    "\n"
    "Prints the equations that the symbolic pass derives from each 'implicit' and 'lagrange'\n"
    "statement of an Acumen model (spec 14.3), in Acumen notation: the linear system\n"
    "A u + b = 0 in the unknowns u, and for at most three unknowns the solved form\n"
    "u = -A^-1 b. Shared subexpressions are bound by 'let'.\n"
    "\n"
    "Options:\n"
    "  --matrix     print only the linear system, not the solved form\n"
    "  --solved     print only the solved form (at most three unknowns)\n"
    "  --no-share   write shared subexpressions out in full instead of binding them by 'let'\n"
    "  --help       show this help\n"
    "\n"
    "Exit status: 0 ok, 1 error in the model, 2 usage error.\n";

bool isZero(const Expr& e) {
  return (e.kind == ExprKind::IntLit && e.ival == 0) ||
         (e.kind == ExprKind::FloatLit && e.dval == 0.0);
}
bool isOne(const Expr& e) {
  return (e.kind == ExprKind::IntLit && e.ival == 1) ||
         (e.kind == ExprKind::FloatLit && e.dval == 1.0);
}

// A coefficient as a factor: parenthesised unless it is a name, a call or a number.
std::string factor(const Expr& e) {
  std::string s = sym::printExpr(e);
  bool atomic = e.kind == ExprKind::Var || e.kind == ExprKind::Call ||
                ((e.kind == ExprKind::IntLit || e.kind == ExprKind::FloatLit) && s[0] != '-');
  return atomic ? s : "(" + s + ")";
}

void printSystem(const SourceFile& src, const sym::DerivedSystem& d, bool matrix, bool solved) {
  LineCol lc = src.lineCol(d.range.begin);
  size_t n = d.unknowns.size();
  std::cout << "// class " << d.className << ", " << src.name() << ":" << lc.line << ":"
            << lc.column << ": " << n << (n == 1 ? " equation" : " equations") << " linear in";
  for (size_t j = 0; j < n; ++j) std::cout << (j ? ", " : " ") << d.unknowns[j].str();
  std::cout << "\n";
  if (matrix) {
    std::cout << "implicit ";
    for (size_t j = 0; j < n; ++j) std::cout << (j ? ", " : "") << d.unknowns[j].str();
    std::cout << "\n";
    for (size_t i = 0; i < n; ++i) {
      std::string row;
      for (size_t j = 0; j < n; ++j) {
        const Expr& a = *d.A[i * n + j];
        if (isZero(a)) continue;
        if (!row.empty()) row += " + ";
        row += isOne(a) ? d.unknowns[j].str() : factor(a) + "*" + d.unknowns[j].str();
      }
      if (!isZero(*d.b[i]) || row.empty()) {
        row += (row.empty() ? "" : " + ") + factor(*d.b[i]);
      }
      std::cout << "  " << row << " = 0" << (i + 1 < n ? ";" : "") << "\n";
    }
    std::cout << "end\n";
  }
  if (solved && !d.solved.empty()) {
    if (matrix) std::cout << "// solved:\n";
    for (size_t j = 0; j < n; ++j) {
      std::cout << d.unknowns[j].str() << " = " << sym::printExpr(*d.solved[j])
                << (j + 1 < n ? ";" : "") << "\n";
    }
  } else if (solved && !matrix) {
    std::cout << "// " << n << " unknowns: no closed form printed (more than 3)\n";
  }
}

int runDerive(const std::vector<std::string>& args) {
  bool matrix = true, solved = true;
  FrontEndOptions opts;
  opts.collectDerived = true;
  std::string file;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kDeriveHelp;
      return 0;
    } else if (a == "--matrix") {
      solved = false;
    } else if (a == "--solved") {
      matrix = false;
    } else if (a == "--no-share") {
      opts.shareSubexpressions = false;
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("derive: unknown option '" + a + "'");
    } else if (!file.empty()) {
      return usageError("derive: one file at a time");
    } else {
      file = a;
    }
  }
  if (file.empty()) return usageError("derive: no input file");
  auto loaded = std::make_shared<SourceFile>();
  std::string err;
  if (!SourceFile::load(file, *loaded, &err)) return usageError("derive: " + err);

  // The whole front end, as `check` runs it: a model with a static error derives nothing.
  CheckedProgram checked = check(loaded, opts);
  std::cerr << checked.rendered();
  if (!checked.ok()) return 1;
  const SourceFile& src = *checked.file;
  const std::vector<sym::DerivedSystem>& derived = checked.derived;
  if (derived.empty()) {
    std::cout << "// " << src.name() << ": no implicit or lagrange statement\n";
    return 0;
  }
  for (size_t k = 0; k < derived.size(); ++k) {
    if (k) std::cout << "\n";
    printSystem(src, derived[k], matrix, solved);
  }
  return 0;
}

const RegisterCommand kDerive{
    Command{"derive", "derive FILE       print the equations derived from implicit/lagrange (EXT)",
            runDerive}};

}  // namespace
}  // namespace acumen::cli
