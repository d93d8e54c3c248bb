// SourceFile: owns the text and a table of line starts so positions map to line/column in
// O(log lines). Columns count code points, so a caret lines up under non-ASCII text.
#include "core/support/source.h"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace acumen {

SourceFile::SourceFile(std::string name, std::string text)
    : name_(std::move(name)), text_(std::move(text)) {
  lineStarts_.push_back(0);
  for (size_t i = 0; i < text_.size(); ++i) {
    char c = text_[i];
    // CR LF, lone CR and lone LF each end a line.
    if (c == '\n' || (c == '\r' && (i + 1 >= text_.size() || text_[i + 1] != '\n'))) {
      lineStarts_.push_back(static_cast<uint32_t>(i + 1));
    }
  }
}

bool SourceFile::load(const std::string& path, SourceFile& out, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (error) *error = "cannot open file '" + path + "'";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    if (error) *error = "cannot read file '" + path + "'";
    return false;
  }
  out = SourceFile(path, ss.str());
  return true;
}

std::string_view SourceFile::slice(SourceRange r) const {
  uint32_t size = static_cast<uint32_t>(text_.size());
  uint32_t b = std::min(r.begin, size);
  uint32_t e = std::min(std::max(r.end, b), size);
  return std::string_view(text_).substr(b, e - b);
}

// Counts code points: every byte that is not a UTF-8 continuation byte (10xxxxxx) starts
// one. Invalid sequences thus count one column per stray byte, which keeps carets stable.
static uint32_t countChars(std::string_view s) {
  uint32_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

LineCol SourceFile::lineCol(uint32_t offset) const {
  offset = std::min(offset, static_cast<uint32_t>(text_.size()));
  auto it = std::upper_bound(lineStarts_.begin(), lineStarts_.end(), offset);
  uint32_t line = static_cast<uint32_t>(it - lineStarts_.begin());  // 1-based
  uint32_t start = lineStarts_[line - 1];
  return {line, countChars(std::string_view(text_).substr(start, offset - start)) + 1};
}

uint32_t SourceFile::lineStart(uint32_t line) const {
  if (line < 1) return 0;
  if (line > lineStarts_.size()) return static_cast<uint32_t>(text_.size());
  return lineStarts_[line - 1];
}

std::string_view SourceFile::lineText(uint32_t line) const {
  if (line < 1 || line > lineStarts_.size()) return {};
  uint32_t b = lineStarts_[line - 1];
  uint32_t e = line < lineStarts_.size() ? lineStarts_[line] : static_cast<uint32_t>(text_.size());
  while (e > b && (text_[e - 1] == '\n' || text_[e - 1] == '\r')) --e;
  return std::string_view(text_).substr(b, e - b);
}

}  // namespace acumen
