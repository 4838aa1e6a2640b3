// A file's size and 64-bit FNV-1a hash, recorded in meta.json when a run completes, so that a run whose
// trace was later damaged (truncated, edited, a bad disk) is not taken for complete on resume or merge.
// FNV-1a is not cryptographic: it guards against accidents, not against an adversary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace gso {

struct FileDigest {
  std::uint64_t bytes = 0;
  std::string fnv1a64;  // 16 lower-case hex digits
};

// The digest of bytes as they pass: a writer keeps one, so that a file's digest needs no second read.
class Digester {
 public:
  void add(const char* data, size_t size) {
    for (size_t i = 0; i < size; ++i) {
      hash_ ^= static_cast<unsigned char>(data[i]);
      hash_ *= 1099511628211ULL;  // FNV prime
    }
    bytes_ += size;
  }
  FileDigest digest() const;

 private:
  std::uint64_t hash_ = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  std::uint64_t bytes_ = 0;
};

// Throws UserError naming the file when it cannot be read.
FileDigest digestFile(const std::string& path);

// The FNV-1a hash of a string (16 lower-case hex digits): meta.json records one of its own summary, so that an
// edited or damaged summary is not kept on resume either.
std::string fnv1a64Of(const std::string& text);

}  // namespace gso
