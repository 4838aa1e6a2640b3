#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <vector>

#include "core/error.h"

namespace gso {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(temporaryPath(path_)) {
  // A left-over temporary (a killed run's) is removed, not written through: if it is a symbolic link, the
  // link goes and its target stays untouched. The new one is created exclusively.
  if (::unlink(tmp_.c_str()) != 0 && errno != ENOENT) {
    throw UserError("cannot remove the old temporary file '" + tmp_ + "': " + std::strerror(errno));
  }
  fd_ = ::open(tmp_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0666);  // read too: rewind() checks
  if (fd_ < 0) throw UserError("cannot write '" + tmp_ + "': " + std::strerror(errno));
}

namespace {

// The digest of the first `bytes` bytes of the file open as fd, read with pread (the file offset stays), or nothing
// when the file is shorter.
std::optional<Digester> prefixDigest(int fd, std::uint64_t bytes) {
  Digester d;
  std::vector<char> block(1 << 16);
  std::uint64_t done = 0;
  while (done < bytes) {
    const ssize_t n =
        ::pread(fd, block.data(), static_cast<size_t>(std::min<std::uint64_t>(block.size(), bytes - done)),
                static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    d.add(block.data(), static_cast<size_t>(n));
    done += static_cast<std::uint64_t>(n);
  }
  return d;
}

}  // namespace

AtomicFile::AtomicFile(std::string path, const FileDigest& prefix)
    : path_(std::move(path)), tmp_(temporaryPath(path_)) {
  fd_ = ::open(tmp_.c_str(), O_RDWR | O_CLOEXEC | O_NOFOLLOW);
  if (fd_ < 0) throw UserError("cannot continue '" + tmp_ + "': " + std::strerror(errno));
  try {
    rewind(prefix);
  } catch (...) {
    ::close(fd_);  // (a constructor that throws runs no destructor: the file stays as it was)
    throw;
  }
}

void AtomicFile::rewind(const FileDigest& prefix) {
  const std::optional<Digester> d = prefixDigest(fd_, prefix.bytes);
  if (!d || d->digest().fnv1a64 != prefix.fnv1a64) {
    throw UserError("cannot continue '" + tmp_ + "': its first " + std::to_string(prefix.bytes) +
                    " bytes are not the ones its checkpoint recorded");
  }
  if (::ftruncate(fd_, static_cast<off_t>(prefix.bytes)) != 0 ||
      ::lseek(fd_, static_cast<off_t>(prefix.bytes), SEEK_SET) < 0) {
    throw UserError("cannot continue '" + tmp_ + "': " + std::strerror(errno));
  }
  digester_ = *d;
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    if (fd_ >= 0) ::close(fd_);
    ::unlink(tmp_.c_str());
  }
}

void AtomicFile::write(const char* data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t w = ::write(fd_, data + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) throw UserError("cannot write '" + tmp_ + "': " + std::strerror(w < 0 ? errno : ENOSPC));
    done += static_cast<size_t>(w);
  }
  digester_.add(data, size);
}

void AtomicFile::commit() {
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw UserError("cannot write '" + tmp_ + "': " + std::strerror(errno));
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    throw UserError("cannot rename '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno));
  }
  committed_ = true;
}

namespace {

// A new file named `path`.PID.N.tmp holding `content`, created with O_EXCL, so no existing file or symbolic
// link is ever written through, with the mode a plain create gives (0666 less the umask); returns its name.
// Throws UserError naming the path on any failure.
std::string writeTemporary(const std::string& path, const std::string& content) {
  static std::atomic<unsigned long> counter{0};
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    tmp = path + "." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ".tmp";
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt > 100)) {
      throw UserError("cannot write '" + path + "': " + std::strerror(errno));
    }
  }
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      const int e = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw UserError("cannot write '" + path + "': " + std::strerror(e));
    }
    done += static_cast<size_t>(w);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw UserError("cannot write '" + path + "': " + std::strerror(e));
  }
  return tmp;
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = writeTemporary(path, content);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    throw UserError("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(e));
  }
}

bool createFileExclusively(const std::string& path, const std::string& content) {
  const std::string tmp = writeTemporary(path, content);
  const int rc = ::link(tmp.c_str(), path.c_str());
  const int e = errno;
  ::unlink(tmp.c_str());
  if (rc == 0) return true;
  if (e == EEXIST) return false;
  throw UserError("cannot create '" + path + "': " + std::strerror(e));
}

void removeOldFile(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(path, ec);
  if (ec || st.type() == std::filesystem::file_type::not_found) return;
  if (st.type() == std::filesystem::file_type::directory) {
    throw UserError("'" + path + "' is a directory where gso keeps a file; remove or rename it");
  }
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    throw UserError("cannot remove '" + path + "': " + std::strerror(errno));
  }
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
