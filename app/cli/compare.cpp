// Joining the per-semantics traces of `run --compare` (compare.h).
#include "app/cli/compare.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include "core/sim/trace.h"

namespace acumen::cli {
namespace {

// One CSV record as written by CsvTraceWriter: cells split at commas outside quotes, kept as
// written (quotes included) so they are copied unchanged; a quoted cell may span lines.
bool readRecord(std::istream& in, std::vector<std::string>& cells) {
  cells.clear();
  std::string cell;
  bool quoted = false, any = false;
  char c;
  while (in.get(c)) {
    any = true;
    if (c == '"') quoted = !quoted;  // "" inside a quoted cell toggles twice: still quoted
    if (!quoted && c == ',') {
      cells.push_back(std::move(cell));
      cell.clear();
      continue;
    }
    if (!quoted && c == '\n') break;
    cell += c;
  }
  if (!any) return false;
  if (!cell.empty() && cell.back() == '\r') cell.pop_back();
  cells.push_back(std::move(cell));
  return true;
}

std::string unquote(const std::string& cell) {
  if (cell.size() < 2 || cell.front() != '"') return cell;
  std::string s;
  for (size_t i = 1; i + 1 < cell.size(); ++i) {
    s += cell[i];
    if (cell[i] == '"') ++i;  // "" -> "
  }
  return s;
}

struct Part {
  std::ifstream in;
  std::vector<std::string> header;  // the part's own header, `time` first
  std::vector<std::string> row;
  bool has = false;  // `row` is the next row not yet written
  double time = 0;
  void next() {
    has = readRecord(in, row);
    if (has && row.empty()) has = false;
    if (has) {
      char* end = nullptr;
      time = std::strtod(row[0].c_str(), &end);
      if (end == row[0].c_str()) time = std::numeric_limits<double>::quiet_NaN();
    }
  }
};

}  // namespace

bool sameOutputTime(double a, double b) {
  return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)});
}

bool joinCsvTraces(const std::vector<ComparePart>& parts, const std::string& outPath,
                   std::string& error) {
  std::vector<std::unique_ptr<Part>> ps;
  for (const ComparePart& cp : parts) {
    auto p = std::make_unique<Part>();
    p->in.open(cp.path, std::ios::binary);
    if (p->in && readRecord(p->in, p->header)) p->next();
    if (p->header.empty()) p->header = {"time"};
    ps.push_back(std::move(p));
  }
  std::ofstream out(outPath, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = "cannot write " + outPath + ": " + std::strerror(errno);
    return false;
  }
  std::string line = "time";
  for (size_t r = 0; r < ps.size(); ++r)
    for (const std::string& h : ps[r]->header)
      line += "," + sim::csvQuote(parts[r].id + ":" + unquote(h));
  out << line << '\n';
  for (;;) {
    // The smallest next time; NaN times (never written by the engine) go first, alone.
    int first = -1;
    for (size_t r = 0; r < ps.size(); ++r)
      if (ps[r]->has && (first < 0 || ps[r]->time < ps[static_cast<size_t>(first)]->time ||
                         std::isnan(ps[r]->time)))
        first = static_cast<int>(r);
    if (first < 0) break;
    double t = ps[static_cast<size_t>(first)]->time;
    line = ps[static_cast<size_t>(first)]->row[0];
    for (size_t r = 0; r < ps.size(); ++r) {
      Part& p = *ps[r];
      bool take = p.has && (static_cast<int>(r) == first || sameOutputTime(p.time, t));
      for (size_t c = 0; c < p.header.size(); ++c) {
        line += ',';
        if (take && c < p.row.size()) line += p.row[c];
      }
      if (take) p.next();
    }
    out << line << '\n';
  }
  out.flush();
  if (!out) {
    error = "cannot write " + outPath + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

bool joinJsonTraces(const std::vector<ComparePart>& parts, const std::string& outPath,
                    std::string& error) {
  std::ofstream out(outPath, std::ios::binary | std::ios::trunc);
  if (!out) {
    error = "cannot write " + outPath + ": " + std::strerror(errno);
    return false;
  }
  for (const ComparePart& cp : parts) {
    std::ifstream in(cp.path, std::ios::binary);
    std::string line;
    // Semantics ids are plain identifiers with dashes: no JSON escaping needed.
    while (std::getline(in, line))
      if (!line.empty() && line[0] == '{')
        out << "{\"semantics\": \"" << cp.id << "\", " << line.substr(1) << '\n';
  }
  out.flush();
  if (!out) {
    error = "cannot write " + outPath + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace acumen::cli
