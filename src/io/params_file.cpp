// Parameter files in TOML: reader with positioned errors, commented writer.
//
// toml++ is compiled into this one translation unit (header-only mode, no
// exceptions; see CMakeLists.txt), so nothing of it shows in the public
// headers or in the exported link interface.
#include "swashplate/io/params_file.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <map>
#include <set>

#include <toml++/toml.h>

#include "swashplate/io/params_schema.hpp"
#include "swashplate/io/read_file.hpp"

namespace swashplate {
namespace {

struct Pos {
  int line = 0, column = 0;
};

Pos pos_of(const toml::source_region& s) {
  return {static_cast<int>(s.begin.line), static_cast<int>(s.begin.column)};
}

// Shortest decimal that reads back as the same double (std::to_chars), made
// a TOML float: "0" would read back as an integer and lose the sign of -0.
std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

const char* type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

// Levenshtein distance, ASCII case folded: "l_bc" is one step from nothing
// but zero from "l_BC", which the caller breaks ties with.
int edit_distance(std::string_view a, std::string_view b) {
  auto fold = [](char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; };
  std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = int(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int sub = prev[j - 1] + (fold(a[i - 1]) == fold(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join(std::string_view table, std::string_view key) {
  if (table.empty()) return std::string(key);
  std::string s(table);
  s += '.';
  s += key;
  return s;
}

// The schema seen as a tree of tables: the ParamTables plus their implicit
// parents ("mass").
struct Tree {
  std::set<std::string, std::less<>> tables;  // every table path, "" = root
  Tree() {
    tables.insert("");
    for (const ParamTable& t : param_tables()) {
      std::string_view n = t.name;
      for (std::size_t dot = n.find('.'); dot != std::string_view::npos; dot = n.find('.', dot + 1))
        tables.insert(std::string(n.substr(0, dot)));
      tables.insert(std::string(n));
    }
  }
  bool is_table(std::string_view path) const { return tables.find(path) != tables.end(); }
  // Names directly under `table` (keys and sub-tables), in schema order.
  std::vector<std::string> children(std::string_view table) const {
    std::vector<std::string> out;
    for (const ParamKey& k : param_keys())
      if (k.table == table) out.emplace_back(k.name);
    for (const std::string& t : tables) {
      if (t.empty() || t == table) continue;
      std::string_view rest = t;
      if (!table.empty()) {
        if (!(rest.size() > table.size() && rest.starts_with(table) && rest[table.size()] == '.')) continue;
        rest.remove_prefix(table.size() + 1);
      }
      if (rest.find('.') == std::string_view::npos) out.emplace_back(rest);
    }
    return out;
  }
};

const Tree& tree() {
  static const Tree t;
  return t;
}

std::string table_label(std::string_view table) {
  return table.empty() ? std::string("at the top level") : "in [" + std::string(table) + "]";
}

class Reader {
 public:
  Reader(const std::string& name, Params& work, std::vector<ParamsFileError>& errors)
      : name_(name), work_(work), errors_(errors) {}

  void walk(std::string_view path, const toml::table& t) {
    table_pos_.emplace(std::string(path), pos_of(t.source()));
    for (auto&& [k, v] : t) {
      // A quoted key may contain a dot ("geometry.L" = 1): that is one key of
      // this table, not a path, and no key of the schema has a dot.
      if (k.str().find('.') != std::string_view::npos) {
        add(pos_of(k.source()), join(path, "\"" + std::string(k.str()) + "\""),
            "unknown key '" + std::string(k.str()) + "' " + table_label(path) +
                " (a quoted key with a dot is a single key, not a path: write the table and the key apart)");
        continue;
      }
      const std::string child = join(path, k.str());
      present_.insert(child);
      if (const ParamKey* key = find_param_key(child)) {
        read_key(*key, v, pos_of(k.source()));
      } else if (tree().is_table(child)) {
        if (const toml::table* sub = v.as_table())
          walk(child, *sub);
        else
          add(pos_of(v.source()), child,
              "must be a table (write [" + child + "]), got " + type_name(v.type()));
      } else {
        unknown(path, k.str(), v.is_table(), pos_of(k.source()));
      }
    }
  }

  void check_missing(const ParamsReadOptions& opt) {
    if (opt.allow_missing) return;
    std::set<std::string> reported_tables;
    for (const ParamKey& k : param_keys()) {
      // Present (even with a wrong type), or explained by a typo already
      // reported ("l_bc: did you mean 'l_BC'?"): no second error.
      if (seen_.count(k.path()) || suggested_.count(k.path()) || explained(k.table)) continue;
      const auto tp = table_pos_.find(k.table);
      if (tp == table_pos_.end()) {
        // The whole table is absent: one error, not one per key.
        if (reported_tables.insert(std::string(k.table)).second) {
          std::string keys;
          for (const std::string& c : tree().children(k.table)) keys += (keys.empty() ? "" : ", ") + c;
          add({}, std::string(k.table), "missing table [" + std::string(k.table) + "] (keys: " + keys + ")");
        }
        continue;
      }
      // Position of the table header that should hold the key (top level: none).
      const Pos p = k.table.empty() ? Pos{} : tp->second;
      add(p, k.path(),
          "missing key '" + std::string(k.name) + "' " + table_label(k.table) + ": " +
              std::string(k.meaning) + ", in " + std::string(k.unit));
    }
  }

  // True when an error already reported accounts for the absence of `table`:
  // it or a parent is not a table ([[mass.plate]], mass = 1) or was misspelt
  // ([geometri]: did you mean 'geometry'?).
  bool explained(std::string_view table) const {
    if (table.empty()) return false;
    for (std::size_t end = table.find('.');; end = table.find('.', end + 1)) {
      const std::string prefix(table.substr(0, end));
      if (suggested_.count(prefix)) return true;
      if (present_.count(prefix) && table_pos_.find(prefix) == table_pos_.end()) return true;
      if (end == std::string_view::npos) return false;
    }
  }

  // validate()'s issues, placed on the key (or array element) they concern.
  void check_valid() {
    for (const ParamIssue& is : validate(work_)) {
      const IssueLocation loc = locate_issue(is.field);
      Pos p;
      std::string msg = is.message;
      if (loc.key) {
        const std::string path = loc.key->path();
        const auto kp = key_pos_.find(path);
        if (kp != key_pos_.end()) {
          p = kp->second;
          if (loc.element >= 0) {
            const auto ep = elem_pos_.find(path);
            if (ep != elem_pos_.end()) p = ep->second[loc.element];
          }
        } else {
          msg += " (the file does not set it: value kept from the defaults)";
        }
        if (loc.element >= 0) msg = std::string(kInertiaElements[loc.element]) + ": " + msg;
      } else if (loc.table) {
        const auto tp = table_pos_.find(loc.table->name);
        if (tp != table_pos_.end()) p = tp->second;
      }
      add(p, loc.path, msg);
    }
  }

 private:
  void add(Pos p, std::string key, std::string msg) {
    errors_.push_back({name_, p.line, p.column, std::move(key), std::move(msg)});
  }

  // A number of the file: integers are accepted (TOML writes 0, not 0.0, for
  // zero), infinities and NaN are not.
  bool number(const toml::node& v, const std::string& path, std::string_view what, std::string_view unit,
              double& out) {
    if (const auto* i = v.as_integer()) {
      out = double(i->get());
      return true;
    }
    if (const auto* f = v.as_floating_point()) {
      out = f->get();
      if (std::isfinite(out)) return true;
      add(pos_of(v.source()), path, std::string(what) + "must be a finite number, got " + format_number(out));
      return false;
    }
    add(pos_of(v.source()), path,
        std::string(what) + "must be a number (" + std::string(unit) + "), got " + type_name(v.type()));
    return false;
  }

  void read_key(const ParamKey& key, const toml::node& v, Pos key_pos) {
    const std::string path = key.path();
    seen_.insert(path);
    key_pos_[path] = key_pos;
    if (key.size == 1) {
      double x;
      if (number(v, path, "", key.unit, x)) key.set(work_, 0, x);
      return;
    }
    const toml::array* a = v.as_array();
    if (!a || a->size() != 3) {
      add(pos_of(v.source()), path,
          "must be an array of 3 numbers [xx, yy, zz] (" + std::string(key.unit) + "), got " +
              (a ? "an array of " + std::to_string(a->size()) : std::string(type_name(v.type()))));
      return;
    }
    auto& ep = elem_pos_[path];
    for (int j = 0; j < 3; ++j) {
      const toml::node& e = (*a)[std::size_t(j)];
      ep[j] = pos_of(e.source());
      double x;
      if (number(e, path, std::string(kInertiaElements[j]) + ": ", key.unit, x)) key.set(work_, j, x);
    }
  }

  void unknown(std::string_view table, std::string_view name, bool is_table, Pos p) {
    const std::string path = join(table, name);
    std::string msg = std::string(is_table ? "unknown table '" : "unknown key '") + std::string(name) + "' " +
                      table_label(table);
    // Closest sibling: a typo of a key that belongs here.
    const std::vector<std::string> sib = tree().children(table);
    std::string best;
    int best_d = 1 << 30;
    for (const std::string& c : sib) {
      // Exact-but-for-case beats any other candidate at distance 0.
      const int d = edit_distance(name, c) * 2 + (c == name ? 0 : 1);
      if (d < best_d) best_d = d, best = c;
    }
    const int limit = std::max<int>(1, int(std::min(name.size(), best.size())) / 3);
    const IssueLocation as_issue = locate_issue(path);
    if (!best.empty() && best_d / 2 <= limit) {
      msg += "; did you mean '" + best + "'?";
      suggested_.insert(join(table, best));
    } else if (as_issue.key) {
      // validate()'s name of a field ("mass.plate_mass") written as a key.
      msg += "; write it as '" + std::string(as_issue.key->name) + "' in [" + std::string(as_issue.key->table) + "]";
      suggested_.insert(as_issue.key->path());
    } else {
      // A key of another table: often a key written after the wrong header
      // (a top-level key must come before the first [table]).
      // Only a name that one key of the schema has is a clear hint ("mass"
      // is in eight tables).
      const ParamKey* other = nullptr;
      int matches = 0;
      for (const ParamKey& k : param_keys())
        if (edit_distance(name, k.name) == 0) other = &k, ++matches;
      std::string elsewhere;
      if (matches == 1 && other->table != table) {
        suggested_.insert(other->path());
        elsewhere = other->table.empty()
                        ? "it is a top-level key: write it before the first [table]"
                        : "'" + std::string(other->name) + "' belongs in [" + std::string(other->table) + "]";
      }
      std::string list;
      for (const std::string& c : sib) list += (list.empty() ? "" : ", ") + c;
      msg += elsewhere.empty() ? " (expected one of: " + list + ")" : "; " + elsewhere;
    }
    add(p, path, msg);
  }

  const std::string& name_;
  Params& work_;
  std::vector<ParamsFileError>& errors_;
  std::set<std::string> seen_;       // keys read (whatever their value)
  std::set<std::string> present_;    // every path the file names
  std::set<std::string> suggested_;  // keys an unknown-key error proposed
  std::map<std::string, Pos, std::less<>> table_pos_, key_pos_;
  std::map<std::string, std::array<Pos, 3>> elem_pos_;
};

void sort_errors(std::vector<ParamsFileError>& e) {
  // File order; errors without a position (missing keys) after the others.
  std::stable_sort(e.begin(), e.end(), [](const ParamsFileError& a, const ParamsFileError& b) {
    const long la = a.line ? a.line : 1L << 40, lb = b.line ? b.line : 1L << 40;
    return la != lb ? la < lb : a.column < b.column;
  });
}

// toml++ 3.3.0 (Debian's) reaches __builtin_unreachable() on some non-ASCII
// input, e.g. "\xcc\xaa" or a non-ASCII character after a line-ending
// backslash in a multi-line string (marzer/tomlplusplus#295, #190; found here
// by fuzz_params_file under UBSan): undefined behaviour. TOML allows
// non-ASCII characters only in comments and strings, and no value of our
// schema is a string, so the parser is only ever shown ASCII: after checking
// the UTF-8 here, every non-ASCII code point becomes one '?'. That keeps the
// document valid exactly where it was (both are legal only inside comments
// and strings) and keeps toml++'s columns, which count code points.
struct AsciiText {
  std::string text;
  struct Replaced {
    int line, column;
    char32_t code_point;
  };
  std::vector<Replaced> replaced;
};

// False (with the position and reason) on malformed UTF-8.
bool to_ascii(std::string_view in, AsciiText& out, Pos& bad, std::string& why) {
  if (in.substr(0, 3) == "\xEF\xBB\xBF") in.remove_prefix(3);  // a byte-order mark, as toml++ allows
  out.text.clear();
  out.text.reserve(in.size());
  int line = 1, column = 1;
  for (std::size_t i = 0; i < in.size();) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    if (c < 0x80) {
      out.text += char(c);
      ++i;
      if (c == '\n') ++line, column = 1;
      else ++column;
      continue;
    }
    // Length and minimum of the sequence (rejects overlong forms).
    int n;
    char32_t cp, min;
    if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1F, min = 0x80;
    else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0F, min = 0x800;
    else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07, min = 0x10000;
    else n = 0, cp = 0, min = 0;
    bool ok = n > 0 && i + std::size_t(n) <= in.size();
    for (int k = 1; ok && k < n; ++k) {
      const unsigned char d = static_cast<unsigned char>(in[i + std::size_t(k)]);
      ok = (d & 0xC0) == 0x80;
      cp = (cp << 6) | (d & 0x3F);
    }
    ok = ok && cp >= min && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF);
    if (!ok) {
      bad = {line, column};
      char buf[64];
      std::snprintf(buf, sizeof buf, "invalid UTF-8 (byte 0x%02X)", unsigned(c));
      why = buf;
      return false;
    }
    out.replaced.push_back({line, column, cp});
    out.text += '?';
    i += std::size_t(n);
    ++column;
  }
  return true;
}

std::string code_point_name(char32_t cp) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "U+%04X", unsigned(cp));
  return buf;
}

bool parse_impl(std::string_view original, const std::string& name, Params& out,
                std::vector<ParamsFileError>& errors, const ParamsReadOptions& opt) {
  errors.clear();
  AsciiText ascii;
  {
    Pos bad;
    std::string why;
    if (!to_ascii(original, ascii, bad, why)) {
      errors.push_back({name, bad.line, bad.column, "", "TOML syntax error: " + why});
      return false;
    }
  }
  toml::parse_result res = toml::parse(ascii.text, std::string_view(name));
  if (!res) {
    const toml::parse_error& e = res.error();
    const Pos p = pos_of(e.source());
    std::string msg = "TOML syntax error: " + std::string(e.description());
    // The '?' toml++ complains about was a non-ASCII character: say so.
    for (const AsciiText::Replaced& r : ascii.replaced)
      if (r.line == p.line && r.column == p.column)
        msg = "TOML syntax error: character " + code_point_name(r.code_point) +
              " is not allowed here (non-ASCII characters belong in comments and strings)";
    errors.push_back({name, p.line, p.column, "", msg});
    return false;
  }
  Params work = out;
  Reader r(name, work, errors);
  r.walk("", res.table());
  r.check_missing(opt);
  // validate() only sees a complete, well-typed parameter set: its messages
  // about a half-read file would only confuse.
  if (errors.empty()) r.check_valid();
  sort_errors(errors);
  if (!errors.empty()) return false;
  out = work;
  return true;
}

// The public entry points promise not to throw: the only exceptions left in
// a no-exceptions toml++ are allocation failures.
template <class F>
bool guarded(const std::string& name, std::vector<ParamsFileError>& errors, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    errors.assign(1, {name, 0, 0, "", std::string("internal error: ") + e.what()});
  } catch (...) {
    errors.assign(1, {name, 0, 0, "", "internal error"});
  }
  return false;
}

bool first_error(bool ok, std::vector<ParamsFileError>& all, ParamsFileError& err) {
  if (!ok) err = all.empty() ? ParamsFileError{"", 0, 0, "", "unknown error"} : all.front();
  return ok;
}

bool read_file(const std::string& path, std::string& text, std::vector<ParamsFileError>& errors) {
  std::string why;
  if (read_regular_file(path, kMaxParamsFileSize, text, why)) return true;
  errors.assign(1, {path, 0, 0, "", why});
  return false;
}

// ---------------------------------------------------------------- writer

void write_table(std::string& s, std::string_view table, const Params& p, bool comments) {
  std::vector<std::pair<std::string, const ParamKey*>> lines;
  std::size_t width = 0;
  for (const ParamKey& k : param_keys()) {
    if (k.table != table) continue;
    std::string l = std::string(k.name) + " = ";
    if (k.size == 1) {
      l += format_number(k.get(p));
    } else {
      l += '[';
      for (int j = 0; j < k.size; ++j) l += (j ? ", " : "") + format_number(k.get(p, j));
      l += ']';
    }
    width = std::max(width, l.size());
    lines.emplace_back(std::move(l), &k);
  }
  for (auto& [l, k] : lines) {
    s += l;
    if (comments) {
      s.append(width - l.size() + 2, ' ');
      s += "# " + std::string(k->unit) + ": " + std::string(k->meaning);
    }
    s += '\n';
  }
}

}  // namespace

std::string ParamsFileError::what() const {
  std::string s = file;
  if (line > 0) s.append(":").append(std::to_string(line)).append(":").append(std::to_string(column));
  s += ": ";
  if (!key.empty()) s.append(key).append(": ");
  s += message;
  return s;
}

bool parse_params(std::string_view text, const std::string& name, Params& out,
                  std::vector<ParamsFileError>& errors, const ParamsReadOptions& options) {
  return guarded(name, errors, [&] { return parse_impl(text, name, out, errors, options); });
}

bool parse_params(std::string_view text, const std::string& name, Params& out, ParamsFileError& err,
                  const ParamsReadOptions& options) {
  std::vector<ParamsFileError> all;
  return first_error(parse_params(text, name, out, all, options), all, err);
}

bool read_params_file(const std::string& path, Params& out, std::vector<ParamsFileError>& errors,
                      const ParamsReadOptions& options) {
  return guarded(path, errors, [&] {
    std::string text;
    return read_file(path, text, errors) && parse_impl(text, path, out, errors, options);
  });
}

bool read_params_file(const std::string& path, Params& out, ParamsFileError& err,
                      const ParamsReadOptions& options) {
  std::vector<ParamsFileError> all;
  return first_error(read_params_file(path, out, all, options), all, err);
}

std::string params_to_toml(const Params& p, bool with_comments) {
  std::string s;
  if (with_comments) {
    s +=
        "# Mechanism parameters of the flybar-less swashplate (docs/params.md).\n"
        "# Geometry and mass data of MODEL.md; the defaults are Table 1 of Liu et al.,\n"
        "# Symmetry 2020, 12, 1849, converted to SI. Every value is in SI units\n"
        "# (m, kg, kg m^2, rad, m/s^2): Table 1's mm, g and 1e-6 kg m^2 must be\n"
        "# converted. Every key is required unless the reader is told to accept a\n"
        "# partial file (then a missing key keeps its default).\n"
        "# Inertias are principal moments about the centre of mass, in the body's\n"
        "# frame; they must be all zero or all positive with I_a + I_b >= I_c.\n\n";
  }
  write_table(s, "", p, with_comments);
  for (const ParamTable& t : param_tables()) {
    s += '\n';
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict, PR 105329)
    // about "literal" + std::string temporaries here.
    if (with_comments) s.append("# ").append(t.meaning).append("\n");
    s.append("[").append(t.name).append("]\n");
    write_table(s, t.name, p, with_comments);
  }
  return s;
}

}  // namespace swashplate
