// The figures a document states, checked by the test that measures them:
// read_doc() gives a file of the repository (README.md, docs/*.md) with every
// run of whitespace made one space, so that a sentence is found wherever its
// lines break; figure() prints a measured value as the documents do.
#pragma once

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace swashplate::test {

// SWASHPLATE_SOURCE_DIR/<relative>, whitespace collapsed; "" if unreadable.
inline std::string read_doc(const std::string& relative) {
  std::ifstream f(std::string(SWASHPLATE_SOURCE_DIR) + "/" + relative);
  std::stringstream ss;
  ss << f.rdbuf();
  std::string out;
  bool space = false;
  for (const char c : ss.str()) {
    if (c == ' ' || c == '\n' || c == '\t' || c == '\r') {
      space = true;
      continue;
    }
    if (space && !out.empty()) out += ' ';
    space = false;
    out += c;
  }
  return out;
}

// v with `digits` significant digits in the documents' style: "7.2e-9",
// "2.5e-5", "1.280e-6" (no '+', no leading zeros in the exponent).
inline std::string figure(double v, int digits = 2) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*e", digits - 1, v);
  std::string s = b;
  const std::size_t e = s.find('e');
  std::string exp = s.substr(e + 1);
  const bool neg = exp[0] == '-';
  exp = exp.substr(exp[0] == '-' || exp[0] == '+' ? 1 : 0);
  while (exp.size() > 1 && exp[0] == '0') exp.erase(0, 1);
  return s.substr(0, e) + "e" + (neg ? "-" : "") + exp;
}

// v with `decimals` digits after the point: "0.3581".
inline std::string fixed(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

}  // namespace swashplate::test
