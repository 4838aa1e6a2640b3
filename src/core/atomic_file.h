// Files are written under a temporary name in the destination directory and renamed into place
// when complete, so a reader never sees a half-written file and a killed run leaves only *.tmp.
#pragma once

#include <cstddef>
#include <string>

#include "core/file_digest.h"

namespace gso {

class AtomicFile {
 public:
  // Where the file at `path` is written until it is complete.
  static std::string temporaryPath(const std::string& path) { return path + ".tmp"; }
  // Opens `path`.tmp for writing; throws UserError naming the path if that fails.
  explicit AtomicFile(std::string path);
  // Continues `path`.tmp as a killed writer left it, from its first prefix.bytes bytes, which must have the hash
  // prefix.fnv1a64 (what the writer recorded then); what follows them goes. Throws UserError naming the file when
  // it is missing, shorter, or its prefix has another hash.
  AtomicFile(std::string path, const FileDigest& prefix);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  // Removes the temporary file unless commit() was called.
  ~AtomicFile();

  // Appends the bytes; throws UserError with the system's reason ("No space left on device") on failure.
  void write(const char* data, size_t size);
  // Closes and renames to the final path; throws UserError on any I/O failure.
  void commit();
  // Goes back to the first prefix.bytes bytes written, which must have the hash prefix.fnv1a64 (what digest() gave
  // then): what followed them goes. Throws UserError when they are not those bytes; the file is unchanged then.
  void rewind(const FileDigest& prefix);
  // The size and hash of everything written so far.
  FileDigest digest() const { return digester_.digest(); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_;
  int fd_ = -1;
  bool committed_ = false;
  Digester digester_;
};

// Writes `content` to `path` atomically, through a temporary file of a unique name (created exclusively) in the
// same directory, so that two processes writing one path never share a temporary file.
void writeFileAtomically(const std::string& path, const std::string& content);

// Writes `content` to `path` only if `path` does not exist, atomically: when two processes race, exactly
// one creates the file, complete, and the other gets false and leaves it alone.
bool createFileExclusively(const std::string& path, const std::string& content);

// Removes the file (or symbolic link) at `path` if there is one; throws UserError naming it when it is a
// directory or cannot be removed.
void removeOldFile(const std::string& path);

// Creates a directory (and parents); throws UserError naming the path if it cannot be created or written.
void ensureWritableDirectory(const std::string& dir);

}  // namespace gso
