// What swash writes, for every subcommand: JSON, CSV, progress lines and
// output files that are either complete or absent (docs/cli.md, "The
// contract" and "Output files").
//
//   Json      a streaming JSON writer: objects, arrays, numbers as "%.17g"
//             (a double survives the round trip through text), keys in the
//             order written. Nesting is checked: a misuse is a bug (exit 1).
//   Csv       a header line and rows of fields, numbers as "%.17g"; every
//             row must have the header's number of columns.
//   Progress  "swash <command>: N of M <unit> (P%)" on stderr every tenth,
//             only when asked for with --progress.
//   AtomicFile  the temporary-then-rename writer behind --out FILE.
//   DataOut   where a command's data goes: stdout (no --out, or --out -),
//             held in memory until the run has succeeded, or an AtomicFile.
//   Report    what a command reports, in each format it offers (JSON, CSV,
//             a table for people) and the summary for --out FILE; Reporter
//             writes it in the format asked for, with --out and --plot. A
//             new output format is one more member here.
//   numbered  the numbered column names of a CSV header.
//
// I/O failures (a full disk, a file-size limit, a file that cannot be
// renamed into place) are exit status 4 (exit_io), with the file and the
// system's reason; every temporary is removed on every failure path.
#pragma once

#include <concepts>
#include <cstddef>
#include <functional>
#include <iterator>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cli_common.hpp"

namespace swash {

// ------------------------------------------------------------------ JSON

// "%.17g" of a finite v (-0 as 0); throws std::domain_error for NaN or infinity.
std::string format_number(double v);

class Json {
 public:
  // A value: at the top level, in an array, or after key().
  Json& value(double v);  // "%.17g"; -0 prints as 0; non-finite throws std::domain_error
  template <class I>
    requires(std::integral<I> && !std::same_as<I, bool>)
  Json& value(I v) {
    return value(double(v));
  }
  Json& value(bool b);
  Json& value(std::string_view s);
  Json& value(const char* s) { return value(std::string_view(s)); }
  Json& value(const std::string& s) { return value(std::string_view(s)); }
  Json& null();
  // An array of the numbers of any indexable sequence std::size() knows
  // (C arrays, std::array, std::vector, Eigen vectors).
  template <class Seq>
  Json& numbers(const Seq& seq) {
    begin_array();
    for (std::size_t i = 0; i < std::size_t(std::size(seq)); ++i) value(double(seq[i]));
    return end_array();
  }

  // Inside an object: the key of the next value.
  Json& key(std::string_view k);
  template <class V>
  Json& field(std::string_view k, const V& v) {
    key(k);
    return value(v);
  }
  template <class Seq>
  Json& numbers(std::string_view k, const Seq& seq) {
    key(k);
    return numbers(seq);
  }

  // Nesting, written by the body: w.object([&] { w.field("h", h); }), or
  // w.array("phi", [&] { ... }) for a member of an object.
  template <class... KeyAndBody>
  Json& object(KeyAndBody&&... key_and_body) {
    return nest('{', key_and_body...);
  }
  template <class... KeyAndBody>
  Json& array(KeyAndBody&&... key_and_body) {
    return nest('[', key_and_body...);
  }
  Json& begin_array() { return open('['); }
  Json& end_array() { return close('['); }

  // The finished text (one value, every object and array closed).
  std::string take();

 private:
  template <class Body>
  Json& nest(char bracket, Body& body) {
    open(bracket);
    body();
    return close(bracket);
  }
  template <class Body>
  Json& nest(char bracket, std::string_view k, Body& body) {
    key(k);
    return nest(bracket, body);
  }
  Json& open(char bracket);   // '{' or '['
  Json& close(char bracket);  // the bracket it was opened with
  void before_value();
  std::string text_;
  std::vector<char> open_;  // '{' or '[' of each open level
  bool first_ = true;       // nothing yet at the innermost level
  bool keyed_ = false;      // key() written, its value pending
  bool done_ = false;       // the top-level value is complete
};

// The status of a library call as machine output: "ok" or its id (core/errors.def).
const char* status_id(swashplate::Error e);

// ------------------------------------------------------------------ CSV

// "name1<suffix>,name2<suffix>,...,nameN<suffix>": numbered CSV columns.
std::string numbered(std::string_view name, int n, std::string_view suffix = "");

class Csv {
 public:
  explicit Csv(std::string_view header);  // comma-separated column names
  Csv& num(double v);                     // "%.17g"
  Csv& field(std::string_view s);
  Csv& flag(bool b);                      // true / false
  template <class Seq>
  Csv& nums(const Seq& seq) {
    for (std::size_t i = 0; i < std::size_t(std::size(seq)); ++i) num(double(seq[i]));
    return *this;
  }
  Csv& end();  // ends the row; a row with the wrong number of fields throws std::logic_error
  // The text so far (header and complete rows), handed over and cleared, to
  // stream a long table.
  std::string take();

 private:
  std::string text_;
  std::size_t columns_ = 0, fields_ = 0;
};

// ------------------------------------------------------------------ progress

// --progress (report on stderr) and --quiet (do not: the default), which
// exclude each other; `flag` is set by --progress.
void add_progress_options(CLI::App& sub, bool& flag);

class Progress {
 public:
  // Reports every tenth of `total` on stderr as "swash <command>: N of M <unit> (P%)", when enabled.
  Progress(bool enabled, std::string command, long total, std::string unit);
  void step();  // one more done
  // `done` of `total` done (a sweep's own count, thread_pool.hpp's
  // ProgressHook): reports each tenth crossed since the last report; the
  // total is taken from the first call when the constructor's is 0.
  void update(long done, long total);

 private:
  bool enabled_;
  std::string command_, unit_;
  long total_, done_ = 0, next_;
};

// ------------------------------------------------------------------ files

class AtomicFile {
 public:
  // Creates the temporary beside the file `target` names (exclusively,
  // O_EXCL): when `target` is a symbolic link, beside the file it points to,
  // resolved once, here; that file is then what commit() replaces, and the
  // link stays. The replaced file's permission bits are kept (a new file
  // gets 0666 less the umask); the rename gives the name a new inode, so
  // another hard link to the old file keeps the old contents. A character
  // device (/dev/null, /dev/full, a terminal) is written in place, not
  // atomically. Refused (exit 2, `what` names the option): an empty name, a
  // directory, a block device or a FIFO (the rename would put a file in its
  // place), a link to nothing, a directory where no file can be created.
  explicit AtomicFile(const std::string& target, std::string what = "--out");
  ~AtomicFile();  // removes the temporary unless committed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void write(std::string_view data);  // exit 4 on an I/O error (ENOSPC, EFBIG, ...)
  // fsync, then rename over the file, after checking with lstat that the
  // path is still absent or a regular file (not a link or a directory put
  // there meanwhile). Exit 4 on failure, the temporary removed.
  void commit();

  const std::string& temporary() const { return tmp_; }

 private:
  // Closes and removes the temporary, then throws the exit-4 Failure
  // "WHAT 'FILE': DOING: REASON" (REASON: errno's text when null).
  [[noreturn]] void fail(const std::string& doing, const char* reason = nullptr);
  std::string what_, target_, tmp_;
  int fd_ = -1;
  int slot_ = -1;       // in the signal handler's list
  int keep_mode_ = -1;  // the permission bits of the file replaced, -1 for a new file
  bool device_ = false;  // a character device, written in place
};

// --out FILE: the option, the file name, and whether it was given (to tell
// --out '' from no --out).
struct OutOption {
  std::string path;
  CLI::Option* option = nullptr;
  bool given() const;
  // No --out, or "-": the data goes to stdout.
  bool to_stdout() const { return !given() || path == "-"; }
};
// --out FILE; the help says '-' is stdout, or, for a file only (a picture),
// that --out is required.
void add_out_option(CLI::App& sub, OutOption& out, const std::string& help, bool to_stdout = true);

// The data of a command, to stdout or to --out FILE.
class DataOut {
 public:
  // Opens --out FILE (an AtomicFile) unless the data goes to stdout.
  explicit DataOut(const OutOption& out);
  bool to_file() const { return file_ != nullptr; }
  void write(std::string_view data);  // to the file, or held for stdout
  // The file: committed, returns "". Stdout: returns the data held, without
  // its final newline (main() adds it).
  std::string finish();

 private:
  std::unique_ptr<AtomicFile> file_;
  std::string held_;
};

// ------------------------------------------------------------------ reports

// What a command reports, in every format it offers: its JSON (`plot`: the
// JSON a --plot picture is drawn from, which may hold more), its CSV, its
// table for people, and the summary that stdout gets with --out FILE. A
// command fills the formats its --format offers.
struct Report {
  std::function<void(Json&, bool plot)> json = nullptr;
  std::function<std::string()> csv = nullptr;
  std::function<std::string()> table = nullptr;
  std::function<void(Json&)> summary = nullptr;
};

// --format, --out FILE and --plot FILE of a command that reports.
struct ReportOptions {
  std::string format = "json", plot;
  OutOption out;
  CLI::Option* plot_option = nullptr;
};

// v with `digits` decimals ("%.*f", -0 as 0): a table's number for people.
std::string fixed(double v, int digits);

// --plot FILE.png|.svg, whose help says it draws `plot_what`.
CLI::Option* add_plot_option(CLI::App& sub, std::string& plot, const std::string& plot_what);

class Options;
// Adds --format (one of `formats`, the first the default), --out FILE and
// --plot FILE.png|.svg (the help says it draws `plot_what`).
void add_report_options(Options& options, CLI::App& sub, ReportOptions& o, const std::string& plot_what,
                        std::vector<std::string> formats = {"json", "csv"});

// --plot FILE checked before any work: its image format ("png" or "svg"),
// exit 2 when it names the same file as --out FILE.
std::string plot_extension(const std::string& plot, const OutOption& out);

// Writes a Report. Made before the computation starts, it checks the output
// options (so that a typo costs no time) and opens the files it will write.
class Reporter {
 public:
  // `kind`: the command, as the summary and the plotter name it.
  Reporter(const ReportOptions& o, std::string kind);
  bool plotting() const { return plot_ != nullptr; }
  // The report in the format asked for, to stdout or --out FILE (then the
  // summary is what stdout gets), and the picture of --plot drawn from its
  // JSON; what the command returns to print.
  std::string finish(const Report& r);

 private:
  ReportOptions o_;
  std::string kind_, plot_ext_;
  std::unique_ptr<DataOut> data_;
  std::unique_ptr<AtomicFile> plot_;
};

// Writes all of `data` to stdout (fd 1); exit 4 naming stdout on failure.
void write_stdout(std::string_view data);

// SIGXFSZ ignored (a file-size limit makes write() fail with EFBIG, which is
// reported and cleaned up, instead of killing the process), and SIGINT,
// SIGTERM, SIGHUP remove the temporaries before the process dies. main()
// calls it first.
void install_output_signal_handlers();

}  // namespace swash
