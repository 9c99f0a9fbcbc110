// Mechanism parameter files in TOML (docs/params.md).
//
// Not real-time: these allocate. Nothing throws out of them; a failure is
// reported as a ParamsFileError naming the file, line, column, key and reason.
// The TOML parser is an implementation detail: users of this header do not
// need toml++.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "swashplate/core/params.hpp"

namespace swashplate {

struct ParamsFileError {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0: no position (a missing key, an unreadable file)
  std::string key;           // dotted key ("geometry.l_BC"); empty for a syntax error
  std::string message;

  // "file:line:col: key: message"; the position is left out when line is 0
  // and the key when it is empty.
  std::string what() const;
};

struct ParamsReadOptions {
  // false (default): every key of the schema must be present, so that a file
  // fully describes its mechanism. true: a key the file leaves out keeps the
  // value the output Params had on entry (Params{} is Table 1), so a file can
  // override a few keys.
  bool allow_missing = false;
};

// Parse `text` (the file's contents; `name` is the file name used in errors).
// On success `out` receives the parameters, which pass validate(); on failure
// `out` is left unchanged and `err` describes the first problem in file order.
bool parse_params(std::string_view text, const std::string& name, Params& out, ParamsFileError& err,
                  const ParamsReadOptions& options = {});
// Same, reporting every problem found (sorted by position, missing keys last).
// A TOML syntax error stops the parse, so it is then the only error.
bool parse_params(std::string_view text, const std::string& name, Params& out,
                  std::vector<ParamsFileError>& errors, const ParamsReadOptions& options = {});

// Read and parse a file (at most kMaxParamsFileSize bytes).
bool read_params_file(const std::string& path, Params& out, ParamsFileError& err,
                      const ParamsReadOptions& options = {});
bool read_params_file(const std::string& path, Params& out, std::vector<ParamsFileError>& errors,
                      const ParamsReadOptions& options = {});

// A parameter file is a few kilobytes; refuse anything far larger (a device,
// a wrong path) instead of reading it into memory.
inline constexpr std::size_t kMaxParamsFileSize = 1 << 20;

// The parameters as a TOML file that parse_params reads back bit for bit.
// Numbers are written in the shortest form that round-trips exactly (at most
// 17 significant digits). With comments, every key carries its unit and
// meaning: `swash params --default` prints params_to_toml(Params::table1()).
std::string params_to_toml(const Params& p, bool with_comments = true);

}  // namespace swashplate
