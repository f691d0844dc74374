#include "BagStructure.hpp"

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <vector>

namespace dor::bag {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
// No record or connection header of a real bag comes near this; a corrupt length would make
// rosbag (and this check) allocate what it claims.
constexpr std::uint64_t kMaxHeaderBytes = 64u << 20;
// rosbag writes chunks of 768 KiB unless told otherwise; this leaves room for any setting.
constexpr std::uint64_t kMaxChunkBytes = 1u << 30;
constexpr std::uint64_t kIndexEntryBytes = 12;     // time (sec, nsec), offset in the chunk
constexpr std::uint64_t kChunkInfoEntryBytes = 8;  // connection, message count

enum Op : int {
  kMessageData = 2,
  kFileHeader = 3,
  kIndexData = 4,
  kChunk = 5,
  kChunkInfo = 6,
  kConnection = 7
};

std::uint64_t littleEndian(const char* bytes, int count) {
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i) value |= std::uint64_t(static_cast<unsigned char>(bytes[i])) << (8 * i);
  return value;
}

using Fields = std::map<std::string, std::string, std::less<>>;

// The fields of a header as ros::Header::parse reads them (a later field of the same name wins),
// or what is wrong with them.
std::string parseFields(const std::string& header, Fields& fields) {
  std::size_t at = 0;
  while (at < header.size()) {
    if (header.size() - at < 4) return "a field's length is cut off";
    const std::uint64_t length = littleEndian(header.data() + at, 4);
    at += 4;
    if (length > header.size() - at)
      return "a field claims " + std::to_string(length) + " bytes, the header has " +
             std::to_string(header.size() - at) + " left";
    const std::string_view field(header.data() + at, length);
    const auto equals = field.find('=');
    if (equals == std::string_view::npos) return "a field has no '='";
    fields.insert_or_assign(std::string(field.substr(0, equals)), std::string(field.substr(equals + 1)));
    at += length;
  }
  return {};
}

// Where records are read from: the file, or a chunk decompressed in memory.
class Bytes {
 public:
  virtual ~Bytes() = default;
  virtual void read(std::uint64_t at, std::size_t count, char* out) = 0;
};

class FileBytes final : public Bytes {
 public:
  explicit FileBytes(std::ifstream& in) : in_(in) {}
  void read(std::uint64_t at, std::size_t count, char* out) override {
    in_.clear();
    in_.seekg(static_cast<std::streamoff>(at));
    if (!in_.read(out, static_cast<std::streamsize>(count)))
      throw std::runtime_error("cannot read " + std::to_string(count) + " bytes at byte " +
                               std::to_string(at));
  }

 private:
  std::ifstream& in_;
};

class MemoryBytes final : public Bytes {
 public:
  explicit MemoryBytes(std::vector<char> data) : data_(std::move(data)) {}
  void read(std::uint64_t at, std::size_t count, char* out) override {
    std::memcpy(out, data_.data() + at, count);
  }

 private:
  std::vector<char> data_;
};

struct Record {
  std::uint64_t at = 0;  // of its header length, in the file or in its chunk
  Fields fields;
  int op = -1;  // -1: no op field of one byte
  std::uint64_t dataAt = 0;
  std::uint64_t dataSize = 0;
};

// Records of `bytes` in [begin, end); `where` names the container ("the file", "the chunk at byte N").
struct Span {
  Bytes& bytes;
  std::uint64_t begin;
  std::uint64_t end;
  std::string where;
};

class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  void check() {
    std::ifstream in(file_, std::ios::binary);
    std::error_code error;
    const std::uint64_t size = std::filesystem::file_size(file_, error);
    if (!in || error) fail("cannot open it");
    std::string line(64, '\0');  // a bag's first line names its format
    in.read(line.data(), static_cast<std::streamsize>(line.size()));
    line.resize(static_cast<std::size_t>(in.gcount()));
    if (const auto newline = line.find('\n'); newline != std::string::npos) line.resize(newline + 1);
    if (line != kMagic) {
      if (!line.empty() && line.back() == '\n') line.pop_back();
      for (char& c : line)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
      fail("its first line is '" + line + "', not '#ROSBAG V2.0', the only format DOR reads");
    }
    FileBytes bytes(in);
    walk({bytes, kMagic.size(), size, "the file"}, [&](const Record& r) { topLevel(bytes, r); });
    for (const auto& [chunkAt, infoAt] : chunkInfos_)
      if (!chunkStarts_.count(chunkAt))
        fail("the chunk info at byte " + std::to_string(infoAt) + " points at byte " +
             std::to_string(chunkAt) + ", where no chunk starts");
    if (indexAt_ != 0 && indexAt_ != size && !recordStarts_.count(indexAt_))
      fail("the file header's index_pos " + std::to_string(indexAt_) + " is not where a record starts");
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(file_ + ": not a readable ROS 1 bag (" + problem + ")");
  }

  static std::string place(std::uint64_t at, const Span& span) {
    return "at byte " + std::to_string(at) + (span.where == "the file" ? "" : " of " + span.where);
  }

  std::uint64_t readLength(const Span& span, std::uint64_t at, const char* part, std::uint64_t recordAt) {
    if (span.end - at < 4)
      fail("cut off in the record " + place(recordAt, span) + " (its " + part + " length)");
    char bytes[4];
    span.bytes.read(at, 4, bytes);
    const std::uint64_t length = littleEndian(bytes, 4);
    if (length > span.end - at - 4)
      fail(std::string("a record's ") + part + " " + place(at, span) + " claims " + std::to_string(length) +
           " bytes, " + span.where + " has " + std::to_string(span.end - at - 4) + " left");
    return length;
  }

  template <class Visit>
  void walk(const Span& span, Visit visit) {
    for (std::uint64_t at = span.begin; at < span.end;) {
      Record r;
      r.at = at;
      const std::uint64_t headerSize = readLength(span, at, "header", r.at);
      if (headerSize > kMaxHeaderBytes)
        fail("the header of the record " + place(r.at, span) + " claims " + std::to_string(headerSize) +
             " bytes, more than " + std::to_string(kMaxHeaderBytes));
      std::string header(headerSize, '\0');
      span.bytes.read(at + 4, headerSize, header.data());
      if (const auto problem = parseFields(header, r.fields); !problem.empty())
        fail("the header of the record " + place(r.at, span) + ": " + problem);
      at += 4 + headerSize;
      r.dataSize = readLength(span, at, "data", r.at);
      r.dataAt = at + 4;
      at = r.dataAt + r.dataSize;
      const auto op = r.fields.find("op");
      if (op != r.fields.end() && op->second.size() == 1) r.op = static_cast<unsigned char>(op->second[0]);
      visit(r);
    }
  }

  // A field holding a little-endian integer of `bytes` bytes; 0 when it is missing (rosbag names that).
  std::uint64_t number(const Record& r, const char* name, int bytes) const {
    const auto field = r.fields.find(name);
    if (field == r.fields.end()) return 0;
    if (field->second.size() != static_cast<std::size_t>(bytes))
      fail("the field '" + std::string(name) + "' of the record at byte " + std::to_string(r.at) + " has " +
           std::to_string(field->second.size()) + " bytes, not " + std::to_string(bytes));
    return littleEndian(field->second.data(), bytes);
  }

  std::vector<char> readData(Bytes& bytes, const Record& r, const std::string& what,
                             std::uint64_t limit) const {
    if (r.dataSize > limit)
      fail(what + " claims " + std::to_string(r.dataSize) + " bytes, more than " + std::to_string(limit));
    std::vector<char> data(r.dataSize);
    bytes.read(r.dataAt, data.size(), data.data());
    return data;
  }

  // A connection record's data is a header of its own (topic, type, md5sum, message_definition).
  void checkConnection(Bytes& bytes, const Record& r, const Span& span) {
    const std::string what = "the connection header " + place(r.dataAt, span);
    const auto data = readData(bytes, r, what, kMaxHeaderBytes);
    Fields fields;
    if (const auto problem = parseFields(std::string(data.begin(), data.end()), fields); !problem.empty())
      fail(what + ": " + problem);
  }

  void topLevel(Bytes& bytes, const Record& r) {
    const Span file{bytes, 0, 0, "the file"};
    if (recordStarts_.empty() && r.op != kFileHeader)
      fail("the record at byte " + std::to_string(r.at) + " is not the file header");
    recordStarts_.insert(r.at);
    switch (r.op) {
      case kFileHeader:
        indexAt_ = number(r, "index_pos", 8);
        break;
      case kConnection:
        checkConnection(bytes, r, file);
        break;
      case kChunk:
        checkChunk(bytes, r);
        break;
      case kIndexData:
        checkIndex(bytes, r);
        break;
      case kChunkInfo: {
        number(r, "ver", 4);
        const std::uint64_t count = number(r, "count", 4);
        if (r.dataSize != count * kChunkInfoEntryBytes)
          fail("the chunk info at byte " + std::to_string(r.at) + " lists " + std::to_string(count) +
               " connections in " + std::to_string(r.dataSize) + " bytes");
        chunkInfos_.emplace_back(number(r, "chunk_pos", 8), r.at);
        break;
      }
      default:
        break;  // rosbag skips records it does not know
    }
  }

  void checkChunk(Bytes& file, const Record& chunk) {
    chunkStarts_.insert(chunk.at);
    chunkMessages_.clear();
    chunkAt_ = chunk.at;
    const std::string name = "the chunk at byte " + std::to_string(chunk.at);
    const auto compression = chunk.fields.find("compression");
    const std::string type = compression == chunk.fields.end() ? "" : compression->second;
    const std::uint64_t size = number(chunk, "size", 4);
    const auto inChunk = [&](Span span) {
      walk(span, [&](const Record& r) {
        if (r.op == kMessageData) chunkMessages_.insert(r.at - span.begin);
        if (r.op == kConnection) checkConnection(span.bytes, r, span);
      });
    };
    if (type == "none") {
      if (size != chunk.dataSize)
        fail(name + " is uncompressed but says it holds " + std::to_string(size) + " bytes in " +
             std::to_string(chunk.dataSize));
      inChunk({file, chunk.dataAt, chunk.dataAt + chunk.dataSize, name});
      return;
    }
    if (type != "bz2" && type != "lz4") fail(name + " is compressed as '" + type + "', not none, bz2 or lz4");
    if (size > kMaxChunkBytes)
      fail(name + " claims " + std::to_string(size) + " bytes uncompressed, more than " +
           std::to_string(kMaxChunkBytes));
    auto compressed = readData(file, chunk, name, kMaxChunkBytes);
    std::vector<char> data(size + 1);  // one more, so that data that decompresses longer is seen
    auto decompressed = static_cast<unsigned int>(data.size());
    const bool ok =
        type == "bz2"
            ? BZ2_bzBuffToBuffDecompress(data.data(), &decompressed, compressed.data(),
                                         static_cast<unsigned int>(compressed.size()), 0, 0) == BZ_OK
            : roslz4_buffToBuffDecompress(compressed.data(), static_cast<unsigned int>(compressed.size()),
                                          data.data(), &decompressed) == ROSLZ4_OK;
    if (!ok || decompressed != size)
      fail(name +
           (ok ? " decompresses to " + std::to_string(decompressed) + " bytes, not " + std::to_string(size)
               : " does not decompress as " + type));
    data.resize(size);
    MemoryBytes memory(std::move(data));
    inChunk({memory, 0, size, name});
  }

  // rosbag reads a message wherever an index entry points in the chunk before it.
  void checkIndex(Bytes& file, const Record& r) {
    const std::string name = "the index at byte " + std::to_string(r.at);
    number(r, "ver", 4);
    const std::uint64_t count = number(r, "count", 4);
    if (r.dataSize != count * kIndexEntryBytes)
      fail(name + " lists " + std::to_string(count) + " messages in " + std::to_string(r.dataSize) +
           " bytes");
    if (count == 0) return;
    if (chunkStarts_.empty()) fail(name + " follows no chunk");
    const auto entries = readData(file, r, name, r.dataSize);
    for (std::uint64_t i = 0; i < count; ++i) {
      const std::uint64_t offset = littleEndian(entries.data() + i * kIndexEntryBytes + 8, 4);
      if (!chunkMessages_.count(offset))
        fail(name + " points at byte " + std::to_string(offset) + " of the chunk at byte " +
             std::to_string(chunkAt_) + ", where no message starts");
    }
  }

  std::string file_;
  std::set<std::uint64_t> recordStarts_, chunkStarts_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunkInfos_;  // chunk_pos, where the info is
  std::set<std::uint64_t> chunkMessages_;                            // of the last chunk
  std::uint64_t chunkAt_ = 0;
  std::uint64_t indexAt_ = 0;
};

}  // namespace

void checkBagStructure(const std::string& file) {
  Checker checker(file);
  try {
    checker.check();
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind(file + ": ", 0) == 0) throw;
    throw std::runtime_error(file + ": not a readable ROS 1 bag (" + what + ")");
  }
}

}  // namespace dor::bag
