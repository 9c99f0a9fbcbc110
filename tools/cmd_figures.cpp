// figures (issue 5): the paper's Figures 7-11 for its numerical example,
// drawn by python3 -m swashplate.figures (python/swashplate/figures.py,
// docs/python.md), run the way --plot runs its plotter (python_module.hpp).
//   swash figures [--out DIR] [--formats png,svg] [--dt S] [--no-reference]
// prints {"out":DIR,"files":[...],"reference":true|false}.
#include <CLI/CLI.hpp>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json.hpp"
#include "python_module.hpp"

namespace swash {

namespace {

struct FiguresOptions {
  std::string out = ".", formats = "png,svg", dt;
  bool no_reference = false;
};

bool is_directory(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

// mkdir -p, so that a directory that cannot be made is a usage error named
// here rather than a Python traceback.
void make_directories(const std::string& dir) {
  for (std::size_t k = 1; k <= dir.size(); ++k) {
    if (k < dir.size() && dir[k] != '/') continue;
    const std::string part = dir.substr(0, k);
    if (is_directory(part)) continue;
    if (::mkdir(part.c_str(), 0777) != 0 && errno != EEXIST)
      usage_error("--out: cannot create the directory '" + printable(part) + "': " + std::strerror(errno));
  }
  if (!is_directory(dir)) usage_error("--out: '" + printable(dir) + "' is not a directory");
}

off_t file_size(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? st.st_size : -1;
}

}  // namespace

void register_figures(CLI::App& root, Registry& registry) {
  auto o = std::make_shared<FiguresOptions>();
  CLI::App* sub = root.add_subcommand(
      "figures",
      "The paper's Figures 7-11 for its numerical example (servo angles, blade pitch, torques, inertia-only torques, "
      "per-body shares) as PNG and SVG, with matplotlib");
  sub->add_option("--out", o->out, "output directory, created if needed (default: .)")->type_name("DIR");
  sub->add_option("--formats", o->formats, "comma-separated file formats: png, svg, pdf (default png,svg)")
      ->type_name("png,svg");
  sub->add_option("--dt", o->dt, "sample step of the example (s; default the paper's 0.001)")->type_name("S");
  sub->add_flag("--no-reference", o->no_reference, "omit the Simbody reference curves");
  registry.push_back({sub, [o, sub] {
    // Every command may get --params FILE from main() (cli_common); these
    // figures are the paper's example on Table 1 and would silently ignore it.
    if (const CLI::Option* p = sub->get_option_no_throw("--params"); p != nullptr && p->count() > 0)
      usage_error("--params: the paper's figures are drawn for its own mechanism (Table 1); they take no parameter file");
    if (o->out.empty()) usage_error("--out: empty directory name");
    std::size_t start = 0, n = 0;
    for (;;) {
      const std::size_t comma = o->formats.find(',', start);
      const std::string f = o->formats.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (f != "png" && f != "svg" && f != "pdf")
        usage_error("--formats: unknown format '" + printable(f) + "' (expected png, svg or pdf, comma-separated)");
      ++n;
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    std::vector<std::string> args{"--out", o->out, "--formats", o->formats};
    if (!o->dt.empty()) {
      const double dt = parse_number("--dt", o->dt);
      if (!(dt >= 1e-5 && dt <= 0.1)) usage_error("--dt: expected a step in [1e-05, 0.1] s, got '" + printable(o->dt) + "'");
      args.insert(args.end(), {"--dt", o->dt});
    }
    if (o->no_reference) args.push_back("--no-reference");
    make_directories(o->out);

    const PythonResult p = run_python_module("figures", "figures", args);
    if (p.status != 0) {
      const std::string why = last_line(p.err);
      if (p.status == 2 || missing_python_module(p.err))
        usage_error("cannot draw the figures: " + (why.empty() ? "python3 exit status 2" : why));
      throw Failure(exit_internal, "python3 -m swashplate.figures failed (exit status " + std::to_string(p.status) +
                                       "): " + why);
    }
    // figures.py prints one path per line, and "note: ..." on stderr when the
    // Simbody curves are left out.
    json::Array files;
    std::size_t count = 0;
    for (std::size_t a = 0; a < p.out.size();) {
      std::size_t b = p.out.find('\n', a);
      if (b == std::string::npos) b = p.out.size();
      const std::string path = p.out.substr(a, b - a);
      a = b + 1;
      if (path.empty()) continue;
      if (file_size(path) <= 0)
        throw Failure(exit_internal, "python3 -m swashplate.figures reported '" + printable(path) +
                                         "' but wrote no such file");
      files.add_raw(json::quoted(path));
      ++count;
    }
    if (count != 5 * n)
      throw Failure(exit_internal, "python3 -m swashplate.figures wrote " + std::to_string(count) + " files, expected " +
                                       std::to_string(5 * n));
    const bool reference = p.err.find("note: ") == std::string::npos;
    return json::Object().add("out", o->out).add("files", files).add_raw("reference", reference ? "true" : "false").str();
  }});
}

}  // namespace swash
