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

std::string where(const SourceFile& src, const sym::DerivedSystem& d) {
  LineCol lc = src.lineCol(d.range.begin);
  return src.name() + ":" + std::to_string(lc.line) + ":" + std::to_string(lc.column);
}

void printListing(const SourceFile& src, const sym::DerivedSystem& d, const Format& f) {
  sym::PresentOptions po;
  po.notation = f.latex ? sym::Notation::Latex : sym::Notation::Acumen;
  po.share = f.share && !f.latex;  // a formula is read whole
  po.matrix = f.matrix;
  po.solved = f.solved;
  std::cout << sym::listing(d, where(src, d), po);
}

nlohmann::json toJson(const SourceFile& src, const sym::DerivedSystem& d) {
  sym::PresentOptions po;
  po.share = false;  // self-contained strings for tools
  sym::SystemText t = sym::present(d, po);
  sym::Blocks b(d);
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
    printListing(src, derived[k], fmt);
  }
  return 0;
}

const RegisterCommand kDerive{
    Command{"derive",
            "derive FILE       print the simplified equations derived from implicit/lagrange (EXT)",
            runDerive}};

}  // namespace
}  // namespace acumen::cli
