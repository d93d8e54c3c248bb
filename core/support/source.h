// Source text and positions. Stage 0 of the pipeline: text -> SourceFile.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace acumen {

// A half-open byte range [begin, end) into one SourceFile's text.
struct SourceRange {
  uint32_t begin = 0;
  uint32_t end = 0;

  bool empty() const { return begin == end; }
  bool valid() const { return begin <= end; }
  static SourceRange cover(SourceRange a, SourceRange b) {
    return {a.begin < b.begin ? a.begin : b.begin, a.end > b.end ? a.end : b.end};
  }
  friend bool operator==(const SourceRange&, const SourceRange&) = default;
};

// 1-based line and column; the column counts Unicode characters (code points), not bytes.
struct LineCol {
  uint32_t line = 1;
  uint32_t column = 1;
};

class SourceFile {
 public:
  SourceFile() = default;
  SourceFile(std::string name, std::string text);

  // Reads a file; returns false (and leaves *error set) when it cannot be read.
  static bool load(const std::string& path, SourceFile& out, std::string* error);

  const std::string& name() const { return name_; }
  const std::string& text() const { return text_; }
  std::string_view slice(SourceRange r) const;

  LineCol lineCol(uint32_t offset) const;
  // The text of a 1-based line, without its line terminator.
  std::string_view lineText(uint32_t line) const;
  uint32_t lineStart(uint32_t line) const;
  uint32_t lineCount() const { return static_cast<uint32_t>(lineStarts_.size()); }

 private:
  std::string name_;
  std::string text_;
  std::vector<uint32_t> lineStarts_;
};

}  // namespace acumen
