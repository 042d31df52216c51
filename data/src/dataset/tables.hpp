#pragma once
// The CSV tables of a dataset parsed from a stream (private to
// edgetrack::dataset): read_dataset() opens the files and calls these, the
// fuzz targets (fuzz/) call them on bytes from memory.
#include <istream>
#include <string>
#include <vector>

#include "edgetrack/data/dataset.hpp"

namespace edgetrack::data {

// poses.csv or truth_poses.csv (`name` is used in the errors): stamps must
// strictly increase. Throws DatasetError.
std::vector<StampedPose> parse_poses(std::istream& is, const std::string& name);

// groundtruth.csv: one row per pose, same stamps; a row whose s, y, theta and
// curvature are all empty means "no structure here". Throws DatasetError.
std::vector<GroundTruthRow> parse_groundtruth(std::istream& is,
                                              const std::vector<StampedPose>& poses);

}  // namespace edgetrack::data
