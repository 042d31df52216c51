#pragma once
// A bounds check of a serialised ROS message before roscpp_serialization
// decodes it. The decoder trusts every length prefix: a corrupt array or
// string length of up to 4 G makes it allocate (and value-initialise) that
// many elements before it notices the stream is short, which exhausts
// memory instead of failing (found by fuzz_bag, a TFMessage).
#include <cstddef>
#include <cstdint>
#include <string>

namespace edgetrack::importer {

enum class MessageKind { LaserScan, PointCloud2, Odometry, TFMessage };

// Walks the message's layout over `size` bytes and returns "" when every
// length fits in what is left, else what overruns (field and sizes).
std::string check_message(MessageKind kind, const std::uint8_t* data, std::size_t size);

}  // namespace edgetrack::importer
