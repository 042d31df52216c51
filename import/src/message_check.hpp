#pragma once
// A bounds check of a serialised ROS message before roscpp_serialization
// decodes it. The decoder resizes an array to its length prefix before it
// reads the elements: a corrupt length of up to 4 G makes it allocate (and
// value-initialise) that many elements before it notices the stream is
// short, which exhausts memory instead of failing (found by fuzz_bag, a
// TFMessage). Strings are checked against the stream by the decoder; the
// walk below still reads their lengths to find the fields after them.
#include <cstddef>
#include <cstdint>
#include <string>

namespace edgetrack::importer {

enum class MessageKind { LaserScan, PointCloud2, Odometry, TFMessage };

// Walks the message's layout over `size` bytes and returns "" when every
// length fits in what is left, else what overruns (field and sizes).
std::string check_message(MessageKind kind, const std::uint8_t* data, std::size_t size);

}  // namespace edgetrack::importer
