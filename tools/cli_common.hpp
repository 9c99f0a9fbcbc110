// What every swash subcommand shares: the exit-code contract, strict parsing
// of numbers and lists, the model-variant option, and the one-line
// description of a failed Status.
//
// Contract (docs/cli.md): on success the JSON result goes to stdout in one
// piece; on failure stdout stays empty and stderr gets exactly one line
// "swash <command>: error: <message>", with exit code
//   2  usage error: malformed, missing or non-finite number, unknown name,
//      wrong count in a list;
//   3  the mechanism cannot do it: unreachable command, singular pose,
//      no convergence (the message names the rod/blade/command and by how much);
//   1  internal error (a bug: a result that cannot be printed).
#pragma once

#include <array>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"
#include "swashplate/core/types.hpp"

namespace CLI {
class App;
}

namespace swash {

enum Exit : int { exit_ok = 0, exit_internal = 1, exit_usage = 2, exit_unreachable = 3 };

// Thrown by the helpers below and by commands; main() turns it into the one
// stderr line and the exit code. (The real-time core never throws; this tool
// is not real-time, and an exception keeps every command's code linear.)
struct Failure : std::runtime_error {
  int code;
  Failure(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
};

[[noreturn]] void usage_error(const std::string& message);

// A token as it may appear in a one-line message: control characters
// replaced, long tokens shortened, so that the message stays one line.
std::string printable(std::string_view token);

// Strict number, by the library's parser (swashplate/io/parse.hpp): the whole
// token must be a decimal floating-point number (an optional sign, digits,
// '.', exponent), finite and in the range of a double. `what` names the
// option in the message, e.g. "--az0: expected a number, got 'x'".
double parse_number(std::string_view what, std::string_view token);

// Exactly `count` comma-separated strict numbers, e.g. --phi 0.1,-0.2,0
// (swashplate::parse_list: spaces around an item are allowed).
std::vector<double> parse_list(std::string_view what, std::string_view token, std::size_t count);

template <std::size_t N>
std::array<double, N> parse_array(std::string_view what, std::string_view token) {
  const std::vector<double> v = parse_list(what, token, N);
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}

// --model exact|paper (the rotating-submodule closure, MODEL.md).
swashplate::Variant parse_model(std::string_view token);
const char* model_name(swashplate::Variant v);
// Adds "--model" to a subcommand, bound to `text` (default "exact").
void add_model_option(CLI::App& sub, std::string& text);

// The exit code that goes with it (2 for bad input, 3 for the mechanism).
int exit_code(swashplate::Error e);
// Throws the Failure for a failed Status; does nothing on success.
void check(const swashplate::Status<double>& s);

// The mechanism every command computes with: the file given with --params
// (read strictly: every key required, see docs/params.md), or Table 1 of the
// paper without it.
const swashplate::Model<double>& model();
// The parameters behind model().
const swashplate::Params& params();
// Reads FILE into params()/model() (main() calls it before run() when
// --params is given). Throws the Failure (exit 2) "FILE:LINE:COL: KEY: message"
// for a file that cannot be read or does not describe a valid mechanism.
void load_params(const std::string& path);
// The --params FILE in effect, empty for Table 1.
const std::string& params_file();

// A subcommand: its CLI11 app and what it does once parsed. run() returns the
// complete stdout text; it is printed only if run() returns normally.
struct Command {
  CLI::App* app;
  std::function<std::string()> run;
};
using Registry = std::vector<Command>;

// Options every subcommand has, added by main() to each registered command
// after all families are registered, so a new command gets them without a
// line of its own: --params FILE. `path` receives the file name.
void add_common_options(Registry& registry, std::string& params_path);

}  // namespace swash
