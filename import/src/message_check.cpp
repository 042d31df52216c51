#include "message_check.hpp"

#include <cstring>
#include <stdexcept>

namespace edgetrack::importer {
namespace {

// A cursor over the bytes; every read checks what is left.
class Cursor {
 public:
  Cursor(const std::uint8_t* data, std::size_t size) : data_(data), left_(size) {}
  void skip(std::size_t n, const char* field) {
    if (n > left_) overrun(field, n);
    data_ += n;
    left_ -= n;
  }
  std::uint32_t u32(const char* field) {
    if (left_ < 4) overrun(field, 4);
    std::uint32_t v = 0;
    std::memcpy(&v, data_, 4);  // ROS serialises little-endian, as this host is
    skip(4, field);
    return v;
  }
  void string(const char* field) { skip(u32(field), field); }
  // An array of `count` elements of at least `min_element` bytes each.
  std::uint32_t array(const char* field, std::size_t min_element) {
    const std::uint32_t n = u32(field);
    if (min_element > 0 && n > left_ / min_element) overrun(field, static_cast<std::size_t>(n) * min_element);
    return n;
  }

 private:
  [[noreturn]] void overrun(const char* field, std::size_t need) const {
    throw std::length_error(std::string("field '") + field + "' needs " + std::to_string(need) + " bytes, " +
                            std::to_string(left_) + " left in the message");
  }
  const std::uint8_t* data_;
  std::size_t left_;
};

void header(Cursor& c) {
  c.skip(12, "header.seq/stamp");
  c.string("header.frame_id");
}

void laser_scan(Cursor& c) {
  header(c);
  c.skip(7 * 4, "angle_min..range_max");
  c.skip(4 * static_cast<std::size_t>(c.array("ranges", 4)), "ranges");
  c.skip(4 * static_cast<std::size_t>(c.array("intensities", 4)), "intensities");
}

void point_cloud2(Cursor& c) {
  header(c);
  c.skip(8, "height/width");
  const std::uint32_t fields = c.array("fields", 4 + 4 + 1 + 4);
  for (std::uint32_t i = 0; i < fields; ++i) {
    c.string("fields.name");
    c.skip(4 + 1 + 4, "fields.offset/datatype/count");
  }
  c.skip(1 + 4 + 4, "is_bigendian/point_step/row_step");
  c.skip(c.array("data", 1), "data");
  c.skip(1, "is_dense");
}

void odometry(Cursor& c) {
  header(c);
  c.string("child_frame_id");
  c.skip((7 + 36 + 6 + 36) * 8, "pose/twist with covariance");
}

void tf_message(Cursor& c) {
  // A TransformStamped: header (12 + 4), child_frame_id (4), 7 doubles.
  const std::uint32_t n = c.array("transforms", 12 + 4 + 4 + 7 * 8);
  for (std::uint32_t i = 0; i < n; ++i) {
    header(c);
    c.string("transforms.child_frame_id");
    c.skip(7 * 8, "transforms.transform");
  }
}

}  // namespace

std::string check_message(MessageKind kind, const std::uint8_t* data, std::size_t size) {
  Cursor c(data, size);
  try {
    switch (kind) {
      case MessageKind::LaserScan: laser_scan(c); break;
      case MessageKind::PointCloud2: point_cloud2(c); break;
      case MessageKind::Odometry: odometry(c); break;
      case MessageKind::TFMessage: tf_message(c); break;
    }
  } catch (const std::length_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace edgetrack::importer
