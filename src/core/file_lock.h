// An advisory lock on a file, held by this open file description: two gso processes (or two threads) that
// try to lock the same path exclude each other, on a local disk and on NFS (where Linux maps it to a POSIX
// lock). The lock goes with the object, and with the process when it dies, even by SIGKILL.
#pragma once

#include <string>

namespace gso {

class FileLock {
 public:
  // Exclusive: one holder. Shared: any number of holders, and no exclusive one beside them.
  enum class Mode { Exclusive, Shared };
  // Creates `path` if needed and tries to lock it without waiting; locked() says whether it got it.
  // Throws UserError naming the path when the file cannot be created or opened.
  explicit FileLock(const std::string& path, Mode mode = Mode::Exclusive);
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();
  bool locked() const { return locked_; }
  // Turns a held lock into the other mode without releasing it, if no one else's lock stands in the way (an
  // upgrade to exclusive fails while another process holds the file shared); returns whether it did.
  bool change(Mode mode);

 private:
  int fd_ = -1;
  bool locked_ = false;
};

}  // namespace gso
