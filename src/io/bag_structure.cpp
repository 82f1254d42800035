// The structural check of a ROS bag (see bag_structure.hpp).
#include "bag_structure.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fire_livwo/core/detail/escape.hpp>

namespace fire_livwo::io_detail {
namespace {

using detail::escape_bytes;

// librosbag-storage trusts the lengths and offsets in a bag: a damaged index or message record
// makes it read outside its buffers. This pass checks every record it will touch (file header,
// connections, chunk infos, chunk headers, index records and, in uncompressed chunks, every
// message record's lengths) with bounds-checked reads.

/// Random access with bounds checks to a bag's bytes: a file, or bytes held in memory.
class CheckedFile {
 public:
  explicit CheckedFile(const std::string& path) : in_(path, std::ios::binary) {
    if (in_) {
      in_.seekg(0, std::ios::end);
      size_ = static_cast<std::uint64_t>(in_.tellg());
    }
  }
  explicit CheckedFile(std::string_view bytes) : memory_(bytes), in_memory_(true) {
    size_ = bytes.size();
  }
  [[nodiscard]] bool ok() const { return in_memory_ || static_cast<bool>(in_); }
  [[nodiscard]] std::uint64_t size() const { return size_; }
  bool read(std::uint64_t pos, void* dst, std::size_t n) {
    if (pos > size_ || n > size_ - pos) return false;
    if (in_memory_) {
      if (n > 0) std::memcpy(dst, memory_.data() + pos, n);
      return true;
    }
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(pos));
    in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
    return static_cast<std::size_t>(in_.gcount()) == n;
  }

 private:
  std::ifstream in_;
  std::string_view memory_;
  bool in_memory_ = false;
  std::uint64_t size_ = 0;
};

/// A record: header fields and where its data lies.
struct Record {
  std::map<std::string, std::string> fields;
  std::uint64_t data_pos = 0;
  std::uint32_t data_len = 0;
  std::uint64_t end = 0;  // first byte after the record

  [[nodiscard]] bool has(const std::string& k, std::size_t bytes) const {
    const auto it = fields.find(k);
    return it != fields.end() && it->second.size() == bytes;
  }
  template <typename T>
  [[nodiscard]] T get(const std::string& k) const {
    T v{};
    std::memcpy(&v, fields.at(k).data(), sizeof(T));
    return v;
  }
  [[nodiscard]] int op() const {
    return has("op", 1) ? static_cast<unsigned char>(fields.at("op")[0]) : -1;
  }
};

constexpr std::uint32_t kMaxHeaderField = 1000000;  // ros::Header::parse refuses longer fields
/// The largest uncompressed chunk accepted. rosbag writes chunks of about 768 KiB (a chunk holds
/// more only for a message that is larger itself); a compressed chunk is decompressed here to
/// check its records, so its size field is never trusted for an allocation beyond this.
constexpr std::uint32_t kMaxChunkSize = 1u << 30;

/// Parses a ROS header block (4-byte length + "name=value", repeated).
std::string parse_fields(const std::string& block, std::map<std::string, std::string>* fields) {
  for (std::size_t i = 0; i < block.size();) {
    std::uint32_t len = 0;
    if (block.size() - i < 4) return "header field truncated";
    std::memcpy(&len, block.data() + i, 4);
    i += 4;
    if (len > block.size() - i) return "header field length beyond the header";
    if (len > kMaxHeaderField) {
      return "header field of " + std::to_string(len) +
             " bytes (librosbag's limit: " + std::to_string(kMaxHeaderField) + ")";
    }
    const std::string field = block.substr(i, len);
    i += len;
    const auto eq = field.find('=');
    if (eq == std::string::npos) return "header field without '='";
    if (fields) (*fields)[field.substr(0, eq)] = field.substr(eq + 1);
  }
  return "";
}

/// Reads the record at `pos`, which must end by `limit`. Returns "" or the reason it is bad.
std::string read_record(CheckedFile& f, std::uint64_t pos, std::uint64_t limit, Record& r,
                        bool want_fields = true) {
  std::uint32_t header_len = 0;
  if (limit > f.size()) limit = f.size();
  if (pos > limit || limit - pos < 8 || !f.read(pos, &header_len, 4))
    return "record beyond the end";
  if (header_len > limit - pos - 8) return "record header length beyond the end";
  std::string header(header_len, '\0');
  if (!f.read(pos + 4, header.data(), header_len)) return "record header unreadable";
  r.fields.clear();
  const std::string why = parse_fields(header, want_fields ? &r.fields : nullptr);
  if (!why.empty()) return why;
  if (!f.read(pos + 4 + header_len, &r.data_len, 4)) return "record data length unreadable";
  r.data_pos = pos + 8 + header_len;
  if (r.data_len > limit - r.data_pos) return "record data beyond the end";
  r.end = r.data_pos + r.data_len;
  return "";
}

/// Checks the message record at `offset` of an uncompressed chunk held in memory.
std::string check_message_record(const std::string& chunk, std::uint32_t offset) {
  std::uint32_t header_len = 0, data_len = 0;
  const std::size_t room = chunk.size() - offset;  // caller: offset + 8 <= chunk.size()
  std::memcpy(&header_len, chunk.data() + offset, 4);
  if (header_len > room - 8) return "record header length beyond the chunk";
  std::map<std::string, std::string> fields;
  const std::string why = parse_fields(chunk.substr(offset + 4, header_len), &fields);
  if (!why.empty()) return why;
  const auto op = fields.find("op");
  if (op == fields.end() || op->second.size() != 1 || op->second[0] != 0x02 ||
      fields["conn"].size() != 4 || fields["time"].size() != 8) {
    return "not a message record";
  }
  std::memcpy(&data_len, chunk.data() + offset + 4 + header_len, 4);
  if (data_len > room - 8 - header_len) return "record data beyond the chunk";
  return "";
}

/// Output of a decompressor that grows while it is filled, up to one byte more than the `size`
/// the chunk claims (so that a longer stream shows), never allocating the claim up front.
class GrowingOutput {
 public:
  GrowingOutput(std::string& out, std::uint32_t size)
      : out_(out), limit_(static_cast<std::size_t>(size) + 1) {
    out_.assign(std::min<std::size_t>(limit_, 1u << 20), '\0');
  }
  /// Doubles the room (up to the limit); false when the limit is reached.
  bool grow() {
    if (out_.size() >= limit_) return false;
    out_.resize(std::min(limit_, 2 * out_.size()));
    return true;
  }
  [[nodiscard]] char* at(std::size_t produced) { return out_.data() + produced; }
  [[nodiscard]] std::size_t room(std::size_t produced) const { return out_.size() - produced; }

 private:
  std::string& out_;
  std::size_t limit_;
};

/// "" when `produced` is the claimed `size`, else the reason.
std::string size_problem(std::size_t produced, std::uint32_t size, bool longer) {
  if (longer) return "decompresses to more than its size field " + std::to_string(size);
  if (produced != size) {
    return "decompresses to " + std::to_string(produced) + " bytes, its size field says " +
           std::to_string(size);
  }
  return "";
}

/// Decompresses a bz2 chunk (as rosbag writes it: one stream) into `out`; "" or the reason.
std::string decompress_bz2(std::string& in, std::uint32_t size, std::string& out) {
  if (in.size() > std::numeric_limits<unsigned int>::max()) return "bz2 data too long";
  bz_stream s{};
  if (BZ2_bzDecompressInit(&s, 0, 0) != BZ_OK) return "bz2 decoder cannot start";
  GrowingOutput buf(out, size);
  s.next_in = in.data();
  s.avail_in = static_cast<unsigned int>(in.size());
  std::size_t produced = 0;
  std::string why;
  bool longer = false;
  for (;;) {
    if (buf.room(produced) == 0 && !buf.grow()) {
      longer = true;
      break;
    }
    s.next_out = buf.at(produced);
    s.avail_out = static_cast<unsigned int>(
        std::min<std::size_t>(buf.room(produced), std::numeric_limits<unsigned int>::max()));
    const unsigned int room = s.avail_out, input = s.avail_in;
    const int rc = BZ2_bzDecompress(&s);
    produced += room - s.avail_out;
    if (rc == BZ_STREAM_END) break;
    if (rc != BZ_OK) {
      why = "bz2 data error " + std::to_string(rc);
      break;
    }
    if ((s.avail_in == 0 && s.avail_out > 0) || (s.avail_in == input && s.avail_out == room)) {
      why = "bz2 stream truncated";
      break;
    }
  }
  BZ2_bzDecompressEnd(&s);
  if (!why.empty()) return why;
  why = size_problem(produced, size, longer);
  out.resize(produced);
  return why;
}

/// Checks the framing of an lz4 chunk (roslz4's stream format: a 7-byte frame header, blocks of
/// at most the header's block size, an end mark and a checksum). roslz4 copies each block into
/// a buffer of the header's block size without comparing the block's own length field.
std::string check_lz4_frame(const std::string& in) {
  if (in.size() < 7) return "lz4 stream shorter than its header";
  std::uint32_t magic = 0;
  std::memcpy(&magic, in.data(), 4);
  if (magic != 0x184D2204u) return "lz4 stream without its magic number";
  const int block_id = (static_cast<unsigned char>(in[5]) >> 4) & 7;
  if (block_id < 4) return "lz4 block size id " + std::to_string(block_id);
  const std::uint32_t max_block = 1u << (8 + 2 * block_id);  // 64 KiB .. 4 MiB
  for (std::size_t pos = 7;;) {
    std::uint32_t word = 0;
    if (in.size() - pos < 4) return "lz4 stream truncated";
    std::memcpy(&word, in.data() + pos, 4);
    pos += 4;
    if (word == 0) {  // end mark, then the stream checksum
      if (in.size() - pos != 4)
        return "lz4 stream: " + std::to_string(in.size() - pos) +
               " bytes after the end mark (expected its 4-byte checksum)";
      return "";
    }
    const std::uint32_t block = word & 0x7FFFFFFFu;
    if (block > max_block) {
      return "lz4 block of " + std::to_string(block) + " bytes at byte " + std::to_string(pos - 4) +
             " exceeds the stream's block size " + std::to_string(max_block);
    }
    if (block > in.size() - pos) return "lz4 block beyond the chunk";
    pos += block;
  }
}

/// Decompresses an lz4 chunk into `out` with roslz4 (as librosbag does); "" or the reason.
std::string decompress_lz4(std::string& in, std::uint32_t size, std::string& out) {
  std::string why = check_lz4_frame(in);
  if (!why.empty()) return why;
  if (in.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    return "lz4 data too long";
  }
  roslz4_stream s{};
  s.input_next = in.data();
  s.input_left = static_cast<int>(in.size());
  if (roslz4_decompressStart(&s) != ROSLZ4_OK) return "lz4 decoder cannot start";
  GrowingOutput buf(out, size);
  std::size_t produced = 0;
  bool longer = false;
  for (;;) {
    s.output_next = buf.at(produced);
    s.output_left = static_cast<int>(std::min<std::size_t>(
        buf.room(produced), static_cast<std::size_t>(std::numeric_limits<int>::max())));
    const int room = s.output_left;
    const int rc = roslz4_decompress(&s);
    produced += static_cast<std::size_t>(room - s.output_left);
    if (rc == ROSLZ4_STREAM_END) {
      if (s.input_left != 0) why = "lz4 data after the end of the stream";
      break;
    }
    if (rc == ROSLZ4_OUTPUT_SMALL || (rc == ROSLZ4_OK && s.output_left == 0 && s.input_left > 0)) {
      if (!buf.grow()) {
        longer = true;
        break;
      }
      continue;
    }
    why = rc == ROSLZ4_OK ? "lz4 stream truncated" : "lz4 data error " + std::to_string(rc);
    break;
  }
  roslz4_decompressEnd(&s);
  if (!why.empty()) return why;
  why = size_problem(produced, size, longer);
  out.resize(produced);
  return why;
}

/// The check of check_bag_structure() over `f`; `path` names the bag in errors.
DamagedMessages check_structure(CheckedFile& f, const std::string& path) {
  const auto fail = [&](const std::string& why) -> std::runtime_error {
    return std::runtime_error("ROS bag '" + path + "' cannot be opened: " + why);
  };
  if (!f.ok()) throw fail("the file cannot be read");
  char magic[13];
  if (!f.read(0, magic, 13) || std::memcmp(magic, "#ROSBAG V2.0\n", 13) != 0) {
    throw fail("not a ROS bag of format 2.0");
  }
  Record head;
  std::string why = read_record(f, 13, f.size(), head);
  if (!why.empty() || head.op() != 0x03 || !head.has("index_pos", 8) ||
      !head.has("conn_count", 4) || !head.has("chunk_count", 4)) {
    throw fail("damaged file header" + (why.empty() ? "" : ": " + why));
  }
  if (head.fields.count("encryptor")) {
    // librosbag would load the named plugin (pluginlib) and decrypt with GPG keys.
    throw fail("encrypted bags (encryptor '" + escape_bytes(head.fields.at("encryptor")) +
               "') are not supported");
  }
  const auto index_pos = head.get<std::uint64_t>("index_pos");
  const auto conn_count = head.get<std::uint32_t>("conn_count");
  const auto chunk_count = head.get<std::uint32_t>("chunk_count");
  if (index_pos == 0 || index_pos >= f.size()) {
    throw fail(
        "the index is missing (truncated or unfinished bag; `rosbag reindex` may repair it)");
  }
  std::map<std::uint32_t, std::string> topics;
  std::uint64_t pos = index_pos;
  for (std::uint32_t i = 0; i < conn_count; ++i) {
    Record c;
    why = read_record(f, pos, f.size(), c);
    if (!why.empty() || c.op() != 0x07 || !c.has("conn", 4) || !c.fields.count("topic")) {
      throw fail("damaged connection record " + std::to_string(i) +
                 (why.empty() ? "" : ": " + why));
    }
    std::string conn_header(c.data_len, '\0');  // the connection header: fields too
    if (!f.read(c.data_pos, conn_header.data(), c.data_len) ||
        !parse_fields(conn_header, nullptr).empty()) {
      throw fail("damaged connection header " + std::to_string(i));
    }
    topics[c.get<std::uint32_t>("conn")] = c.fields.at("topic");
    pos = c.end;
  }
  struct ChunkRef {
    std::uint64_t pos;
    std::uint32_t connections;
  };
  std::vector<ChunkRef> chunks;
  for (std::uint32_t i = 0; i < chunk_count; ++i) {
    Record ci;
    why = read_record(f, pos, f.size(), ci);
    if (!why.empty() || ci.op() != 0x06 || !ci.has("chunk_pos", 8) || !ci.has("count", 4) ||
        !ci.has("ver", 4) || ci.get<std::uint32_t>("ver") != 1 ||
        ci.data_len != 8ull * ci.get<std::uint32_t>("count")) {
      throw fail("damaged chunk info record " + std::to_string(i) +
                 (why.empty() ? "" : ": " + why));
    }
    chunks.push_back({ci.get<std::uint64_t>("chunk_pos"), ci.get<std::uint32_t>("count")});
    pos = ci.end;
  }
  DamagedMessages damaged;
  for (std::size_t k = 0; k < chunks.size(); ++k) {
    const std::string where =
        "chunk " + std::to_string(k) + " at byte " + std::to_string(chunks[k].pos);
    Record chunk;
    why = read_record(f, chunks[k].pos, index_pos, chunk);
    if (!why.empty() || chunk.op() != 0x05 || !chunk.has("size", 4) ||
        !chunk.fields.count("compression")) {
      throw fail("damaged " + where + (why.empty() ? "" : ": " + why));
    }
    const std::string compression = chunk.fields.at("compression");
    const auto size = chunk.get<std::uint32_t>("size");  // uncompressed
    const bool plain = compression == "none";
    if (plain && size != chunk.data_len) {
      throw fail(where + ": size " + std::to_string(size) + " ≠ data length " +
                 std::to_string(chunk.data_len));
    }
    if (!plain && compression != "bz2" && compression != "lz4") {
      throw fail(where + ": unknown compression '" + escape_bytes(compression) + "'");
    }
    if (!plain && size > kMaxChunkSize) {
      throw fail(where + ": size field " + std::to_string(size) + " (uncompressed " + compression +
                 " chunk) is beyond the reader's limit of " + std::to_string(kMaxChunkSize) +
                 " bytes");
    }
    pos = chunk.end;
    // The chunk's records as librosbag will see them, read (and decompressed) once: every
    // message record an index entry points to is checked in them.
    std::string data(chunk.data_len, '\0');
    if (!f.read(chunk.data_pos, data.data(), data.size())) throw fail(where + " unreadable");
    if (!plain) {
      std::string packed;
      packed.swap(data);
      why = compression == "bz2" ? decompress_bz2(packed, size, data)
                                 : decompress_lz4(packed, size, data);
      if (!why.empty()) throw fail(where + " (" + compression + "): " + why);
    }
    for (std::uint32_t c = 0; c < chunks[k].connections; ++c) {
      Record ix;
      why = read_record(f, pos, index_pos, ix);
      if (!why.empty() || ix.op() != 0x04 || !ix.has("ver", 4) ||
          ix.get<std::uint32_t>("ver") != 1 || !ix.has("conn", 4) || !ix.has("count", 4) ||
          ix.data_len != 12ull * ix.get<std::uint32_t>("count") ||
          !topics.count(ix.get<std::uint32_t>("conn"))) {
        throw fail("damaged index record after " + where + (why.empty() ? "" : ": " + why));
      }
      const std::string& topic = topics.at(ix.get<std::uint32_t>("conn"));
      std::vector<std::uint8_t> entries(ix.data_len);
      if (!f.read(ix.data_pos, entries.data(), entries.size())) throw fail("index unreadable");
      for (std::size_t e = 0; e < entries.size(); e += 12) {
        std::uint32_t sec, nsec, offset;
        std::memcpy(&sec, entries.data() + e, 4);
        std::memcpy(&nsec, entries.data() + e + 4, 4);
        std::memcpy(&offset, entries.data() + e + 8, 4);
        const long long key = static_cast<long long>(sec) * 1000000000LL + nsec;
        std::string bad;
        if (offset >= size || size - offset < 8) {
          bad = "its index entry points outside " + where;
        } else {
          bad = check_message_record(data, offset);
          if (!bad.empty()) bad = "damaged message record in " + where + ": " + bad;
        }
        if (!bad.empty()) damaged.emplace(std::make_pair(topic, key), bad);
      }
      pos = ix.end;
    }
  }
  return damaged;
}

}  // namespace

DamagedMessages check_bag_structure(const std::string& path) {
  CheckedFile f(path);
  return check_structure(f, path);
}

DamagedMessages check_bag_bytes(std::string_view bytes, const std::string& name) {
  CheckedFile f(bytes);
  return check_structure(f, name);
}

}  // namespace fire_livwo::io_detail
