#include "csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace edgetrack::data::csv {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream is(line);
  while (std::getline(is, field, ',')) out.push_back(trim(field));
  if (!line.empty() && line.back() == ',') out.emplace_back();  // trailing empty field
  return out;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

std::vector<Row> read(const std::string& dir, const std::string& name,
                      const std::vector<std::string>& columns) {
  const std::filesystem::path path = std::filesystem::path(dir) / name;
  std::ifstream is(path);
  if (!is) throw DatasetError(name, 0, "missing or unreadable");
  return parse(is, name, columns);
}

std::vector<Row> parse(std::istream& is, const std::string& name,
                       const std::vector<std::string>& columns) {
  std::string line;
  std::size_t n = 0;
  if (!std::getline(is, line))
    throw DatasetError(name, 1, "empty file, expected header '" + join(columns) + "'");
  ++n;
  const auto header = split(trim(line));
  bool ok = header.size() >= columns.size();
  for (std::size_t i = 0; ok && i < columns.size(); ++i) ok = header[i] == columns[i];
  if (!ok) {
    throw DatasetError(name, 1, "header is '" + trim(line) + "', expected '" + join(columns) + "'");
  }
  std::vector<Row> rows;
  while (std::getline(is, line)) {
    ++n;
    if (trim(line).empty()) continue;
    Row r{n, split(line)};
    if (r.fields.size() < columns.size()) {
      throw DatasetError(name, n,
                         "has " + std::to_string(r.fields.size()) + " fields, expected " +
                             std::to_string(columns.size()) + " (" + join(columns) + ")");
    }
    rows.push_back(std::move(r));
  }
  return rows;
}

double number(const std::string& file, const Row& row, std::size_t col,
              const std::vector<std::string>& columns) {
  const std::string& f = row.fields[col];
  char* end = nullptr;
  errno = 0;
  const double v = f.empty() ? NAN : std::strtod(f.c_str(), &end);
  if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE || !std::isfinite(v)) {
    throw DatasetError(file, row.line,
                       "field '" + columns[col] + "' is not a finite number ('" + f + "')");
  }
  return v;
}

}  // namespace edgetrack::data::csv
