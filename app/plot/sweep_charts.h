// The sweep's summary chart, drawn by the IDE's Sweep dialog and by `acumen-cli sweep --plot`
// (through the acumen-cli-plot helper) with this one piece of code: a measure against the
// parameter varied (points coloured pass/fail, joined in parameter order), a pass/fail map over
// the first two parameters, or a measure per run when more parameters vary. Qt Charts only; it
// knows nothing of the engine, so the CLI helper can draw from the rows a sweep wrote.
#pragma once

#include <QColor>
#include <QString>
#include <QStringList>
#include <QVector>

class QChart;

namespace acumen::plot {

// The colours of a run in every sweep view (table, summary chart, fan chart).
inline const QColor kPassColour{0x2e, 0x7d, 0x32};  // a passing run's marker and status
inline const QColor kFailColour{0xc6, 0x28, 0x28};  // a failing run
inline const QColor kLineColour{0x15, 0x65, 0xc0};  // curves of passing runs

struct SweepChartData {
  QStringList params;    // the parameters varied, in --set order
  QStringList measures;  // the measures, in --measure order
  struct Run {
    int index = 0;
    QVector<double> params;    // NaN where the value is not a number
    QVector<double> measures;  // NaN where the measure did not evaluate or is not a number
    bool passed = false;
  };
  QVector<Run> runs;  // in run order
};

// Reads the JSON lines of `acumen-cli sweep --out F.jsonl` (core/sim/sweep.h, jsonRow). False
// with a message naming the line.
bool readJsonLines(const QByteArray& text, SweepChartData& out, QString* error);

// Fills `chart` (cleared first). `measure`: an index into data.measures, or -1 for pass/fail
// (a map over two parameters when two or more vary).
void drawSummary(QChart* chart, const SweepChartData& data, int measure);

}  // namespace acumen::plot
