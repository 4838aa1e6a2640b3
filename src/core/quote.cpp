#include "core/quote.h"

#include <cstdio>

namespace gso {

namespace {

constexpr size_t kMaxShown = 80;  // characters of a value a message shows
constexpr size_t kHead = 60, kTail = 16;

void escape(std::string& out, std::string_view text) {
  for (const char c : text) {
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

std::string quotePlaces(const std::vector<std::string>& places) {
  std::string s;
  for (const std::string& p : places) s += (s.empty() ? "'" : ", '") + p + "'";
  return s;
}

}  // namespace gso
