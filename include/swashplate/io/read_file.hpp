// Reading a small input file safely (POSIX): it must be a regular file, so
// that a FIFO, a device or a directory given by mistake is refused at once
// instead of blocking forever or being read without end.
//
// Not real-time: allocates. Nothing throws.
#pragma once

#include <cstddef>
#include <string>

namespace swashplate {

// Reads the whole file at `path` into `text` (replacing its contents).
// The file is opened with O_NONBLOCK (opening a FIFO without a writer
// returns at once), checked with fstat on the descriptor itself (no race
// with a rename), and read only when it is a regular file of at most
// `max_size` bytes. On failure returns false and `error` says why, in words
// for a one-line message:
//   "cannot open: <errno text>"
//   "cannot read: Is a directory"
//   "is not a regular file (a FIFO)", "(a device)", "(a socket)"
//   "larger than <max_size> bytes"
//   "cannot read: <errno text>"
bool read_regular_file(const std::string& path, std::size_t max_size, std::string& text, std::string& error);

}  // namespace swashplate
