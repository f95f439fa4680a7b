// Minimal numeric CSV reading and writing for the continuum solver.
// A table is a header line of column names followed by rows of numbers;
// lines starting with '#' and blank lines are skipped; "nan", "inf" and empty
// fields are accepted (empty = NaN). Errors name the file and line.
#ifndef LIQUID_CONTINUUM_CSV_TABLE_H
#define LIQUID_CONTINUUM_CSV_TABLE_H

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace continuum {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvTable {
  std::string path;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }

  int find(const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return static_cast<int>(k);
    return -1;
  }
  bool has(const std::string& name) const { return find(name) >= 0; }

  const std::vector<double>& column(const std::string& name) const {
    const int k = find(name);
    if (k < 0) {
      std::string have;
      for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
      throw InputError(path + ": no column '" + name + "' (have: " + have + ")");
    }
    return columns[static_cast<std::size_t>(k)];
  }
};

inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

inline std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// Parses a number; returns false if the text is not entirely a number.
inline bool parse_number(const std::string& text, double& value) {
  if (text.empty()) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  errno = 0;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0';
}

inline CsvTable read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open");
  CsvTable t;
  t.path = path;
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    const auto fields = split_fields(s);
    if (!header) {
      t.names = fields;
      t.columns.assign(fields.size(), {});
      header = true;
      continue;
    }
    if (fields.size() != t.names.size())
      throw InputError(path + ":" + std::to_string(lineno) + ": " + std::to_string(fields.size()) +
                       " fields, the header has " + std::to_string(t.names.size()));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      double v;
      if (!parse_number(fields[k], v))
        throw InputError(path + ":" + std::to_string(lineno) + ": '" + fields[k] +
                         "' is not a number (column " + t.names[k] + ")");
      t.columns[k].push_back(v);
    }
  }
  if (!header) throw InputError(path + ": empty file (no header line)");
  return t;
}

inline void write_csv(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write");
  for (std::size_t k = 0; k < names.size(); ++k) out << (k ? "," : "") << names[k];
  out << "\n";
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  char buf[64];
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const double v = columns[k][i];
      if (std::isnan(v))
        std::snprintf(buf, sizeof buf, "nan");
      else
        std::snprintf(buf, sizeof buf, "%.12g", v);
      out << (k ? "," : "") << buf;
    }
    out << "\n";
  }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace continuum

#endif
