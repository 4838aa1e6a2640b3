#include "core/file_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace gso {

namespace {

// Tries to set the whole file's OFD lock to `mode` without waiting; false when another holder stands in the way.
bool setLock(int fd, FileLock::Mode mode, int& error) {
  struct flock fl {};
  fl.l_type = mode == FileLock::Mode::Exclusive ? F_WRLCK : F_RDLCK;
  fl.l_whence = SEEK_SET;
  if (::fcntl(fd, F_OFD_SETLK, &fl) == 0) return true;
  error = errno == EAGAIN || errno == EACCES ? 0 : errno;
  return false;
}

}  // namespace

FileLock::FileLock(const std::string& path, Mode mode) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw UserError("cannot open the lock file '" + path + "': " + std::strerror(errno));
  int error = 0;
  if (setLock(fd_, mode, error)) {
    locked_ = true;
  } else if (error != 0) {
    ::close(fd_);
    fd_ = -1;
    throw UserError("cannot lock '" + path + "': " + std::strerror(error));
  }
}

bool FileLock::change(Mode mode) {
  int error = 0;
  return locked_ && setLock(fd_, mode, error);
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases an OFD lock
}

}  // namespace gso
