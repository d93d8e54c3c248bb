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

  // The largest model file load() reads (16 MiB: the largest model of the Acumen
  // distribution is below 100 KiB). Documented with the other limits in core/README.md.
  static constexpr size_t kMaxFileBytes = size_t{16} << 20;

  // Why load() failed. CannotOpen: the path names nothing readable (no such file,
  // permission denied, a loop of links, a directory); Refused: it names something that is
  // not a model (a device, a FIFO, a socket) or a file above the size limit, refused before
  // reading; ReadError: reading failed part way.
  enum class Failure { None, CannotOpen, Refused, ReadError };

  // Reads a regular file of at most maxBytes bytes; returns false (and leaves *error set to
  // "cannot open 'PATH': no such file or directory" and the like) when it cannot.
  static bool load(const std::string& path, SourceFile& out, std::string* error,
                   size_t maxBytes = kMaxFileBytes, Failure* failure = nullptr);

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
