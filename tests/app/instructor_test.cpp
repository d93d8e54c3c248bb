// For instructors (issue 14 item 7), as the user sees it: presentation mode (the window full
// screen with only the 3D view, a large time/speed overlay whose pixels are there, enlarged
// fonts, Esc puts everything back) and remembered layouts (a named layout restores splitters and
// docks; the last layout comes back in the next session).
#include <QDockWidget>
#include <QMenuBar>
#include <QScreen>
#include <QSettings>
#include <QSplitter>
#include <QTabBar>
#include <QTabWidget>
#include <QtTest>

#include "app/ide/code_editor.h"
#include "app/ide/event_inspector.h"
#include "app/ide/layouts.h"
#include "app/ide/main_window.h"
#include "app/ide/presentation_mode.h"
#include "app/ide/run_controller.h"
#include "app/ide/scene_view.h"
#include "app/ide/table_view.h"
#include "tests/app/app_test_support.h"

using namespace acumen::ide;
using namespace acumen::ide::testing;

namespace {

bool runToEndAndWait(MainWindow& w) {
  bool done = false, ok = false;
  w.runToEnd([&](bool r) {
    done = true;
    ok = r;
  });
  QElapsedTimer t;
  t.start();
  while (!done && t.elapsed() < 120000) QTest::qWait(20);
  return done && ok;
}

QSplitter* mainSplitter(MainWindow& w) {
  return qobject_cast<QSplitter*>(w.centralWidget());
}

}  // namespace

class InstructorTest : public QObject {
  Q_OBJECT
 private slots:
  void init() { QSettings().clear(); }
  void presentationModeShowsOnlyTheSceneWithALargeOverlay();
  void namedLayoutsRestoreSplittersAndDocks();
  void theLastLayoutComesBackNextSession();
};

void InstructorTest::presentationModeShowsOnlyTheSceneWithALargeOverlay() {
  MainWindow w;
  w.resize(1200, 900);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QVERIFY(w.loadFile(example("bouncing_ball.acm")));
  QVERIFY(runToEndAndWait(w));
  SceneView* scene = w.sceneView();
  scene->seekTime(2.5);
  double normalFont = QFontInfo(scene->font()).pointSizeF();
  int tab = w.resultTabs()->currentIndex();

  w.activateWindow();
  QVERIFY(QTest::qWaitForWindowActive(&w));
  QTest::keyClick(&w, Qt::Key_F5);  // View > Presentation Mode
  QTRY_VERIFY(w.presentation()->active());
  QTRY_VERIFY(w.isFullScreen());
  QTest::qWait(200);
  QVERIFY(w.presentationAction()->isChecked());
  QVERIFY(!w.editor()->isVisible());
  QVERIFY(!w.menuBar()->isVisible());
  QVERIFY(!w.eventInspector()->isVisible());
  QVERIFY(!w.resultTabs()->tabBar()->isVisible());
  QVERIFY(scene->isVisible());
  QRect screen = w.screen()->geometry();
  QVERIFY2(scene->width() >= screen.width() * 95 / 100,
           qPrintable(QStringLiteral("%1 of %2").arg(scene->width()).arg(screen.width())));
  QVERIFY(scene->height() >= screen.height() * 85 / 100);
  // The playback bar's type is enlarged (what the font resolves to, in pixels).
  QVERIFY(QFontInfo(scene->font()).pointSizeF() >=
          normalFont * (PresentationMode::kFontScale - 0.1));

  // The overlay: the time and the speed in large type over the view.
  PresentationOverlay* o = w.presentation()->overlay();
  QVERIFY(o && o->isVisible());
  QCOMPARE(o->timeText(), QStringLiteral("t = 2.50 s"));
  QVERIFY2(o->speedText().startsWith(QStringLiteral("1\u00d7 speed")), qPrintable(o->speedText()));
  QVERIFY(o->height() >= screen.height() / 12);
  QVERIFY(scene->rect().contains(o->geometry()));
  QImage img = w.grab().toImage();
  saveShot(&w, QStringLiteral("presentation_mode"));
  QRect box(o->mapTo(&w, QPoint(0, 0)), o->size());
  int light = 0, dark = 0;
  for (int y = box.top(); y < box.bottom(); ++y)
    for (int x = box.left(); x < box.right(); ++x) {
      int g = qGray(img.pixel(x, y));
      light += g > 200;
      dark += g < 100;
    }
  QVERIFY2(light > 500, "no large white text in the overlay");
  QVERIFY2(dark > box.width() * box.height() / 3, "no dark backing behind the text");
  // The overlay follows playback.
  scene->seekTime(7.25);
  QTRY_COMPARE(o->timeText(), QStringLiteral("t = 7.25 s"));

  QTest::keyClick(&w, Qt::Key_Escape);
  QTRY_VERIFY(!w.presentation()->active());
  QTRY_VERIFY(!w.isFullScreen());
  QVERIFY(!w.presentationAction()->isChecked());
  QVERIFY(w.editor()->isVisible());
  QVERIFY(w.menuBar()->isVisible());
  QVERIFY(w.resultTabs()->tabBar()->isVisible());
  QCOMPARE(w.resultTabs()->currentIndex(), tab);
  QCOMPARE(QFontInfo(scene->font()).pointSizeF(), normalFont);
  QVERIFY(!w.presentation()->overlay());
}

void InstructorTest::namedLayoutsRestoreSplittersAndDocks() {
  MainWindow w;
  w.resize(1400, 900);
  w.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w));
  QSplitter* split = mainSplitter(w);
  QVERIFY(split);
  QDockWidget* events = nullptr;
  for (QDockWidget* d : w.findChildren<QDockWidget*>())
    if (d->objectName() == QStringLiteral("eventsDock")) events = d;
  QVERIFY(events);

  // "Lecture": a narrow editor, the table shown, no events dock.
  split->setSizes({300, 1100});
  w.resultTabs()->setCurrentWidget(static_cast<QWidget*>(w.tableView()));
  events->hide();
  w.derivedDock()->hide();
  QTest::qWait(50);
  int editorWidth = w.editor()->width();
  QVERIFY(editorWidth < 400);
  w.layouts()->save(QStringLiteral("Lecture"));
  QCOMPARE(w.layouts()->names(), QStringList{QStringLiteral("Lecture")});

  // Rearranged for work...
  split->setSizes({900, 500});
  w.resultTabs()->setCurrentIndex(0);
  events->show();
  QTest::qWait(50);
  QVERIFY(w.editor()->width() > 700);
  QVERIFY(events->isVisible());

  // ...and back to the lecture.
  QVERIFY(w.layouts()->restore(QStringLiteral("Lecture")));
  QTest::qWait(50);
  QCOMPARE(w.editor()->width(), editorWidth);
  QVERIFY(!events->isVisible());
  QCOMPARE(w.resultTabs()->currentWidget(), static_cast<QWidget*>(w.tableView()));
  saveShot(&w, QStringLiteral("layout_lecture"));
  QVERIFY(!w.layouts()->restore(QStringLiteral("nosuch")));
  w.layouts()->remove(QStringLiteral("Lecture"));
  QVERIFY(w.layouts()->names().isEmpty());
}

void InstructorTest::theLastLayoutComesBackNextSession() {
  QList<int> sizes;
  {
    MainWindow w;
    w.resize(1400, 900);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w));
    mainSplitter(w)->setSizes({420, 980});
    w.resultTabs()->setCurrentIndex(2);
    QTest::qWait(50);
    sizes = mainSplitter(w)->sizes();
    QVERIFY(w.close());  // writes the settings
  }
  MainWindow w2;
  w2.show();
  QVERIFY(QTest::qWaitForWindowExposed(&w2));
  QTest::qWait(50);
  QCOMPARE(mainSplitter(w2)->sizes(), sizes);
  QCOMPARE(w2.resultTabs()->currentIndex(), 2);
}

QTEST_MAIN(InstructorTest)
#include "instructor_test.moc"
