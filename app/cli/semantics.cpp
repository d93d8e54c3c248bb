// acumen-cli semantics: lists the semantics registry (id, display name, description, aliases).
#include <iomanip>
#include <iostream>

#include "app/cli/command.h"
#include "core/sim/semantics.h"

namespace acumen::cli {
namespace {

int runSemantics(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << "Usage: acumen-cli semantics\n\nLists the semantics that 'run --semantics ID' "
                   "accepts.\n";
      return 0;
    }
    return usageError("semantics: unexpected argument '" + a + "'");
  }
  for (const auto& s : sim::registry().all()) {
    const sim::SemanticsInfo& i = s->info();
    std::cout << std::left << std::setw(18) << i.id << std::setw(28) << i.displayName
              << i.description;
    if (!i.aliases.empty()) {
      std::cout << " (alias";
      for (const auto& a : i.aliases) std::cout << " " << a;
      std::cout << ")";
    }
    std::cout << "\n";
  }
  return 0;
}

const RegisterCommand reg{{"semantics", "semantics  list the available semantics", runSemantics}};

}  // namespace
}  // namespace acumen::cli
