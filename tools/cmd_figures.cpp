// figures: the paper's Figures 7-11 for its numerical example, drawn by
// python3 -m swashplate.figures (bindings/python/swashplate/figures.py,
// docs/python.md), run the way --plot runs its plotter (python_module.hpp).
//   swash figures [--out DIR] [--formats png,svg] [--dt S] [--no-reference] [--params FILE]
// prints {"out":DIR,"files":[...],"reference":true|false}. With --params the
// figures are computed for that mechanism, and their titles say so.
#include <CLI/CLI.hpp>

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "output.hpp"
#include "python_module.hpp"
#include "swashplate/analysis/scenario.hpp"

namespace swash {

namespace {

struct Figures {
  explicit Figures(CLI::App& app) : options(app) {}
  std::string out = ".", formats = "png,svg";
  double dt = swashplate::Scenario::paper().dt;
  bool no_reference = false;
  Options options;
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
  CLI::App* sub = root.add_subcommand(
      "figures",
      "The paper's Figures 7-11 for its numerical example (servo angles, blade pitch, torques, inertia-only torques, "
      "per-body shares) as PNG and SVG, with matplotlib; for Table 1 or the mechanism of --params FILE or --template "
      "NAME");
  auto c = std::make_shared<Figures>(*sub);
  sub->add_option("--out", c->out, "output directory, created if needed (default " + c->out + ")")->type_name("DIR");
  sub->add_option("--formats", c->formats, "comma-separated file formats: png, svg, pdf (default " + c->formats + ")")
      ->type_name("png,svg");
  c->options.number("--dt", c->dt, "sample step of the example", "s", {1e-5, 0.1});
  sub->add_flag("--no-reference", c->no_reference, "omit the Simbody reference curves");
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
    std::vector<std::string> args{"--out", c->out, "--formats", c->formats};
    if (c->options.given("--dt")) args.insert(args.end(), {"--dt", format_number(c->dt)});
    if (c->no_reference) args.push_back("--no-reference");
    // main() has read and checked the file: the figures are of its mechanism.
    if (!params_file().empty()) args.insert(args.end(), {"--params", params_file()});
    if (!template_name().empty()) args.insert(args.end(), {"--template", template_name()});
    make_directories(c->out);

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
