#include "core/file_digest.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "core/error.h"

namespace gso {

FileDigest Digester::digest() const {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash_));
  return {bytes_, hex};
}

std::string fnv1a64Of(const std::string& text) {
  Digester d;
  d.add(text.data(), text.size());
  return d.digest().fnv1a64;
}

FileDigest digestFile(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw UserError("cannot read '" + path + "': " + std::strerror(errno));
  Digester d;
  std::vector<char> buf(1 << 16);
  size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) d.add(buf.data(), n);
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw UserError("cannot read '" + path + "': read error");
  return d.digest();
}

}  // namespace gso
