// JSON, CSV, progress and output files of swash (output.hpp). POSIX.
#include "output.hpp"

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "options.hpp"
#include "python_module.hpp"
#include "swashplate/core/status.hpp"
#include "swashplate/io/numbers.hpp"

namespace swash {

std::string format_number(double v) {
  if (!std::isfinite(v)) throw std::domain_error("non-finite number in the output");
  return swashplate::format_machine(v);
}

namespace {

void append_quoted(std::string& out, std::string_view s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

[[noreturn]] void misuse(const char* what) { throw std::logic_error(std::string("JSON writer: ") + what); }

}  // namespace

// ------------------------------------------------------------------ JSON

void Json::before_value() {
  if (done_) misuse("a second top-level value");
  if (open_.empty()) return;
  if (open_.back() == '{') {
    if (!keyed_) misuse("a value in an object without its key");
    keyed_ = false;
    return;
  }
  if (!first_) text_ += ',';
  first_ = false;
}

Json& Json::value(double v) {
  before_value();
  text_ += format_number(v);
  done_ = open_.empty();
  return *this;
}

Json& Json::value(bool b) {
  before_value();
  text_ += b ? "true" : "false";
  done_ = open_.empty();
  return *this;
}

Json& Json::value(std::string_view s) {
  before_value();
  append_quoted(text_, s);
  done_ = open_.empty();
  return *this;
}

Json& Json::null() {
  before_value();
  text_ += "null";
  done_ = open_.empty();
  return *this;
}

Json& Json::key(std::string_view k) {
  if (open_.empty() || open_.back() != '{' || keyed_) misuse("a key outside an object or after a key");
  if (!first_) text_ += ',';
  first_ = false;
  append_quoted(text_, k);
  text_ += ':';
  keyed_ = true;
  return *this;
}

Json& Json::open(char bracket) {
  before_value();
  text_ += bracket;
  open_.push_back(bracket);
  first_ = true;
  return *this;
}

Json& Json::close(char bracket) {
  if (open_.empty() || open_.back() != bracket || keyed_) misuse("an object or array closed out of turn");
  text_ += bracket == '{' ? '}' : ']';
  open_.pop_back();
  first_ = false;
  done_ = open_.empty();
  return *this;
}

std::string Json::take() {
  if (!done_) misuse("the text taken before its value is complete");
  done_ = false;
  first_ = true;
  return std::exchange(text_, {});
}

const char* status_id(swashplate::Error e) { return e == swashplate::Error::none ? "ok" : swashplate::error_id(e); }

// ------------------------------------------------------------------ CSV

Csv::Csv(std::string_view header) : text_(header) {
  columns_ = 1;
  for (const char c : header) columns_ += c == ',' ? 1 : 0;
  text_ += '\n';
}

Csv& Csv::num(double v) { return field(format_number(v)); }

Csv& Csv::flag(bool b) { return field(b ? "true" : "false"); }

Csv& Csv::field(std::string_view s) {
  if (s.find_first_of(",\"\n") != std::string_view::npos) throw std::logic_error("CSV field needs quoting");
  if (fields_++ > 0) text_ += ',';
  text_ += s;
  return *this;
}

Csv& Csv::end() {
  if (fields_ != columns_)
    throw std::logic_error("CSV row of " + std::to_string(fields_) + " fields, the header has " +
                           std::to_string(columns_));
  text_ += '\n';
  fields_ = 0;
  return *this;
}

std::string Csv::take() {
  if (fields_ != 0) throw std::logic_error("CSV text taken in the middle of a row");
  return std::exchange(text_, {});
}

// ------------------------------------------------------------------ progress

void add_progress_options(CLI::App& sub, bool& flag) {
  CLI::Option* progress = sub.add_flag("--progress", flag, "report progress on stderr, every tenth of the run");
  const std::string quiet_help = "no progress report (the default)";
  CLI::Option* quiet = sub.add_flag("--quiet", quiet_help);
  progress->excludes(quiet);
  quiet->excludes(progress);
}

Progress::Progress(bool enabled, std::string command, long total, std::string unit)
    : enabled_(enabled), command_(std::move(command)), unit_(std::move(unit)), total_(total),
      next_(std::max(1L, total / 10)) {}

void Progress::step() {
  ++done_;
  if (!enabled_ || done_ < next_) return;
  std::fprintf(stderr, "swash %s: %ld of %ld %s (%.0f%%)\n", command_.c_str(), done_, total_, unit_.c_str(),
               100.0 * double(done_) / double(total_));
  next_ += std::max(1L, total_ / 10);
}

void Progress::update(long done, long total) {
  if (total_ <= 0 && total > 0) total_ = total, next_ = std::max(1L, total / 10);
  if (!enabled_ || total_ <= 0 || done < next_) return;
  done_ = done;
  std::fprintf(stderr, "swash %s: %ld of %ld %s (%.0f%%)\n", command_.c_str(), done_, total_, unit_.c_str(),
               100.0 * double(done_) / double(total_));
  while (next_ <= done) next_ += std::max(1L, total_ / 10);
}

// ------------------------------------------------------------------ files

namespace {

// The temporaries being written, for the signal handler (a command may
// write a few at once, e.g. --out and --plot).
constexpr int kSlots = 4;
char g_tmp[kSlots][PATH_MAX];
std::atomic<bool> g_has_tmp[kSlots];

extern "C" void remove_tmp_and_die(int sig) {
  for (int k = 0; k < kSlots; ++k)
    if (g_has_tmp[k].load()) ::unlink(g_tmp[k]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

std::string directory_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
}

std::string quoted_name(const std::string& path) { return "'" + printable(path) + "'"; }

// A file that is not a regular file, said for a person.
const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a directory";
  if (S_ISFIFO(mode)) return "is a FIFO, not a regular file";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
  if (S_ISSOCK(mode)) return "is a socket, not a regular file";
  return "is not a regular file";
}

}  // namespace

AtomicFile::AtomicFile(const std::string& target, std::string what) : what_(std::move(what)), target_(target) {
  if (target.empty()) usage_error(what_ + ": empty file name");
  const std::string named = what_ + ": " + quoted_name(target);
  // The file commit() replaces: the target, or the file its links lead to,
  // resolved now and only now.
  struct stat st {};
  if (::lstat(target.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    char resolved[PATH_MAX];
    if (::realpath(target.c_str(), resolved) == nullptr)
      usage_error(named + " is a symbolic link that leads to no file (" + std::strerror(errno) + ")");
    target_ = resolved;
    if (::stat(target_.c_str(), &st) != 0) usage_error(named + ": " + std::strerror(errno));
  }
  if (::stat(target_.c_str(), &st) == 0 && S_ISCHR(st.st_mode)) {
    // A character device (/dev/null, a terminal, /dev/full) is written in
    // place, as the data comes: there is no file to replace atomically.
    fd_ = ::open(target_.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) {
      const int e = errno;
      usage_error(named + ": cannot open the device: " + std::strerror(e));
    }
    device_ = true;
    return;
  }
  if (::stat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    // rename(2) would put a regular file in place of a block device or a FIFO
    // (and fail at the very end for a directory): refuse before any work.
    usage_error(named + " " + kind_of(st.st_mode) +
                (S_ISDIR(st.st_mode) ? "" : " (it would be replaced by one; --out - writes to stdout)"));
  }
  // The file replaced keeps its permission bits (a 0640 file stays 0640).
  if (::stat(target_.c_str(), &st) == 0) keep_mode_ = int(st.st_mode & 07777);
  std::string templ = target_ + ".tmp-XXXXXX";
  fd_ = ::mkstemp(templ.data());  // O_CREAT | O_EXCL
  if (fd_ < 0) {
    const int e = errno;
    const std::string why = what_ + ": cannot create a file in " + quoted_name(directory_of(target_)) + ": " +
                            std::strerror(e);
    throw Failure(e == ENOSPC || e == EDQUOT || e == EIO ? exit_io : exit_usage, why);
  }
  tmp_ = templ;
  for (int k = 0; k < kSlots && tmp_.size() < sizeof g_tmp[k]; ++k) {
    if (g_has_tmp[k].load()) continue;
    std::memcpy(g_tmp[k], tmp_.c_str(), tmp_.size() + 1);
    g_has_tmp[k].store(true);
    slot_ = k;
    break;
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  if (slot_ >= 0) g_has_tmp[slot_].store(false);
}

void AtomicFile::fail(const std::string& doing, const char* reason) {
  const std::string why = reason != nullptr ? reason : std::strerror(errno);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
  tmp_.clear();
  throw Failure(exit_io, what_ + " " + quoted_name(target_) + ": " + doing + ": " + why);
}

void AtomicFile::write(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    data.remove_prefix(std::size_t(n));
  }
}

void AtomicFile::commit() {
  if (device_) {
    const int fd = std::exchange(fd_, -1);
    if (::close(fd) != 0) fail("cannot close");
    return;
  }
  // The mode of the file replaced; of a new file, as the umask allows
  // (mkstemp creates 0600).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd_, keep_mode_ >= 0 ? mode_t(keep_mode_) : 0666 & ~mask);
  if (::fsync(fd_) != 0) fail("cannot flush");
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) fail("cannot close");
  // What the path is now: absent or a regular file may be replaced; a link
  // or anything else put there since the start may not.
  struct stat st {};
  if (::lstat(target_.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    fail("not replaced", S_ISLNK(st.st_mode) ? "it became a symbolic link while swash ran"
                                             : "it became something other than a regular file while swash ran");
  if (::rename(tmp_.c_str(), target_.c_str()) != 0) fail("cannot rename the result into place");
  tmp_.clear();
  if (slot_ >= 0) g_has_tmp[slot_].store(false);
  slot_ = -1;
}

bool OutOption::given() const { return option != nullptr && option->count() > 0; }

void add_out_option(CLI::App& sub, OutOption& out, const std::string& help, bool to_stdout) {
  out.option = sub.add_option("--out", out.path, help + (to_stdout ? "; - for stdout" : " (required)"))->type_name("FILE");
}

DataOut::DataOut(const OutOption& out) {
  if (out.given() && out.path.empty()) usage_error("--out: empty file name");
  if (!out.to_stdout()) file_ = std::make_unique<AtomicFile>(out.path, "--out");
}

void DataOut::write(std::string_view data) {
  if (file_) file_->write(data);
  else held_ += data;
}

std::string DataOut::finish() {
  if (file_) {
    file_->commit();
    return "";
  }
  if (!held_.empty() && held_.back() == '\n') held_.pop_back();
  return std::exchange(held_, {});
}

void write_stdout(std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(STDOUT_FILENO, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Failure(exit_io, std::string("stdout: cannot write: ") + std::strerror(errno));
    }
    data.remove_prefix(std::size_t(n));
  }
}

void install_output_signal_handlers() {
  std::signal(SIGXFSZ, SIG_IGN);
  // A signal the caller ignores (nohup, a background job) stays ignored.
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction now {};
    if (::sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_IGN) continue;
    std::signal(sig, remove_tmp_and_die);
  }
}

// ------------------------------------------------------------------ reports

std::string numbered(std::string_view name, int n, std::string_view suffix) {
  std::string s;
  for (int i = 1; i <= n; ++i) {
    if (i > 1) s += ',';
    s.append(name).append(std::to_string(i)).append(suffix);
  }
  return s;
}

void add_report_options(Options& options, CLI::App& sub, ReportOptions& o, const std::string& plot_what,
                        std::vector<std::string> formats) {
  options.choice("--format", o.format, std::move(formats), "output format");
  add_out_option(sub, o.out, "write the output to FILE (atomically) and a JSON summary to stdout");
  o.plot_option = add_plot_option(sub, o.plot, plot_what);
}

CLI::Option* add_plot_option(CLI::App& sub, std::string& plot, const std::string& plot_what) {
  return sub.add_option("--plot", plot, "also draw " + plot_what + " into FILE (.png or .svg; needs python3-matplotlib)")
      ->type_name("FILE.png|FILE.svg");
}

std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v == 0 ? 0.0 : v);
  return b;
}

std::string plot_extension(const std::string& plot, const OutOption& out) {
  const std::string ext = plot_format(plot);
  if (out.given() && !out.to_stdout() && out.path == plot) usage_error("--plot: names the same file as --out");
  return ext;
}

Reporter::Reporter(const ReportOptions& o, std::string kind) : o_(o), kind_(std::move(kind)) {
  const bool plot_given = o.plot_option != nullptr && o.plot_option->count() > 0;
  if (plot_given) plot_ext_ = plot_extension(o.plot, o.out);
  data_ = std::make_unique<DataOut>(o.out);
  if (plot_given) plot_ = std::make_unique<AtomicFile>(o.plot, "--plot");
}

std::string Reporter::finish(const Report& r) {
  std::string text;
  if (o_.format == "csv") {
    text = r.csv();
  } else if (o_.format == "table") {
    text = r.table();
  } else {
    Json w;
    r.json(w, false);
    text = w.take() + '\n';
  }
  if (plot_) {
    Json w;
    r.json(w, true);
    draw_flight_plot(kind_, w.take(), plot_->temporary(), plot_ext_);
  }
  data_->write(text);
  if (plot_) plot_->commit();
  if (!data_->to_file()) return data_->finish();
  data_->finish();
  Json s;
  s.object([&] {
    s.field("command", kind_).field("out", o_.out.path).field("format", o_.format);
    if (plot_) s.field("plot", o_.plot);
    s.object("summary", [&] { r.summary(s); });
  });
  return s.take();
}

}  // namespace swash
