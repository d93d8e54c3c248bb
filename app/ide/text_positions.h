// Core ranges are UTF-8 byte offsets; Qt text positions count UTF-16 code units. This maps
// one to the other for one string; ASCII text (the usual case) maps by identity.
#pragma once

#include <QByteArray>
#include <QString>
#include <vector>

namespace acumen::ide {

class Utf8Index {
 public:
  Utf8Index(const QString& text, const QByteArray& utf8);
  explicit Utf8Index(const QString& text) : Utf8Index(text, text.toUtf8()) {}

  int toChar(uint32_t byteOffset) const;  // clamps to the end
  uint32_t toByte(int charPosition) const;

 private:
  bool m_ascii = true;
  int m_chars = 0;
  uint32_t m_bytes = 0;
  std::vector<int> m_charOfByte;  // only when not ASCII; size bytes + 1
  std::vector<uint32_t> m_byteOfChar;
};

}  // namespace acumen::ide
