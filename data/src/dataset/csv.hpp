#pragma once
// Strict CSV reading for the dataset files (private to edgetrack::dataset).
#include <fstream>
#include <string>
#include <vector>

#include "edgetrack/data/dataset.hpp"

namespace edgetrack::data::csv {

struct Row {
  std::size_t line = 0;             // 1-based line number in the file
  std::vector<std::string> fields;  // trimmed
};

// Reads `dir/name`, checks that the header starts with `columns` (extra
// columns after them are allowed and ignored), returns the data rows; each
// row must have at least columns.size() fields. Blank lines are skipped.
std::vector<Row> read(const std::string& dir, const std::string& name,
                      const std::vector<std::string>& columns);
// The same from a stream already open on the file `name` (fuzz targets feed
// bytes from memory through this).
std::vector<Row> parse(std::istream& is, const std::string& name,
                       const std::vector<std::string>& columns);

// A finite number, or a DatasetError naming the file, line and column.
double number(const std::string& file, const Row& row, std::size_t col,
              const std::vector<std::string>& columns);

}  // namespace edgetrack::data::csv
