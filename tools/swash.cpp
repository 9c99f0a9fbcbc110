// swash: the command line of the swashplate library.
//
// main() owns the output contract of cli_common.hpp: the result is printed
// only after the command succeeded, in one write; any failure prints one
// line on stderr and nothing on stdout.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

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
    } catch (const swash::Failure& f) {
      return fail(where, f.what(), f.code);
    } catch (const std::exception& e) {
      return fail(where, std::string("internal error: ") + e.what(), swash::exit_internal);
    }
    return swash::exit_ok;
  }
  return fail("swash", "no command given", swash::exit_usage);  // unreachable: require_subcommand(1)
}
