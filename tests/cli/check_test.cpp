// Runs the real acumen-cli binary: exit codes and output of `check` and `pretty`.
#include <gtest/gtest.h>

#include "tests/cli/cli_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using cli_test::Result;
using cli_test::slurp;

const fs::path kTmp = cli_test::tmpDir("check");

Result run(const std::string& args) {
  return cli_test::runCli(kTmp, args);
}

fs::path write(const std::string& name, const std::string& text) {
  return cli_test::writeFile(kTmp, name, text);
}

std::string quoted(const fs::path& p) {
  return cli_test::quoted(p);
}

const std::string kValid =
    "class Main(simulator)\n  private x := 0; x' := 1 end\n  simulator.endTime := 1\nend\n";

}  // namespace

TEST(CliCheck, ValidFileExitsZero) {
  auto p = write("ok.acm", kValid);
  Result r = run("check " + quoted(p));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("ok.acm: ok"), std::string::npos);
  EXPECT_EQ(run("check -q " + quoted(p)).out, "");
}

TEST(CliCheck, EveryExampleIsAccepted) {
  std::string args = "check -q";
  int n = 0;
  for (const auto& e : fs::directory_iterator(fs::path(ACUMEN_SOURCE_DIR) / "examples")) {
    if (e.path().extension() == ".acm") {
      args += " " + quoted(e.path());
      ++n;
    }
  }
  ASSERT_GE(n, 16);
  Result r = run(args);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST(CliCheck, SyntaxErrorExitsOneWithClangStyleDiagnostic) {
  auto p = write("bad.acm", "class Main(simulator)\n  x = 1e-3\nend\n");
  Result r = run("check " + quoted(p));
  EXPECT_EQ(r.code, 1);
  std::string want = p.string() +
                     ":2:8: error: ';' expected but 'e' found (an exponent needs a decimal point: "
                     "write 1.0e5, not 1e5)\n  x = 1e-3\n       ^\n";
  EXPECT_EQ(r.err.substr(0, want.size()), want);
  EXPECT_NE(r.err.find("1 error, 0 warnings"), std::string::npos);
}

TEST(CliCheck, StaticErrorFromTheResolverExitsOne) {
  auto p = write("undeclared.acm", "class Main(simulator)\n  y = 1\nend\n");
  Result r = run("check " + quoted(p));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(p.string() + ":2:3: error:"), std::string::npos) << r.err;
}

TEST(CliCheck, WarningsAloneExitZero) {
  auto p =
      write("fix1.acm",
            "class Main(simulator)\n  private x := 0 end\n  if x > 0 x = 1 end\n  x = 2\nend\n");
  Result r = run("check " + quoted(p));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(":3:21: warning: missing ';' after 'end' accepted"), std::string::npos)
      << r.err;
  Result strict = run("check --strict-2013 " + quoted(p));
  EXPECT_EQ(strict.code, 1);
  EXPECT_NE(strict.err.find(":4:3: error: ';' expected but 'x' found"), std::string::npos)
      << strict.err;
}

TEST(CliCheck, AnyBadFileMakesTheRunFail) {
  auto good = write("good.acm", kValid);
  auto bad = write("bad2.acm", "class Main(simulator) x = ) end\n");
  Result r = run("check " + quoted(good) + " " + quoted(bad));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("good.acm: ok"), std::string::npos);
  EXPECT_NE(r.err.find("bad2.acm:1:27: error: expression expected but ')' found"),
            std::string::npos)
      << r.err;
}

TEST(CliCheck, BadInputsOfIssue2ExitOneWithAPosition) {
  struct Case {
    const char* name;
    std::string text;
    const char* where;  // expected "file:line:col: error" prefix after the path
  };
  std::string parens = "class Main(simulator) private x := 0 end x = " + std::string(20000, '(') +
                       "1" + std::string(20000, ')') + " end\n";
  std::string terms = "class Main(simulator) private x := 0 end x = 1";
  for (int i = 0; i < 200000; ++i) terms += "+1";
  terms += " end\n";
  std::string garbage;
  for (int i = 0; i < 50000; ++i) garbage += static_cast<char>((i * 7919 + 13) % 256);
  Case cases[] = {
      {"empty.acm", "", ":1:1: error: "},
      {"garbage.acm", garbage, ":"},
      {"latin1.acm", "class Main(simulator) end // caf\xE9\n", ":1:33: error: invalid UTF-8"},
      {"string.acm", "class Main(simulator) private s := \"abc\n end end\n",
       ":1:36: error: unclosed string"},
      {"comment.acm", "class Main(simulator) end\n/* open\n", ":2:1: error: unclosed comment"},
      {"noend.acm", "class Main(simulator)\n  private x := 0 end\n",
       ":2:21: error: 'end' expected but end of file found"},
      {"parens.acm", parens, ":1:1045: error: expression nested too deeply"},
      {"terms.acm", terms, ":1:"},
  };
  for (const Case& c : cases) {
    auto p = write(c.name, c.text);
    Result r = run("check " + quoted(p));
    EXPECT_EQ(r.code, 1) << c.name << "\n" << r.err.substr(0, 2000);
    EXPECT_NE(r.err.find(p.string() + c.where), std::string::npos) << c.name << "\n"
                                                                   << r.err.substr(0, 2000);
  }
}

TEST(CliCheck, UsageErrorsExitTwo) {
  Result missing = run("check '" + (kTmp / "does_not_exist.acm").string() + "'");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos);
  EXPECT_NE(missing.err.find("no such file or directory"), std::string::npos) << missing.err;
  Result unknown = run("check --bogus " + quoted(write("ok2.acm", kValid)));
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown option '--bogus'"), std::string::npos);
  EXPECT_EQ(run("check").code, 2);
}

TEST(CliCheck, HelpExitsZero) {
  Result r = run("check --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Usage: acumen-cli check"), std::string::npos);
  EXPECT_NE(r.out.find("Exit status: 0"), std::string::npos);
}

TEST(CliPretty, PrintsCanonicalLayout) {
  auto p = write("pretty.acm", "class Main(simulator) private x:=0; x' :=1 end x'=-x^2 end");
  Result r = run("pretty " + quoted(p));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(
      r.out,
      "class Main(simulator)\n  private\n    x := 0;\n    x' := 1\n  end\n  x' = -x ^ 2\nend\n");
  EXPECT_EQ(run("pretty " + quoted(write("bad3.acm", "class"))).code, 1);
  EXPECT_EQ(run("pretty").code, 2);
}

TEST(CliCheck, FrontEndLimitsAreOptionsNamedInTheirMessages) {
  // The nesting depth and the symbolic expansion budget (core/README.md "Limits") are set per
  // run with check's and run's options, and each message names its option.
  auto nest = write("nest12.acm",
                    "class Main(simulator)\n  private x := 0 end\n  x = ((((((((((((1))))))))))))\n"
                    "end\n");
  EXPECT_EQ(run("check " + quoted(nest)).code, 0);
  Result deep = run("check --max-nesting-depth 5 " + quoted(nest));
  EXPECT_EQ(deep.code, 1);
  EXPECT_NE(deep.err.find(nest.string() +
                          ":3:11: error: expression nested too deeply (more than 5 levels; "
                          "limit max-nesting-depth: --max-nesting-depth, or Model > "
                          "Limits... in the IDE)"),
            std::string::npos)
      << deep.err;
  // A deeper limit accepts what the default refuses (1200 parentheses).
  auto parens = write("parens1200.acm",
                      "class Main(simulator) private x := 0 end x = " + std::string(1200, '(') +
                          "1" + std::string(1200, ')') + " end\n");
  EXPECT_EQ(run("check " + quoted(parens)).code, 1);
  EXPECT_EQ(run("check --max-nesting-depth 3000 " + quoted(parens)).code, 0);

  auto sym = write("partial.acm",
                   "class Main(simulator)\n  private x := 1; x' := 0; y := 0 end\n"
                   "  y = partial(sin(x)*exp(x)*x^3, x)\nend\n");
  EXPECT_EQ(run("check " + quoted(sym)).code, 0);
  for (const char* cmd : {"check ", "run --end-time 0.01 "}) {
    Result big = run(std::string(cmd) + "--max-expansion-nodes 5 " + quoted(sym));
    EXPECT_EQ(big.code, 1) << cmd;
    EXPECT_NE(big.err.find(sym.string() +
                           ":3:7: error: symbolic expansion too large: more than 5 expression "
                           "nodes in class Main (limit max-expansion-nodes: "
                           "--max-expansion-nodes, or Model > Limits... in the IDE)"),
              std::string::npos)
        << cmd << big.err;
  }
  Result bad = run("check --max-nesting-depth 1e30 " + quoted(sym));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--max-nesting-depth needs a whole number from 1 to 1e6, not 1e30"),
            std::string::npos)
      << bad.err;
}
