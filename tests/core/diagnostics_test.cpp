#include "core/support/diagnostics.h"

#include <gtest/gtest.h>

using namespace acumen;

TEST(Diagnostics, CountsErrorsNotWarnings) {
  Diagnostics d;
  EXPECT_FALSE(d.hasErrors());
  d.warning(DiagKind::MissingSemicolonAccepted, {0, 1}, "w");
  EXPECT_FALSE(d.hasErrors());
  d.error(DiagKind::Expected, {0, 1}, "e");
  d.error(DiagKind::Expected, {0, 1}, "e2");
  EXPECT_TRUE(d.hasErrors());
  EXPECT_EQ(d.errorCount(), 2u);
  EXPECT_EQ(d.all().size(), 3u);
  d.clear();
  EXPECT_TRUE(d.all().empty());
}

TEST(Diagnostics, RendersClangStyleWithCaretAndTildes) {
  SourceFile f("m.acm", "class A()\n  x = 1e5\nend\n");
  Diagnostic d{Severity::Error, DiagKind::Expected, {17, 19}, "';' expected but 'e5' found", {}};
  EXPECT_EQ(renderDiagnostic(f, d),
            "m.acm:2:8: error: ';' expected but 'e5' found\n"
            "  x = 1e5\n"
            "       ^~\n");
}

TEST(Diagnostics, WarningWordAndEmptyRangeGivesCaretOnly) {
  SourceFile f("m.acm", "abc");
  Diagnostic d{Severity::Warning, DiagKind::Other, {1, 1}, "careful", {}};
  EXPECT_EQ(renderDiagnostic(f, d), "m.acm:1:2: warning: careful\nabc\n ^\n");
}

TEST(Diagnostics, TabsAreCopiedAndUnicodeCountsAsOneColumn) {
  SourceFile f("t.acm", "\t\xC3\xA9 = @");
  Diagnostic d{Severity::Error, DiagKind::IllegalCharacter, {6, 7}, "illegal character '@'", {}};
  EXPECT_EQ(renderDiagnostic(f, d),
            "t.acm:1:6: error: illegal character '@'\n\t\xC3\xA9 = @\n\t    ^\n");
}

TEST(Diagnostics, MultiLineRangeIsClippedToFirstLine) {
  SourceFile f("m.acm", "if x\n  y\nend");
  Diagnostic d{Severity::Error, DiagKind::Other, {0, 12}, "m", {}};
  EXPECT_EQ(renderDiagnostic(f, d), "m.acm:1:1: error: m\nif x\n^~~~\n");
}

TEST(Diagnostics, PositionAtEndOfFile) {
  SourceFile f("m.acm", "class A()\n");
  Diagnostic d{
      Severity::Error, DiagKind::Expected, {10, 10}, "'end' expected but end of file found", {}};
  EXPECT_EQ(renderDiagnostic(f, d),
            "m.acm:2:1: error: 'end' expected but end of file found\n\n^\n");
}

TEST(Diagnostics, NotesFollowTheirDiagnostic) {
  SourceFile f("m.acm", "class A() end\nclass A() end\n");
  Diagnostic d{Severity::Error, DiagKind::DuplicateClass, {20, 21}, "class A defined twice", {}};
  d.notes.push_back({{6, 7}, "first definition here"});
  std::string s = renderDiagnostic(f, d);
  EXPECT_NE(s.find("m.acm:2:7: error: class A defined twice\n"), std::string::npos);
  EXPECT_NE(s.find("m.acm:1:7: note: first definition here\n"), std::string::npos);
}

TEST(Diagnostics, InvalidUtf8InQuotedLineIsSanitised) {
  SourceFile f("b.acm",
               "x\xFF"
               "y");
  Diagnostic d{Severity::Error, DiagKind::InvalidUtf8, {1, 2}, "invalid UTF-8", {}};
  EXPECT_EQ(renderDiagnostic(f, d), "b.acm:1:2: error: invalid UTF-8\nx?y\n ^\n");
}

TEST(Diagnostics, RenderAllConcatenates) {
  SourceFile f("m.acm", "ab");
  std::vector<Diagnostic> ds{{Severity::Error, DiagKind::Other, {0, 1}, "a", {}},
                             {Severity::Error, DiagKind::Other, {1, 2}, "b", {}}};
  EXPECT_EQ(renderDiagnostics(f, ds), "m.acm:1:1: error: a\nab\n^\nm.acm:1:2: error: b\nab\n ^\n");
}
