// Model > Limits... (issue 17, item 4) as a user sees it: the dialog sets a limit, the limit
// is kept for the next session (QSettings), a run that exceeds it stops with an error in the
// console naming the limit, the live checker applies the front end's limits, and Restore
// Defaults forgets them.
#include <QAction>
#include <QApplication>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QListWidget>
#include <QPushButton>
#include <QSettings>
#include <QTemporaryDir>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/console_widget.h"
#include "app/ide/limits_dialog.h"
#include "app/ide/main_window.h"
#include "app/ide/run_controller.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

// Main creates a B in every discrete step: the object count grows without bound.
const char* kGrowing =
    "class B() end\n"
    "class Main(simulator)\n"
    "  private end\n"
    "  create B()\n"
    "end\n";

QString consoleText(MainWindow& w) {
  QStringList lines;
  for (int i = 0; i < w.console()->count(); ++i) lines << w.console()->item(i)->text();
  return lines.join(QLatin1Char('\n'));
}

// Opens Model > Limits... through its menu action and, once the modal dialog shows, calls
// `edit` on it (which presses OK or Cancel).
void withLimitsDialog(MainWindow& w, const std::function<void(LimitsDialog*)>& edit) {
  auto* action = w.findChild<QAction*>(QStringLiteral("limitsAction"));
  QVERIFY(action);
  bool seen = false;
  QTimer::singleShot(200, [&] {
    auto* dialog = qobject_cast<LimitsDialog*>(QApplication::activeModalWidget());
    QVERIFY(dialog);
    seen = true;
    edit(dialog);
  });
  action->trigger();  // exec() returns when the dialog closes
  QVERIFY(seen);
}

// Types `value` into the limit's field as a user would (select all, type).
void type(LimitsDialog* d, const char* name, const QString& value) {
  QDoubleSpinBox* box = d->field(QString::fromUtf8(name));
  QVERIFY(box);
  box->setFocus();
  box->selectAll();
  QTest::keyClicks(box, value);
  box->interpretText();
}

void press(LimitsDialog* d, QDialogButtonBox::StandardButton which) {
  auto* buttons = d->findChild<QDialogButtonBox*>();
  QVERIFY(buttons);
  QTest::mouseClick(buttons->button(which), Qt::LeftButton);
}

}  // namespace

class LimitsDialogTest : public QObject {
  Q_OBJECT

 private slots:
  void init() { QSettings().clear(); }

  void anObjectLimitSetInTheDialogStopsTheRunAndIsKept() {
    QTemporaryDir tmp;
    QString path = tmp.filePath(QStringLiteral("growing.acm"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(kGrowing);
    f.close();
    {
      MainWindow w;
      w.show();
      QVERIFY(QTest::qWaitForWindowExposed(&w));
      QVERIFY(w.loadFile(path));
      QString shown;
      withLimitsDialog(w, [&](LimitsDialog* d) {
        shown = d->field(QStringLiteral("max-objects"))->text();
        type(d, "max-objects", QStringLiteral("50"));
        press(d, QDialogButtonBox::Ok);
      });
      QCOMPARE(shown, QStringLiteral("10000000"));  // the default, before the edit
      // Kept for the next session.
      QCOMPARE(QSettings().value(QStringLiteral("limits/max-objects")).toULongLong(), 50ull);
      QVERIFY(runAndWait(w));
      const RunOutcome& out = w.runner()->outcome();
      QVERIFY(out.failed);
      // The console shows the error, naming the limit and both places to set it.
      QString text = consoleText(w);
      QVERIFY2(text.contains(QStringLiteral("too many live objects (the limit is 50; limit "
                                            "max-objects: --max-objects, or Model > Limits... "
                                            "in the IDE)")),
               qPrintable(text));
    }
    {
      // A new window (the next session) shows the kept value and runs with it.
      MainWindow w;
      w.show();
      QVERIFY(w.loadFile(path));
      QString shown;
      withLimitsDialog(w, [&](LimitsDialog* d) {
        shown = d->field(QStringLiteral("max-objects"))->text();
        press(d, QDialogButtonBox::Cancel);
      });
      QCOMPARE(shown, QStringLiteral("50"));
      QVERIFY(runAndWait(w));
      QVERIFY(w.runner()->outcome().failed);
      QVERIFY(consoleText(w).contains(QStringLiteral("the limit is 50;")));
      // Restore Defaults + OK forgets the saved value.
      withLimitsDialog(w, [&](LimitsDialog* d) {
        press(d, QDialogButtonBox::RestoreDefaults);
        QCOMPARE(d->field(QStringLiteral("max-objects"))->text(), QStringLiteral("10000000"));
        press(d, QDialogButtonBox::Ok);
      });
      QVERIFY(!QSettings().contains(QStringLiteral("limits/max-objects")));
    }
  }

  void theLiveCheckerUsesTheNestingLimit() {
    MainWindow w;
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    withLimitsDialog(w, [&](LimitsDialog* d) {
      type(d, "max-nesting-depth", QStringLiteral("5"));
      press(d, QDialogButtonBox::Ok);
    });
    w.editor()->setPlainText(QStringLiteral(
        "class Main(simulator)\n  private x := 0 end\n  x = ((((((((1))))))))\nend\n"));
    QTRY_VERIFY_WITH_TIMEOUT(!w.editor()->diagnostics().isEmpty(), 5000);
    QVERIFY(w.editor()->diagnostics().first().message.contains(
        QStringLiteral("limit max-nesting-depth")));
  }

  void everyLimitOfTheTableHasAField() {
    LimitsDialog d;
    for (const char* name :
         {"max-objects", "max-object-depth", "max-discrete-steps", "max-time-steps",
          "max-vector-length", "max-nesting-depth", "max-expansion-nodes"})
      QVERIFY2(d.field(QString::fromUtf8(name)), name);
  }
};

QTEST_MAIN(LimitsDialogTest)
#include "limits_dialog_test.moc"
