// swash: the command line of the swashplate library.
//
// main() owns the output contract of cli_common.hpp: the result is printed
// only after the command succeeded, in one write; any failure prints one
// line on stderr and nothing on stdout.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "output.hpp"

#ifndef SWASH_VERSION
#define SWASH_VERSION "unknown"
#endif

namespace {

// "swash" or "swash ik": the deepest subcommand the parser reached, so that
// an error names the command it belongs to.
std::string command_path(const CLI::App& root) {
  std::string path = root.get_name();
  const CLI::App* app = &root;
  for (;;) {
    const auto subs = app->get_subcommands();
    if (subs.empty()) break;
    app = subs.front();
    path += " " + app->get_name();
  }
  return path;
}

// Edit distance with adjacent transpositions ("--colective" is one step
// from "--collective", "--clsoure" one from "--closure").
int edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<int>> d(a.size() + 1, std::vector<int>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = int(i);
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = int(j);
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The first argument of the command line that `sub` does not know, in the
// order typed, in words: "unknown option '--colective'; did you mean
// --collective?" (the closest option within a third of its length), or
// "unexpected argument '0.1'" for a value no option takes. Empty when every
// argument is known (the parse failed for another reason).
std::string first_unknown(const CLI::App& sub, int first, int argc, char** argv) {
  for (int k = first; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--") break;
    if (a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9') && a[1] != '.') {
      const std::string name = a.substr(0, a.find('='));
      if (const CLI::Option* o = sub.get_option_no_throw(name)) {
        // A value follows unless written with '=' or the option is a flag.
        if (name.size() == a.size() && o->get_expected_min() > 0) ++k;
        continue;
      }
      std::string best;
      int best_d = 1 << 30;
      for (const CLI::Option* o : sub.get_options())
        for (const std::string& l : o->get_lnames()) {
          const int dist = edit_distance(name, "--" + l);
          if (dist < best_d) best_d = dist, best = "--" + l;
        }
      std::string msg = "unknown option '" + swash::printable(name) + "'";
      if (!best.empty() && best_d <= std::max<int>(1, int(name.size()) / 3)) msg += "; did you mean " + best + "?";
      return msg + " (" + sub.get_name() + " --help lists the options)";
    }
    // A bare word: a positional argument of the command, or a stray value.
    bool positional = false;
    for (const CLI::Option* o : sub.get_options())
      if (o->get_positional() && o->count() > 0) positional = true;
    if (!positional) return "unexpected argument '" + swash::printable(a) + "' (no option takes it)";
  }
  return "";
}

int fail(const std::string& where, const std::string& message, int code) {
  std::string line = message;
  // One line, whatever the message: CLI11 sometimes wraps.
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "%s: error: %s\n", where.c_str(), line.c_str());
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  swash::install_output_signal_handlers();
  CLI::App app{"swash: exact kinematics of the flybar-less swashplate (SI units, radians, JSON on stdout)", "swash"};
  app.set_version_flag("--version", SWASH_VERSION);
  app.footer("Exit status: 0 success, 2 usage error, 3 the mechanism cannot do it, 4 I/O failure writing the output,\n"
             "1 internal error. "
             "Failures print nothing on stdout and one line on stderr. Reference: docs/cli.md");
  app.require_subcommand(1);
  swash::Registry registry;
  for (const swash::RegisterFn add : swash::command_families) add(app, registry);
  // --params FILE and --template NAME on every command, whichever family registered it.
  swash::CommonOptions common;
  swash::add_common_options(registry, common);

  // CLI11 reads "--opt=" (nothing after '=') as "take the next argument",
  // which swallows the next option and blames it; refuse it by name instead.
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a.size() > 3 && a.starts_with("--") && a.back() == '=' && a.find('=') == a.size() - 1) {
      std::string where = "swash";
      for (const swash::Command& cmd : registry)
        if (cmd.app->get_name() == argv[1]) where += " " + cmd.app->get_name();
      return fail(where,
                  a.substr(0, a.size() - 1) + ": expected a value after '='", swash::exit_usage);
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);  // help of the selected subcommand, on stdout, exit 0
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // CLI11 reports "swash foo" as a missing subcommand; name the typo instead.
    if (app.get_subcommands().empty() && argc > 1 && argv[1][0] != '-') {
      std::string known;
      for (const swash::Command& cmd : registry) known += (known.empty() ? "" : ", ") + cmd.app->get_name();
      return fail("swash", "unknown command '" + swash::printable(argv[1]) + "' (expected one of: " + known + ")",
                  swash::exit_usage);
    }
    // An unknown or misspelt option: name the first one typed, and the option meant.
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !app.get_subcommands().empty()) {
      const CLI::App& sub = *app.get_subcommands().front();
      const std::string why = first_unknown(sub, 2, argc, argv);
      if (!why.empty()) return fail(command_path(app), why, swash::exit_usage);
    }
    return fail(command_path(app), e.what(), swash::exit_usage);
  }

  for (const swash::Command& cmd : registry) {
    if (!cmd.app->parsed()) continue;
    const std::string where = command_path(app);
    try {
      if (cmd.before_params) cmd.before_params();
      // The mechanism first: every command computes with it, and a bad file
      // is reported even by a command that would fail on its options anyway.
      swash::load_mechanism(*cmd.app, common);
      swash::write_stdout(cmd.run() + '\n');
      // Only now, on success: the contract's one stderr line is for failures.
      for (const std::string& w : swash::warnings()) std::fprintf(stderr, "%s: warning: %s\n", where.c_str(), w.c_str());
    } catch (const swash::Failure& f) {
      return fail(where, f.what(), f.code);
    } catch (const std::exception& e) {
      return fail(where, std::string("internal error: ") + e.what(), swash::exit_internal);
    }
    return swash::exit_ok;
  }
  return fail("swash", "no command given", swash::exit_usage);  // unreachable: require_subcommand(1)
}
