#include "app/ide/text_positions.h"

namespace acumen::ide {

Utf8Index::Utf8Index(const QString& text, const QByteArray& utf8)
    : m_ascii(utf8.size() == text.size()),
      m_chars(static_cast<int>(text.size())),
      m_bytes(static_cast<uint32_t>(utf8.size())) {
  if (m_ascii) return;
  m_charOfByte.assign(m_bytes + 1, m_chars);
  m_byteOfChar.assign(static_cast<size_t>(m_chars) + 1, m_bytes);
  uint32_t b = 0;
  for (int c = 0; c < m_chars; ++c) {
    m_byteOfChar[c] = b;
    char32_t u = text[c].unicode();
    int units = 1;
    if (text[c].isHighSurrogate() && c + 1 < m_chars) {
      units = 2;
      u = QChar::surrogateToUcs4(text[c], text[c + 1]);
    }
    uint32_t len = u < 0x80 ? 1 : u < 0x800 ? 2 : u < 0x10000 ? 3 : 4;
    for (uint32_t k = 0; k < len && b + k <= m_bytes; ++k) m_charOfByte[b + k] = c;
    if (units == 2) m_byteOfChar[c + 1] = b;
    b += len;
    c += units - 1;
  }
}

int Utf8Index::toChar(uint32_t byteOffset) const {
  if (byteOffset >= m_bytes) return m_chars;
  return m_ascii ? static_cast<int>(byteOffset) : m_charOfByte[byteOffset];
}

uint32_t Utf8Index::toByte(int charPosition) const {
  if (charPosition <= 0) return 0;
  if (charPosition >= m_chars) return m_bytes;
  return m_ascii ? static_cast<uint32_t>(charPosition) : m_byteOfChar[charPosition];
}

}  // namespace acumen::ide
