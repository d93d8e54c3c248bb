#include "core/lang/lexer.h"
#include "core/lang/resolve.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace acumen;

namespace {

struct Lexed {
  std::vector<Token> toks;
  Diagnostics diags;
  std::string text;
};

Lexed lex(std::string text, LexOptions opts = {}) {
  Lexed l;
  l.text = std::move(text);
  l.toks = tokenize(std::string_view(l.text), l.diags, opts);
  return l;
}

std::vector<Tok> kinds(const Lexed& l) {
  std::vector<Tok> k;
  for (const auto& t : l.toks) k.push_back(t.kind);
  return k;
}

std::string spell(const Lexed& l, size_t i) {
  const auto& r = l.toks.at(i).range;
  return l.text.substr(r.begin, r.end - r.begin);
}

}  // namespace

TEST(Lexer, EmptyTextGivesOnlyEndOfFile) {
  auto l = lex("");
  ASSERT_EQ(l.toks.size(), 1u);
  EXPECT_EQ(l.toks[0].kind, Tok::EndOfFile);
  EXPECT_TRUE(l.diags.all().empty());
}

TEST(Lexer, IdentifiersAndPrimesAreSeparateTokens) {
  auto l = lex("x'' _3D m_1 Pos");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Prime, Tok::Prime, Tok::Ident, Tok::Ident,
                                        Tok::Ident, Tok::EndOfFile}));
  EXPECT_EQ(spell(l, 3), "_3D");
  EXPECT_EQ(spell(l, 5), "Pos");
}

TEST(Lexer, ThreeDIsIntThenIdent) {
  auto l = lex("3D");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::IntLit, Tok::Ident, Tok::EndOfFile}));
  EXPECT_EQ(l.toks[0].ival, 3);
}

TEST(Lexer, UnicodeLettersFormIdentifiers) {
  auto l =
      lex("\xCE\xB8"
          "1 = caf\xC3\xA9");  // θ1 = café
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Equals, Tok::Ident, Tok::EndOfFile}));
  EXPECT_EQ(spell(l, 0),
            "\xCE\xB8"
            "1");
  EXPECT_EQ(spell(l, 2), "caf\xC3\xA9");
}

TEST(Lexer, AllReservedWords) {
  const char* words[] = {"class", "end",   "private", "if",    "else",   "switch",     "case",
                         "for",   "in",    "sum",     "let",   "create", "terminate",  "move",
                         "type",  "claim", "true",    "false", "none",   "Continuous", "Discrete"};
  for (const char* w : words) {
    EXPECT_TRUE(isKeyword(keywordKind(w, false))) << w;
    EXPECT_STREQ(tokenSpelling(keywordKind(w, false)), w);
  }
  EXPECT_EQ(keywordKind("True"), Tok::Ident);  // the paper's True is not a boolean
  EXPECT_EQ(keywordKind("FixedPoint"), Tok::Ident);
  EXPECT_EQ(keywordKind("self"), Tok::Ident);
}

TEST(Lexer, ExtKeywordsOnlyInExtMode) {
  for (const char* w : {"implicit", "lagrange", "over", "forces"}) {
    EXPECT_TRUE(isKeyword(keywordKind(w, true))) << w;
    EXPECT_EQ(keywordKind(w, false), Tok::Ident) << w;
  }
  LexOptions strict;
  strict.ext = false;
  EXPECT_EQ(lex("over", strict).toks[0].kind, Tok::Ident);
  EXPECT_EQ(lex("over").toks[0].kind, Tok::KwOver);
  // partial, ddt and dif stay ordinary names.
  EXPECT_EQ(lex("partial ddt dif").toks[2].kind, Tok::Ident);
}

TEST(Lexer, NumberRules) {
  auto l = lex("0 42 1.5 2. 1.0e-3 6.02E23 3.e2 2147483647");
  EXPECT_EQ(l.toks[0].kind, Tok::IntLit);
  EXPECT_EQ(l.toks[1].ival, 42);
  EXPECT_EQ(l.toks[2].kind, Tok::FloatLit);
  EXPECT_EQ(l.toks[2].dval, 1.5);
  EXPECT_EQ(l.toks[3].kind, Tok::FloatLit);
  EXPECT_EQ(l.toks[3].dval, 2.0);
  EXPECT_EQ(l.toks[4].dval, 1.0e-3);
  EXPECT_EQ(l.toks[5].dval, 6.02e23);
  EXPECT_EQ(l.toks[6].dval, 300.0);
  EXPECT_EQ(l.toks[7].kind, Tok::IntLit);
  EXPECT_EQ(l.toks[7].ival, 2147483647);
  EXPECT_TRUE(l.diags.all().empty());
}

TEST(Lexer, Quirk1ExponentNeedsDecimalPoint) {
  auto l = lex("1e5");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::IntLit, Tok::Ident, Tok::EndOfFile}));
  EXPECT_EQ(spell(l, 1), "e5");
  auto m = lex("x = 1e-3");  // 1, e, -, 3
  EXPECT_EQ(kinds(m), (std::vector<Tok>{Tok::Ident, Tok::Equals, Tok::IntLit, Tok::Ident,
                                        Tok::Minus, Tok::IntLit, Tok::EndOfFile}));
}

TEST(Lexer, LeadingPointIsNotANumber) {
  auto l = lex(".5");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Dot, Tok::IntLit, Tok::EndOfFile}));
}

TEST(Lexer, MinusIsSeparate) {
  auto l = lex("-3");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Minus, Tok::IntLit, Tok::EndOfFile}));
}

TEST(Lexer, TwoDotStarThreeIsFloatTimesInt) {
  auto l = lex("2.*3");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::FloatLit, Tok::Star, Tok::IntLit, Tok::EndOfFile}));
  EXPECT_EQ(l.toks[0].dval, 2.0);
}

TEST(Lexer, IntervalDotsAfterInteger) {
  auto l = lex("[1..2]");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::LBracket, Tok::IntLit, Tok::DotDot, Tok::IntLit,
                                        Tok::RBracket, Tok::EndOfFile}));
}

TEST(Lexer, IntegerOverflowIsPositionedError) {
  auto l = lex("x := 2147483648");
  ASSERT_EQ(l.diags.all().size(), 1u);
  const auto& d = l.diags.all()[0];
  EXPECT_EQ(d.kind, DiagKind::IntegerTooLarge);
  EXPECT_EQ(d.range.begin, 5u);
  EXPECT_EQ(d.range.end, 15u);
  EXPECT_EQ(l.toks[2].kind, Tok::IntLit);
  EXPECT_TRUE(l.toks[2].flags & TokLexError);
  EXPECT_EQ(lex("99999999999999999999999999").diags.all().size(), 1u);
}

TEST(Lexer, HugeFloatIsInfinityNotError) {
  auto l = lex("1.0e999 1.0e-999");
  EXPECT_TRUE(std::isinf(l.toks[0].dval));
  EXPECT_EQ(l.toks[1].dval, 0.0);
  EXPECT_TRUE(l.diags.all().empty());
}

TEST(Lexer, StringsHaveNoEscapes) {
  auto l = lex(R"("a\b" "car.obj")");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::StringLit, Tok::StringLit, Tok::EndOfFile}));
  EXPECT_EQ(spell(l, 0), R"("a\b")");
}

TEST(Lexer, UnclosedStringEndsAtLineEnd) {
  auto l = lex("s := \"abc\nx");
  ASSERT_EQ(l.diags.all().size(), 1u);
  EXPECT_EQ(l.diags.all()[0].kind, DiagKind::UnclosedString);
  EXPECT_EQ(l.diags.all()[0].range.begin, 5u);
  EXPECT_EQ(l.toks[2].kind, Tok::StringLit);
  EXPECT_EQ(l.toks[3].kind, Tok::Ident);  // lexing goes on on the next line
}

TEST(Lexer, Comments) {
  auto l = lex("a // b c\n d /* e \n f */ g");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Ident, Tok::Ident, Tok::EndOfFile}));
  LexOptions keep;
  keep.keepComments = true;
  auto k = lex("a // b\n/* c */", keep);
  EXPECT_EQ(kinds(k), (std::vector<Tok>{Tok::Ident, Tok::Comment, Tok::Comment, Tok::EndOfFile}));
  EXPECT_EQ(spell(k, 1), "// b");
  EXPECT_EQ(spell(k, 2), "/* c */");
}

TEST(Lexer, BlockCommentsDoNotNest) {
  auto l = lex("/* a /* b */ c */");
  // The first */ ends the comment: c, *, / remain.
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Star, Tok::Slash, Tok::EndOfFile}));
}

TEST(Lexer, CommentBetweenNameAndPrime) {
  auto l = lex("x/* c */'");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Prime, Tok::EndOfFile}));
}

TEST(Lexer, UnclosedCommentIsPositionedError) {
  auto l = lex("x = 1;\n  /* never closed\n");
  ASSERT_EQ(l.diags.all().size(), 1u);
  EXPECT_EQ(l.diags.all()[0].kind, DiagKind::UnclosedComment);
  EXPECT_EQ(l.diags.all()[0].range.begin, 9u);
}

TEST(Lexer, LongestMatchOperators) {
  auto l =
      lex("( ) [ ] { } ; , ' . : @ = := =[i] =[t] + - * / ^ % .+ .- .* ./ .^ < > <= >= == ~= "
          "&& || & | << >> .. +/-");
  std::vector<Tok> want{
      Tok::LParen,  Tok::RParen,   Tok::LBracket, Tok::RBracket, Tok::LBrace,    Tok::RBrace,
      Tok::Semi,    Tok::Comma,    Tok::Prime,    Tok::Dot,      Tok::Colon,     Tok::At,
      Tok::Equals,  Tok::ColonEq,  Tok::EqI,      Tok::EqT,      Tok::Plus,      Tok::Minus,
      Tok::Star,    Tok::Slash,    Tok::Caret,    Tok::Percent,  Tok::DotPlus,   Tok::DotMinus,
      Tok::DotStar, Tok::DotSlash, Tok::DotCaret, Tok::Lt,       Tok::Gt,        Tok::Le,
      Tok::Ge,      Tok::EqEq,     Tok::Neq,      Tok::AndAnd,   Tok::OrOr,      Tok::Amp,
      Tok::Pipe,    Tok::Shl,      Tok::Shr,      Tok::DotDot,   Tok::PlusMinus, Tok::EndOfFile};
  EXPECT_EQ(kinds(l), want);
  EXPECT_TRUE(l.diags.all().empty());
  for (size_t i = 0; i + 1 < l.toks.size(); ++i) {
    EXPECT_EQ(spell(l, i), tokenSpelling(l.toks[i].kind));
  }
}

TEST(Lexer, Quirk2EqIWithoutSpaces) {
  auto l = lex("p=[i]");
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::EqI, Tok::EndOfFile}));
  auto m = lex("p = [i]");
  EXPECT_EQ(kinds(m), (std::vector<Tok>{Tok::Ident, Tok::Equals, Tok::LBracket, Tok::Ident,
                                        Tok::RBracket, Tok::EndOfFile}));
  auto n = lex("p=[j]");
  EXPECT_EQ(kinds(n), (std::vector<Tok>{Tok::Ident, Tok::Equals, Tok::LBracket, Tok::Ident,
                                        Tok::RBracket, Tok::EndOfFile}));
}

TEST(Lexer, PlusSlashWithoutMinusIsTwoTokens) {
  auto l = lex("a+/b");
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::Ident, Tok::Plus, Tok::Slash, Tok::Ident, Tok::EndOfFile}));
}

TEST(Lexer, IllegalCharactersArePositionedAndCoalesced) {
  auto l = lex("x = 1 #$ y ! ~");
  ASSERT_EQ(l.diags.all().size(), 3u);
  EXPECT_EQ(l.diags.all()[0].kind, DiagKind::IllegalCharacter);
  EXPECT_EQ(l.diags.all()[0].range.begin, 6u);
  EXPECT_EQ(l.diags.all()[0].range.end, 8u);
  EXPECT_EQ(l.diags.all()[0].message, "illegal character '#'");
  EXPECT_EQ(l.diags.all()[1].range.begin, 11u);
  EXPECT_EQ(l.diags.all()[2].message, "illegal character '~'");
  // Error tokens are dropped from the parser's stream.
  EXPECT_EQ(kinds(l),
            (std::vector<Tok>{Tok::Ident, Tok::Equals, Tok::IntLit, Tok::Ident, Tok::EndOfFile}));
}

TEST(Lexer, NonLetterUnicodeIsIllegal) {
  auto l = lex("a \xE2\x82\xAC b");  // €
  ASSERT_EQ(l.diags.all().size(), 1u);
  EXPECT_EQ(l.diags.all()[0].message, "illegal character U+20AC");
}

TEST(Lexer, InvalidUtf8IsPositionedError) {
  auto l = lex("x = \xFF\xFE 1");
  ASSERT_EQ(l.diags.all().size(), 1u);
  EXPECT_EQ(l.diags.all()[0].kind, DiagKind::InvalidUtf8);
  EXPECT_EQ(l.diags.all()[0].range.begin, 4u);
  EXPECT_EQ(l.diags.all()[0].range.end, 6u);
  // Overlong encodings and surrogates are invalid too.
  EXPECT_EQ(lex("\xC0\xAF").diags.all().size(), 1u);
  EXPECT_EQ(lex("\xED\xA0\x80").diags.all().size(), 1u);
  // Invalid bytes in a comment or string are reported as well.
  EXPECT_EQ(lex("// caf\xE9\n").diags.all()[0].kind, DiagKind::InvalidUtf8);
  EXPECT_EQ(lex("\"caf\xE9\"").diags.all()[0].kind, DiagKind::InvalidUtf8);
}

TEST(Lexer, ControlCharactersAreWhiteSpace) {
  auto l = lex(std::string("a\0\x01\tb\x1f", 6));
  EXPECT_EQ(kinds(l), (std::vector<Tok>{Tok::Ident, Tok::Ident, Tok::EndOfFile}));
}

TEST(Lexer, BinaryGarbageStopsAfterErrorLimit) {
  std::string g;
  for (int i = 0; i < 100000; ++i) g += static_cast<char>((i * 7919 + 13) % 256);
  auto l = lex(g);
  EXPECT_FALSE(l.diags.all().empty());
  EXPECT_LE(l.diags.all().size(), 101u);
  EXPECT_EQ(l.toks.back().kind, Tok::EndOfFile);
}

TEST(LexLine, RestartsInsideBlockComment) {
  std::vector<Token> out;
  LexState s = lexLine("x = 1 /* start", {}, out);
  EXPECT_TRUE(s.inBlockComment);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[3].kind, Tok::Comment);
  EXPECT_EQ(out[3].range.begin, 6u);
  EXPECT_EQ(out[3].range.end, 14u);
  out.clear();
  s = lexLine("", s, out);  // an empty line inside the comment
  EXPECT_TRUE(s.inBlockComment);
  EXPECT_TRUE(out.empty());
  s = lexLine("still */ y'", s, out);
  EXPECT_FALSE(s.inBlockComment);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].kind, Tok::Comment);
  EXPECT_EQ(out[0].range.begin, 0u);
  EXPECT_EQ(out[0].range.end, 8u);
  EXPECT_EQ(out[1].kind, Tok::Ident);
  EXPECT_EQ(out[2].kind, Tok::Prime);
}

TEST(LexLine, ErrorsAreTokensNotDiagnostics) {
  std::vector<Token> out;
  LexState s = lexLine("s := \"open # 99999999999", {}, out);
  EXPECT_FALSE(s.inBlockComment);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[2].kind, Tok::StringLit);
  EXPECT_TRUE(out[2].flags & TokUnterminated);
  out.clear();
  lexLine("a # 99999999999", {}, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[1].kind, Tok::Error);
  EXPECT_TRUE(out[2].flags & TokLexError);
}

TEST(LexLine, LineTerminatorIsWhiteSpace) {
  std::vector<Token> out;
  lexLine("a // c\r\n", {}, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].range.end, 6u);
}

TEST(LexLine, AgreesWithWholeFileTokenizer) {
  std::string text =
      "class A(x)\n  private y := 1.5; /* multi\n line */ s := \"t\" end\n"
      "  y' = -x^2 +/- 0.1 // c\nend\n";
  Diagnostics d;
  LexOptions keep;
  keep.keepComments = true;
  auto whole = tokenize(std::string_view(text), d, keep);
  std::vector<Token> lines;
  LexState st;
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    std::string_view line(text.data() + start, nl - start);
    std::vector<Token> out;
    st = lexLine(line, st, out);
    for (auto t : out) {
      t.range.begin += static_cast<uint32_t>(start);
      t.range.end += static_cast<uint32_t>(start);
      lines.push_back(t);
    }
    start = nl + 1;
  }
  // The multi-line comment is one token in the file and two in lines; compare the rest.
  std::vector<Token> a, b;
  for (auto& t : whole)
    if (t.kind != Tok::Comment && t.kind != Tok::EndOfFile) a.push_back(t);
  for (auto& t : lines)
    if (t.kind != Tok::Comment) b.push_back(t);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind) << i;
    EXPECT_EQ(a[i].range, b[i].range) << i;
  }
}

TEST(Lexer, ClassifiesBuiltinNames) {
  EXPECT_EQ(classifyName("sin"), NameClass::BuiltinFunction);
  EXPECT_EQ(classifyName("norm"), NameClass::BuiltinFunction);
  EXPECT_EQ(classifyName("partial"), NameClass::BuiltinFunction);
  EXPECT_EQ(classifyName("pi"), NameClass::BuiltinConstant);
  EXPECT_EQ(classifyName("magenta"), NameClass::BuiltinConstant);
  EXPECT_EQ(classifyName("_3D"), NameClass::SpecialName);
  EXPECT_EQ(classifyName("self"), NameClass::SpecialName);
  EXPECT_EQ(classifyName("x"), NameClass::Plain);
  EXPECT_EQ(classifyName("min"), NameClass::Plain);  // not in 2013 (6.9)
}

TEST(Lexer, HighlighterFunctionsAgreeWithTheResolver) {
  // Every function of spec 6 that the resolver accepts is coloured as a function, and the only
  // extra names are the EXT operators of 14.3 (which the symbolic pass removes before).
  const char* spec6[] = {"not",    "xor",    "atan2", "dot",       "cross",    "norm",
                         "length", "sin",    "cos",   "tan",       "asin",     "acos",
                         "atan",   "sinh",   "cosh",  "tanh",      "exp",      "log",
                         "log10",  "sqrt",   "cbrt",  "floor",     "ceil",     "rint",
                         "round",  "signum", "abs",   "toRadians", "toDegrees"};
  for (const char* f : spec6) {
    EXPECT_TRUE(isBuiltinFunction(f)) << f;
    EXPECT_TRUE(isKnownFunction(f)) << f;
  }
  for (const char* f : {"partial", "ddt", "dif"}) {
    EXPECT_TRUE(isBuiltinFunction(f)) << f;
    EXPECT_FALSE(isKnownFunction(f)) << f;
  }
}
