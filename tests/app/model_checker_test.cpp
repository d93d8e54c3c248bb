// The IDE's live checker (app/ide/model_checker.cpp) runs the whole front end of the pipeline
// facade (parse, symbolic pass, resolve): every example opens with no error marker in the
// editor — no red wave underline, no red gutter mark — where the old checker, which skipped the
// symbolic pass, marked every lagrange/implicit/ddt/partial line red. A broken model still
// shows its marker, so the inspection below can see one.
#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QFileInfo>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/main_window.h"
#include "app/ide/model_checker.h"

using namespace acumen::ide;

namespace {

QStringList examples() {
  QStringList out;
  QDirIterator it(QStringLiteral(ACUMEN_SOURCE_DIR "/examples"), {QStringLiteral("*.acm")},
                  QDir::Files, QDirIterator::Subdirectories);
  while (it.hasNext()) out << it.next();
  out.sort();
  return out;
}

// What the user sees of diagnostics in the editor: wave-underlined ranges (red for errors,
// amber for warnings), and the gutter marks, which are painted from the same list.
struct Markers {
  int errors = 0;    // red underlines
  int warnings = 0;  // amber underlines
  int gutterErrors = 0;
  QStringList where;  // "line N: message" of each red underline
};

Markers markersOf(const CodeEditor& e) {
  Markers m;
  const QColor red(0xd0, 0x20, 0x20);
  for (const QTextEdit::ExtraSelection& s : e.extraSelections()) {
    if (s.format.underlineStyle() != QTextCharFormat::WaveUnderline) continue;
    if (s.format.underlineColor() == red) {
      ++m.errors;
      m.where << QStringLiteral("line %1: %2")
                     .arg(s.cursor.block().blockNumber() + 1)
                     .arg(e.diagnosticAt(s.cursor.selectionStart()));
    } else {
      ++m.warnings;
    }
  }
  for (const EditorDiagnostic& d : e.diagnostics())  // the gutter's marks
    if (d.error) ++m.gutterErrors;
  return m;
}

// Opens a file and waits until the live check has put its result into the editor.
bool openAndWaitForCheck(MainWindow& w, const QString& path) {
  QSignalSpy spy(&w, &MainWindow::checked);
  if (!w.loadFile(path)) return false;
  return !spy.isEmpty() || spy.wait(20000);
}

}  // namespace

class ModelCheckerTest : public QObject {
  Q_OBJECT

 private slots:
  void everyExampleOpensWithZeroErrorMarkers_data() {
    QTest::addColumn<QString>("path");
    const QStringList all = examples();
    QVERIFY(all.size() >= 16);
    for (const QString& p : all) QTest::newRow(qPrintable(QFileInfo(p).fileName())) << p;
  }
  void everyExampleOpensWithZeroErrorMarkers() {
    QFETCH(QString, path);
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    QVERIFY2(openAndWaitForCheck(w, path), "the live check did not finish");
    QCOMPARE(w.editor()->toPlainText().isEmpty(), false);
    Markers m = markersOf(*w.editor());
    QVERIFY2(m.errors == 0, qPrintable(m.where.join(QLatin1Char('\n'))));
    QCOMPARE(m.gutterErrors, 0);
    // Our examples are warning-free too (tests/core/frontend_golden_test.cpp checks the same
    // with the core front end).
    QCOMPARE(m.warnings, 0);
    QDir().mkpath(QStringLiteral(ACUMEN_SCREENSHOT_DIR));
    QVERIFY(w.grab().save(QStringLiteral(ACUMEN_SCREENSHOT_DIR "/checked_") +
                          QFileInfo(path).completeBaseName() + QStringLiteral(".png")));
  }

  void aBrokenLagrangeModelShowsItsMarker() {
    // The same inspection sees a real error: a lagrange statement over an undeclared name.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString path = dir.filePath(QStringLiteral("broken.acm"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(
        "class Main(simulator)\n"
        "  private a := 0; a' := 0; a'' := 0; L := 0 end\n"
        "  L = 0.5*a'^2 - cos(a);\n"
        "  lagrange L over b\n"
        "end\n");
    f.close();
    MainWindow w;
    w.show();
    QVERIFY(openAndWaitForCheck(w, path));
    Markers m = markersOf(*w.editor());
    QVERIFY2(m.errors >= 1, "no red underline for the lagrange error");
    QVERIFY(m.gutterErrors >= 1);
    QVERIFY(m.where.first().startsWith(QStringLiteral("line 4: ")));
  }

  void checkModelAcceptsTheExtConstructs() {
    // The checker alone (no window): partial, ddt and lagrange are expanded before resolving.
    CheckResult r = checkModel(
        QStringLiteral("class Main(simulator)\n"
                       "  private x := 1; x' := 0; x'' := 0; L := 0; d := 0; q := 0 end\n"
                       "  L = 0.5*x'^2 - 0.5*x^2;\n"
                       "  lagrange L over x;\n"
                       "  d = partial(L, x);\n"
                       "  q = ddt(x^2)\n"
                       "end\n"),
        QStringLiteral("ext.acm"));
    QVERIFY2(r.errors == 0, qPrintable(r.rendered.join(QLatin1Char('\n'))));
    QCOMPARE(r.classes.size(), 1);
    QVERIFY(r.classes[0].fields.contains(QStringLiteral("x''")));
  }
};

QTEST_MAIN(ModelCheckerTest)
#include "model_checker_test.moc"
