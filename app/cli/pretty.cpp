// acumen-cli pretty FILE: parse and print the model in canonical layout (spec 12.3).
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen::cli {
namespace {

int runPretty(const std::vector<std::string>& args) {
  ParseOptions opts;
  std::string file;
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << "Usage: acumen-cli pretty [--strict-2013] [--no-ext] FILE\n\n"
                   "Parses FILE and prints it in canonical layout on standard output.\n"
                   "Exit status: 0 success, 1 the file has a syntax error, 2 usage error.\n";
      return 0;
    }
    if (a == "--strict-2013") {
      opts.strict2013 = true;
    } else if (a == "--no-ext") {
      opts.ext = false;
    } else if (a.size() > 1 && a[0] == '-') {
      return usageError("pretty: unknown option '" + a + "'");
    } else if (!file.empty()) {
      return usageError("pretty: only one file can be printed");
    } else {
      file = a;
    }
  }
  if (file.empty()) return usageError("pretty: no input file");
  SourceFile src;
  if (int rc = loadModelFile(file, src)) return rc;
  Diagnostics diags;
  ParseResult parsed = parseProgram(src, diags, opts);
  std::cerr << renderDiagnostics(src, diags.all());
  if (!parsed.ok()) return 1;
  std::cout << printProgram(parsed.program);
  return 0;
}

const RegisterCommand kRegister{
    {"pretty", "pretty FILE     print a model in canonical layout", runPretty}};

}  // namespace
}  // namespace acumen::cli
