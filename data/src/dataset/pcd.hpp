#pragma once
// PCD header and body-size checks without PCL (private to edgetrack::dataset).
#include <string>

namespace edgetrack::data {

// Throws DatasetError naming `name` when the file at `path` is not a PCD file
// that read_scan() can read safely.
void check_pcd_file(const std::string& path, const std::string& name);

}  // namespace edgetrack::data
