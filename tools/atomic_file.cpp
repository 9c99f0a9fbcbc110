// AtomicFile: write-to-temporary, fsync, rename (POSIX).
#include "atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <vector>

#include "cli_common.hpp"

namespace swash {

namespace {

// The temporaries being written, for the signal handler (a command may
// write a few at once, e.g. --out and --plot).
constexpr int kSlots = 4;
char g_tmp[kSlots][4096];
std::atomic<bool> g_has_tmp[kSlots];

extern "C" void remove_tmp_and_die(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_has_tmp[k].load()) ::unlink(g_tmp[k]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
}

std::string error_text(const std::string& what, const std::string& path) {
  return what + " '" + printable(path) + "': " + std::strerror(errno);
}

}  // namespace

AtomicFile::AtomicFile(std::string target, const std::string& what) : target_(std::move(target)) {
  if (target_.empty()) usage_error(what + ": empty file name");
  // The result replaces the target by rename(2), which would put a regular
  // file in place of a directory entry of another kind: refuse those before
  // any work (for a directory the rename would only fail at the very end).
  struct stat st {};
  if (::stat(target_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) usage_error(what + ": '" + printable(target_) + "' is a directory");
    if (!S_ISREG(st.st_mode))
      usage_error(what + ": '" + printable(target_) +
                  "' is not a regular file (it would be replaced by one; omit --out to write to stdout)");
  }
  std::string templ = target_ + ".tmp-XXXXXX";
  std::vector<char> buf(templ.begin(), templ.end());
  buf.push_back('\0');
  fd_ = ::mkstemp(buf.data());
  if (fd_ < 0) throw Failure(exit_usage, error_text(what + ": cannot create a file in", directory_of(target_)));
  tmp_ = buf.data();
  for (int k = 0; k < kSlots && tmp_.size() < sizeof g_tmp[k]; ++k) {
    if (g_has_tmp[k].load()) continue;
    std::memcpy(g_tmp[k], tmp_.c_str(), tmp_.size() + 1);
    g_has_tmp[k].store(true);
    slot_ = k;
    std::signal(SIGINT, remove_tmp_and_die);
    std::signal(SIGTERM, remove_tmp_and_die);
    std::signal(SIGHUP, remove_tmp_and_die);
    break;
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !tmp_.empty()) ::unlink(tmp_.c_str());
  if (slot_ >= 0) g_has_tmp[slot_].store(false);
}

void AtomicFile::write(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Failure(exit_internal, error_text("cannot write", tmp_));
    }
    data.remove_prefix(std::size_t(n));
  }
}

void AtomicFile::commit() {
  // The mode of a new file as the umask allows (mkstemp creates 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, 0666 & ~mask);
  if (::fsync(fd_) != 0) throw Failure(exit_internal, error_text("cannot flush", tmp_));
  if (::close(fd_) != 0) {
    fd_ = -1;
    throw Failure(exit_internal, error_text("cannot close", tmp_));
  }
  fd_ = -1;
  if (::rename(tmp_.c_str(), target_.c_str()) != 0)
    throw Failure(exit_internal, error_text("cannot rename the result to", target_));
  committed_ = true;
  if (slot_ >= 0) g_has_tmp[slot_].store(false);
  slot_ = -1;
}

}  // namespace swash
