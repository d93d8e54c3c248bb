// Lexer: text -> tokens (spec section 2, EXT keywords of 14.3; DIALECT-2015 1.1-1.4 with
// LexOptions::dialect2015).
//
// Two entry points share one scanner:
//  * tokenize(): the whole file, for the parser. Lexical errors go to Diagnostics; comments
//    and error tokens are dropped unless asked for.
//  * lexLine(): one line at a time, restartable at a line boundary, for the IDE highlighter.
//    The only state that crosses a line end is "inside a block comment" (strings cannot span
//    lines). It never reports diagnostics; errors show up as Tok::Error tokens or TokLexError
//    flags, and comments are always returned as Tok::Comment tokens.
#pragma once

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "core/lang/token.h"
#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen {

struct LexOptions {
  bool ext = true;               // implicit, lagrange, over, forces are reserved (EXT, 14.3)
  bool dialect2015 = false;      // the reserved words and operators of DIALECT-2015 1.2-1.3
  bool keepComments = false;     // tokenize(): also return Tok::Comment tokens
  bool keepErrorTokens = false;  // tokenize(): also return Tok::Error tokens
  size_t maxErrors = 100;        // tokenize(): after this many lexical errors, stop lexing
};

// What the lexer knows at a line boundary.
struct LexState {
  bool inBlockComment = false;
  friend bool operator==(const LexState&, const LexState&) = default;
};

// Lexes one line (its terminator may be included or not). Token ranges are byte offsets from
// the start of `line`. Appends to `out` (no EndOfFile token) and returns the state at the end
// of the line, to be passed in for the next line.
LexState lexLine(std::string_view line, LexState in, std::vector<Token>& out,
                 const LexOptions& opts = {});

// Lexes `text` as lexLine() does, handing each token to `f` until `f` returns false: for a
// reader that needs only the first tokens (the file header), without a vector of all of them.
void lexEach(std::string_view text, const LexOptions& opts,
             const std::function<bool(const Token&)>& f);

// Lexes a whole file. The result always ends with one EndOfFile token whose range is empty
// and sits at the end of the text.
std::vector<Token> tokenize(const SourceFile& file, Diagnostics& diags,
                            const LexOptions& opts = {});
// Same, for text that is not a SourceFile (offsets are into `text`).
std::vector<Token> tokenize(std::string_view text, Diagnostics& diags, const LexOptions& opts = {});

// Tok::Ident when `word` is not reserved (with or without EXT, in the 2013 or the 2015 dialect),
// else its keyword kind.
Tok keywordKind(std::string_view word, bool ext = true, bool dialect2015 = false);

// How the highlighter should colour an identifier that is not reserved (spec 2.3, 6, 10).
enum class NameClass : uint8_t {
  Plain,
  BuiltinFunction,  // sin, norm, not, xor, ... and EXT partial, ddt, dif
  BuiltinConstant,  // pi and the eight colour names
  SpecialName,      // self, parent, children, className, Main, Simulator, simulator, _3D, _3DView
};
NameClass classifyName(std::string_view ident);
bool isBuiltinFunction(std::string_view ident);
bool isBuiltinConstant(std::string_view ident);

// True for the characters that may start / continue an identifier (spec 2.2: any Unicode
// letter, '_' and, after the first, ASCII digits).
bool isIdentStart(char32_t c);
bool isIdentContinue(char32_t c);

}  // namespace acumen
