// Command-history CSV files (commands_file.hpp).
#include "swashplate/io/commands_file.hpp"

#include <cstdio>
#include <vector>

#include "swashplate/core/constants.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/ranges.hpp"

namespace swashplate {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    std::size_t end = line.find(',', start);
    std::string_view f = line.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t' || f.back() == '\r')) f.remove_suffix(1);
    out.push_back(f);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return out;
}

std::string printable(std::string_view s) {
  std::string o;
  for (char c : s.substr(0, 40)) o += (c >= 32 && c < 127) ? c : '?';
  if (s.size() > 40) o += "...";
  return o;
}

enum Col { t, coll, az0, az90, speed, lat, lon, moment };
struct Column {
  Col what;
  int blade;
  double scale;
  std::string_view name;  // as the header spells it
};

// The range each column's values are checked against (io/ranges.def), and
// the column to use instead when a value reads as the other unit.
const QuantityRange* range_of(Col c) {
  if (c == coll || c == az0 || c == az90 || c == lat || c == lon) return &quantity_range(Quantity::pitch);
  if (c == speed) return &quantity_range(Quantity::rotor_speed);
  return nullptr;
}
std::string other_spelling(std::string_view n) {
  if (n == "rotor_speed") return "rotor_rpm";
  if (n == "rotor_rpm") return "rotor_speed";
  if (n.size() > 4 && n.substr(n.size() - 4) == "_deg") return std::string(n.substr(0, n.size() - 4));
  return std::string(n) + "_deg";
}

// One file's reading: the header's columns, then each row's values. Every
// step returns false after setting err (fail) on the first problem.
struct Reader {
  Reader(const std::string& file, int blade_count, CommandsFileError& error)
      : name(file), blades(blade_count), err(error) {}
  const std::string& name;
  int blades;
  CommandsFileError& err;
  std::vector<CommandsFileError> found;  // the plausibility warnings
  std::string_view spelling[7];  // the header's name of each kind of column
  std::vector<bool> warned;      // per column: a plausibility warning given
  std::vector<Column> cols;
  bool have[7] = {};
  int moments = 0;
  std::vector<double> tt, speeds;
  std::vector<PitchCommand<double>> cmd;
  std::vector<HarmonicCommand<double>> harm;
  std::vector<BladeMoments<double>> mom;
  bool harmonic = false;

  bool fail(int line, std::string msg) {
    err = {name, line, std::move(msg)};
    return false;
  }

  // A header name's column: its quantity, blade (moments) and unit scale.
  bool column(std::string_view n, int line_no, Column& c) {
    c = {t, 0, 1.0, n};
    if (n == "t") c.what = t;
    else if (n == "collective") c.what = coll;
    else if (n == "collective_deg") c = {coll, 0, kDeg, n};
    else if (n == "az0") c.what = az0;
    else if (n == "az0_deg") c = {az0, 0, kDeg, n};
    else if (n == "az90") c.what = az90;
    else if (n == "az90_deg") c = {az90, 0, kDeg, n};
    else if (n == "cyclic_lat") c.what = lat;
    else if (n == "cyclic_lat_deg") c = {lat, 0, kDeg, n};
    else if (n == "cyclic_lon") c.what = lon;
    else if (n == "cyclic_lon_deg") c = {lon, 0, kDeg, n};
    else if (n == "rotor_speed") c.what = speed;
    else if (n == "rotor_rpm") c = {speed, 0, kRpm, n};
    else if (n.substr(0, 6) == "moment" && n.size() > 6) {
      int k = 0;
      for (char ch : n.substr(6)) k = (ch >= '0' && ch <= '9' && k < 100) ? k * 10 + (ch - '0') : 1000;
      if (k < 1 || k > blades)
        return fail(line_no, "column '" + printable(n) + "': the mechanism has blades 1.." + std::to_string(blades));
      c = {moment, k, 1.0, n};
      ++moments;
    } else {
      return fail(line_no, "unknown column '" + printable(n) +
                               "' (expected t, collective[_deg], az0[_deg] and az90[_deg] or cyclic_lat[_deg] and "
                               "cyclic_lon[_deg], rotor_speed or rotor_rpm, moment1..moment" +
                               std::to_string(blades) + ")");
    }
    return true;
  }

  // The header line: every column known and given once, a three-point or a
  // harmonic command, t and the command's columns present, moments for every
  // blade or none.
  bool header(const std::vector<std::string_view>& f, int line_no) {
    for (std::string_view n : f) {
      Column c;
      if (!column(n, line_no, c)) return false;
      if (c.what != moment) {
        if (have[c.what]) {
          if (spelling[c.what] == n) return fail(line_no, "column '" + printable(n) + "' given twice");
          // collective and collective_deg, rotor_speed and rotor_rpm: one quantity in two units.
          return fail(line_no, "columns '" + printable(spelling[c.what]) + "' and '" + printable(n) +
                                   "' are both given: they are the same column in two units; keep one");
        }
        have[c.what] = true;
        spelling[c.what] = n;
      }
      cols.push_back(c);
    }
    // A three-point command (az0, az90) or a harmonic one (cyclic_lat, cyclic_lon), not both.
    if ((have[az0] || have[az90]) && (have[lat] || have[lon]))
      return fail(line_no, "give a three-point command (az0, az90) or a harmonic one (cyclic_lat, cyclic_lon), "
                           "not both");
    harmonic = have[lat] || have[lon];
    for (const auto& [k, label] :
         {std::pair{t, "t"}, std::pair{coll, "collective"}, std::pair{harmonic ? lat : az0, harmonic ? "cyclic_lat" : "az0"},
          std::pair{harmonic ? lon : az90, harmonic ? "cyclic_lon" : "az90"}})
      if (!have[k]) return fail(line_no, std::string("missing column '") + label + "'");
    if (moments != 0 && moments != blades)
      return fail(line_no, "give a moment column for every blade (moment1..moment" + std::to_string(blades) +
                               ") or none");
    return true;
  }

  // Value j of a row, in SI: a number, inside its column's range (else the
  // error, naming the other unit's column where the value reads as it); the
  // first implausible value of each column is a warning.
  bool value(std::size_t j, std::string_view text, int line_no, double& v) {
    NumberError why;
    if (!parse_number(text, v, why))
      return fail(line_no, "value " + std::to_string(j + 1) + " ('" + printable(text) + "'): " + to_string(why));
    if (const QuantityRange* r = range_of(cols[j].what)) {
      const bool person = cols[j].scale != 1.0;
      const std::string bad = range_error(r->quantity, v, person);
      if (!bad.empty())
        return fail(line_no, std::string(cols[j].name) + " = " + bad +
                                 (suggests_person_unit(r->quantity, v, person)
                                      ? " name the column " + other_spelling(cols[j].name)
                                      : ""));
      // Possible but implausible: the first of each column is a warning.
      const std::string odd = plausibility_warning(r->quantity, v * cols[j].scale);
      if (!odd.empty() && !warned[j]) {
        warned[j] = true;
        found.push_back({name, line_no, std::string(cols[j].name) + " = " + odd});
      }
    }
    v *= cols[j].scale;
    return true;
  }

  // A data row: one value per column, its time after the previous row's.
  bool row(const std::vector<std::string_view>& f, int line_no) {
    if (warned.size() != cols.size()) warned.assign(cols.size(), false);
    if (f.size() != cols.size())
      return fail(line_no, "expected " + std::to_string(cols.size()) + " values, got " + std::to_string(f.size()));
    PitchCommand<double> c;
    HarmonicCommand<double> hc;
    BladeMoments<double> m;
    double tv = 0, sv = 0;
    for (std::size_t j = 0; j < f.size(); ++j) {
      double v;
      if (!value(j, f[j], line_no, v)) return false;
      switch (cols[j].what) {
        case t: tv = v; break;
        case coll: c.collective = hc.collective = v; break;
        case lat: hc.lateral = v; break;
        case lon: hc.longitudinal = v; break;
        case az0: c.az0 = v; break;
        case az90: c.az90 = v; break;
        case speed: sv = v; break;
        case moment: m[cols[j].blade - 1] = v; break;
      }
    }
    if (!tt.empty() && !(tv > tt.back())) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "row %zu: t = %.9g s %s row %zu's t = %.9g s", tt.size() + 1, tv,
                    tv == tt.back() ? "repeats" : "comes before", tt.size(), tt.back());
      return fail(line_no, std::string(buf) + ": times must increase strictly down the rows (sorted, each time once)");
    }
    tt.push_back(tv);
    if (harmonic) harm.push_back(hc);
    else cmd.push_back(c);
    if (have[speed]) speeds.push_back(sv);
    if (moments) mom.push_back(m);
    return true;
  }
};

}  // namespace

std::string CommandsFileError::what() const {
  return file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message;
}

bool parse_commands(std::string_view text, const std::string& name, int blades, CommandHistory& out,
                    CommandsFileError& err, std::vector<CommandsFileError>* warnings) {
  Reader r{name, blades, err};
  int line_no = 0;
  bool header = false;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = text.find('\n', pos);
    const std::string_view line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
    pos = end == std::string_view::npos ? text.size() + 1 : end + 1;
    ++line_no;
    std::string_view trimmed = line;
    while (!trimmed.empty() && (trimmed.front() == ' ' || trimmed.front() == '\t')) trimmed.remove_prefix(1);
    while (!trimmed.empty() && (trimmed.back() == '\r' || trimmed.back() == ' ')) trimmed.remove_suffix(1);
    if (trimmed.empty() || trimmed.front() == '#') continue;
    const std::vector<std::string_view> f = split(trimmed);
    if (!(header ? r.row(f, line_no) : r.header(f, line_no))) return false;
    header = true;
  }
  if (!header) return r.fail(0, "empty: no header line");
  if (r.tt.size() < 4) return r.fail(0, "at least 4 rows are needed (the spline), got " + std::to_string(r.tt.size()));
  out.t = std::move(r.tt);
  out.command = std::move(r.cmd);
  out.harmonic = std::move(r.harm);
  out.rotor_speed = std::move(r.speeds);
  out.moments = std::move(r.mom);
  if (warnings) *warnings = std::move(r.found);
  return true;
}

}  // namespace swashplate
