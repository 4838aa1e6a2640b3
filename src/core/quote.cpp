#include "core/quote.h"

#include <cstdio>

namespace gso {

namespace {

constexpr size_t kMaxShown = 80;  // characters of a value a message shows
constexpr size_t kHead = 60, kTail = 16;

// The length of the UTF-8 sequence at text[i] when it is a character a reader cannot see or that changes the text
// around it: a C1 control (U+0080 to U+009F), the soft hyphen U+00AD, the zero-width and direction marks U+200B to
// U+200F, U+2028 to U+202E, U+2060 to U+2064, and the byte order mark U+FEFF (a BOM pasted into a key); else 0.
size_t invisibleAt(std::string_view text, size_t i) {
  auto byte = [&](size_t k) { return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u; };
  const unsigned a = byte(i), b = byte(i + 1), c = byte(i + 2);
  if (a == 0xc2 && ((b >= 0x80 && b <= 0x9f) || b == 0xad)) return 2;
  if (a == 0xe2 && b == 0x80 && ((c >= 0x8b && c <= 0x8f) || (c >= 0xa8 && c <= 0xae))) return 3;
  if (a == 0xe2 && b == 0x81 && c >= 0xa0 && c <= 0xa4) return 3;
  if (a == 0xef && b == 0xbb && c == 0xbf) return 3;
  return 0;
}

// The code point of the UTF-8 sequence of n bytes at text[i] (a well-formed one, as invisibleAt found it).
unsigned codePoint(std::string_view text, size_t i, size_t n) {
  auto byte = [&](size_t k) { return static_cast<unsigned>(static_cast<unsigned char>(text[i + k])); };
  return n == 2 ? ((byte(0) & 0x1f) << 6) | (byte(1) & 0x3f)
                : ((byte(0) & 0x0f) << 12) | ((byte(1) & 0x3f) << 6) | (byte(2) & 0x3f);
}

void escape(std::string& out, std::string_view text) {
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", u);
      out += buf;
    } else if (const size_t n = invisibleAt(text, i); n > 0) {
      char buf[12];
      std::snprintf(buf, sizeof buf, "\\u%04x", codePoint(text, i, n));
      out += buf;
      i += n - 1;
    } else {
      out += c;
    }
  }
}

}  // namespace

std::string quoteValue(std::string_view text) {
  std::string out = "'";
  if (text.size() <= kMaxShown) {
    escape(out, text);
    return out + "'";
  }
  // Cut between characters, never inside a UTF-8 sequence (its continuation bytes are 10xxxxxx).
  auto continuation = [&](size_t i) { return (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80; };
  size_t head = kHead, tail = text.size() - kTail;
  while (head > 0 && continuation(head)) --head;
  while (tail < text.size() && continuation(tail)) ++tail;
  escape(out, text.substr(0, head));
  out += "...";
  escape(out, text.substr(tail));
  return out + "' (" + std::to_string(text.size()) + " characters)";
}

std::string escapeInvisible(std::string_view text) {
  std::string out;
  escape(out, text);
  return out;
}

std::string quotePlaces(const std::vector<std::string>& places) {
  std::string s;
  for (const std::string& p : places) s += (s.empty() ? "'" : ", '") + p + "'";
  return s;
}

}  // namespace gso
