// The Derived equations pane (issue 14 item 6) as the user sees it: a pendulum written with
// `lagrange` over theta shows its solved form as a fraction with θ in it (the painted pixels
// are checked, not only the box tree), copy as LaTeX / Acumen give exactly what
// `acumen-cli derive [--latex]` prints, a click selects the `lagrange` line, the pane follows
// the editor after each check, and a huge derive is shown by its size with the text form.
#include <QApplication>
#include <QClipboard>
#include <QDockWidget>
#include <QLabel>
#include <QPlainTextEdit>
#include <QProcess>
#include <QPushButton>
#include <QTemporaryDir>
#include <QTextBlock>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/derived_pane.h"
#include "app/ide/formula_layout.h"
#include "app/ide/main_window.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

const char* kPendulum =
    "// A pendulum in its angle theta.\n"
    "class Pendulum(m, l, theta0)\n"
    "  private\n"
    "    theta := theta0; theta' := 0; theta'' := 0; g := 9.81; L := 0\n"
    "  end\n"
    "  L = 0.5*m*(l*theta')^2 + m*g*l*cos(theta);\n"
    "  lagrange L over theta\n"
    "end\n"
    "class Main(simulator)\n"
    "  private p := create Pendulum(1, 2, 0.5) end\n"
    "end\n";

// Dark (ink) pixels inside `r` of `img`.
int inkIn(const QImage& img, const QRectF& r) {
  int n = 0;
  QRect q = r.toAlignedRect().intersected(img.rect());
  for (int y = q.top(); y <= q.bottom(); ++y)
    for (int x = q.left(); x <= q.right(); ++x)
      if (qGray(img.pixel(x, y)) < 128) ++n;
  return n;
}

bool writeFile(const QString& path, const QByteArray& text) {
  QFile f(path);
  return f.open(QIODevice::WriteOnly) && f.write(text) == text.size();
}

// Waits for the live check of the current text.
bool checked(MainWindow& w) {
  QSignalSpy spy(&w, &MainWindow::checked);
  w.checkNow();
  return spy.wait(20000);
}

QString derive(const QString& dir, const QString& file, const QStringList& extra) {
  QProcess p;
  p.setWorkingDirectory(dir);
  p.start(QStringLiteral(ACUMEN_BINARY_DIR "/app/cli/acumen-cli"),
          QStringList{QStringLiteral("derive")} + extra + QStringList{file});
  p.waitForFinished(60000);
  return QString::fromUtf8(p.readAllStandardOutput());
}

}  // namespace

class DerivedPaneTest : public QObject {
  Q_OBJECT
 private slots:
  void pendulumShowsAFractionAndTheta();
  void followsTheEditor();
  void hugeDeriveShowsItsSizeAndTheTextForm();
  void typesetsRootsMatricesAndScripts();
};

void DerivedPaneTest::pendulumShowsAFractionAndTheta() {
  QTemporaryDir dir;
  QString path = dir.filePath(QStringLiteral("pendulum.acm"));
  QVERIFY(writeFile(path, kPendulum));
  MainWindow w;
  w.resize(1400, 1000);
  w.show();
  QVERIFY(w.loadFile(path));
  QVERIFY(checked(w));
  QTest::qWait(50);
  DerivedPane* pane = w.derivedPane();
  QVERIFY(w.derivedDock()->isVisible());  // a file with derived equations shows them
  QCOMPARE(pane->systems().size(), 1);
  QVERIFY(pane->headerLabel(0)->text().contains(QStringLiteral("line 7")));
  FormulaView* f = pane->formula(0);
  QVERIFY(f);
  QVERIFY(f->isVisible());

  // What is painted: a fraction bar (the solved form -g sin θ / l) drawn in ink, and θ.
  QImage img = f->grab().toImage();
  saveShot(w.derivedDock(), QStringLiteral("derived_pendulum"));
  int bars = 0, thetas = 0;
  for (const math::Placed& p : f->placed()) {
    if (p.what == math::Placed::What::FractionBar) {
      ++bars;
      QVERIFY2(p.rect.width() > 20, "a fraction as wide as its numerator");
      // The bar's pixels are ink along its whole length (at least 80 % of them).
      QVERIFY(inkIn(img, p.rect.adjusted(0, -0.5, 0, 0.5)) >= 0.8 * p.rect.width());
    }
    if (p.what == math::Placed::What::Glyphs && p.text == QStringLiteral("θ")) {
      ++thetas;
      QVERIFY(inkIn(img, p.rect) > 5);  // the glyph is drawn, not a blank box
    }
  }
  QCOMPARE(bars, 1);
  QVERIFY(thetas >= 3);  // in f, in the solved form and the accented unknown
  QString d = f->description();
  QVERIFY2(d.contains(QStringLiteral("θ'' = −(g sin(θ))/(l)")), qPrintable(d));
  QVERIFY2(d.contains(QStringLiteral("M = ([l^2 m])")), qPrintable(d));
  QCOMPARE(f->accessibleDescription(), d);

  // Copy as LaTeX / Acumen: what acumen-cli derive prints for the same file.
  QApplication::clipboard()->clear();
  QTest::mouseClick(pane->copyLatexButton(0), Qt::LeftButton);
  QString latex = QApplication::clipboard()->text();
  QCOMPARE(latex,
           QStringLiteral("% class Pendulum, pendulum.acm:7:3: 1 equation linear in "
                          "theta'', M(q) q'' = f(q, q')\n"
                          "\\begin{align*}\n"
                          "  M &= \\begin{pmatrix} l^{2} m \\end{pmatrix} \\\\\n"
                          "  f &= \\begin{pmatrix} -g l m \\sin(\\theta) \\end{pmatrix} \\\\\n"
                          "  \\ddot{\\theta} &= -\\frac{g \\sin(\\theta)}{l}\n"
                          "\\end{align*}\n"));
  QCOMPARE(latex, derive(dir.path(), QStringLiteral("pendulum.acm"), {QStringLiteral("--latex")}));
  QTest::mouseClick(pane->copyAcumenButton(0), Qt::LeftButton);
  QString acumen = QApplication::clipboard()->text();
  QVERIFY2(acumen.contains(QStringLiteral("theta'' = -g*sin(theta)/l")), qPrintable(acumen));
  QCOMPARE(acumen, derive(dir.path(), QStringLiteral("pendulum.acm"), {}));

  // A click on the formula selects the lagrange statement in the editor.
  w.editor()->moveCursor(QTextCursor::Start);
  QTest::mouseClick(f, Qt::LeftButton, {}, QPoint(15, 15));
  QTextCursor c = w.editor()->textCursor();
  QCOMPARE(c.selectedText(), QStringLiteral("lagrange L over theta"));
  QCOMPARE(c.block().blockNumber() + 1, 7);
}

void DerivedPaneTest::followsTheEditor() {
  QTemporaryDir dir;
  QString path = dir.filePath(QStringLiteral("pendulum.acm"));
  QVERIFY(writeFile(path, kPendulum));
  MainWindow w;
  w.resize(1400, 1000);
  w.show();
  QVERIFY(w.loadFile(path));
  QVERIFY(checked(w));
  DerivedPane* pane = w.derivedPane();
  QCOMPARE(pane->systems().size(), 1);

  // A second coordinate: the pane shows the 2x2 system after the next check.
  QString text = w.editor()->toPlainText();
  text.replace(QStringLiteral("theta := theta0;"),
               QStringLiteral("theta := theta0; x := 0; x' := 0; x'' := 0;"));
  text.replace(QStringLiteral("+ m*g*l*cos(theta);"),
               QStringLiteral("+ m*g*l*cos(theta) + 0.5*m*x'^2 - 0.5*x^2;"));
  text.replace(QStringLiteral("over theta"), QStringLiteral("over theta, x"));
  w.editor()->setPlainText(text);
  QVERIFY(checked(w));
  QCOMPARE(pane->systems().size(), 1);
  QCOMPARE(pane->systems()[0].unknowns, QStringLiteral("theta'', x''"));
  QVERIFY(pane->formula(0)->description().contains(QStringLiteral("x'' = −(x)/(m)")));

  // An error: the last good system stays, marked, and greyed.
  w.editor()->setPlainText(
      text.replace(QStringLiteral("lagrange L over"), QStringLiteral("lagrange L over (")));
  QVERIFY(checked(w));
  QCOMPARE(pane->systems().size(), 1);
  QVERIFY2(pane->statusText().contains(QStringLiteral("errors")), qPrintable(pane->statusText()));
  QVERIFY(!pane->formula(0)->isEnabled());

  // No lagrange at all.
  w.editor()->setPlainText(QStringLiteral("class Main(simulator)\n  private x := 0 end\nend\n"));
  QVERIFY(checked(w));
  QCOMPARE(pane->systems().size(), 0);
  QVERIFY(pane->statusText().contains(QStringLiteral("No implicit or lagrange")));
}

void DerivedPaneTest::hugeDeriveShowsItsSizeAndTheTextForm() {
  // f is a sum of 2000 sines (in 40 bracketed groups, within the parser's nesting limit): far
  // past what a formula can show, well within the text form.
  QStringList groups;
  for (int g = 0; g < 40; ++g) {
    QStringList terms;
    for (int k = 1; k <= 50; ++k) terms << QStringLiteral("sin(%1*a)").arg(50 * g + k);
    groups << QStringLiteral("(%1)").arg(terms.join(QStringLiteral(" + ")));
  }
  QString sum = QStringLiteral(" + ") + groups.join(QStringLiteral(" + "));
  QString model = QStringLiteral(
                      "class Main(simulator)\n"
                      "  private a := 0; a' := 1; a'' := 0 end\n"
                      "  implicit a''\n"
                      "    a'' = 0%1\n"
                      "  end\n"
                      "end\n")
                      .arg(sum);
  QTemporaryDir dir;
  QString path = dir.filePath(QStringLiteral("huge.acm"));
  QVERIFY(writeFile(path, model.toUtf8()));
  MainWindow w;
  w.resize(1400, 1000);
  w.show();
  QVERIFY(w.loadFile(path));
  QVERIFY(checked(w));
  DerivedPane* pane = w.derivedPane();
  QCOMPARE(pane->systems().size(), 1);
  const DerivedInfo& d = pane->systems()[0];
  QVERIFY(d.operations > kTypesetOperationLimit);
  QVERIFY(!pane->formula(0));  // not typeset
  QVERIFY(pane->sizeLabel(0)->isVisible());
  QString note = pane->sizeLabel(0)->text();
  QVERIFY2(note.contains(QStringLiteral("Too large to typeset")), qPrintable(note));
  QVERIFY2(note.contains(QLocale().toString(static_cast<qlonglong>(std::llround(d.operations)))),
           qPrintable(note));
  QVERIFY(!pane->copyLatexButton(0)->isEnabled());
  QVERIFY(pane->copyAcumenButton(0)->isEnabled());
  QVERIFY(!pane->textForm(0)->isVisible());
  QTest::mouseClick(pane->showTextButton(0), Qt::LeftButton);
  QVERIFY(pane->textForm(0)->isVisible());
  QString shown = pane->textForm(0)->toPlainText();
  QVERIFY(shown.contains(QStringLiteral("sin(2000*a)")));
  QCOMPARE(shown, derive(dir.path(), QStringLiteral("huge.acm"), {}));
  saveShot(w.derivedDock(), QStringLiteral("derived_huge"));
}

void DerivedPaneTest::typesetsRootsMatricesAndScripts() {
  struct Case {
    const char* latex;
    const char* reading;
  } cases[] = {
      {"\\sqrt{x^{2} + y^{2}}", "sqrt(x^2 + y^2)"},
      {"\\sqrt[3]{a}", "root3(a)"},
      {"\\left|\\omega\\right| \\cdot 10^{-3}", "|ω| · 10^−3"},
      {"\\dot{t}_{1}^{2}", "t'_1^2"},
      {"\\sin^{2}(\\phi)", "sin^2(ϕ)"},
      {"\\begin{pmatrix} a & b \\\\ c & d \\end{pmatrix}", "([a, b; c, d])"},
      {"\\mathrm{w1} = \\frac{\\frac{1}{2}}{\\Omega}", "w1 = ((1)/(2))/(Ω)"},
      {"\\unknown{x} }}} {", "unknown x"},  // never an error
  };
  for (const Case& c : cases) {
    math::BoxPtr b = math::parseLatex(QString::fromUtf8(c.latex));
    QCOMPARE(math::describe(*b), QString::fromUtf8(c.reading));
  }
  // A nested fraction is smaller than the outer one, and both bars are painted.
  FormulaView v;
  v.setLatex(QStringLiteral("\\frac{\\frac{1}{2}}{\\Omega}"));
  v.show();
  QVERIFY(QTest::qWaitForWindowExposed(&v));
  std::vector<math::Placed> bars;
  for (const math::Placed& p : v.placed())
    if (p.what == math::Placed::What::FractionBar) bars.push_back(p);
  QCOMPARE(bars.size(), size_t(2));
  QImage img = v.grab().toImage();
  for (const math::Placed& p : bars) QVERIFY(inkIn(img, p.rect.adjusted(0, -0.5, 0, 0.5)) > 0);
  double glyph1 = 0, glyphO = 0;
  for (const math::Placed& p : v.placed()) {
    if (p.text == QStringLiteral("1")) glyph1 = p.rect.height();
    if (p.text == QStringLiteral("Ω")) glyphO = p.rect.height();
  }
  QVERIFY(glyph1 > 0 && glyphO > 0);
  QVERIFY(glyph1 < glyphO);  // the inner fraction's digits are set smaller
}

QTEST_MAIN(DerivedPaneTest)
#include "derived_pane_test.moc"
