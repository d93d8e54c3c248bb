// Tokens of the Acumen 2013 lexical structure (spec section 2), plus the EXT keywords of 14.3
// and the reserved words, directives and operators of the 2015 dialect (DIALECT-2015 1.2-1.4).
#pragma once

#include <cstdint>
#include <string_view>

#include "core/support/source.h"

namespace acumen {

enum class Tok : uint8_t {
  EndOfFile,
  Error,    // an illegal character or a run of invalid UTF-8 (already reported)
  Comment,  // only produced when comments are kept (the IDE highlighter)

  Ident,
  IntLit,
  FloatLit,
  StringLit,

  // The 21 reserved words of 2013 (spec 2.3).
  KwClass,
  KwEnd,
  KwPrivate,
  KwIf,
  KwElse,
  KwSwitch,
  KwCase,
  KwFor,
  KwIn,
  KwSum,
  KwLet,
  KwCreate,
  KwTerminate,
  KwMove,
  KwType,
  KwClaim,
  KwTrue,
  KwFalse,
  KwNone,
  KwContinuous,
  KwDiscrete,
  // Reserved only in EXT mode (spec 14.3).
  KwImplicit,
  KwLagrange,
  KwOver,
  KwForces,
  // Reserved only in the 2015 dialect (DIALECT-2015 1.2); 'end', 'case', 'none', 'Discrete',
  // 'Continuous' and the shared words above keep their 2013 kinds.
  KwModel,
  KwInitially,
  KwAlways,
  KwThen,
  KwElseif,
  KwNoelse,
  KwMatch,
  KwWith,
  KwForeach,
  KwDo,
  KwHypothesis,
  KwTypeOf,
  KwCross,
  KwDot,
  KwZeros,
  KwOnes,
  Kw3D,    // _3D
  KwPlot,  // _plot
  KwInit,
  KwInitial,
  KwFixedPoint,

  // Directives (DIALECT-2015 1.4), lexed in both dialects.
  HashInclude,    // #include
  HashSemantics,  // #semantics

  // Punctuation and operators (spec 2.5).
  LParen,     // (
  RParen,     // )
  LBracket,   // [
  RBracket,   // ]
  LBrace,     // {
  RBrace,     // }
  Semi,       // ;
  Comma,      // ,
  Prime,      // '
  Dot,        // .
  Colon,      // :
  At,         // @
  Equals,     // =
  ColonEq,    // :=
  EqI,        // =[i]
  EqT,        // =[t]
  Plus,       // +
  Minus,      // -
  Star,       // *
  Slash,      // /
  Caret,      // ^
  Percent,    // %
  DotPlus,    // .+
  DotMinus,   // .-
  DotStar,    // .*
  DotSlash,   // ./
  DotCaret,   // .^
  Lt,         // <
  Gt,         // >
  Le,         // <=
  Ge,         // >=
  EqEq,       // ==
  Neq,        // ~=
  AndAnd,     // &&
  OrOr,       // ||
  Amp,        // &
  Pipe,       // |
  Shl,        // <<
  Shr,        // >>
  DotDot,     // ..
  PlusMinus,  // +/-
  LtGt,       // <>        (2015 dialect: not equal)
  Question,   // ?         (2015 dialect: field test a?f)
  Arrow,      // ->        (2015 dialect: match clauses)
};

// Flags on a token.
enum TokFlags : uint8_t {
  TokNone = 0,
  TokLexError = 1,      // the token carries a lexical error (unclosed string, too large int)
  TokUnterminated = 2,  // a string or block comment that does not end where it should
};

struct Token {
  Tok kind = Tok::EndOfFile;
  uint8_t flags = TokNone;
  SourceRange range;  // byte offsets into the text that was lexed
  int32_t ival = 0;   // IntLit
  double dval = 0.0;  // FloatLit
};

// A short description of a token kind for messages: "'end'", "identifier", "end of file".
const char* tokenKindName(Tok kind);
// The spelling of punctuation and keywords ("+/-", "class"); nullptr for the other kinds.
const char* tokenSpelling(Tok kind);

inline bool isKeyword(Tok k) {
  return k >= Tok::KwClass && k <= Tok::KwFixedPoint;
}
inline bool isOperator(Tok k) {
  return k >= Tok::LParen;
}

}  // namespace acumen
