#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace swarm::mcap {

// A small MCAP (https://mcap.dev/spec, major version 0) writer: std only, no compression.
//
// Layout written:
//   Magic Header
//   Data section: [Chunk (Schema | Channel | Message ...) MessageIndex per channel] ...
//                 Metadata ... DataEnd(data_section_crc)
//   Summary:      Schema... Channel... Statistics ChunkIndex... MetadataIndex...
//   Summary offsets: one SummaryOffset per group
//   Footer(summary_start, summary_offset_start, summary_crc) Magic
//
// CRCs: each chunk carries the CRC-32 of its records; DataEnd carries the CRC-32 of every byte
// of the file before the DataEnd record (leading magic and header included); the footer carries
// the CRC-32 from the summary's first byte through the footer's summary_offset_start field.
// A schema and a channel are written into the chunk that holds their first message (so a chunk
// read alone, or a file read as a stream, meets them before their messages) and again in the
// summary. Each finished chunk is flushed to disk, so a process killed mid-run leaves a file
// whose complete chunks are readable by a recovering reader (it has no summary or footer).
struct WriterOptions {
  std::string profile;                     // "" for protobuf/JSON recordings; "ros2" etc.
  std::string library = "greedy-swarm mcap writer";
  size_t chunk_size_bytes = 1 << 20;       // a chunk is closed once its records reach this size
};

struct WriterStatistics {
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;         // ns; 0 while no message was written
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

class Writer {
 public:
  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // closes the file (writing the summary) if still open

  // Creates or truncates `path` and writes magic and header. Returns "" or an error line.
  std::string Open(const std::string& path, const WriterOptions& options = {});
  bool is_open() const { return file_ != nullptr; }

  // Registers a schema; `encoding` e.g. "protobuf", `data` e.g. a serialized
  // FileDescriptorSet. Returns its id (> 0; ids are never reused).
  uint16_t AddSchema(const std::string& name, const std::string& encoding, std::string data);
  // Registers a channel on `schema_id` (0: schemaless). Returns its id (ids start at 1).
  uint16_t AddChannel(uint16_t schema_id, const std::string& topic,
                      const std::string& message_encoding,
                      const std::map<std::string, std::string>& metadata = {});
  // Writes a Metadata record (key-value pairs about the whole recording).
  void AddMetadata(const std::string& name, const std::map<std::string, std::string>& metadata);

  // Writes one message on `channel_id` (returned by AddChannel); times in ns since the
  // recording's epoch. Messages of one channel should come in log-time order (indexes are
  // sorted anyway). No-op when the writer is not open.
  void Write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
             const void* data, size_t size);
  void Write(uint16_t channel_id, uint64_t log_time_ns, const std::string& data) {
    Write(channel_id, log_time_ns, log_time_ns, data.data(), data.size());
  }

  // Closes the open chunk, writes the summary section, footer and magic, and closes the file.
  // Returns "" or the first error met since Open.
  std::string Close();

  const WriterStatistics& statistics() const { return statistics_; }
  uint64_t bytes_written() const { return position_; }

 private:
  struct Schema {
    uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length;
    std::map<uint16_t, uint64_t> message_index_offsets;
    uint64_t message_index_length, size;
  };
  struct MetadataIndex {
    uint64_t offset, length;
    std::string name;
  };

  void WriteToFile(const std::string& bytes);  // updates position_ and the data-section CRC
  void EnsureInChunk(uint16_t channel_id);
  void FlushChunk();
  void Fail(const std::string& what);

  std::FILE* file_ = nullptr;
  std::string path_;
  std::string error_;
  WriterOptions options_;
  uint64_t position_ = 0;
  uint32_t data_crc_ = 0;  // CRC-32 of every byte written so far

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  WriterStatistics statistics_;

  // The open chunk: its records, message index per channel, time range, what it declared.
  std::string chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  uint64_t chunk_start_time_ = 0, chunk_end_time_ = 0;
  bool chunk_has_messages_ = false;
  std::vector<bool> schema_declared_, channel_declared_;  // by id: already written in a chunk
};

}  // namespace swarm::mcap
