// An exclusive lock on a file (flock), held for the object's lifetime: the processes that
// mpirun starts at once (`mpirun -np P tfem ensemble ...`) all want the same cache entry,
// and the first to take its lock compiles it while the others wait and then find it built.
// The lock goes with the process, so a compiler killed halfway leaves none behind.
#pragma once
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tfem::cli {

class file_lock {
 public:
  explicit file_lock(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open the lock file " + path + ": " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) {
        const int e = errno;
        ::close(fd_);
        throw std::runtime_error("cannot lock " + path + ": " + std::strerror(e));
      }
  }
  ~file_lock() { ::close(fd_); }  // closing the descriptor releases the lock
  file_lock(const file_lock&) = delete;
  file_lock& operator=(const file_lock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace tfem::cli
