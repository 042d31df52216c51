#pragma once
// A structural check of a ROS bag (format 2.0) before rosbag_storage opens it.
#include <string>

namespace edgetrack::importer {

// Walks the record structure of the bag at `path` (bag header, connection and
// chunk info records at index_pos, each chunk's header and the index data
// records after it, and the message record each index entry points to) and
// throws ImportError naming the record kind and its file offset when a length
// runs past the file or its chunk, a count disagrees, or a field is missing or
// of the wrong size. Messages themselves are not decoded (rosbag does that).
void check_bag_structure(const std::string& path);

}  // namespace edgetrack::importer
