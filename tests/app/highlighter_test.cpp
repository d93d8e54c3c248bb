// The highlighter colours each line with the core lexer's tokens and carries the
// "inside a block comment" state across lines (spec 11.3).
#include <QTextBlock>
#include <QTextDocument>
#include <QTextLayout>
#include <QtTest>

#include "app/ide/highlighter.h"

using acumen::ide::Highlighter;

class HighlighterTest : public QObject {
  Q_OBJECT

  // The format applied at `column` of line `line`, or a default format when none.
  static QTextCharFormat formatAt(QTextDocument& doc, int line, int column) {
    QTextBlock b = doc.findBlockByNumber(line);
    for (const QTextLayout::FormatRange& r : b.layout()->formats())
      if (column >= r.start && column < r.start + r.length) return r.format;
    return {};
  }
  // QSyntaxHighlighter highlights a fresh document from the event loop; do it now.
  static void load(QTextDocument& doc, Highlighter& h, const QString& text) {
    doc.setPlainText(text);
    h.rehighlight();
    QCoreApplication::processEvents();  // the delayed first pass, so later edits are incremental
  }
  static bool same(const QTextCharFormat& a, const QTextCharFormat& b) {
    return a.foreground() == b.foreground() && a.fontWeight() == b.fontWeight();
  }

 private slots:
  void coloursTokensOfOneLine() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("class Ball(h0) x' = sin(pi) + 2.5 * \"s\" // c"));
    QVERIFY(same(formatAt(doc, 0, 0), h.format(Highlighter::Keyword)));    // class
    QVERIFY(formatAt(doc, 0, 6).foreground() == QBrush());                 // Ball: plain
    QVERIFY(same(formatAt(doc, 0, 20), h.format(Highlighter::Function)));  // sin
    QVERIFY(same(formatAt(doc, 0, 24), h.format(Highlighter::Constant)));  // pi
    QVERIFY(same(formatAt(doc, 0, 30), h.format(Highlighter::Number)));    // 2.5
    QVERIFY(same(formatAt(doc, 0, 36), h.format(Highlighter::String)));    // "s"
    QVERIFY(same(formatAt(doc, 0, 41), h.format(Highlighter::Comment)));   // // c
    QVERIFY(same(formatAt(doc, 0, 16), h.format(Highlighter::Operator)));  // the prime
    QVERIFY(same(formatAt(doc, 0, 18), h.format(Highlighter::Operator)));  // =
  }

  void the2015DialectHasItsOwnKeywords() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("model Main(s) =\nalways if x <> 1 then x+ = 1 noelse"));
    QCoreApplication::processEvents();
    QVERIFY(h.isDialect2015());
    QVERIFY(same(formatAt(doc, 0, 0), h.format(Highlighter::Keyword)));    // model
    QVERIFY(same(formatAt(doc, 1, 0), h.format(Highlighter::Keyword)));    // always
    QVERIFY(same(formatAt(doc, 1, 17), h.format(Highlighter::Keyword)));   // then
    QVERIFY(same(formatAt(doc, 1, 29), h.format(Highlighter::Keyword)));   // noelse
    QVERIFY(same(formatAt(doc, 1, 12), h.format(Highlighter::Operator)));  // <>
    // The same words in a 2013 file are plain names.
    load(doc, h, QStringLiteral("class Main(s)\n  private model := 0 end end"));
    QCoreApplication::processEvents();
    QVERIFY(!h.isDialect2015());
    QVERIFY(formatAt(doc, 1, 10).foreground() == QBrush());              // model
    QVERIFY(same(formatAt(doc, 0, 0), h.format(Highlighter::Keyword)));  // class
    QVERIFY(same(formatAt(doc, 1, 2), h.format(Highlighter::Keyword)));  // private
  }

  // Typing changes the dialect: every line is recoloured with the new reserved words, also
  // lines the incremental pass would not revisit. Comments and directives before the first
  // definition do not decide (DIALECT-2015 1.5, the parser's readFileHeader()).
  void editingTheFirstDefinitionSwitchesTheDialect() {
    QTextDocument doc;
    doc.documentLayout();  // as in the editor: without a layout, edits report no change
    Highlighter h(&doc);
    load(doc, h,
         QStringLiteral("// a model of a ball\n#semantics \"2015 Reference\"\n"
                        "class Main(s)\n  private then := 1 end\n  switch then case 1 end\nend"));
    QVERIFY(!h.isDialect2015());
    QVERIFY(same(formatAt(doc, 2, 0), h.format(Highlighter::Keyword)));  // class
    QVERIFY(same(formatAt(doc, 4, 2), h.format(Highlighter::Keyword)));  // switch
    QVERIFY(formatAt(doc, 3, 10).foreground() == QBrush());              // then: a name
    QTextCursor c(doc.findBlockByNumber(2));
    c.movePosition(QTextCursor::EndOfWord, QTextCursor::KeepAnchor);
    c.insertText(QStringLiteral("model"));
    QCoreApplication::processEvents();
    QCOMPARE(doc.findBlockByNumber(2).text(), QStringLiteral("model Main(s)"));
    QVERIFY(h.isDialect2015());
    QVERIFY(same(formatAt(doc, 2, 0), h.format(Highlighter::Keyword)));   // model
    QVERIFY(same(formatAt(doc, 3, 10), h.format(Highlighter::Keyword)));  // then
    QVERIFY(formatAt(doc, 4, 2).foreground() == QBrush());                // switch: a name
    QVERIFY(same(formatAt(doc, 0, 0), h.format(Highlighter::Comment)));
    // And back.
    c = QTextCursor(doc.findBlockByNumber(2));
    c.movePosition(QTextCursor::EndOfWord, QTextCursor::KeepAnchor);
    c.insertText(QStringLiteral("class"));
    QCoreApplication::processEvents();
    QVERIFY(!h.isDialect2015());
    QVERIFY(same(formatAt(doc, 4, 2), h.format(Highlighter::Keyword)));  // switch
    QVERIFY(formatAt(doc, 3, 10).foreground() == QBrush());              // then
  }

  void blockCommentSpansLines() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("x = 1; /* start\nclass inside\nend */ y = 2\nclass"));
    QVERIFY(Highlighter::endsInBlockComment(doc.findBlockByNumber(0)));
    QVERIFY(Highlighter::endsInBlockComment(doc.findBlockByNumber(1)));
    QVERIFY(!Highlighter::endsInBlockComment(doc.findBlockByNumber(2)));
    QVERIFY(same(formatAt(doc, 1, 0), h.format(Highlighter::Comment)));  // "class" in comment
    QVERIFY(same(formatAt(doc, 2, 0), h.format(Highlighter::Comment)));  // "end */"
    QVERIFY(same(formatAt(doc, 2, 11), h.format(Highlighter::Number)));  // 2 after the comment
    QVERIFY(same(formatAt(doc, 3, 0), h.format(Highlighter::Keyword)));

    // Closing the comment on the first line re-highlights the lines after it.
    QTextCursor c(doc.findBlockByNumber(0));
    c.movePosition(QTextCursor::EndOfBlock);
    c.insertText(QStringLiteral(" */"));
    QCOMPARE(doc.findBlockByNumber(0).text(), QStringLiteral("x = 1; /* start */"));
    // Re-highlighting the edited line carries the new state on to the following lines.
    h.rehighlightBlock(doc.findBlockByNumber(0));
    QVERIFY(!Highlighter::endsInBlockComment(doc.findBlockByNumber(0)));
    QVERIFY(!Highlighter::endsInBlockComment(doc.findBlockByNumber(1)));
    QVERIFY(same(formatAt(doc, 1, 0), h.format(Highlighter::Keyword)));
  }

  void lexicalErrorsAreMarked() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("x = \"open\ny = 3 # 4"));
    // An unclosed string is underlined; `#` is an illegal character.
    QCOMPARE(formatAt(doc, 0, 5).underlineStyle(), QTextCharFormat::WaveUnderline);
    QCOMPARE(formatAt(doc, 1, 6).underlineStyle(), QTextCharFormat::WaveUnderline);
    QVERIFY(
        !Highlighter::endsInBlockComment(doc.findBlockByNumber(1)));  // strings never span lines
  }

  void nonAsciiTextKeepsColumns() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("\u00e9t\u00e9 = 3 // \u00fc"));
    QVERIFY(formatAt(doc, 0, 0).foreground() == QBrush());              // été: identifier
    QVERIFY(same(formatAt(doc, 0, 6), h.format(Highlighter::Number)));  // 3 at column 6
    QVERIFY(same(formatAt(doc, 0, 8), h.format(Highlighter::Comment)));
  }

  void plainTextWhenDisabled() {
    QTextDocument doc;
    Highlighter h(&doc);
    load(doc, h, QStringLiteral("class Main"));
    h.setEnabled(false);
    QVERIFY(doc.findBlockByNumber(0).layout()->formats().isEmpty());
  }
};

QTEST_MAIN(HighlighterTest)
#include "highlighter_test.moc"
