// Running a module of the swashplate Python package from swash (the plots of
// the flight commands, `swash figures`): python3 -m swashplate.<module> with
// PYTHONPATH pointing at the package.
//
// The interpreter: $SWASHPLATE_PYTHON, else the one the build was configured
// with (SWASH_PYTHON_EXECUTABLE, /usr/bin/python3 by default).
// The package directory, the first of these that holds swashplate/<module>.py:
//   $SWASHPLATE_PYTHONPATH (taken as given, not checked);
//   the build tree's python/ when this swash is the build tree's;
//   the install location relative to this swash (<prefix>/bin -> <prefix>/<python site dir>);
//   the configured install prefix's.
// (An installed swash never falls back to the build tree's package.)
// MPLBACKEND=Agg and PYTHONDONTWRITEBYTECODE=1 are set for the child.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace swash {

struct PythonResult {
  int status = 0;            // exit status of the interpreter (128 + signal if killed)
  std::string out, err;      // its stdout and stderr
};

// Runs `python3 -m swashplate.<module> args...`, feeding `input` on its
// stdin, and returns what it printed. Throws Failure (exit 2) when the
// interpreter cannot be started or the package cannot be found; `what`
// names the option or command in those messages ("--plot", "figures").
// `on_stderr`, when set, also receives the child's stderr as it arrives
// (chunks, not lines: a progress report passed on live).
PythonResult run_python_module(const std::string& what, const std::string& module,
                               const std::vector<std::string>& args, const std::string& input = "",
                               const std::function<void(std::string_view)>& on_stderr = {});

// The last non-empty line of a child's stderr (the exception of a Python
// traceback), shortened to one printable line.
std::string last_line(const std::string& text);

// True when the text says a Python module is missing (numpy, matplotlib, the
// swashplate extension): the environment, not a bug.
bool missing_python_module(const std::string& err);

// --plot FILE (docs/cli.md "Plots"): the image format of FILE, "png" or
// "svg" from its name (case-insensitive). Exit 2 for an empty name, '-' (an
// image cannot go to stdout) and any other ending.
std::string plot_format(const std::string& path);

// Draws a swash command's JSON with python3 -m swashplate.flight_plots KIND
// - FILE --format EXT into `file` (an AtomicFile's temporary). Exit 2 when
// the interpreter, the package or matplotlib is missing or the plotter
// refuses the JSON (its status 2); 1 when it fails otherwise.
void draw_flight_plot(const std::string& kind, const std::string& json, const std::string& file,
                      const std::string& ext);

}  // namespace swash
