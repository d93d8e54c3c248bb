// acumen-cli check FILE...: lex, parse and run the static checks (resolver, spec 4) on each
// file; every diagnostic goes to stderr. Exit 0 when all files are valid, 1 when any has an
// error, 2 for usage errors (unknown option, missing or unreadable file).
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen::cli {
namespace {

constexpr const char* kCheckHelp =
    "Usage: acumen-cli check [OPTIONS] FILE...\n"
    "\n"
    "Checks Acumen models without running them: lexical and syntax errors (spec 2, 3), the\n"
    "symbolic expansion of the EXT constructs (spec 14.3) and the static checks done when a\n"
    "model is loaded (spec 4). Diagnostics are printed on standard error as\n"
    "file:line:col: error: message, followed by the source line and a caret.\n"
    "\n"
    "Options:\n"
    "  --strict-2013  reject what Acumen 2013 rejected: a missing ';' after 'end' (FIX-1)\n"
    "                 and 'sum ... for i = c' (FIX-2) become errors instead of warnings\n"
    "  --no-ext       the 2013 language without our extensions (spec 14.3): implicit,\n"
    "                 lagrange, over and forces are ordinary names\n"
    "  -q, --quiet    print nothing for valid files\n" ACUMEN_CLI_FRONT_END_LIMITS_HELP
    "  --help         show this help\n"
    "\n"
    "Exit status: 0 every file is valid, 1 some file has an error, 2 usage error.\n";

int runCheck(const std::vector<std::string>& args) {
  FrontEndOptions opts;
  bool quiet = false;
  std::vector<std::string> files;
  bool onlyFiles = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    int rc = onlyFiles ? -1 : frontEndLimitOption(args, i, "check", opts);
    if (rc > 0) return rc;
    if (rc == 0) continue;
    if (!onlyFiles && a == "--") {
      onlyFiles = true;
    } else if (!onlyFiles && (a == "--help" || a == "-h")) {
      std::cout << kCheckHelp;
      return 0;
    } else if (!onlyFiles && a == "--strict-2013") {
      opts.strict2013 = true;
    } else if (!onlyFiles && a == "--no-ext") {
      opts.ext = false;
    } else if (!onlyFiles && (a == "--quiet" || a == "-q")) {
      quiet = true;
    } else if (!onlyFiles && a.size() > 1 && a[0] == '-') {
      return usageError("check: unknown option '" + a + "'");
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) return usageError("check: no input files");

  // Every file is checked, even after one that cannot be read; the worst status wins
  // (a file that cannot be opened: 2, as before; one refused or with errors: 1).
  int status = 0;
  size_t totalErrors = 0, totalWarnings = 0;
  for (const std::string& path : files) {
    auto src = std::make_shared<SourceFile>();
    if (int rc = loadModelFile(path, *src)) {
      status = std::max(status, rc);
      continue;
    }
    CheckedProgram checked = check(std::shared_ptr<const SourceFile>(src), opts);
    const Diagnostics& diags = checked.diags;
    size_t errors = diags.errorCount();
    size_t warnings = diags.all().size() - errors;
    std::cerr << checked.rendered();
    if (errors == 0 && !quiet) std::cout << src->name() << ": ok\n";
    totalErrors += errors;
    totalWarnings += warnings;
  }
  if (totalErrors > 0 || totalWarnings > 0) {
    std::cerr << totalErrors << (totalErrors == 1 ? " error" : " errors") << ", " << totalWarnings
              << (totalWarnings == 1 ? " warning" : " warnings") << "\n";
  }
  return std::max(status, totalErrors > 0 ? 1 : 0);
}

const RegisterCommand kRegister{
    {"check", "check FILE...   check models for errors without running them", runCheck}};

}  // namespace
}  // namespace acumen::cli
