// SourceFile: owns the text and a table of line starts so positions map to line/column in
// O(log lines). Columns count code points, so a caret lines up under non-ASCII text.
#include "core/support/source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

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

// strerror's text with a lower-case first letter, as in "no such file or directory".
static std::string reason(int err) {
  std::string r = std::strerror(err);
  if (!r.empty() && r[0] >= 'A' && r[0] <= 'Z' && !(r.size() > 1 && r[1] >= 'A' && r[1] <= 'Z'))
    r[0] = static_cast<char>(r[0] - 'A' + 'a');
  return r;
}

static std::string kindOf(mode_t m) {
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a pipe";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

bool SourceFile::load(const std::string& path, SourceFile& out, std::string* error, size_t maxBytes,
                      Failure* failure) {
  auto fail = [&](Failure f, const std::string& msg) {
    if (error) *error = msg;
    if (failure) *failure = f;
    return false;
  };
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat decides before any read.
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(Failure::CannotOpen, "cannot open '" + path + "': " + reason(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    return fail(Failure::CannotOpen, "cannot open '" + path + "': " + reason(errno));
  if (S_ISDIR(st.st_mode))
    return fail(Failure::CannotOpen, "cannot open '" + path + "': " + reason(EISDIR));
  if (!S_ISREG(st.st_mode))
    return fail(Failure::Refused,
                "refusing '" + path + "': " + kindOf(st.st_mode) + ", not a model file");
  auto tooLarge = [&] {
    return fail(Failure::Refused,
                "refusing '" + path + "': larger than " + std::to_string(maxBytes >> 20) +
                    " MiB (" + std::to_string(maxBytes) + " bytes), the limit of a model file");
  };
  if (static_cast<unsigned long long>(st.st_size) > maxBytes) return tooLarge();
  std::string text;
  text.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  // Read to the end even if the file grew after fstat, but never past the limit.
  for (;;) {
    if (got == text.size()) {
      if (text.size() >= maxBytes + 1) break;
      text.resize(std::min(maxBytes + 1, std::max<size_t>(text.size() * 2, 4096)));
    }
    ssize_t n = ::read(fd, text.data() + got, text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(Failure::ReadError, "cannot read '" + path + "': " + reason(errno));
    }
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  if (got > maxBytes) return tooLarge();
  text.resize(got);
  if (failure) *failure = Failure::None;
  out = SourceFile(path, std::move(text));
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
