// Tokens of the Acumen 2013 lexical structure (spec section 2), plus the EXT keywords of 14.3.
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
  return k >= Tok::KwClass && k <= Tok::KwForces;
}
inline bool isOperator(Tok k) {
  return k >= Tok::LParen;
}

}  // namespace acumen
