#pragma once
// meta.yaml I/O (private to edgetrack::dataset).
#include <string>

#include "edgetrack/data/dataset.hpp"

namespace edgetrack::data {

DatasetMeta read_meta(const std::string& dir);  // throws DatasetError
void write_meta(const std::string& dir, const DatasetMeta& meta);

}  // namespace edgetrack::data
