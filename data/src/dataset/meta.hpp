#pragma once
// meta.yaml I/O (private to edgetrack::dataset).
#include <string>

#include "edgetrack/data/dataset.hpp"

namespace edgetrack::data {

DatasetMeta read_meta(const std::string& dir);  // throws DatasetError
// The same from the text of a meta.yaml (read_meta reads the file and calls
// this; the fuzz targets call it on bytes from memory).
DatasetMeta parse_meta(const std::string& text);
void write_meta(const std::string& dir, const DatasetMeta& meta);

}  // namespace edgetrack::data
