// Golden files of the symbolic pass (tests/data/sym/, conventions of tests/data/README.md):
// each file goes through the front end (parse, expand, resolve); its diagnostics must equal the
// expect-error comments, a fail_ file must have at least one error, and every EXT kind of Appendix
// B must appear.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"

using namespace acumen;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::path(ACUMEN_SOURCE_DIR) / "tests" / "data" / "sym";

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// "error[Kind] LINE:COL: message"
std::multiset<std::string> expectations(const std::string& text) {
  std::multiset<std::string> out;
  std::regex re(R"(// expect-(error|warning)\[(\w+)\](?:@(\d+))? (\d+): (.*?)\s*$)");
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    std::string at = m[3].matched ? m[3].str() : std::to_string(n);
    out.insert(m[1].str() + "[" + m[2].str() + "] " + at + ":" + m[4].str() + ": " + m[5].str());
  }
  return out;
}

}  // namespace

TEST(SymGolden, DiagnosticsMatchTheirAnnouncements) {
  std::set<std::string> kinds;
  size_t files = 0;
  for (const auto& entry : fs::directory_iterator(kDir)) {
    if (entry.path().extension() != ".acm") continue;
    ++files;
    std::string name = entry.path().filename().string();
    SourceFile file(name, readFile(entry.path()));
    // The whole front end (core/sim/pipeline.h): a file that passes the symbolic pass is
    // resolved too, so its expansion must also be a valid program.
    CheckedProgram checked = check(file);
    const Diagnostics& diags = checked.diags;
    ASSERT_TRUE(checked.parsed) << checked.rendered();
    std::multiset<std::string> got;
    for (const Diagnostic& d : diags.all()) {
      LineCol lc = file.lineCol(d.range.begin);
      got.insert(std::string(d.severity == Severity::Error ? "error" : "warning") + "[" +
                 diagKindName(d.kind) + "] " + std::to_string(lc.line) + ":" +
                 std::to_string(lc.column) + ": " + d.message);
      kinds.insert(diagKindName(d.kind));
    }
    EXPECT_EQ(got, expectations(file.text())) << name << "\n"
                                              << renderDiagnostics(file, diags.all());
    EXPECT_EQ(name.rfind("fail_", 0) == 0, diags.hasErrors()) << name;
  }
  EXPECT_GE(files, 8u);
  for (DiagKind k :
       {DiagKind::CannotDifferentiate, DiagKind::DefinitionCycle, DiagKind::TimeDerivativeUnknown,
        DiagKind::NotLinear, DiagKind::UnknownsEquationsMismatch, DiagKind::ExpansionTooLarge,
        DiagKind::BadCoordinate}) {
    EXPECT_TRUE(kinds.count(diagKindName(k))) << diagKindName(k) << " has no golden file";
  }
}
