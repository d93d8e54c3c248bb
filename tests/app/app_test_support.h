// What the IDE's GUI tests share: the path of an example, a screenshot saved for a person to
// look at, and running the open model until every run (the comparison's too) has ended.
#pragma once

#include <QDir>
#include <QElapsedTimer>
#include <QSignalSpy>
#include <QString>
#include <QWidget>
#include <QtTest>

#include "app/ide/main_window.h"
#include "app/ide/run_controller.h"

namespace acumen::ide::testing {

inline QString example(const char* name) {
  return QStringLiteral(ACUMEN_SOURCE_DIR "/examples/") + name;
}

// Saved under the build tree's screenshots/ (ACUMEN_SCREENSHOT_DIR), not compared: for review.
inline void saveShot(QWidget* w, const QString& name) {
  QDir().mkpath(QStringLiteral(ACUMEN_SCREENSHOT_DIR));
  QVERIFY(w->grab().save(QStringLiteral(ACUMEN_SCREENSHOT_DIR "/") + name + ".png"));
}

// Runs the open model and waits for its end; false when nothing ran (static errors) or it
// did not end within `timeoutMs`.
inline bool runAndWait(MainWindow& w, int timeoutMs = 240000) {
  QSignalSpy done(w.runner(), &RunController::finished);
  w.runOrPause();
  if (w.runner()->state() == RunController::State::Idle && done.isEmpty()) return false;
  return done.wait(timeoutMs) || !done.isEmpty();
}

inline bool allIdle(const MainWindow& w) {
  if (w.runner()->isActive()) return false;
  for (RunController* r : w.compareRunners())
    if (r->isActive()) return false;
  return true;
}

// Runs and waits until every run of the comparison has ended.
inline bool runAll(MainWindow& w) {
  w.runOrPause();
  QElapsedTimer t;
  t.start();
  while (!allIdle(w) && t.elapsed() < 120000) QTest::qWait(20);
  QTest::qWait(100);  // the queued finished handlers
  return allIdle(w);
}

}  // namespace acumen::ide::testing
