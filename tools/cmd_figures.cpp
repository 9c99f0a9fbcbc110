// figures: the paper's Figures 7-11 for its numerical example, drawn by
// python3 -m swashplate.figures (bindings/python/swashplate/figures.py,
// docs/python.md), run the way --plot runs its plotter (python_module.hpp).
//   swash figures [--out DIR] [--formats png,svg] [--dt S] [--t-end S] [--am NM] [--commands FILE]
//                 [--no-reference] [--params FILE]
// prints {"out":DIR,"files":[...],"reference":true|false}. With --params the
// figures are computed for that mechanism, and their titles say so.
// The motion is run here first (the exact closure, as simulate runs it), so
// that a mechanism that cannot follow it is exit 3 with the library's
// message naming the sample, before any directory is made; directories this
// command made are removed again when it fails.
#include <CLI/CLI.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "python_module.hpp"
#include "swashplate/analysis/commanded_motion.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"

namespace swash {

namespace {

struct Figures {
  explicit Figures(CLI::App& app) : options(app) {}
  std::string out = ".", formats = "png,svg", commands_file;
  swashplate::Scenario scenario = swashplate::Scenario::paper();
  bool no_reference = false;
  Options options;
};

bool is_directory(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// The directories make_directories() created, removed again (deepest first,
// only while empty) unless the command succeeded: a failed run leaves no
// empty output directory behind.
struct MadeDirectories {
  std::vector<std::string> made;
  bool keep = false;
  ~MadeDirectories() {
    if (keep) return;
    for (auto it = made.rbegin(); it != made.rend(); ++it) ::rmdir(it->c_str());
  }
};

// mkdir -p, so that a directory that cannot be made is a usage error named
// here rather than a Python traceback.
void make_directories(const std::string& dir, MadeDirectories& made) {
  for (std::size_t k = 1; k <= dir.size(); ++k) {
    if (k < dir.size() && dir[k] != '/') continue;
    const std::string part = dir.substr(0, k);
    if (is_directory(part)) continue;
    if (::mkdir(part.c_str(), 0777) != 0) {
      if (errno != EEXIST)
        usage_error("--out: cannot create the directory '" + printable(part) + "': " + std::strerror(errno));
    } else {
      made.made.push_back(part);
    }
  }
  if (!is_directory(dir)) usage_error("--out: '" + printable(dir) + "' is not a directory");
}

off_t file_size(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? st.st_size : -1;
}

}  // namespace

void register_figures(CLI::App& root, Registry& registry) {
  CLI::App* sub = root.add_subcommand(
      "figures",
      "The paper's Figures 7-11 for its numerical example (servo angles, blade pitch, torques, inertia-only torques, "
      "per-body shares) as PNG and SVG, with matplotlib; for Table 1 or the mechanism of --params FILE or --template "
      "NAME");
  auto c = std::make_shared<Figures>(*sub);
  sub->add_option("--out", c->out, "output directory, created if needed (default " + c->out + ")")->type_name("DIR");
  sub->add_option("--formats", c->formats, "comma-separated file formats: png, svg, pdf (default " + c->formats + ")")
      ->type_name("png,svg");
  swashplate::Scenario& sc = c->scenario;
  c->options.number("--dt", sc.dt, "sample step of the example", "s", {1e-5, 0.1})
      .number("--t-end", sc.t_end, "end time of the example, included", "s", {0, 1e4})
      .number("--am", sc.moment_amplitude, "blade-moment amplitude A_m", "N m");
  CLI::Option* commands =
      sub->add_option("--commands", c->commands_file,
                      "a command history instead of the example's servo motion: the CSV of `swash simulate "
                      "--commands` (the example's rotor speed and A_m where it has no columns for them)")
          ->type_name("FILE");
  for (const char* o : {"--dt", "--t-end"})
    for (CLI::Option* x : c->options.cli(o)) commands->excludes(x);
  sub->add_flag("--no-reference", c->no_reference, "omit the Simbody reference curves (always omitted with --commands)");
  registry.push_back({sub, [c] {
    c->options.parse();
    require_mass_data();  // the figures are of the dynamics too
    if (c->out.empty()) usage_error("--out: empty directory name");
    if (c->out == "-") usage_error("--out: the figures are files: name a directory ('-', stdout, cannot hold them)");
    std::size_t start = 0, n = 0;
    for (;;) {
      const std::size_t comma = c->formats.find(',', start);
      const std::string f = c->formats.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (f != "png" && f != "svg" && f != "pdf")
        usage_error("--formats: unknown format '" + printable(f) + "' (expected png, svg or pdf, comma-separated)");
      ++n;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    swashplate::Scenario& sc = c->scenario;
    if (const char* why = sc.check(); why[0] != '\0') usage_error(std::string("scenario: ") + why);
    const bool history = !c->commands_file.empty();
    swashplate::CommandHistory h;
    if (history) h = read_commands(c->commands_file, sc, false, c->options.given("--am"));
    // The motion first, as simulate runs it: exit 3 with the library's
    // message (which rod, at which sample) before anything is written.
    run_motion(sc, history ? &h : nullptr, c->commands_file, swashplate::Closure::exact,
               [](const swashplate::SampleResult<double>&) { return true; });

    std::vector<std::string> args{"--out", c->out, "--formats", c->formats};
    for (const char* o : {"--dt", "--t-end", "--am"})
      if (c->options.given(o))
        args.insert(args.end(), {o, format_number(std::string(o) == "--dt"      ? sc.dt
                                                  : std::string(o) == "--t-end" ? sc.t_end
                                                                                : sc.moment_amplitude)});
    if (history) args.insert(args.end(), {"--commands", c->commands_file});
    if (c->no_reference) args.push_back("--no-reference");
    // main() has read and checked the file: the figures are of its mechanism.
    if (!params_file().empty()) args.insert(args.end(), {"--params", params_file()});
    if (!template_name().empty()) args.insert(args.end(), {"--template", template_name()});
    MadeDirectories made;
    make_directories(c->out, made);

    const PythonResult p = run_python_module("figures", "figures", args);
    if (p.status != 0) {
      std::string why = last_line(p.err);
      if (p.status == 2 || missing_python_module(p.err))
        usage_error("cannot draw the figures: " + (why.empty() ? "python3 exit status 2" : why));
      // figures.py's exit 3: the mechanism cannot follow the motion (in the
      // closures or the reference this command does not run itself).
      if (p.status == 3) {
        if (why.rfind("figures: ", 0) == 0) why.erase(0, 9);
        throw Failure(exit_unreachable, why);
      }
      throw Failure(exit_internal, "python3 -m swashplate.figures failed (exit status " + std::to_string(p.status) +
                                       "): " + why);
    }
    // figures.py prints one path per line, and "note: ..." on stderr when the
    // Simbody curves are left out.
    std::vector<std::string> files;
    for (std::size_t a = 0; a < p.out.size();) {
      std::size_t b = p.out.find('\n', a);
      if (b == std::string::npos) b = p.out.size();
      const std::string path = p.out.substr(a, b - a);
      a = b + 1;
      if (path.empty()) continue;
      if (file_size(path) <= 0)
        throw Failure(exit_internal, "python3 -m swashplate.figures reported '" + printable(path) +
                                         "' but wrote no such file");
      files.push_back(path);
    }
    if (files.size() != 5 * n)
      throw Failure(exit_internal, "python3 -m swashplate.figures wrote " + std::to_string(files.size()) +
                                       " files, expected " + std::to_string(5 * n));
    made.keep = true;
    Json w;
    w.object([&] {
      w.field("out", c->out);
      w.array("files", [&] {
        for (const std::string& f : files) w.value(f);
      });
      w.field("reference", p.err.find("note: ") == std::string::npos);
    });
    return w.take();
  }});
}

}  // namespace swash
