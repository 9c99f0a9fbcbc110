// What every swash subcommand shares: the exit-code contract, strict parsing
// of numbers and lists, the mechanism (--params), and the one-line
// description of a failed Status. Options are bound in options.hpp, output
// is written by output.hpp.
//
// Contract (docs/cli.md): on success the result goes to stdout in one piece;
// on failure stdout stays empty and stderr gets exactly one line
// "swash <command>: error: <message>", with exit code
//   2  usage error: malformed, missing or non-finite number, an angle beyond
//      its range, unknown name, wrong count in a list, contradictory options,
//      a parameter file that cannot be read or is not a mechanism;
//   3  the mechanism cannot do it: unreachable command, singular pose,
//      no convergence (the message names the rod/blade/command and by how much);
//   4  an I/O failure writing the output: a full disk, a file-size limit, a
//      file that cannot be renamed into place (the message names the file
//      and the system's reason);
//   1  internal error (a bug: a result that cannot be printed).
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "swashplate/core/model.hpp"
#include "swashplate/core/status.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace swash {

enum Exit : int { exit_ok = 0, exit_internal = 1, exit_usage = 2, exit_unreachable = 3, exit_io = 4 };

// Thrown by the helpers below and by commands; main() turns it into the one
// stderr line and the exit code. (The real-time core never throws; this tool
// is not real-time, and an exception keeps every command's code linear.)
struct Failure : std::runtime_error {
  int code;
  Failure(int exit_code, const std::string& message) : std::runtime_error(message), code(exit_code) {}
};

[[noreturn]] void usage_error(const std::string& message);
// f() with a library's option error (std::invalid_argument) made a usage
// error (exit 2, its message).
template <class F>
auto guarded(F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    usage_error(e.what());
  }
}

// A token as it may appear in a one-line message: control characters
// replaced, long tokens shortened, so that the message stays one line.
std::string printable(std::string_view token);

// Strict number, by the library's parser (swashplate/io/numbers.hpp): the whole
// token must be a decimal floating-point number (an optional sign, digits,
// '.', exponent), finite and in the range of a double. `what` names the
// option in the message, e.g. "--az0: expected a number, got 'x'".
double parse_number(std::string_view what, std::string_view token);

// Exactly `count` comma-separated strict numbers, e.g. --phi 0.1,-0.2,0
// (swashplate::parse_list: spaces around an item are allowed).
std::vector<double> parse_list(std::string_view what, std::string_view token, std::size_t count);

// The exit code that goes with it (2 for bad input, 3 for the mechanism).
int exit_code(swashplate::Error e);
// Throws the Failure for a failed Status; does nothing on success.
void check(const swashplate::Status<double>& s);

// The mechanism every command computes with: the file given with --params
// (read strictly: every key of the general description, see docs/params.md),
// the named template of --template, or Table 1 of the paper without either.
const swashplate::Model<double>& model();
// The parameters behind model().
const swashplate::Params& params();
// Reads FILE into params()/model() (main() calls it before run() when
// --params is given). Throws the Failure (exit 2) "FILE:LINE:COL: KEY: message"
// for a file that cannot be read or does not describe a valid mechanism.
// The file's plausibility warnings become warnings(), "FILE: KEY: message".
void load_params(const std::string& path);
// The template NAME into params()/model(); exit 2 naming the templates when
// there is no such template.
void load_template(const std::string& name);
// Warnings: what a successful command read that is possible but looks like
// a unit slip (the plausibility warnings of a --params FILE, implausible
// values in a --commands FILE, what a command history left to the
// scenario). main() prints each on stderr, "swash <command>: warning: TEXT",
// after the command has succeeded and written its output; a failed command
// prints only its one error line.
void add_warning(const std::string& text);
const std::vector<std::string>& warnings();
// Drops the warnings of the --params FILE (params --check reports them in its output instead).
void clear_params_warnings();
// The --params FILE in effect, empty for Table 1 or a template.
const std::string& params_file();
// The --template NAME in effect, empty otherwise.
const std::string& template_name();
// Usage error for --closure paper on a rotor that has only the exact closure.
void check_closure(swashplate::Closure c);
// The mechanism in words: "Table 1", "template h3-120" or "FILE".
std::string mechanism_label();
// Usage error (no_mass_data, exit 2) before a dynamics command starts on a
// kinematic-only description: "FILE: the dynamics need the mass data ...".
void require_mass_data();

// A subcommand: its CLI11 app and what it does once parsed. run() returns the
// complete stdout text; it is printed only if run() returns normally.
// before_params, when set, checks the request before main() reads --params
// FILE (a contradiction involving --params itself).
struct Command {
  CLI::App* app;
  std::function<std::string()> run;
  std::function<void()> before_params = nullptr;
};
using Registry = std::vector<Command>;

// A new subcommand `name` of root (into sub) and the state its options write
// into, C(*sub), shared by the closures the registry keeps.
template <class C, class App>
std::shared_ptr<C> new_command(App& root, App*& sub, const std::string& name, const std::string& help) {
  sub = root.add_subcommand(name, help);
  return std::make_shared<C>(*sub);
}

// Options every subcommand has, added by main() to each registered command
// after all families are registered, so a new command gets them without a
// line of its own: --params FILE and --template NAME (one of them at most).
struct CommonOptions {
  std::string params_path, template_name;
};
void add_common_options(Registry& registry, CommonOptions& common);
// Reads the mechanism of the parsed command's --params or --template.
void load_mechanism(const CLI::App& command, const CommonOptions& common);

}  // namespace swash
