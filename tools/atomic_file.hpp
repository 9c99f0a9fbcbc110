// Output files that are either complete or absent: data goes to a temporary
// file beside the target, which is renamed over it only when the run has
// succeeded. An interrupted or failed run leaves the previous file intact
// (and removes its temporary on error or on SIGINT/SIGTERM).
#pragma once

#include <string>
#include <string_view>

namespace swash {

class AtomicFile {
 public:
  // Throws Failure (exit 2) if it cannot be created; `what` names the option in that message.
  explicit AtomicFile(std::string target, const std::string& what = "--out");
  ~AtomicFile();                            // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);  // throws Failure on I/O error
  void commit();                      // flush, fsync, rename over the target

  const std::string& temporary() const { return tmp_; }

 private:
  std::string target_, tmp_;
  int fd_ = -1;
  bool committed_ = false;
  int slot_ = -1;  // of the signal handler's list
};

}  // namespace swash
