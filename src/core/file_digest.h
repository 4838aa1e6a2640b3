// A file's size and 64-bit FNV-1a hash, recorded in meta.json when a run completes, so that a run whose
// trace was later damaged (truncated, edited, a bad disk) is not taken for complete on resume or merge.
// FNV-1a is not cryptographic: it guards against accidents, not against an adversary.
#pragma once

#include <cstdint>
#include <string>

namespace gso {

struct FileDigest {
  std::uint64_t bytes = 0;
  std::string fnv1a64;  // 16 lower-case hex digits
};

// Throws UserError naming the file when it cannot be read.
FileDigest digestFile(const std::string& path);

}  // namespace gso
