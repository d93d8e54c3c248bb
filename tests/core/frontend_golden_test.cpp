// Golden-file tests of the front end (lexer and parser), the examples, and the bad inputs of
// issue 2. The conventions of tests/data/lex/ and tests/data/parse/ are in tests/data/README.md:
//   * a file whose name starts with fail_ must produce at least one error; other files none;
//   * every diagnostic is announced in a comment
//       // expect-error[Kind] COL: message        (on the line it concerns), or
//       // expect-error[Kind]@LINE COL: message   (anywhere, for lines that cannot hold one)
//     and expect-warning likewise; the diagnostics must match the announcements exactly;
//   * lex/X.tokens lists the tokens of lex/X.acm, one "LINE:COL what" per line;
//   * parse/X.expected is the canonical pretty-printed form of parse/X.acm.
#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/lang/lexer.h"
#include "core/lang/parser.h"
#include "core/lang/pretty.h"
#include "core/lang/resolve.h"
#include "core/sim/pipeline.h"
#include "core/support/diagnostics.h"
#include "tests/core/golden_support.h"
#include "tests/sanitizers.h"

using namespace acumen;
namespace fs = std::filesystem;

namespace {

using golden::actual;
using golden::expectSameDiagnostics;
using golden::filesIn;
using golden::kData;
using golden::readExpectations;
using golden::readFile;

const fs::path kExamples = fs::path(ACUMEN_SOURCE_DIR) / "examples";

std::string describeToken(const SourceFile& f, const Token& t) {
  LineCol lc = f.lineCol(t.range.begin);
  std::string s = std::to_string(lc.line) + ":" + std::to_string(lc.column) + " ";
  char buf[64];
  switch (t.kind) {
    case Tok::Ident:
      return s + "identifier " + std::string(f.slice(t.range));
    case Tok::IntLit:
      return s + "integer " + std::to_string(t.ival);
    case Tok::FloatLit: {
      auto res = std::to_chars(buf, buf + sizeof buf, t.dval);  // shortest round trip
      return s + "number " + std::string(buf, res.ptr);
    }
    case Tok::StringLit:
      return s + "string " + std::string(f.slice(t.range));
    default:
      return s + tokenSpelling(t.kind);
  }
}

}  // namespace

// ---- lexer golden files ------------------------------------------------------------------------

TEST(LexGolden, EveryFileMatchesItsExpectations) {
  auto files = filesIn(kData / "lex", ".acm");
  ASSERT_GE(files.size(), 8u);
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics d;
    std::vector<Token> toks = tokenize(f, d);
    expectSameDiagnostics(p, readExpectations(f.text()), actual(f, d));
    fs::path golden = p;
    golden.replace_extension(".tokens");
    if (p.filename().string().rfind("fail_", 0) != 0) {
      ASSERT_TRUE(fs::exists(golden)) << golden;
    }
    if (!fs::exists(golden)) continue;
    std::string got;
    for (const Token& t : toks) {
      if (t.kind != Tok::EndOfFile) got += describeToken(f, t) + "\n";
    }
    EXPECT_EQ(readFile(golden), got) << p.filename();
  }
}

TEST(LexGolden, LineByLineLexingGivesTheSameTokens) {
  // The highlighter's entry point must agree with the whole-file lexer on every golden file.
  for (const auto& p : filesIn(kData / "lex", ".acm")) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics d;
    LexOptions keep;
    keep.keepComments = true;
    keep.keepErrorTokens = true;
    std::vector<Token> whole = tokenize(f, d, keep);
    std::vector<Token> lines;
    LexState st;
    for (uint32_t l = 1; l <= f.lineCount(); ++l) {
      std::vector<Token> out;
      st = lexLine(f.lineText(l), st, out);
      for (Token t : out) {
        t.range.begin += f.lineStart(l);
        t.range.end += f.lineStart(l);
        lines.push_back(t);
      }
    }
    // Comments spanning lines are split per line; compare everything else.
    auto strip = [](std::vector<Token> v) {
      v.erase(std::remove_if(v.begin(), v.end(),
                             [](const Token& t) {
                               return t.kind == Tok::Comment || t.kind == Tok::EndOfFile;
                             }),
              v.end());
      return v;
    };
    auto a = strip(whole), b = strip(lines);
    ASSERT_EQ(a.size(), b.size()) << p.filename();
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].kind, b[i].kind) << p.filename() << " token " << i;
      EXPECT_EQ(a[i].range, b[i].range) << p.filename() << " token " << i;
    }
  }
}

// ---- parser golden files -----------------------------------------------------------------------

TEST(ParseGolden, EveryFileMatchesItsExpectations) {
  auto files = filesIn(kData / "parse", ".acm");
  ASSERT_GE(files.size(), 10u);
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics d;
    ParseResult r = parseProgram(f, d);
    expectSameDiagnostics(p, readExpectations(f.text()), actual(f, d));
    fs::path golden = p;
    golden.replace_extension(".expected");
    if (fs::exists(golden)) {
      EXPECT_EQ(readFile(golden), printProgram(r.program)) << p.filename();
    }
  }
}

TEST(ParseGolden, ValidFilesRoundTripThroughThePrettyPrinter) {
  for (const auto& p : filesIn(kData / "parse", ".acm")) {
    if (p.filename().string().rfind("fail_", 0) == 0) continue;
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics d;
    ParseResult r = parseProgram(f, d);
    ASSERT_TRUE(r.ok()) << p;
    std::string once = printProgram(r.program);
    SourceFile g("printed", once);
    Diagnostics d2;
    ParseResult r2 = parseProgram(g, d2);
    ASSERT_TRUE(r2.ok()) << p << "\n" << renderDiagnostics(g, d2.all()) << once;
    EXPECT_TRUE(d2.all().empty()) << p << ": the canonical form gives no warnings";
    EXPECT_TRUE(equalProgram(r.program, r2.program)) << p;
    EXPECT_EQ(once, printProgram(r2.program)) << p;
  }
}

TEST(FrontendGolden, EveryLexicalAndSyntaxDiagnosticKindIsExercised) {
  // The front end's kinds (lexical and syntax, Appendix B); the static, symbolic and run-time
  // kinds are covered by the golden files of their own stages.
  std::set<std::string> seen;
  for (const char* dir : {"lex", "parse"}) {
    for (const auto& p : filesIn(kData / dir, ".acm")) {
      for (const auto& e : readExpectations(readFile(p))) seen.insert(e.kind);
    }
  }
  for (DiagKind k : {DiagKind::IllegalCharacter, DiagKind::UnclosedString,
                     DiagKind::UnclosedComment, DiagKind::IntegerTooLarge, DiagKind::InvalidUtf8,
                     DiagKind::Expected, DiagKind::NestingTooDeep,
                     DiagKind::MissingSemicolonAccepted, DiagKind::SumWithEqualsAccepted}) {
    EXPECT_TRUE(seen.count(diagKindName(k))) << diagKindName(k) << " has no golden file";
  }
}

// ---- examples ----------------------------------------------------------------------------------

TEST(Examples, EveryExampleParsesResolvesAndRoundTrips) {
  auto files = filesIn(kExamples, ".acm");
  ASSERT_GE(files.size(), 16u);
  for (const auto& p : files) {
    SourceFile f(p.filename().string(), readFile(p));
    Diagnostics d;
    ParseResult r = parseProgram(f, d);
    ASSERT_TRUE(r.ok()) << renderDiagnostics(f, d.all());
    EXPECT_TRUE(d.all().empty()) << p.filename() << " has warnings:\n"
                                 << renderDiagnostics(f, d.all());
    std::string printed = printProgram(r.program);
    SourceFile g(p.filename().string() + " (printed)", printed);
    Diagnostics d2;
    ParseResult r2 = parseProgram(g, d2);
    ASSERT_TRUE(r2.ok()) << renderDiagnostics(g, d2.all());
    EXPECT_TRUE(equalProgram(r.program, r2.program)) << p.filename();
    EXPECT_EQ(printed, printProgram(r2.program)) << p.filename();
    EXPECT_EQ(printed.find(" '"), std::string::npos) << "a space before a prime";
    // The whole front end (core/sim/pipeline.h, as `acumen-cli check` runs it) accepts it too.
    CheckedProgram checked = check(f);
    EXPECT_TRUE(checked.ok()) << checked.rendered();
    EXPECT_TRUE(checked.diags.all().empty()) << checked.rendered();
    EXPECT_GE(checked.resolved.mainClass, 0) << p.filename();
  }
}

TEST(Examples, TheQuadcopterExampleExists) {
  // The IDE opens it at start.
  EXPECT_TRUE(fs::exists(kExamples / "quadcopter.acm"));
  EXPECT_TRUE(fs::exists(kExamples / "README.md"));
}

// ---- bad inputs of issue 2 ---------------------------------------------------------------------

namespace {

struct Run {
  SourceFile file;
  Diagnostics diags;
  ParseResult result;
  double seconds = 0;
};

std::unique_ptr<Run> parseText(std::string text) {
  auto r = std::make_unique<Run>();
  r->file = SourceFile("bad.acm", std::move(text));
  auto t0 = std::chrono::steady_clock::now();
  r->result = parseProgram(r->file, r->diags);
  r->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// Every error has a position inside the file.
void expectPositioned(const Run& r) {
  ASSERT_FALSE(r.diags.all().empty());
  for (const auto& d : r.diags.all()) {
    EXPECT_LE(d.range.begin, r.file.text().size());
    EXPECT_LE(d.range.end, r.file.text().size());
    std::string s = renderDiagnostic(r.file, d);
    EXPECT_EQ(s.rfind("bad.acm:", 0), 0u) << s;
  }
}

}  // namespace

TEST(BadInput, EmptyFileParsesAndTheResolverReportsNoMain) {
  auto r = parseText("");
  EXPECT_TRUE(r->result.ok());
  ResolvedProgram rp;
  EXPECT_FALSE(resolve(r->result.program, r->diags, rp));
  expectPositioned(*r);
  EXPECT_EQ(r->diags.all()[0].kind, DiagKind::NoMain);
}

TEST(BadInput, BinaryGarbage) {
  std::string g;
  uint32_t x = 12345;
  for (int i = 0; i < 200000; ++i) {
    x = x * 1103515245u + 12345u;
    g += static_cast<char>(x >> 24);
  }
  auto r = parseText(g);
  EXPECT_FALSE(r->result.ok());
  expectPositioned(*r);
  EXPECT_LE(r->diags.all().size(), 202u);  // bounded by the error limits
}

TEST(BadInput, NonUtf8Bytes) {
  auto r = parseText("class Main(simulator)\n  // \xE9t\xE9\nend\n");
  EXPECT_FALSE(r->result.ok());
  ASSERT_EQ(r->diags.all().size(), 2u);
  EXPECT_EQ(r->diags.all()[0].kind, DiagKind::InvalidUtf8);
  LineCol lc = r->file.lineCol(r->diags.all()[0].range.begin);
  EXPECT_EQ(lc.line, 2u);
  EXPECT_EQ(lc.column, 6u);
}

TEST(BadInput, UnterminatedStringAndComment) {
  auto s = parseText("class Main(simulator) private s := \"abc\n end end");
  EXPECT_FALSE(s->result.ok());
  EXPECT_EQ(s->diags.all()[0].kind, DiagKind::UnclosedString);
  auto c = parseText("class Main(simulator) end /* comment");
  EXPECT_FALSE(c->result.ok());
  EXPECT_EQ(c->diags.all()[0].kind, DiagKind::UnclosedComment);
  EXPECT_EQ(c->diags.all()[0].range.begin, 26u);
}

TEST(BadInput, MissingEnd) {
  auto r = parseText("class Main(simulator)\n  private x := 0 end\n  x = 1\n");
  EXPECT_EQ(r->result.errors, 1u);
  EXPECT_EQ(r->diags.all()[0].message, "'end' expected but end of file found");
  LineCol lc = r->file.lineCol(r->diags.all()[0].range.begin);
  EXPECT_EQ(lc.line, 3u);
  EXPECT_EQ(lc.column, 8u);
}

TEST(BadInput, TwentyThousandNestedParentheses) {
  auto r = parseText("class Main(simulator) private x := 0 end x = " + std::string(20000, '(') +
                     "1" + std::string(20000, ')') + " end");
  ASSERT_EQ(r->result.errors, 1u);
  EXPECT_EQ(r->diags.all()[0].kind, DiagKind::NestingTooDeep);
  expectPositioned(*r);
}

TEST(BadInput, TwoHundredThousandTermExpression) {
  std::string s = "class Main(simulator) private x := 0 end x = 1";
  for (int i = 1; i < 200000; ++i) s += " + 1";
  auto r = parseText(s + " end");
  ASSERT_EQ(r->result.errors, 1u);
  EXPECT_EQ(r->diags.all()[0].kind, DiagKind::NestingTooDeep);
  expectPositioned(*r);
  // The caret line is shown as a window, not as the whole 800 kB line.
  EXPECT_LT(renderDiagnostic(r->file, r->diags.all()[0]).size(), 1000u);
}

TEST(BadInput, TenMegabyteFileIsParsedInReasonableTime) {
  ACUMEN_SKIP_TIMED_UNDER_SANITIZERS();
  std::string unit =
      "class C%(a, b)\n"
      "  private x := a; x' := b; x'' := 0; y := [1, 2.5, -3]; s := \"idle\" end\n"
      "  x'' = -a * x + sum k*k for k in 1:4 if k % 2 == 0;  // a comment\n"
      "  if x > 0 && x' < 0 x' := -0.7 * x' end;\n"
      "  switch s case \"idle\" claim x > 0 y = [x, x', 0] case \"busy\" y = -y end\n"
      "end\n";
  std::string text;
  text.reserve(10'500'000);
  int i = 0;
  while (text.size() < 10'000'000) {
    std::string u = unit;
    u.replace(u.find('%'), 1, std::to_string(i++));
    text += u;
  }
  text += "class Main(simulator) end\n";
  auto r = parseText(std::move(text));
  EXPECT_TRUE(r->result.ok());
  EXPECT_EQ(r->result.program.classes.size(), static_cast<size_t>(i) + 1);
  // About 1.5 s on the development machine; the bound only catches super-linear behaviour.
  EXPECT_LT(r->seconds, 30.0);
  std::printf("10 MB (%d classes) parsed in %.2f s\n", i, r->seconds);
}
