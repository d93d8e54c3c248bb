// `acumen-cli run FILE --compare ID,ID...`: the traces of one model run under several semantics,
// joined into one file. Each run streams its own trace (the ordinary CsvTraceWriter or
// JsonLinesTraceWriter) to a part file beside the output; these functions join the parts with
// bounded memory (one row per run at a time).
#pragma once

#include <string>
#include <vector>

namespace acumen::cli {

struct ComparePart {
  std::string id;    // the semantics id, the prefix of its columns
  std::string path;  // its own trace (may be empty or missing: a run that never started)
};

// CSV: `time`, then per run `ID:time` and its columns as `ID:(#0.1 : Ball).x`. The time grids
// of the runs differ (event location adds rows; accumulated steps drift in the last bits), so
// rows are aligned at the union of output times: each output row takes the next row of every
// run whose time is within 1e-9 (relative, at least 1e-9 absolute) of the smallest next time;
// the other runs' cells stay empty. Several rows at one instant (discrete steps) pair up in
// order. `time` is the earliest of the aligned times; `ID:time` keeps each run's own.
bool joinCsvTraces(const std::vector<ComparePart>& parts, const std::string& outPath,
                   std::string& error);

// JSON lines: per-run rows, the runs one after the other in the order given, each row with a
// leading "semantics": ID member.
bool joinJsonTraces(const std::vector<ComparePart>& parts, const std::string& outPath,
                    std::string& error);

// Two times that are one output time of a comparison.
bool sameOutputTime(double a, double b);

}  // namespace acumen::cli
