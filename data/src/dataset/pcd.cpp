// PCD scans. The header is parsed and checked here before PCL sees the file:
// Debian's PCL 1.13.0 crashes on some malformed files (an empty file, for
// one: PCL issue #5854), and a clear error beats a crash.
#include "pcd.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "edgetrack/data/dataset.hpp"

namespace edgetrack::data {
namespace {

// Sanity bounds, checked before PCL allocates WIDTH x HEIGHT x point size
// bytes (fuzz_pcd: "COUNT 1 1 1 88888881" made PCL allocate and clear 1 GB for
// a 3-point file). A 128-beam scan has ~2.6e5 points of ~50 bytes.
constexpr long kMaxPoints = 100'000'000;
constexpr std::size_t kMaxPointBytes = 65'536;
// LZF expands at most ~88x (a 3-byte back reference covers 264 bytes).
constexpr std::size_t kMaxLzfRatio = 100;

struct PcdHeader {
  std::vector<std::string> fields;
  std::vector<int> size, count;
  std::vector<char> type;
  long width = -1, height = -1, points = -1;
  std::string data;
  std::size_t data_offset = 0;  // bytes from the start of the file to the body
  std::size_t point_size() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < size.size(); ++i) n += static_cast<std::size_t>(size[i] * count[i]);
    return n;
  }
};

// PCL 1.13's header parser does not stop at the DATA line: it goes on reading
// lines while they are empty, comments or VERSION, and parses a line starting
// with a header keyword as header, even inside a binary body (fuzz_pcd: a
// body starting with "COLUMNS" re-sized the fields and PCL crashed). Such a
// file is refused before PCL sees it.
void check_after_data(std::istream& is, const std::function<DatasetError(const std::string&)>& err) {
  static const char* kKeywords[] = {"FIELDS", "COLUMNS", "SIZE",   "TYPE", "COUNT", "WIDTH",
                                    "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
  std::string line;
  while (std::getline(is, line)) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string token;
    ls >> token;
    if (token.rfind('#', 0) == 0 || token.rfind("VERSION", 0) == 0) continue;
    for (const char* k : kKeywords) {
      if (token.rfind(k, 0) == 0) {
        throw err(std::string("the body starts with the header keyword '") + k +
                  "' (a header line after DATA)");
      }
    }
    return;
  }
}

template <typename T>
std::vector<T> values(std::istringstream& is) {
  std::vector<T> v;
  T x;
  while (is >> x) v.push_back(x);
  return v;
}

PcdHeader parse_header(const std::string& path, std::ifstream& is) {
  const auto err = [&](std::size_t line, const std::string& what) {
    return DatasetError(path, line, what);
  };
  PcdHeader h;
  std::string line;
  std::size_t n = 0;
  std::set<std::string> seen;
  while (std::getline(is, line)) {
    ++n;
    if (n > 64) throw err(n, "no DATA line in the first 64 lines: not a PCD header");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    // A repeated line (two FIELDS, ...) makes PCL's arrays disagree with ours:
    // PCL crashed on one (fuzz_pcd).
    if (!seen.insert(key).second) throw err(n, "duplicate header line '" + key + "'");
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS") {
      h.fields = values<std::string>(ls);
    } else if (key == "SIZE") {
      h.size = values<int>(ls);
    } else if (key == "TYPE") {
      h.type = values<char>(ls);
    } else if (key == "COUNT") {
      h.count = values<int>(ls);
    } else if (key == "WIDTH" || key == "HEIGHT" || key == "POINTS") {
      long v = -1;
      if (!(ls >> v) || v < 0) throw err(n, key + " must be a non-negative integer");
      if (v > kMaxPoints) throw err(n, key + " = " + std::to_string(v) + " exceeds " + std::to_string(kMaxPoints));
      (key == "WIDTH" ? h.width : key == "HEIGHT" ? h.height : h.points) = v;
    } else if (key == "DATA") {
      ls >> h.data;
      if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed") {
        throw err(n, "DATA must be ascii, binary or binary_compressed, got '" + h.data + "'");
      }
      h.data_offset = static_cast<std::size_t>(is.tellg());
      check_after_data(is, [&](const std::string& what) { return err(n + 1, what); });
      break;
    } else {
      throw err(n, "unknown header line '" + line.substr(0, 40) + "'");
    }
  }
  if (n == 0) throw err(0, "empty file");
  if (h.data.empty()) throw err(n, "no DATA line: truncated or not a PCD file");
  if (h.fields.empty()) throw err(0, "header has no FIELDS");
  if (h.count.empty()) h.count.assign(h.fields.size(), 1);
  if (h.size.size() != h.fields.size() || h.type.size() != h.fields.size() ||
      h.count.size() != h.fields.size()) {
    throw err(0, "FIELDS, SIZE, TYPE and COUNT have different lengths");
  }
  std::size_t point_bytes = 0;
  for (std::size_t i = 0; i < h.fields.size(); ++i) {
    const int s = h.size[i];
    const char t = h.type[i];
    if ((t != 'F' && t != 'I' && t != 'U') || (s != 1 && s != 2 && s != 4 && s != 8) ||
        (t == 'F' && s != 4 && s != 8) || h.count[i] < 1) {
      throw err(0, "field '" + h.fields[i] + "' has an invalid SIZE/TYPE/COUNT");
    }
    if (static_cast<std::size_t>(h.count[i]) > kMaxPointBytes ||
        (point_bytes += static_cast<std::size_t>(s) * static_cast<std::size_t>(h.count[i])) >
            kMaxPointBytes) {
      throw err(0, "SIZE x COUNT exceeds " + std::to_string(kMaxPointBytes) + " bytes per point");
    }
  }
  for (const char* f : {"x", "y", "z"}) {
    const auto it = std::find(h.fields.begin(), h.fields.end(), f);
    if (it == h.fields.end()) throw err(0, std::string("no field '") + f + "' in FIELDS");
    const auto i = static_cast<std::size_t>(it - h.fields.begin());
    if (h.type[i] != 'F' || h.count[i] != 1)
      throw err(0, std::string("field '") + f + "' must be F with COUNT 1");
  }
  if (h.width < 0 || h.height < 0) throw err(0, "header needs WIDTH and HEIGHT");
  // Both are <= kMaxPoints: the product cannot overflow.
  if (h.width * h.height > kMaxPoints) throw err(0, "WIDTH x HEIGHT exceeds " + std::to_string(kMaxPoints));
  if (h.points < 0) h.points = h.width * h.height;
  if (h.points != h.width * h.height) throw err(0, "POINTS differs from WIDTH x HEIGHT");
  return h;
}

void check_body(const std::string& path, const std::string& name, std::ifstream& is,
                const PcdHeader& h) {
  const auto total = static_cast<std::size_t>(std::filesystem::file_size(path));
  const std::size_t body = total - std::min(total, h.data_offset);
  const std::size_t need = static_cast<std::size_t>(h.points) * h.point_size();
  if (h.data == "binary" && body < need) {
    throw DatasetError(name, 0,
                       "binary body has " + std::to_string(body) + " bytes, expected " +
                           std::to_string(need) + " (truncated file)");
  }
  if (h.data == "binary_compressed" && h.points > 0) {
    std::uint32_t sizes[2] = {0, 0};
    is.clear();
    is.seekg(static_cast<std::streamoff>(h.data_offset));
    if (body < 8 || !is.read(reinterpret_cast<char*>(sizes), 8)) {
      throw DatasetError(name, 0, "binary_compressed body is truncated");
    }
    if (sizes[1] != need || sizes[0] == 0 || sizes[0] > body - 8 ||
        need > kMaxLzfRatio * static_cast<std::size_t>(sizes[0])) {
      throw DatasetError(name, 0, "binary_compressed sizes are inconsistent with the header");
    }
  }
  if (h.data == "ascii") {
    is.clear();
    is.seekg(static_cast<std::streamoff>(h.data_offset));
    std::string line;
    long lines = 0;
    while (std::getline(is, line)) {
      if (line.find_first_not_of(" \t\r") != std::string::npos) ++lines;
    }
    if (lines < h.points) {
      throw DatasetError(name, 0,
                         "ascii body has " + std::to_string(lines) + " points, header says " +
                             std::to_string(h.points));
    }
    // Every value takes at least one byte: a shorter body cannot hold them
    // (and PCL allocates POINTS x point size before it reads a line).
    std::size_t values = 0;
    for (const int c : h.count) values += static_cast<std::size_t>(c);
    if (static_cast<std::size_t>(h.points) * values > body) {
      throw DatasetError(name, 0,
                         "ascii body has " + std::to_string(body) + " bytes, too few for " +
                             std::to_string(h.points) + " points of " + std::to_string(values) +
                             " values");
    }
  }
}

PcdHeader check(const std::string& path, const std::string& name) {
  std::ifstream is(path, std::ios::binary);
  if (!is) throw DatasetError(name, 0, "missing or unreadable");
  PcdHeader h = parse_header(name, is);
  check_body(path, name, is, h);
  return h;
}

}  // namespace

void check_pcd_file(const std::string& path, const std::string& name) { check(path, name); }

std::vector<Eigen::Vector3f> read_scan(const std::string& path) {
  const PcdHeader h = check(path, path);
  std::vector<Eigen::Vector3f> out;
  if (h.points == 0) return out;
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) < 0) throw DatasetError(path, 0, "PCL could not parse the body");
  int off[3] = {-1, -1, -1};
  int dtype[3] = {0, 0, 0};
  for (const auto& f : cloud.fields) {
    const int k = f.name == "x" ? 0 : f.name == "y" ? 1 : f.name == "z" ? 2 : -1;
    if (k >= 0) {
      off[k] = static_cast<int>(f.offset);
      dtype[k] = f.datatype;
    }
  }
  const std::size_t n = static_cast<std::size_t>(cloud.width) * cloud.height;
  if (off[0] < 0 || off[1] < 0 || off[2] < 0 || cloud.data.size() < n * cloud.point_step) {
    throw DatasetError(path, 0, "PCL returned a cloud without x y z");
  }
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3f q;
    for (int k = 0; k < 3; ++k) {
      if (dtype[k] == pcl::PCLPointField::FLOAT64) {
        double d;
        std::memcpy(&d, p + off[k], sizeof d);
        q[k] = static_cast<float>(d);
      } else {
        std::memcpy(&q[k], p + off[k], sizeof(float));
      }
    }
    if (q.allFinite()) out.push_back(q);  // organised clouds mark "no return" with NaN
  }
  return out;
}

void write_scan(const std::string& path, const std::vector<Eigen::Vector3f>& points,
                PcdEncoding encoding) {
  if (points.empty()) {  // PCL refuses to write an empty cloud; the format allows it
    std::ofstream os(path);
    os << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z\n"
          "SIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
          "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n";
    if (!os) throw std::runtime_error("cannot write " + path);
    return;
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud[i].x = points[i].x();
    cloud[i].y = points[i].y();
    cloud[i].z = points[i].z();
  }
  cloud.width = static_cast<std::uint32_t>(points.size());
  cloud.height = 1;
  cloud.is_dense = true;
  pcl::PCDWriter w;
  const int rc = encoding == PcdEncoding::Ascii    ? w.writeASCII(path, cloud)
                 : encoding == PcdEncoding::Binary ? w.writeBinary(path, cloud)
                                                   : w.writeBinaryCompressed(path, cloud);
  if (rc < 0) throw std::runtime_error("cannot write " + path);
}

}  // namespace edgetrack::data
