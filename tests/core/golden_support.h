// Shared machinery of the golden-file tests (conventions in tests/data/README.md): reading the
// files of a folder, the `// expect-error[Kind] COL: message` announcements, and comparing them
// with the diagnostics of a run as multisets.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/support/diagnostics.h"
#include "core/support/source.h"

namespace acumen::golden {

namespace fs = std::filesystem;

inline const fs::path kData = fs::path(ACUMEN_SOURCE_DIR) / "tests" / "data";

inline std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The files of `dir` whose extension is `ext` (".acm"), sorted by name.
inline std::vector<fs::path> filesIn(const fs::path& dir, const std::string& ext) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ext) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

inline bool isFailFile(const fs::path& p) {
  return p.filename().string().rfind("fail_", 0) == 0;
}

struct Expectation {
  Severity severity;
  std::string kind;
  uint32_t line, column;
  std::string message;
  std::string str() const {
    return std::string(severity == Severity::Error ? "error" : "warning") + "[" + kind + "] " +
           std::to_string(line) + ":" + std::to_string(column) + ": " + message;
  }
  friend bool operator<(const Expectation& a, const Expectation& b) { return a.str() < b.str(); }
};

inline std::vector<Expectation> readExpectations(const std::string& text) {
  static const std::regex re(
      R"(//\s*expect-(error|warning)\[(\w+)\](?:@(\d+))?\s+(\d+):\s(.*?)\s*$)");
  std::vector<Expectation> out;
  std::istringstream in(text);
  std::string line;
  uint32_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::smatch m;
    if (!std::regex_search(line, m, re)) continue;
    Expectation e;
    e.severity = m[1] == "error" ? Severity::Error : Severity::Warning;
    e.kind = m[2];
    e.line = m[3].matched ? static_cast<uint32_t>(std::stoul(m[3])) : n;
    e.column = static_cast<uint32_t>(std::stoul(m[4]));
    e.message = m[5];
    out.push_back(e);
  }
  return out;
}

inline Expectation describe(const SourceFile& f, const Diagnostic& x) {
  LineCol lc = f.lineCol(x.range.begin);
  return {x.severity, diagKindName(x.kind), lc.line, lc.column, x.message};
}

inline std::vector<Expectation> actual(const SourceFile& f, const Diagnostics& d) {
  std::vector<Expectation> out;
  for (const Diagnostic& x : d.all()) {
    if (x.severity != Severity::Note) out.push_back(describe(f, x));
  }
  return out;
}

// Compares as multisets and prints both sides on failure; also checks that fail_ files, and
// only they, announce an error.
inline void expectSameDiagnostics(const fs::path& p, std::vector<Expectation> want,
                                  std::vector<Expectation> got) {
  std::sort(want.begin(), want.end());
  std::sort(got.begin(), got.end());
  std::string w, g;
  for (auto& e : want) w += "  " + e.str() + "\n";
  for (auto& e : got) g += "  " + e.str() + "\n";
  EXPECT_EQ(w, g) << p.filename() << ": expected diagnostics (first) differ from actual (second)";
  bool anyError = std::any_of(want.begin(), want.end(),
                              [](const Expectation& e) { return e.severity == Severity::Error; });
  EXPECT_EQ(isFailFile(p), anyError)
      << p.filename() << ": fail_ files, and only they, expect errors";
}

}  // namespace acumen::golden
