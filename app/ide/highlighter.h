// Syntax highlighting driven by the core lexer (core/lang/lexer.h), one line at a time:
// QSyntaxHighlighter's block state carries the lexer's "inside a block comment" flag, so a
// change re-lexes only until the state at a line end stops changing (spec 11.3).
#pragma once

#include <QSyntaxHighlighter>
#include <QTextBlock>
#include <QTextCharFormat>

namespace acumen::ide {

class Highlighter : public QSyntaxHighlighter {
  Q_OBJECT
 public:
  enum Role {
    Keyword,
    Function,
    Constant,
    Special,
    Number,
    String,
    Comment,
    Operator,
    Error,
    Count
  };

  explicit Highlighter(QTextDocument* document);

  // README and other non-model files are shown as plain text.
  void setEnabled(bool on);
  // Lazy mode (huge files): every line is still lexed, to carry the comment state, but only
  // the lines on screen get formats; formatVisible() formats the lines that scroll into view.
  void setLazy(bool on);
  bool isLazy() const { return m_lazy; }
  void formatVisible(int firstBlock, int lastBlock);
  bool isEnabled() const { return m_enabled; }
  // True when the document is in the 2015 dialect (its own reserved words: model, then, ...).
  bool isDialect2015() const { return m_dialect2015; }
  const QTextCharFormat& format(Role role) const { return m_formats[role]; }
  // Whether a block comment is still open at the end of this line (its block state).
  static bool endsInBlockComment(const QTextBlock& block);

 protected:
  void highlightBlock(const QString& text) override;

 private:
  QTextCharFormat m_formats[Count];
  // A line's block state: a comment open at its end, and the dialect it was coloured with.
  static constexpr int kInComment = 1, kDialect2015 = 2;
  static constexpr int kDialectWindow = 8192;  // characters read to find the first definition
  void checkDialect(const QTextBlock& current);
  QString m_head;  // the text readFileHeader() last judged
  bool m_dialect2015 = false;
  bool m_enabled = true;
  bool m_lazy = false;
  bool m_force = false;
  int m_visibleFirst = 0;
  int m_visibleLast = -1;
};

}  // namespace acumen::ide
