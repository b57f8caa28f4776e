#include "bag_check.h"

#include <pipe/error.h>

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace pipeline::rosbridge {

namespace {

constexpr char kVersionLine[] = "#ROSBAG V2.0\n";
constexpr uint8_t kMessageData = 0x02, kBagHeader = 0x03, kIndexData = 0x04, kChunk = 0x05, kChunkInfo = 0x06,
                  kConnection = 0x07;
// rosbag allocates a compressed chunk's unpacked size as its header claims, before unpacking. rosbag
// record writes chunks of 768 KB (its --chunksize default); a claim over 1 GiB is a damaged header.
constexpr uint64_t kMaxChunkBytes = uint64_t{1} << 30;

using Fields = std::map<std::string, std::string>;

// [u32 header length][header: fields u32 length, "name=value"][u32 data length][data]
struct Record {
  uint64_t pos = 0;
  uint8_t op = 0;
  Fields header;
  uint64_t data_pos = 0, data_len = 0;
  uint64_t end() const { return data_pos + data_len; }
};

uint64_t little_endian(const char* bytes, size_t n) {
  uint64_t v = 0;
  for (size_t i = n; i-- > 0;) v = (v << 8) | static_cast<unsigned char>(bytes[i]);
  return v;
}

class BagBytes {
 public:
  explicit BagBytes(const std::filesystem::path& file) : file_(file), in_(file, std::ios::binary) {
    if (!in_) throw Error(fmt::format("cannot open bag '{}'", file.string()));
    in_.seekg(0, std::ios::end);
    size_ = static_cast<uint64_t>(in_.tellg());
  }

  uint64_t size() const { return size_; }

  [[noreturn]] void fail(uint64_t pos, const std::string& what) const {
    throw Error(fmt::format("cannot open bag '{}': byte {}: {}", file_.string(), pos, what));
  }

  // n bytes at pos, which the caller has checked lie inside the file.
  std::string read(uint64_t pos, uint64_t n) {
    if (pos >= window_pos_ && pos - window_pos_ <= window_.size() && n <= window_.size() - (pos - window_pos_))
      return window_.substr(pos - window_pos_, n);
    std::string bytes(n, '\0');
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(bytes.data(), static_cast<std::streamsize>(n));
    if (!in_) fail(pos, "cannot be read");
    return bytes;
  }

  // Keeps these bytes (a chunk's) in memory while its records are walked: one read, not three a
  // record.
  void hold(uint64_t pos, uint64_t n) {
    window_.clear();
    window_ = read(pos, n);
    window_pos_ = pos;
  }

  // The record at pos, which must end by `end` (the file's, or its chunk's).
  Record record(uint64_t pos, uint64_t end, const char* within) {
    Record r;
    r.pos = pos;
    const uint64_t header_len = length(pos, end, "header", within);
    r.header = fields(read(pos + 4, header_len), pos + 4);
    auto op = r.header.find("op");
    if (op == r.header.end() || op->second.size() != 1) fail(pos, "record without its one-byte 'op' field");
    r.op = static_cast<uint8_t>(op->second[0]);
    const uint64_t data_at = pos + 4 + header_len;
    r.data_len = length(data_at, end, "data", within);
    r.data_pos = data_at + 4;
    return r;
  }

  Fields fields(const std::string& bytes, uint64_t pos) const {
    Fields f;
    for (size_t i = 0; i < bytes.size();) {
      if (bytes.size() - i < 4) fail(pos + i, "header field length cut off");
      const uint64_t len = little_endian(bytes.data() + i, 4);
      if (len > bytes.size() - i - 4) fail(pos + i, fmt::format("header field of {} bytes runs past its header", len));
      const std::string field = bytes.substr(i + 4, len);
      const size_t eq = field.find('=');
      if (eq == std::string::npos) fail(pos + i, "header field without '='");
      f[field.substr(0, eq)] = field.substr(eq + 1);
      i += 4 + len;
    }
    return f;
  }

  uint64_t number(const Record& r, const char* name, size_t bytes) const {
    auto it = r.header.find(name);
    if (it == r.header.end() || it->second.size() != bytes)
      fail(r.pos, fmt::format("record (op {}) without its {}-byte '{}' field", r.op, bytes, name));
    return little_endian(it->second.data(), bytes);
  }

  void expect(const Record& r, uint8_t op, const char* what) const {
    if (r.op != op) fail(r.pos, fmt::format("{} expected here, found a record of op {}", what, r.op));
  }

 private:
  uint64_t length(uint64_t pos, uint64_t end, const char* part, const char* within) {
    if (pos > end || end - pos < 4) fail(pos, fmt::format("record {} length runs past the end of {}", part, within));
    const uint64_t len = little_endian(read(pos, 4).data(), 4);
    if (len > end - pos - 4) fail(pos, fmt::format("record {} of {} bytes runs past the end of {}", part, len, within));
    return len;
  }

  std::filesystem::path file_;
  std::ifstream in_;
  uint64_t size_ = 0;
  std::string window_;
  uint64_t window_pos_ = 0;
};

// The offsets (from the chunk's data) of an uncompressed chunk's message records; for a compressed
// one only its unpacked size can be checked.
struct ChunkLayout {
  bool compressed = false;
  uint64_t size = 0;
  std::set<uint64_t> messages;
};

ChunkLayout check_chunk(BagBytes& bag, const Record& chunk, std::set<uint64_t>& connections) {
  ChunkLayout layout;
  auto compression = chunk.header.find("compression");
  if (compression == chunk.header.end()) bag.fail(chunk.pos, "chunk without its 'compression' field");
  layout.size = bag.number(chunk, "size", 4);
  if (compression->second == "none") {
    if (layout.size != chunk.data_len)
      bag.fail(chunk.pos, fmt::format("uncompressed chunk of {} bytes claims {}", chunk.data_len, layout.size));
    bag.hold(chunk.data_pos, chunk.data_len);
    for (uint64_t pos = chunk.data_pos; pos < chunk.end();) {
      const Record r = bag.record(pos, chunk.end(), "its chunk");
      if (r.op == kConnection) {
        connections.insert(static_cast<uint32_t>(bag.number(r, "conn", 4)));
        bag.fields(bag.read(r.data_pos, r.data_len), r.data_pos);
      } else if (r.op == kMessageData) {
        bag.number(r, "time", 8);
        if (!connections.count(bag.number(r, "conn", 4))) bag.fail(pos, "message of a connection the bag does not have");
        layout.messages.insert(pos - chunk.data_pos);
      } else {
        bag.fail(pos, fmt::format("record of op {} inside a chunk", r.op));
      }
      pos = r.end();
    }
  } else if (compression->second == "bz2" || compression->second == "lz4") {
    layout.compressed = true;
    if (layout.size > kMaxChunkBytes)
      bag.fail(chunk.pos, fmt::format("chunk claims {} bytes unpacked, over {}", layout.size, kMaxChunkBytes));
  } else {
    bag.fail(chunk.pos, fmt::format("unknown chunk compression '{}'", compression->second));
  }
  return layout;
}

// The index records that follow a chunk: per connection, the time and offset of each message.
void check_chunk_index(BagBytes& bag, const Record& r, const ChunkLayout& chunk, const std::set<uint64_t>& connections) {
  bag.expect(r, kIndexData, "the index of a chunk");
  if (bag.number(r, "ver", 4) != 1) bag.fail(r.pos, "index record of a version other than 1");
  if (!connections.count(bag.number(r, "conn", 4))) bag.fail(r.pos, "index of a connection the bag does not have");
  const uint64_t count = bag.number(r, "count", 4);
  if (r.data_len != count * 12) bag.fail(r.pos, fmt::format("index of {} messages holds {} bytes", count, r.data_len));
  const std::string entries = bag.read(r.data_pos, r.data_len);
  for (uint64_t k = 0; k < count; ++k) {
    const uint64_t offset = little_endian(entries.data() + 12 * k + 8, 4);
    if (chunk.compressed ? offset >= chunk.size : !chunk.messages.count(offset))
      bag.fail(r.data_pos + 12 * k, fmt::format("index entry {}: offset {} is no message of its chunk", k, offset));
  }
}

}  // namespace

void check_bag_structure(const std::filesystem::path& file) {
  BagBytes bag(file);
  const size_t version_len = sizeof(kVersionLine) - 1;
  if (bag.size() < version_len || bag.read(0, version_len) != kVersionLine)
    bag.fail(0, "no '#ROSBAG V2.0' line (only bag format 2.0 is read)");

  std::vector<Record> records;
  std::map<uint64_t, size_t> record_at;
  for (uint64_t pos = version_len; pos < bag.size(); pos = records.back().end()) {
    record_at[pos] = records.size();
    records.push_back(bag.record(pos, bag.size(), "the file"));
  }
  if (records.empty()) bag.fail(version_len, "no bag header record");
  const Record& header = records.front();
  bag.expect(header, kBagHeader, "the bag header");
  auto encryptor = header.header.find("encryptor");
  if (encryptor != header.header.end() && !encryptor->second.empty() && encryptor->second != "rosbag/NoEncryptor")
    bag.fail(header.pos, fmt::format("encrypted bag ('{}'): not read", encryptor->second));
  const uint64_t index_pos = bag.number(header, "index_pos", 8);
  const uint64_t connection_count = bag.number(header, "conn_count", 4), chunk_count = bag.number(header, "chunk_count", 4);
  if (index_pos == 0) bag.fail(header.pos, "bag without an index (its writer did not close it; `rosbag reindex` repairs it)");
  if (connection_count + chunk_count == 0) return;
  auto index = record_at.find(index_pos);
  if (index == record_at.end()) bag.fail(index_pos, "the bag header's index position is not the start of a record");
  if (index->second + connection_count + chunk_count > records.size())
    bag.fail(index_pos, fmt::format("the index announces {} connections and {} chunks; {} records follow", connection_count,
                                    chunk_count, records.size() - index->second));

  std::set<uint64_t> connections;
  for (uint64_t i = 0; i < connection_count; ++i) {
    const Record& r = records[index->second + i];
    bag.expect(r, kConnection, "a connection record of the index");
    connections.insert(bag.number(r, "conn", 4));
    bag.fields(bag.read(r.data_pos, r.data_len), r.data_pos);
  }
  for (uint64_t j = 0; j < chunk_count; ++j) {
    const Record& info = records[index->second + connection_count + j];
    bag.expect(info, kChunkInfo, "a chunk info record of the index");
    if (bag.number(info, "ver", 4) != 1) bag.fail(info.pos, "chunk info of a version other than 1");
    bag.number(info, "start_time", 8);
    bag.number(info, "end_time", 8);
    const uint64_t per_connection = bag.number(info, "count", 4);
    if (info.data_len != per_connection * 8)
      bag.fail(info.pos, fmt::format("chunk info of {} connections holds {} bytes", per_connection, info.data_len));
    const std::string counts = bag.read(info.data_pos, info.data_len);
    for (uint64_t k = 0; k < per_connection; ++k)
      if (!connections.count(little_endian(counts.data() + 8 * k, 4)))
        bag.fail(info.data_pos + 8 * k, "chunk info of a connection the bag does not have");
    const uint64_t chunk_pos = bag.number(info, "chunk_pos", 8);
    auto chunk = record_at.find(chunk_pos);
    if (chunk == record_at.end()) bag.fail(info.pos, fmt::format("chunk position {} is not the start of a record", chunk_pos));
    bag.expect(records[chunk->second], kChunk, "a chunk (where a chunk info points)");
    std::set<uint64_t> chunk_connections = connections;
    const ChunkLayout layout = check_chunk(bag, records[chunk->second], chunk_connections);
    if (chunk->second + per_connection >= records.size())
      bag.fail(chunk_pos, fmt::format("chunk without the {} index records its chunk info announces", per_connection));
    for (uint64_t k = 1; k <= per_connection; ++k)
      check_chunk_index(bag, records[chunk->second + k], layout, chunk_connections);
  }
}

}  // namespace pipeline::rosbridge
