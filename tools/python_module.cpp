// python3 -m swashplate.<module> as a child process (python_module.hpp), POSIX.
#include "python_module.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>

#include "cli_common.hpp"

extern char** environ;

#ifndef SWASH_PYTHON_EXECUTABLE
#define SWASH_PYTHON_EXECUTABLE "/usr/bin/python3"
#endif
// Set by python/CMakeLists.txt when the package is built (absolute build
// dir, install dir relative to the prefix, and from the bin dir to it).
#ifndef SWASH_PYTHON_BUILD_DIR
#define SWASH_PYTHON_BUILD_DIR ""
#endif
#ifndef SWASH_BUILD_TREE
#define SWASH_BUILD_TREE ""
#endif
#ifndef SWASH_PYTHON_INSTALL_DIR
#define SWASH_PYTHON_INSTALL_DIR ""
#endif
#ifndef SWASH_PYTHON_FROM_BINDIR
#define SWASH_PYTHON_FROM_BINDIR ""
#endif

namespace swash {

namespace {

bool is_file(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string self_directory() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string p(buf, std::size_t(n));
  const std::size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? "" : p.substr(0, slash);
}

bool under(const std::string& path, const std::string& dir) {
  return !dir.empty() && path.size() > dir.size() && path.compare(0, dir.size(), dir) == 0 && path[dir.size()] == '/';
}

// The directory to put on PYTHONPATH, or "" (and the places looked at).
std::string package_dir(const std::string& module, std::string& looked) {
  if (const char* env = std::getenv("SWASHPLATE_PYTHONPATH"); env && env[0] != '\0') return env;
  const std::string self = self_directory(), build = SWASH_PYTHON_BUILD_DIR, tree = SWASH_BUILD_TREE;
  std::vector<std::string> candidates;
  if (!build.empty() && under(self, tree)) candidates.push_back(build);
  if (!self.empty() && std::strlen(SWASH_PYTHON_FROM_BINDIR) > 0)
    candidates.push_back(self + "/" + SWASH_PYTHON_FROM_BINDIR);
  if (std::strlen(SWASH_PYTHON_INSTALL_DIR) > 0) candidates.push_back(SWASH_PYTHON_INSTALL_DIR);
  for (const std::string& c : candidates) {
    if (is_file(c + "/swashplate/" + module + ".py")) return c;
    if (looked.find(c) == std::string::npos) looked += (looked.empty() ? "" : ", ") + c;
  }
  return "";
}

void set_nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

}  // namespace

std::string last_line(const std::string& text) {
  std::size_t end = text.size();
  while (end > 0) {
    while (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r' || text[end - 1] == ' ')) --end;
    const std::size_t start = text.rfind('\n', end == 0 ? 0 : end - 1);
    const std::size_t from = start == std::string::npos ? 0 : start + 1;
    if (end > from) {
      std::string line = text.substr(from, end - from);
      for (char& c : line)
        if (static_cast<unsigned char>(c) < 0x20) c = ' ';
      if (line.size() > 300) line = line.substr(0, 300) + "...";
      return line;
    }
    end = from;
  }
  return "";
}

bool missing_python_module(const std::string& err) {
  return err.find("ModuleNotFoundError") != std::string::npos || err.find("No module named") != std::string::npos;
}

PythonResult run_python_module(const std::string& what, const std::string& module,
                               const std::vector<std::string>& args, const std::string& input,
                               const std::function<void(std::string_view)>& on_stderr) {
  std::string python = SWASH_PYTHON_EXECUTABLE;
  if (const char* env = std::getenv("SWASHPLATE_PYTHON"); env && env[0] != '\0') python = env;
  std::string looked;
  const std::string dir = package_dir(module, looked);
  if (dir.empty())
    usage_error(what + ": the swashplate Python package (swashplate/" + module + ".py) is not available: looked in " +
                (looked.empty() ? std::string("no place (this swash was built without the Python module)") : looked) +
                "; build it (SWASHPLATE_PYTHON=ON, pybind11) or set SWASHPLATE_PYTHONPATH");

  // The child's environment: ours, with PYTHONPATH, MPLBACKEND and
  // PYTHONDONTWRITEBYTECODE replaced.
  std::string pythonpath = dir;
  if (const char* old = std::getenv("PYTHONPATH"); old && old[0] != '\0') pythonpath += std::string(":") + old;
  std::vector<std::string> env_strings{"PYTHONPATH=" + pythonpath, "MPLBACKEND=Agg", "PYTHONDONTWRITEBYTECODE=1"};
  for (char** e = environ; e && *e; ++e) {
    const std::string_view s(*e);
    if (s.starts_with("PYTHONPATH=") || s.starts_with("MPLBACKEND=") || s.starts_with("PYTHONDONTWRITEBYTECODE="))
      continue;
    env_strings.emplace_back(s);
  }
  std::vector<char*> envp;
  for (std::string& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);

  std::vector<std::string> argv_strings{python, "-m", "swashplate." + module};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  int in_pipe[2], out_pipe[2], err_pipe[2];
  if (::pipe2(in_pipe, O_CLOEXEC) != 0 || ::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
    throw Failure(exit_internal, what + ": cannot create a pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_pipe[0], 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  pid_t pid = 0;
  // A bare name ("python3") is looked up on PATH, a path is taken as it is.
  const int rc = python.find('/') == std::string::npos
                     ? ::posix_spawnp(&pid, python.c_str(), &actions, nullptr, argv.data(), envp.data())
                     : ::posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(in_pipe[0]);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(in_pipe[1]);
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    usage_error(what + ": cannot run the Python interpreter '" + printable(python) + "': " + std::strerror(rc) +
                " (install python3, or set SWASHPLATE_PYTHON)");
  }

  // Feed stdin and drain stdout/stderr together, so that neither side blocks.
  // A child that exits without reading its input must not kill us with SIGPIPE.
  struct sigaction ignore{}, old_pipe{};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &old_pipe);
  PythonResult r;
  set_nonblocking(in_pipe[1]);
  std::size_t written = 0;
  int fds[3] = {in_pipe[1], out_pipe[0], err_pipe[0]};
  if (input.empty()) ::close(fds[0]), fds[0] = -1;
  while (fds[0] >= 0 || fds[1] >= 0 || fds[2] >= 0) {
    pollfd p[3];
    int n = 0, which[3];
    if (fds[0] >= 0) p[n] = {fds[0], POLLOUT, 0}, which[n++] = 0;
    if (fds[1] >= 0) p[n] = {fds[1], POLLIN, 0}, which[n++] = 1;
    if (fds[2] >= 0) p[n] = {fds[2], POLLIN, 0}, which[n++] = 2;
    if (::poll(p, nfds_t(n), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < n; ++k) {
      if (p[k].revents == 0) continue;
      const int w = which[k];
      if (w == 0) {
        const ssize_t m = ::write(fds[0], input.data() + written, input.size() - written);
        if (m > 0) written += std::size_t(m);
        if ((m < 0 && errno != EAGAIN && errno != EINTR) || written == input.size()) ::close(fds[0]), fds[0] = -1;
      } else {
        char buf[65536];
        const ssize_t m = ::read(fds[w], buf, sizeof buf);
        if (m > 0 && w == 2 && on_stderr) on_stderr(std::string_view(buf, std::size_t(m)));
        if (m > 0) (w == 1 ? r.out : r.err).append(buf, std::size_t(m));
        else if (m == 0 || (errno != EAGAIN && errno != EINTR)) ::close(fds[w]), fds[w] = -1;
      }
    }
  }
  ::sigaction(SIGPIPE, &old_pipe, nullptr);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return r;
}

std::string plot_format(const std::string& path) {
  if (path.empty()) usage_error("--plot: empty file name");
  if (path == "-") usage_error("--plot: an image cannot go to stdout ('-'); name a .png or .svg file");
  auto ends = [&](std::string_view ext) {
    if (path.size() <= ext.size()) return false;
    for (std::size_t i = 0; i < ext.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
    return true;
  };
  if (ends(".png")) return "png";
  if (ends(".svg")) return "svg";
  usage_error("--plot: expected a file name ending in .png or .svg, got '" + printable(path) + "'");
}

void draw_flight_plot(const std::string& kind, const std::string& json, const std::string& file,
                      const std::string& ext) {
  const PythonResult p = run_python_module("--plot", "flight_plots", {kind, "-", file, "--format", ext}, json);
  if (p.status == 0) return;
  const std::string why = last_line(p.err);
  if (p.status == 2 || missing_python_module(p.err))
    usage_error("--plot: cannot draw the plot: " + (why.empty() ? "python3 exit status 2" : why));
  throw Failure(exit_internal, "--plot: the plotter failed (python3 exit status " + std::to_string(p.status) +
                                   "): " + why);
}

}  // namespace swash
