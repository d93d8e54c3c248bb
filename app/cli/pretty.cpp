// acumen-cli pretty FILE: parse and print the model in canonical layout (spec 12.3).
#include <iostream>
#include <string>
#include <vector>

#include "app/cli/command.h"
#include "core/lang/ast.h"
#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen::cli {
namespace {

int runPretty(const std::vector<std::string>& args) {
  ParseOptions opts;
  std::string file, dialect;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout
          << "Usage: acumen-cli pretty [--dialect 2013|2015] [--strict-2013] [--no-ext] FILE\n\n"
             "Parses FILE and prints it in canonical layout on standard output, in its own\n"
             "dialect or the one --dialect names: a 2013 class model in the modern syntax\n"
             "(with #semantics \"reference2013\", so it keeps its results), or a 2015 model\n"
             "as the 2013 core it desugars to. A construct the other dialect cannot write is\n"
             "an error at its position. Comments are not carried over.\n"
             "Exit status: 0 success, 1 a syntax error or an untranslatable construct, 2 usage\n"
             "error.\n";
      return 0;
    }
    if (a == "--dialect") {
      if (i + 1 >= args.size() || (args[i + 1] != "2013" && args[i + 1] != "2015"))
        return usageError("pretty: --dialect must be 2013 or 2015");
      dialect = args[++i];
    } else if (a == "--strict-2013") {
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
  Dialect target = dialect.empty()     ? parsed.program.dialect
                   : dialect == "2013" ? Dialect::Acumen2013
                                       : Dialect::Acumen2015;
  Diagnostics problems;
  std::string text = printProgramAs(parsed.program, target, problems);
  if (!problems.all().empty()) {
    std::cerr << renderDiagnostics(src, problems.all());
    return 1;  // nothing half-translated on standard output
  }
  std::cout << text;
  if (target == Dialect::Acumen2013 && parsed.program.dialect == Dialect::Acumen2015)
    std::cerr << "acumen-cli: note: the 2013 dialect has no #semantics line; run the result with "
                 "--semantics "
              << defaultSemanticsId(readFileHeader(src)) << " for the results of " << file << "\n";
  return 0;
}

const RegisterCommand kRegister{
    {"pretty", "pretty FILE     print a model in canonical layout", runPretty}};

}  // namespace
}  // namespace acumen::cli
