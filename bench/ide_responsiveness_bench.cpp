// The IDE's responsiveness, measured (the timed parts of main_window_test, which failed on a
// loaded machine): how long Stop takes to end a running simulation (a long continuous run and a
// discrete phase that never settles; target < 100 ms), how long a 10 MB file takes to open and
// colour, and one keystroke in it (target < 500 ms), and 10^6 events in the inspector: scroll
// to the last and select it (< 500 ms), filter them by object (< 3 s). Needs a display: run under
// `xvfb-run -a build/bench/ide_responsiveness_bench [ROUNDS]`. Prints each measurement; exit 1
// when a run does not stop or the file does not open.
#include <QApplication>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFile>
#include <QTemporaryDir>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <vector>

#include <QComboBox>
#include <QTableView>

#include "app/ide/code_editor.h"
#include "app/ide/event_inspector.h"
#include "app/ide/main_window.h"
#include "app/ide/run_controller.h"

using namespace acumen::ide;

namespace {

void wait(int ms) {
  QEventLoop loop;
  QTimer::singleShot(ms, &loop, &QEventLoop::quit);
  loop.exec();
}

// Milliseconds from Stop to the finished signal, or -1 when it never comes (10 s).
double stopLatency(const QString& file) {
  MainWindow w;
  w.setScripted(true);
  w.show();
  if (!w.loadFile(file)) return -1;
  bool done = false;
  QObject::connect(w.runner(), &RunController::finished, [&] { done = true; });
  w.runToEnd([](bool) {});
  wait(300);
  if (done) return 0;  // ended by itself (a bound), nothing to measure
  QElapsedTimer t;
  t.start();
  w.stop();
  while (!done && t.elapsed() < 10000) QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
  return done ? t.nsecsElapsed() / 1e6 : -1;
}

void report(const char* what, std::vector<double> ms, double target) {
  std::sort(ms.begin(), ms.end());
  std::printf("%-44s median %8.1f ms  max %8.1f ms  (%zu rounds; target < %.0f ms)\n", what,
              ms[ms.size() / 2], ms.back(), ms.size(), target);
}

}  // namespace

int main(int argc, char** argv) {
  qputenv("ACUMEN_NO_DIALOGS", "1");
  QApplication app(argc, argv);
  int rounds = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const QString data = QStringLiteral(ACUMEN_SOURCE_DIR "/tests/app/data/");
  int status = 0;
  for (const char* name : {"forever.acm", "unsettled.acm"}) {
    std::vector<double> ms;
    for (int r = 0; r < rounds; ++r) {
      double v = stopLatency(data + name);
      if (v < 0) {
        std::printf("%s: the run did not stop within 10 s\n", name);
        status = 1;
      } else if (v == 0) {
        std::printf("%s: the run ended by itself (a bound) before Stop\n", name);
      } else {
        ms.push_back(v);
      }
    }
    if (!ms.empty()) report(qPrintable(QStringLiteral("Stop -> finished, %1").arg(name)), ms, 100);
  }

  QTemporaryDir tmp;
  QString big = tmp.filePath(QStringLiteral("big.acm"));
  {
    QFile f(big);
    if (!f.open(QIODevice::WriteOnly)) return 1;
    QByteArray chunk =
        "class C(a) private x := 1.5; x' := 0 end /* comment\n  still */ "
        "x' = -x + sin(pi * a); // line\nend\n";
    while (f.size() < 10 * 1024 * 1024) f.write(chunk);
  }
  std::vector<double> open, key;
  for (int r = 0; r < std::min(rounds, 3); ++r) {
    MainWindow w;
    w.setScripted(true);
    w.show();
    QElapsedTimer t;
    t.start();
    if (!w.loadFile(big)) return 1;
    QCoreApplication::processEvents();
    open.push_back(t.nsecsElapsed() / 1e6);
    t.restart();
    w.editor()->insertPlainText(QStringLiteral("x"));
    QCoreApplication::processEvents();
    key.push_back(t.nsecsElapsed() / 1e6);
  }
  report("10 MB file opened and highlighted", open, 8000);
  report("one keystroke in the 10 MB file", key, 500);

  // 10^6 events in the inspector (event_inspector_test asserts that the list is virtual).
  {
    QString many = tmp.filePath(QStringLiteral("events.acm"));
    QFile f(many);
    if (!f.open(QIODevice::WriteOnly)) return 1;
    f.write(
        "class Main(simulator)\n  private n := 0; t := 0; t' := 1; last := -1 end\n"
        "  t' = 1;\n  if t > last  last := t; n := n + 1 end;\n"
        "  simulator.timeStep := 0.0001;\n  simulator.endTime := 100\nend\n");
    f.close();
    MainWindow w;
    w.setScripted(true);
    w.resize(1200, 900);
    w.show();
    if (!w.loadFile(many) || !w.selectSemantics(QStringLiteral("traditional"))) return 1;
    bool done = false;
    w.runToEnd([&](bool) { done = true; });
    while (!done) QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    EventInspector* ins = w.eventInspector();
    std::vector<double> scroll, filter;
    for (int r = 0; r < rounds; ++r) {
      ins->table()->scrollToTop();
      QCoreApplication::processEvents();
      QElapsedTimer t;
      t.start();
      ins->table()->scrollToBottom();
      ins->table()->selectRow(ins->model()->rowCount() - 1);
      QCoreApplication::processEvents();
      ins->table()->viewport()->repaint();
      scroll.push_back(t.nsecsElapsed() / 1e6);
      t.restart();
      ins->filter()->setCurrentIndex(r % 2 ? 0
                                           : ins->filter()->findText(QStringLiteral("#0 : Main")));
      QCoreApplication::processEvents();
      filter.push_back(t.nsecsElapsed() / 1e6);
    }
    std::printf("%d events in the inspector\n", ins->model()->rowCount());
    report("scroll to the last event and select it", scroll, 500);
    report("filter the events by object", filter, 3000);
  }
  return status;
}
