#include "common/mcap/mcap_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/mcap/crc32.h"

namespace swarm::mcap {
namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian serialization of the spec's primitive types into a byte string.
void PutU8(std::string& out, uint8_t v) { out.push_back(static_cast<char>(v)); }
void PutU16(std::string& out, uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
void PutU64(std::string& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
// String: uint32 byte length, then the bytes.
void PutString(std::string& out, const std::string& s) {
  PutU32(out, static_cast<uint32_t>(s.size()));
  out += s;
}
// Map<string, string>: uint32 byte length of the entries, then key/value strings.
void PutStringMap(std::string& out, const std::map<std::string, std::string>& map) {
  std::string entries;
  for (const auto& [key, value] : map) {
    PutString(entries, key);
    PutString(entries, value);
  }
  PutU32(out, static_cast<uint32_t>(entries.size()));
  out += entries;
}
// Map<uint16, uint64>.
void PutU16U64Map(std::string& out, const std::map<uint16_t, uint64_t>& map) {
  PutU32(out, static_cast<uint32_t>(map.size() * 10));
  for (const auto& [key, value] : map) {
    PutU16(out, key);
    PutU64(out, value);
  }
}
// A record: opcode, uint64 content length, content.
void PutRecord(std::string& out, Opcode opcode, const std::string& content) {
  PutU8(out, opcode);
  PutU64(out, content.size());
  out += content;
}

std::string SchemaRecord(uint16_t id, const std::string& name, const std::string& encoding,
                         const std::string& data) {
  std::string content;
  PutU16(content, id);
  PutString(content, name);
  PutString(content, encoding);
  PutU32(content, static_cast<uint32_t>(data.size()));  // bytes, uint32-prefixed
  content += data;
  std::string record;
  PutRecord(record, kSchema, content);
  return record;
}

std::string ChannelRecord(uint16_t id, uint16_t schema_id, const std::string& topic,
                          const std::string& encoding,
                          const std::map<std::string, std::string>& metadata) {
  std::string content;
  PutU16(content, id);
  PutU16(content, schema_id);
  PutString(content, topic);
  PutString(content, encoding);
  PutStringMap(content, metadata);
  std::string record;
  PutRecord(record, kChannel, content);
  return record;
}

}  // namespace

Writer::~Writer() {
  if (file_ != nullptr) Close();
}

std::string Writer::Open(const std::string& path, const WriterOptions& options) {
  if (file_ != nullptr || position_ != 0) return path + ": an mcap::Writer is used for one file";
  path_ = path;
  options_ = options;
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) return path + ": cannot create: " + std::strerror(errno);
  data_crc_ = 0;
  std::string bytes(kMagic, sizeof(kMagic));
  std::string header;
  PutString(header, options_.profile);
  PutString(header, options_.library);
  PutRecord(bytes, kHeader, header);
  WriteToFile(bytes);
  return error_;
}

uint16_t Writer::AddSchema(const std::string& name, const std::string& encoding,
                           std::string data) {
  const auto id = static_cast<uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, name, encoding, std::move(data)});
  schema_declared_.resize(id + 1u, false);
  return id;
}

uint16_t Writer::AddChannel(uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  channel_declared_.resize(id + 1u, false);
  return id;
}

void Writer::AddMetadata(const std::string& name,
                         const std::map<std::string, std::string>& metadata) {
  if (file_ == nullptr) return;
  FlushChunk();  // metadata lives in the data section, outside chunks
  std::string content;
  PutString(content, name);
  PutStringMap(content, metadata);
  std::string record;
  PutRecord(record, kMetadata, content);
  metadata_indexes_.push_back({position_, record.size(), name});
  WriteToFile(record);
}

void Writer::EnsureInChunk(uint16_t channel_id) {
  if (channel_declared_[channel_id]) return;
  const Channel& channel = channels_[channel_id - 1u];
  if (channel.schema_id != 0 && !schema_declared_[channel.schema_id]) {
    const Schema& schema = schemas_[channel.schema_id - 1u];
    chunk_ += SchemaRecord(schema.id, schema.name, schema.encoding, schema.data);
    schema_declared_[channel.schema_id] = true;
  }
  chunk_ += ChannelRecord(channel.id, channel.schema_id, channel.topic, channel.message_encoding,
                          channel.metadata);
  channel_declared_[channel_id] = true;
}

void Writer::Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                   const void* data, size_t size) {
  if (file_ == nullptr) return;
  if (channel_id == 0 || channel_id > channels_.size()) {
    Fail("message on unknown channel " + std::to_string(channel_id));
    return;
  }
  EnsureInChunk(channel_id);
  uint64_t& count = statistics_.channel_message_counts[channel_id];
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  std::string content;
  content.reserve(22 + size);
  PutU16(content, channel_id);
  PutU32(content, static_cast<uint32_t>(count));  // sequence: per channel, from 0
  PutU64(content, log_time_ns);
  PutU64(content, publish_time_ns);
  content.append(static_cast<const char*>(data), size);
  PutRecord(chunk_, kMessage, content);
  ++count;

  if (!chunk_has_messages_) {
    chunk_start_time_ = chunk_end_time_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  if (statistics_.message_count == 0) {
    statistics_.message_start_time = statistics_.message_end_time = log_time_ns;
  }
  statistics_.message_start_time = std::min(statistics_.message_start_time, log_time_ns);
  statistics_.message_end_time = std::max(statistics_.message_end_time, log_time_ns);
  ++statistics_.message_count;
  if (chunk_.size() >= options_.chunk_size_bytes) FlushChunk();
}

void Writer::FlushChunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{};
  index.start_time = chunk_has_messages_ ? chunk_start_time_ : 0;
  index.end_time = chunk_has_messages_ ? chunk_end_time_ : 0;
  index.offset = position_;
  index.size = chunk_.size();

  std::string bytes;
  bytes.reserve(chunk_.size() + 64);
  std::string head;
  PutU64(head, index.start_time);
  PutU64(head, index.end_time);
  PutU64(head, chunk_.size());                       // uncompressed_size
  PutU32(head, Crc32(chunk_.data(), chunk_.size()));  // uncompressed_crc
  PutString(head, "");                               // compression: none
  PutU64(head, chunk_.size());                       // records, uint64-prefixed
  PutU8(bytes, kChunk);
  PutU64(bytes, head.size() + chunk_.size());
  bytes += head;
  bytes += chunk_;
  index.length = bytes.size();

  // One Message Index record per channel in the chunk, entries in log-time order.
  uint64_t offset = position_ + bytes.size();
  const uint64_t indexes_start = offset;
  for (auto& [channel_id, entries] : chunk_message_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string content;
    PutU16(content, channel_id);
    PutU32(content, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, record_offset] : entries) {
      PutU64(content, time);
      PutU64(content, record_offset);
    }
    index.message_index_offsets[channel_id] = offset;
    const size_t before = bytes.size();
    PutRecord(bytes, kMessageIndex, content);
    offset += bytes.size() - before;
  }
  index.message_index_length = offset - indexes_start;
  WriteToFile(bytes);
  if (file_ != nullptr && std::fflush(file_) != 0) Fail(std::string("flush: ") + std::strerror(errno));

  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  chunk_.clear();
  chunk_message_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::WriteToFile(const std::string& bytes) {
  if (file_ == nullptr || !error_.empty()) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    Fail(std::string("write: ") + std::strerror(errno));
    return;
  }
  data_crc_ = Crc32Update(data_crc_, bytes.data(), bytes.size());
  position_ += bytes.size();
}

void Writer::Fail(const std::string& what) {
  if (error_.empty()) error_ = path_ + ": " + what;
}

std::string Writer::Close() {
  if (file_ == nullptr) return error_;
  FlushChunk();

  // Data End closes the data section; its CRC covers every byte before it.
  std::string data_end;
  PutU32(data_end, data_crc_);
  std::string bytes;
  PutRecord(bytes, kDataEnd, data_end);
  WriteToFile(bytes);

  // Summary section, grouped by record kind; each group gets a Summary Offset record.
  const uint64_t summary_start = position_;
  std::string summary;
  std::vector<std::pair<Opcode, std::pair<uint64_t, uint64_t>>> groups;
  const auto begin_group = [&] { return summary.size(); };
  const auto end_group = [&](Opcode opcode, size_t start) {
    if (summary.size() > start) {
      groups.push_back({opcode, {summary_start + start, summary.size() - start}});
    }
  };
  size_t start = begin_group();
  for (const Schema& schema : schemas_) {
    summary += SchemaRecord(schema.id, schema.name, schema.encoding, schema.data);
  }
  end_group(kSchema, start);
  start = begin_group();
  for (const Channel& channel : channels_) {
    summary += ChannelRecord(channel.id, channel.schema_id, channel.topic,
                             channel.message_encoding, channel.metadata);
  }
  end_group(kChannel, start);
  start = begin_group();
  {
    std::string content;
    PutU64(content, statistics_.message_count);
    PutU16(content, static_cast<uint16_t>(schemas_.size()));
    PutU32(content, static_cast<uint32_t>(channels_.size()));
    PutU32(content, 0);  // attachment_count
    PutU32(content, static_cast<uint32_t>(metadata_indexes_.size()));
    PutU32(content, statistics_.chunk_count);
    PutU64(content, statistics_.message_start_time);
    PutU64(content, statistics_.message_end_time);
    PutU16U64Map(content, statistics_.channel_message_counts);
    PutRecord(summary, kStatistics, content);
  }
  end_group(kStatistics, start);
  start = begin_group();
  for (const ChunkIndex& index : chunk_indexes_) {
    std::string content;
    PutU64(content, index.start_time);
    PutU64(content, index.end_time);
    PutU64(content, index.offset);
    PutU64(content, index.length);
    PutU16U64Map(content, index.message_index_offsets);
    PutU64(content, index.message_index_length);
    PutString(content, "");  // compression
    PutU64(content, index.size);  // compressed_size (= uncompressed: none)
    PutU64(content, index.size);  // uncompressed_size
    PutRecord(summary, kChunkIndex, content);
  }
  end_group(kChunkIndex, start);
  start = begin_group();
  for (const MetadataIndex& index : metadata_indexes_) {
    std::string content;
    PutU64(content, index.offset);
    PutU64(content, index.length);
    PutString(content, index.name);
    PutRecord(summary, kMetadataIndex, content);
  }
  end_group(kMetadataIndex, start);

  const uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [opcode, range] : groups) {
    std::string content;
    PutU8(content, opcode);
    PutU64(content, range.first);
    PutU64(content, range.second);
    PutRecord(summary, kSummaryOffset, content);
  }
  // Footer: the CRC runs from the summary's start through summary_offset_start.
  PutU8(summary, kFooter);
  PutU64(summary, 8 + 8 + 4);
  PutU64(summary, summary_start);
  PutU64(summary, summary_offset_start);
  PutU32(summary, Crc32(summary.data(), summary.size()));
  summary.append(kMagic, sizeof(kMagic));
  WriteToFile(summary);

  if (std::fclose(file_) != 0) Fail(std::string("close: ") + std::strerror(errno));
  file_ = nullptr;
  return error_;
}

}  // namespace swarm::mcap
