#include "core/atomic_file.h"

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace gso {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".tmp") {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw UserError("cannot write '" + tmp_ + "': " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw UserError("write failed for '" + tmp_ + "'");
  out_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw UserError("cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno));
  }
  committed_ = true;
}

void writeFileAtomically(const std::string& path, const std::string& content) {
  AtomicFile f(path);
  f.stream() << content;
  f.commit();
}

void ensureWritableDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UserError("cannot create directory '" + dir + "': " + ec.message());
  if (!std::filesystem::is_directory(dir)) throw UserError("'" + dir + "' is not a directory");
  if (::access(dir.c_str(), W_OK) != 0) {
    throw UserError("directory '" + dir + "' is not writable: " + std::strerror(errno));
  }
}

}  // namespace gso
