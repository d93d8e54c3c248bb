#include "app/ide/highlighter.h"

#include <QTextBlock>
#include <vector>

#include "app/ide/text_positions.h"
#include "core/lang/lexer.h"
#include "core/lang/parser.h"

namespace acumen::ide {

Highlighter::Highlighter(QTextDocument* document) : QSyntaxHighlighter(document) {
  auto make = [](QColor c, bool bold = false) {
    QTextCharFormat f;
    f.setForeground(c);
    if (bold) f.setFontWeight(QFont::Bold);
    return f;
  };
  m_formats[Keyword] = make(QColor(0x00, 0x00, 0xa0), true);
  m_formats[Function] = make(QColor(0x00, 0x70, 0x80));
  m_formats[Constant] = make(QColor(0x80, 0x00, 0x80));
  m_formats[Special] = make(QColor(0x80, 0x40, 0x00), true);
  m_formats[Number] = make(QColor(0xb0, 0x50, 0x00));
  m_formats[String] = make(QColor(0x10, 0x80, 0x10));
  m_formats[Comment] = make(QColor(0x80, 0x80, 0x80));  // not italic (11.3)
  m_formats[Operator] = make(QColor(0x60, 0x20, 0x20));
  m_formats[Error] = make(QColor(0xd0, 0x00, 0x00));
  m_formats[Error].setUnderlineStyle(QTextCharFormat::WaveUnderline);
  m_formats[Error].setUnderlineColor(QColor(0xd0, 0x00, 0x00));
}

void Highlighter::setEnabled(bool on) {
  if (on == m_enabled) return;
  m_enabled = on;
  rehighlight();
}

namespace {
struct Formatted : QTextBlockUserData {};  // marks a block that has its formats (lazy mode)
}  // namespace

void Highlighter::setLazy(bool on) {
  m_lazy = on;
}

void Highlighter::formatVisible(int firstBlock, int lastBlock) {
  m_visibleFirst = firstBlock;
  m_visibleLast = lastBlock;
  if (!m_lazy || !m_enabled || !document()) return;
  for (QTextBlock b = document()->findBlockByNumber(firstBlock);
       b.isValid() && b.blockNumber() <= lastBlock; b = b.next()) {
    if (b.userData()) continue;
    m_force = true;
    rehighlightBlock(b);
    m_force = false;
  }
}

// The reserved words depend on the file's dialect (DIALECT-2015 1.5), which the parser's own
// readFileHeader() decides from the first definition. Checked whenever a line of the head is
// highlighted: only an edit there can change it, and by then the document holds the new text
// (a contentsChange handler may see the document half-replaced: setPlainText() reports the
// clear before the insert, which read every file as an empty one, that is 2015). The dialect
// is part of each line's block state, so when it changes QSyntaxHighlighter carries the new
// colours down the whole file by itself; only the lines above need a second look.
void Highlighter::checkDialect(const QTextBlock& current) {
  QString head;
  for (QTextBlock b = document()->begin(); b.isValid() && head.size() < kDialectWindow;
       b = b.next()) {
    head += b.text();
    head += QLatin1Char('\n');
  }
  head.truncate(kDialectWindow);
  if (head == m_head || head.trimmed().isEmpty()) return;  // an empty file has no words
  m_head = head;
  QByteArray utf8 = head.toUtf8();
  bool d15 = readFileHeader(SourceFile("", std::string(utf8.constData(), utf8.size()))).dialect ==
             Dialect::Acumen2015;
  if (d15 == m_dialect2015) return;
  m_dialect2015 = d15;
  int above = current.blockNumber();
  if (above == 0) return;
  QMetaObject::invokeMethod(
      this,
      [this, above] {
        for (QTextBlock b = document()->begin(); b.isValid() && b.blockNumber() < above;
             b = b.next())
          rehighlightBlock(b);
      },
      Qt::QueuedConnection);
}

bool Highlighter::endsInBlockComment(const QTextBlock& block) {
  return block.userState() > 0 && (block.userState() & kInComment);
}

void Highlighter::highlightBlock(const QString& text) {
  if (!m_enabled) {
    setCurrentBlockState(0);
    return;
  }
  if (currentBlock().position() < kDialectWindow) checkDialect(currentBlock());
  int number = currentBlock().blockNumber();
  bool format = !m_lazy || m_force || (number >= m_visibleFirst && number <= m_visibleLast);
  LexState in;
  const int previous = previousBlockState();  // -1 for the first line
  in.inBlockComment = previous > 0 && (previous & kInComment);
  QByteArray utf8 = text.toUtf8();
  std::vector<Token> tokens;
  tokens.reserve(16);
  LexOptions lo;
  lo.dialect2015 = m_dialect2015;
  LexState out =
      lexLine(std::string_view(utf8.constData(), static_cast<size_t>(utf8.size())), in, tokens, lo);
  setCurrentBlockState((out.inBlockComment ? kInComment : 0) | (m_dialect2015 ? kDialect2015 : 0));
  if (!format) {
    setCurrentBlockUserData(nullptr);
    return;
  }
  if (m_lazy) setCurrentBlockUserData(new Formatted);

  Utf8Index index(text, utf8);
  for (const Token& t : tokens) {
    Role role = Count;
    switch (t.kind) {
      case Tok::Comment:
        role = Comment;
        break;
      case Tok::Error:
        role = Error;
        break;
      case Tok::IntLit:
      case Tok::FloatLit:
        role = Number;
        break;
      case Tok::StringLit:
        role = String;
        break;
      case Tok::KwTrue:
      case Tok::KwFalse:
      case Tok::KwNone:
        role = Constant;
        break;
      case Tok::Ident: {
        std::string_view word(utf8.constData() + t.range.begin, t.range.end - t.range.begin);
        switch (classifyName(word)) {
          case NameClass::BuiltinFunction:
            role = Function;
            break;
          case NameClass::BuiltinConstant:
            role = Constant;
            break;
          case NameClass::SpecialName:
            role = Special;
            break;
          case NameClass::Plain:
            break;
        }
        break;
      }
      default:
        if (isKeyword(t.kind))
          role = Keyword;
        else if (isOperator(t.kind) && t.kind != Tok::Semi && t.kind != Tok::Comma)
          role = Operator;
        break;
    }
    if (role == Count) continue;
    int b = index.toChar(t.range.begin);
    int e = index.toChar(t.range.end);
    QTextCharFormat f = m_formats[role];
    if ((t.flags & TokLexError) && role != Error) {
      f.setUnderlineStyle(QTextCharFormat::WaveUnderline);
      f.setUnderlineColor(QColor(0xd0, 0x00, 0x00));
    }
    setFormat(b, e - b, f);
  }
}

}  // namespace acumen::ide
