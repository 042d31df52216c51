// Why this file exists: rosbag_storage trusts a bag's index. An index entry's
// offset into its chunk, a record's header length and a message's data length
// are used as they are, so a corrupt bag (bytes flipped in the index records
// at its end) makes rosbag::Bag::readHeaderFromBuffer read past its buffer and
// segfault instead of throwing. This check walks the same records rosbag
// reads (ROS bag format 2.0, wiki.ros.org/Bags/Format/2.0) before rosbag opens
// the file, and rejects what would make it read outside the file or outside a
// chunk. It is structural only: the messages are still read by rosbag_storage.
//
// Records are <header_len u32><header: fields <len u32><name>=<value>>
// <data_len u32><data>, integers little-endian (as rosbag itself assumes).
#include "bag_check.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string_view>

#include "edgetrack/import/conversions.hpp"

namespace edgetrack::importer {
namespace {

constexpr std::uint8_t kOpMessage = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndexData = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint64_t kIndexEntryBytes = 12;     // time sec, nsec, offset (u32 each)
constexpr std::uint64_t kChunkInfoEntryBytes = 8;  // conn, count (u32 each)
// rosbag allocates a record header and a whole uncompressed chunk at once.
constexpr std::uint64_t kMaxHeaderBytes = 16ULL << 20;
constexpr std::uint64_t kMaxChunkBytes = 1ULL << 30;

// The bytes records are read from: the file, or one chunk's uncompressed data.
struct Source {
  std::ifstream* file = nullptr;
  std::string_view mem;
  std::uint64_t size = 0;
  std::string in;  // "" (the file) or " in the chunk at offset N"

  std::string bytes(std::uint64_t pos, std::uint64_t n) const {  // bounds checked by the caller
    if (!file) return std::string(mem.substr(pos, n));
    std::string s(n, '\0');
    file->clear();
    file->seekg(static_cast<std::streamoff>(pos));
    file->read(s.data(), static_cast<std::streamsize>(n));
    return s;
  }
  std::uint32_t u32(std::uint64_t pos) const {
    const std::string b = bytes(pos, 4);
    std::uint32_t v = 0;
    std::memcpy(&v, b.data(), 4);
    return v;
  }
};

using Fields = std::map<std::string, std::string, std::less<>>;

struct Record {
  std::uint64_t pos = 0;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  Fields fields;
};

class Checker {
 public:
  explicit Checker(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const char* kind, std::uint64_t pos, const Source& s,
                         const std::string& what) const {
    throw ImportError(path_ + ": not a readable ROS 1 bag: " + kind + " record at offset " +
                      std::to_string(pos) + s.in + ": " + what);
  }

  // The <len><name>=<value> fields of `len` bytes at `at`. rosbag parses them
  // with ros::Header::parse, which checks a field's length only against 10^6,
  // not against the bytes left (the fuzzer's first finding).
  Fields fields(const Source& s, std::uint64_t at, std::uint64_t len, const char* kind,
                std::uint64_t pos, const char* what) const {
    Fields out;
    const std::string h = s.bytes(at, len);
    for (std::uint64_t q = 0; q < len;) {
      std::uint32_t n = 0;
      if (q + 4 <= len) std::memcpy(&n, h.data() + q, 4);
      if (q + 4 > len || q + 4 + n > len) {
        fail(kind, pos, s,
             std::string("a field of the ") + what + " runs past its " + std::to_string(len) +
                 " bytes");
      }
      const std::string_view f(h.data() + q + 4, n);
      const auto eq = f.find('=');
      if (eq == std::string_view::npos)
        fail(kind, pos, s, std::string("a field of the ") + what + " has no '='");
      out[std::string(f.substr(0, eq))] = std::string(f.substr(eq + 1));
      q += 4 + n;
    }
    return out;
  }

  // The record at pos, its header parsed; op must be `op`. With data_in_source,
  // its data must lie inside the source too.
  Record read(const Source& s, std::uint64_t pos, const char* kind, std::uint8_t op,
              bool data_in_source = true) const {
    const std::string end = s.file ? "the file (" : "the chunk (";
    if (pos + 4 > s.size)
      fail(kind, pos, s, "starts past the end of " + end + std::to_string(s.size) + " bytes)");
    const std::uint64_t header_len = s.u32(pos);
    if (header_len > kMaxHeaderBytes || pos + 8 + header_len > s.size) {
      fail(kind, pos, s,
           "header length " + std::to_string(header_len) + " runs past the end of " + end +
               std::to_string(s.size) + " bytes)");
    }
    Record r;
    r.pos = pos;
    r.fields = fields(s, pos + 4, header_len, kind, pos, "header");
    const auto it = r.fields.find("op");
    if (it == r.fields.end() || it->second.size() != 1)
      fail(kind, pos, s, "no one-byte 'op' field");
    if (static_cast<std::uint8_t>(it->second[0]) != op) {
      fail(kind, pos, s,
           "op is " + std::to_string(static_cast<std::uint8_t>(it->second[0])) + ", expected " +
               std::to_string(op));
    }
    r.data_pos = pos + 8 + header_len;
    r.data_len = s.u32(r.data_pos - 4);
    if (data_in_source && r.data_pos + r.data_len > s.size) {
      fail(kind, pos, s,
           "data length " + std::to_string(r.data_len) + " runs past the end of " + end +
               std::to_string(s.size) + " bytes)");
    }
    return r;
  }

  template <typename T>
  T num(const Record& r, const Source& s, const char* kind, const char* name) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end() || it->second.size() != sizeof(T)) {
      fail(kind, r.pos, s,
           std::string("field '") + name + "' is missing or not " + std::to_string(sizeof(T)) +
               " bytes");
    }
    T v{};
    std::memcpy(&v, it->second.data(), sizeof(T));
    return v;
  }

  void run() {
    std::ifstream in(path_, std::ios::binary | std::ios::ate);
    if (!in) throw ImportError(path_ + ": cannot open");
    Source file{&in, {}, static_cast<std::uint64_t>(in.tellg()), ""};
    if (file.size < kMagic.size() || file.bytes(0, kMagic.size()) != kMagic) {
      throw ImportError(path_ +
                        ": not a readable ROS 1 bag: does not start with '#ROSBAG V2.0' "
                        "(only bag format 2.0 is read)");
    }
    const char* kind = "bag header";
    const Record bh = read(file, kMagic.size(), kind, kOpBagHeader);
    const auto index_pos = num<std::uint64_t>(bh, file, kind, "index_pos");
    const auto conn_count = num<std::uint32_t>(bh, file, kind, "conn_count");
    const auto chunk_count = num<std::uint32_t>(bh, file, kind, "chunk_count");
    chunks_begin_ = bh.data_pos + bh.data_len;
    if (index_pos == 0)
      fail(kind, bh.pos, file, "index_pos is 0: unindexed (rosbag reindex repairs it)");
    if (index_pos < chunks_begin_ || index_pos >= file.size) {
      fail(kind, bh.pos, file,
           "index_pos " + std::to_string(index_pos) + " lies outside the file's " +
               std::to_string(chunks_begin_) + ".." + std::to_string(file.size) + " bytes");
    }
    index_pos_ = index_pos;
    std::uint64_t pos = index_pos;
    for (std::uint32_t i = 0; i < conn_count; ++i) pos = connection(file, pos);
    std::vector<std::pair<std::uint64_t, std::map<std::uint32_t, std::uint32_t>>> infos;
    for (std::uint32_t i = 0; i < chunk_count; ++i) pos = chunk_info(file, pos, infos);
    if (pos != file.size) {
      fail("chunk info", pos, file,
           std::to_string(file.size - pos) + " bytes follow the " + std::to_string(chunk_count) +
               " chunk info record(s) and " + std::to_string(conn_count) +
               " connection record(s) the bag header counts");
    }
    for (const auto& [chunk_pos, counts] : infos) chunk(file, chunk_pos, counts);
  }

 private:
  std::uint64_t connection(const Source& s, std::uint64_t pos) {
    const char* kind = "connection";
    const Record r = read(s, pos, kind, kOpConnection);
    conns_.insert(num<std::uint32_t>(r, s, kind, "conn"));
    if (r.fields.count("topic") == 0) fail(kind, pos, s, "field 'topic' is missing");
    // The data is itself a header (type, md5sum, message_definition...).
    fields(s, r.data_pos, r.data_len, kind, pos, "connection header");
    return r.data_pos + r.data_len;
  }

  std::uint64_t chunk_info(
      const Source& s, std::uint64_t pos,
      std::vector<std::pair<std::uint64_t, std::map<std::uint32_t, std::uint32_t>>>& infos) {
    const char* kind = "chunk info";
    const Record r = read(s, pos, kind, kOpChunkInfo);
    if (num<std::uint32_t>(r, s, kind, "ver") != 1) fail(kind, pos, s, "version is not 1");
    const auto chunk_pos = num<std::uint64_t>(r, s, kind, "chunk_pos");
    num<std::uint64_t>(r, s, kind, "start_time");
    num<std::uint64_t>(r, s, kind, "end_time");
    const std::uint64_t count = num<std::uint32_t>(r, s, kind, "count");
    if (count * kChunkInfoEntryBytes > r.data_len) {
      fail(kind, pos, s,
           "count " + std::to_string(count) + " needs " +
               std::to_string(count * kChunkInfoEntryBytes) + " data bytes, the record has " +
               std::to_string(r.data_len));
    }
    if (chunk_pos < chunks_begin_ || chunk_pos >= index_pos_) {
      fail(kind, pos, s,
           "chunk_pos " + std::to_string(chunk_pos) + " lies outside the chunk section " +
               std::to_string(chunks_begin_) + ".." + std::to_string(index_pos_));
    }
    std::map<std::uint32_t, std::uint32_t> counts;  // conn -> messages (rosbag keeps a map too)
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint32_t conn = s.u32(r.data_pos + i * kChunkInfoEntryBytes);
      if (!conns_.count(conn))
        fail(kind, pos, s, "connection " + std::to_string(conn) + " has no connection record");
      counts[conn] = s.u32(r.data_pos + i * kChunkInfoEntryBytes + 4);
    }
    infos.emplace_back(chunk_pos, std::move(counts));
    return r.data_pos + r.data_len;
  }

  // The chunk's uncompressed data (rosbag allocates `size` bytes for it).
  std::string chunk_data(const Source& s, const Record& r, const std::string& compression,
                         std::uint64_t size) const {
    const char* kind = "chunk";
    std::string raw = s.bytes(r.data_pos, r.data_len);
    if (compression == "none") {
      if (size != r.data_len) {
        fail(kind, r.pos, s,
             "uncompressed, but 'size' " + std::to_string(size) + " differs from its data length " +
                 std::to_string(r.data_len));
      }
      return raw;
    }
    if (size > kMaxChunkBytes)
      fail(kind, r.pos, s, "'size' " + std::to_string(size) + " is over 1 GiB");
    std::string out(size, '\0');
    auto n = static_cast<unsigned int>(size);
    bool ok = false;
    if (compression == "bz2") {
      ok = BZ2_bzBuffToBuffDecompress(out.data(), &n, raw.data(), r.data_len, 0, 0) == BZ_OK;
    } else if (compression == "lz4") {
      ok = roslz4_buffToBuffDecompress(raw.data(), r.data_len, out.data(), &n) == ROSLZ4_OK;
    } else {
      fail(kind, r.pos, s, "unknown compression '" + compression + "'");
    }
    if (!ok || n != size)
      fail(kind, r.pos, s,
           compression + " data does not decompress to 'size' " + std::to_string(size) + " bytes");
    return out;
  }

  void chunk(const Source& s, std::uint64_t pos,
             const std::map<std::uint32_t, std::uint32_t>& counts) {
    const char* kind = "chunk";
    const Record r = read(s, pos, kind, kOpChunk);
    const auto it = r.fields.find("compression");
    if (it == r.fields.end()) fail(kind, pos, s, "field 'compression' is missing");
    const std::uint64_t size = num<std::uint32_t>(r, s, kind, "size");
    if (r.data_pos + r.data_len > index_pos_)
      fail(kind, pos, s, "data runs past index_pos " + std::to_string(index_pos_));
    const std::string data = chunk_data(s, r, it->second, size);
    const Source mem{nullptr, data, size, " in the chunk at offset " + std::to_string(pos)};

    // One index data record per connection of the chunk follows its data.
    std::uint64_t at = r.data_pos + r.data_len;
    std::set<std::uint32_t> seen;
    for (std::size_t k = 0; k < counts.size(); ++k) {
      const char* ik = "index data";
      // Entries are read as count x 12 bytes from the data start, and the next
      // record follows them, as rosbag reads it: room_demo.bag's index records
      // declare data_len = 20 x count (the size of format 1.2's entries).
      const Record ir = read(s, at, ik, kOpIndexData, false);
      if (num<std::uint32_t>(ir, s, ik, "ver") != 1) fail(ik, at, s, "version is not 1");
      const auto conn = num<std::uint32_t>(ir, s, ik, "conn");
      const std::uint64_t count = num<std::uint32_t>(ir, s, ik, "count");
      const auto c = counts.find(conn);
      if (c == counts.end() || !seen.insert(conn).second) {
        fail(ik, at, s,
             "connection " + std::to_string(conn) +
                 " is not one the chunk info lists (or comes twice)");
      }
      if (count != c->second) {
        fail(ik, at, s,
             "count " + std::to_string(count) + " disagrees with the chunk info's " +
                 std::to_string(c->second) + " messages of connection " + std::to_string(conn));
      }
      const std::uint64_t bytes = count * kIndexEntryBytes;
      if (bytes > ir.data_len || ir.data_pos + bytes > index_pos_) {
        fail(ik, at, s,
             std::to_string(count) + " entries run past the record or the chunk section");
      }
      const std::string e = s.bytes(ir.data_pos, bytes);
      for (std::uint64_t i = 0; i < count; ++i) {
        std::uint32_t nsec = 0;
        std::uint32_t offset = 0;
        std::memcpy(&nsec, e.data() + i * kIndexEntryBytes + 4, 4);
        std::memcpy(&offset, e.data() + i * kIndexEntryBytes + 8, 4);
        if (nsec >= 1000000000U)
          fail(ik, at, s,
               "entry " + std::to_string(i) + ": nsec " + std::to_string(nsec) +
                   " is not below 10^9");
        if (offset >= size) {
          fail(ik, at, s,
               "entry " + std::to_string(i) + ": offset " + std::to_string(offset) +
                   " runs past the chunk's uncompressed size " + std::to_string(size));
        }
        const Record m = read(mem, offset, "message data", kOpMessage);
        if (num<std::uint32_t>(m, mem, "message data", "conn") != conn) {
          fail("message data", offset, mem,
               "belongs to another connection than index entry " + std::to_string(i) +
                   " of the index data at offset " + std::to_string(at));
        }
      }
      at = ir.data_pos + bytes;
    }
  }

  std::string path_;
  std::set<std::uint32_t> conns_;
  std::uint64_t chunks_begin_ = 0;
  std::uint64_t index_pos_ = 0;
};

}  // namespace

void check_bag_structure(const std::string& path) { Checker(path).run(); }

}  // namespace edgetrack::importer
