// The editor widget (spec 11.3): soft tabs, font size, bracket matching, diagnostics with
// hover text, completion, read-only while running, and the find/replace bar.
#include <QAbstractItemView>
#include <QCheckBox>
#include <QCompleter>
#include <QLineEdit>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/find_bar.h"
#include "app/ide/model_checker.h"

using namespace acumen::ide;

class EditorTest : public QObject {
  Q_OBJECT

 private slots:
  void tabInsertsTwoSpaces() {
    CodeEditor e;
    e.show();
    QTest::keyClick(&e, Qt::Key_Tab);
    QCOMPARE(e.toPlainText(), QStringLiteral("  "));
    QTest::keyClicks(&e, QStringLiteral("x"));
    QTest::keyClick(&e, Qt::Key_Return);  // keeps the indentation
    QCOMPARE(e.toPlainText(), QStringLiteral("  x\n  "));
  }

  void fontSizeKeys() {
    CodeEditor e;
    QCOMPARE(e.pointSize(), CodeEditor::kDefaultPointSize);
    e.zoomBy(2);
    QCOMPARE(e.pointSize(), CodeEditor::kDefaultPointSize + 2);
    e.zoomBy(-5);
    QCOMPARE(e.pointSize(), CodeEditor::kDefaultPointSize - 3);
    e.resetZoom();
    QCOMPARE(e.pointSize(), 12);  // 11.2: back to 12 pt
  }

  void bracketMatchingHighlightsBothEnds() {
    CodeEditor e;
    e.setPlainText(QStringLiteral("x = [(1, 2), 3]"));
    QTextCursor c = e.textCursor();
    c.setPosition(4);  // before '['
    e.setTextCursor(c);
    QList<int> marked;
    for (const QTextEdit::ExtraSelection& s : e.extraSelections())
      if (s.cursor.hasSelection() && s.cursor.selectedText().size() == 1)
        marked << s.cursor.selectionStart();
    QVERIFY(marked.contains(4));
    QVERIFY(marked.contains(14));
  }

  void diagnosticsUnderlineAndHover() {
    CodeEditor e;
    e.setPlainText(QStringLiteral("class Main(simulator)\n  x := 1\nend"));
    e.setDiagnostics({{26, 27, true, QStringLiteral("undeclared variable x")}});
    QCOMPARE(e.diagnosticAt(26), QStringLiteral("undeclared variable x"));
    QVERIFY(e.diagnosticAt(3).isEmpty());
    bool underlined = false;
    for (const QTextEdit::ExtraSelection& s : e.extraSelections())
      underlined |= s.format.underlineStyle() == QTextCharFormat::WaveUnderline &&
                    s.cursor.selectionStart() == 26;
    QVERIFY(underlined);
  }

  void checkerReportsPositionedErrors() {
    CheckResult r =
        checkModel(QStringLiteral("class Main(simulator)\n  x := 1\nend"), QStringLiteral("t.acm"));
    QCOMPARE(r.errors, 2);  // x is not declared, so it is not a field either
    QCOMPARE(r.diagnostics.first().begin, 24);
    QVERIFY(r.rendered.first().startsWith(QStringLiteral("t.acm:2:3: error:")));
    CheckResult ok =
        checkModel(QStringLiteral("class Main(simulator) private x := 1 end x := 2 end"), {});
    QCOMPARE(ok.errors, 0);
    QCOMPARE(ok.classes.size(), 1);
    QVERIFY(ok.classes.first().fields.contains(QStringLiteral("x")));
  }

  void completionOffersKeywordsBuiltinsAndFields() {
    QStringList words = completionWords();
    for (const char* w : {"class", "private", "sin", "pi", "red", "simulator", "create"})
      QVERIFY2(words.contains(QString::fromLatin1(w)), w);
    CodeEditor e;
    e.show();
    e.setCompletionWords(words);
    e.setContextWords([](int) {
      return QStringList{QStringLiteral("height"), QStringLiteral("heat")};
    });
    QTest::keyClicks(&e, QStringLiteral("he"));
    QTest::keyClick(&e, Qt::Key_Tab);
    QVERIFY(e.completer()->popup()->isVisible());
    QCOMPARE(e.completer()->completionCount(), 2);
    QTest::keyClick(e.completer()->popup(), Qt::Key_Down);
    QTest::keyClick(e.completer()->popup(), Qt::Key_Return);
    QCOMPARE(e.toPlainText(), QStringLiteral("height"));
  }

  void readOnlyWhileRunning() {
    CodeEditor e;
    e.show();
    e.setPlainText(QStringLiteral("abc"));
    e.setRunning(true);
    QTest::keyClicks(&e, QStringLiteral("zzz"));
    QCOMPARE(e.toPlainText(), QStringLiteral("abc"));
    e.setRunning(false);
    QTest::keyClicks(&e, QStringLiteral("d"));
    QCOMPARE(e.toPlainText().size(), 4);
  }

  void findAndReplace() {
    CodeEditor e;
    FindBar bar(&e);
    e.setPlainText(QStringLiteral("x1 X1 x22 x1"));
    bar.findField()->setText(QStringLiteral("x1"));
    QVERIFY(bar.findNext());
    QCOMPARE(e.textCursor().selectionStart(), 0);
    QVERIFY(bar.findNext());
    QCOMPARE(e.textCursor().selectionStart(), 3);  // case-insensitive by default
    bar.caseBox()->setChecked(true);
    QVERIFY(bar.findNext());
    QCOMPARE(e.textCursor().selectionStart(), 10);
    QVERIFY(bar.findNext(true));  // backward wraps to the previous match
    QCOMPARE(e.textCursor().selectionStart(), 0);
    bar.regexBox()->setChecked(true);
    bar.findField()->setText(QStringLiteral("x(\\d+)"));
    bar.replaceField()->setText(QStringLiteral("y\\1"));
    QCOMPARE(bar.replaceAll(), 3);
    QCOMPARE(e.toPlainText(), QStringLiteral("y1 X1 y22 y1"));
    e.undo();  // one undo step for the whole replacement
    QCOMPARE(e.toPlainText(), QStringLiteral("x1 X1 x22 x1"));
    bar.findField()->setText(QStringLiteral("nothere"));
    QVERIFY(!bar.findNext());
  }
};

QTEST_MAIN(EditorTest)
#include "editor_test.moc"
