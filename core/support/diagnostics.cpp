// Clang-style rendering of diagnostics. The caret line copies tabs from the source line so
// that the caret stays under the right character whatever the terminal's tab width.
#include "core/support/diagnostics.h"

#include <algorithm>

namespace acumen {

void Diagnostics::error(DiagKind kind, SourceRange range, std::string message) {
  list_.push_back(Diagnostic{Severity::Error, kind, range, std::move(message), {}});
}

void Diagnostics::warning(DiagKind kind, SourceRange range, std::string message) {
  list_.push_back(Diagnostic{Severity::Warning, kind, range, std::move(message), {}});
}

bool Diagnostics::hasErrors() const {
  return errorCount() > 0;
}

size_t Diagnostics::errorCount() const {
  return static_cast<size_t>(std::count_if(list_.begin(), list_.end(), [](const Diagnostic& d) {
    return d.severity == Severity::Error;
  }));
}

const char* diagKindName(DiagKind kind) {
  switch (kind) {
    case DiagKind::IllegalCharacter:
      return "IllegalCharacter";
    case DiagKind::UnclosedString:
      return "UnclosedString";
    case DiagKind::UnclosedComment:
      return "UnclosedComment";
    case DiagKind::IntegerTooLarge:
      return "IntegerTooLarge";
    case DiagKind::InvalidUtf8:
      return "InvalidUtf8";
    case DiagKind::Expected:
      return "Expected";
    case DiagKind::NestingTooDeep:
      return "NestingTooDeep";
    case DiagKind::MissingSemicolonAccepted:
      return "MissingSemicolonAccepted";
    case DiagKind::SumWithEqualsAccepted:
      return "SumWithEqualsAccepted";
    case DiagKind::MixedDialects:
      return "MixedDialects";
    case DiagKind::Bad3DAttribute:
      return "Bad3DAttribute";
    case DiagKind::DuplicateClass:
      return "DuplicateClass";
    case DiagKind::UndeclaredVariable:
      return "UndeclaredVariable";
    case DiagKind::UndefinedClass:
      return "UndefinedClass";
    case DiagKind::ContinuousTargetNotField:
      return "ContinuousTargetNotField";
    case DiagKind::DiscreteTargetNotField:
      return "DiscreteTargetNotField";
    case DiagKind::UnknownFunction:
      return "UnknownFunction";
    case DiagKind::DuplicateDeclaration:
      return "DuplicateDeclaration";
    case DiagKind::MissingLowerDerivative:
      return "MissingLowerDerivative";
    case DiagKind::PrimesAfterClassName:
      return "PrimesAfterClassName";
    case DiagKind::NoMain:
      return "NoMain";
    case DiagKind::MainArity:
      return "MainArity";
    case DiagKind::CreateArity:
      return "CreateArity";
    case DiagKind::SimulatorAssigned:
      return "SimulatorAssigned";
    case DiagKind::BadPlot:
      return "BadPlot";
    case DiagKind::IncludeError:
      return "IncludeError";
    case DiagKind::UnknownSemantics:
      return "UnknownSemantics";
    case DiagKind::NotSupported:
      return "NotSupported";
    case DiagKind::ShadowedParameter:
      return "ShadowedParameter";
    case DiagKind::SemanticsRule:
      return "SemanticsRule";
    case DiagKind::CannotDifferentiate:
      return "CannotDifferentiate";
    case DiagKind::DefinitionCycle:
      return "DefinitionCycle";
    case DiagKind::TimeDerivativeUnknown:
      return "TimeDerivativeUnknown";
    case DiagKind::NotLinear:
      return "NotLinear";
    case DiagKind::UnknownsEquationsMismatch:
      return "UnknownsEquationsMismatch";
    case DiagKind::ExpansionTooLarge:
      return "ExpansionTooLarge";
    case DiagKind::BadCoordinate:
      return "BadCoordinate";
    case DiagKind::Runtime:
      return "Runtime";
    case DiagKind::Scene:
      return "Scene";
    case DiagKind::Other:
      return "Other";
  }
  return "Other";
}

static const char* severityWord(Severity s) {
  switch (s) {
    case Severity::Note:
      return "note";
    case Severity::Warning:
      return "warning";
    case Severity::Error:
      return "error";
  }
  return "error";
}

// Invalid UTF-8 in a quoted source line would garble a terminal: show each stray byte as '?'.
static std::string sanitizeLine(std::string_view line) {
  std::string out;
  out.reserve(line.size());
  size_t i = 0;
  while (i < line.size()) {
    unsigned char c = static_cast<unsigned char>(line[i]);
    size_t len = c < 0x80           ? 1
                 : (c >> 5) == 0x6  ? 2
                 : (c >> 4) == 0xE  ? 3
                 : (c >> 3) == 0x1E ? 4
                                    : 0;
    bool ok = len > 0 && i + len <= line.size();
    for (size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(line[i + k]) & 0xC0) == 0x80;
    if (!ok) {
      // A stray continuation byte counts as its own column (SourceFile::lineCol), so
      // replace it one for one; a bad lead byte also counts one column.
      out += '?';
      ++i;
      continue;
    }
    if (c < 0x20 && c != '\t') {
      out += ' ';  // other control characters would move the cursor
    } else {
      out.append(line.substr(i, len));
    }
    i += len;
  }
  return out;
}

static void renderOne(std::string& out, const SourceFile& file, Severity sev, SourceRange range,
                      const std::string& message) {
  LineCol lc = file.lineCol(range.begin);
  out += file.name();
  out += ':' + std::to_string(lc.line) + ':' + std::to_string(lc.column) + ": ";
  out += severityWord(sev);
  out += ": ";
  out += message;
  out += '\n';
  if (file.text().empty()) return;
  std::string line = sanitizeLine(file.lineText(lc.line));
  // Tildes run to the end of the range, clipped to the first line.
  uint32_t lineEnd = file.lineStart(lc.line) + static_cast<uint32_t>(file.lineText(lc.line).size());
  uint32_t end = std::min(range.end, lineEnd);
  uint32_t tildes = 0;
  if (end > range.begin) {
    LineCol endLc = file.lineCol(end);
    tildes = endLc.column > lc.column + 1 ? endLc.column - lc.column - 1 : 0;
  }
  // A very long line (generated code) is shown as a window around the caret.
  constexpr uint32_t kWindow = 160, kBefore = 60;
  std::vector<size_t> starts;  // byte offset of each character of the line
  for (size_t i = 0; i < line.size(); ++i) {
    if ((static_cast<unsigned char>(line[i]) & 0xC0) != 0x80) starts.push_back(i);
  }
  uint32_t first = 1;  // column of the first character shown
  std::string prefix, suffix;
  if (starts.size() > kWindow) {
    first = lc.column > kBefore ? lc.column - kBefore : 1;
    size_t firstIdx = std::min<size_t>(first - 1, starts.size());
    size_t lastIdx = std::min<size_t>(firstIdx + kWindow, starts.size());
    size_t b = firstIdx < starts.size() ? starts[firstIdx] : line.size();
    size_t e = lastIdx < starts.size() ? starts[lastIdx] : line.size();
    if (firstIdx > 0) prefix = "...";
    if (lastIdx < starts.size()) suffix = "...";
    line = line.substr(b, e - b);
    tildes = std::min(tildes, kWindow);
  }
  out += prefix + line + suffix;
  out += '\n';
  // Caret line: walk the characters before the caret, copying tabs.
  std::string caret(prefix.size(), ' ');
  uint32_t col = first;
  for (size_t i = 0; i < line.size() && col < lc.column; ++i) {
    unsigned char c = static_cast<unsigned char>(line[i]);
    if ((c & 0xC0) == 0x80) continue;
    caret += c == '\t' ? '\t' : ' ';
    ++col;
  }
  while (col < lc.column) {  // past the end of the line (e.g. at end of file)
    caret += ' ';
    ++col;
  }
  caret += '^';
  caret.append(tildes, '~');
  out += caret;
  out += '\n';
}

std::string renderDiagnostic(const SourceFile& file, const Diagnostic& d) {
  std::string out;
  renderOne(out, file, d.severity, d.range, d.message);
  for (const auto& n : d.notes) renderOne(out, file, Severity::Note, n.range, n.message);
  return out;
}

std::string renderDiagnostics(const SourceFile& file, const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += renderDiagnostic(file, d);
  return out;
}

}  // namespace acumen
