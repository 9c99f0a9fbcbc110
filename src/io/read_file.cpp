// read_regular_file: open without blocking, fstat, read (read_file.hpp).
#include "swashplate/io/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace swashplate {

namespace {

class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }

 private:
  int fd_;
};

const char* not_regular(mode_t mode) {
  if (S_ISFIFO(mode)) return "is not a regular file (a FIFO)";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is not a regular file (a device)";
  if (S_ISSOCK(mode)) return "is not a regular file (a socket)";
  return "is not a regular file";
}

}  // namespace

bool read_regular_file(const std::string& path, std::size_t max_size, std::string& text, std::string& error) {
  text.clear();
  const Descriptor fd(::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (fd.get() < 0) {
    error = std::string("cannot open: ") + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) {
    error = std::string("cannot read: ") + std::strerror(errno);
    return false;
  }
  if (S_ISDIR(st.st_mode)) {
    error = std::string("cannot read: ") + std::strerror(EISDIR);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    error = not_regular(st.st_mode);
    return false;
  }
  // A regular file never blocks; reading it the usual way from here on.
  ::fcntl(fd.get(), F_SETFL, ::fcntl(fd.get(), F_GETFL) & ~O_NONBLOCK);
  if (std::size_t(st.st_size) > max_size) {
    error = "larger than " + std::to_string(max_size) + " bytes";
    return false;
  }
  char buf[8192];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      error = std::string("cannot read: ") + std::strerror(errno);
      return false;
    }
    if (n == 0) return true;
    text.append(buf, std::size_t(n));
    // The size may grow while it is read: the limit holds for what is read.
    if (text.size() > max_size) {
      error = "larger than " + std::to_string(max_size) + " bytes";
      return false;
    }
  }
}

}  // namespace swashplate
