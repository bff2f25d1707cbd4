#include "common/mcap/mcap_writer.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "common/mcap/crc32.h"

namespace swarm::mcap {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

uint64_t U64At(const std::string& bytes, size_t at) {
  uint64_t value = 0;
  for (int i = 7; i >= 0; --i) value = value << 8 | static_cast<uint8_t>(bytes[at + i]);
  return value;
}
uint32_t U32At(const std::string& bytes, size_t at) {
  uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = value << 8 | static_cast<uint8_t>(bytes[at + i]);
  return value;
}

const std::string kMagic("\x89MCAP0\r\n", 8);

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u);
  EXPECT_EQ(Crc32("", 0), 0u);
}

TEST(Crc32Test, IncrementalEqualsOneShot) {
  std::string data;
  for (int i = 0; i < 1000; ++i) data.push_back(static_cast<char>(i * 7));
  uint32_t crc = Crc32Update(0, data.data(), 3);
  crc = Crc32Update(crc, data.data() + 3, 501);
  crc = Crc32Update(crc, data.data() + 504, data.size() - 504);
  EXPECT_EQ(crc, Crc32(data.data(), data.size()));
  // Bit at a time from the definition, independent of the library.
  uint32_t reference = 0xFFFFFFFFu;
  for (const char byte : data) {
    reference ^= static_cast<uint8_t>(byte);
    for (int bit = 0; bit < 8; ++bit) reference = (reference >> 1) ^ (0xEDB88320u & (0u - (reference & 1u)));
  }
  EXPECT_EQ(crc, ~reference);
}

class WriterTest : public ::testing::Test {
 protected:
  std::string path_ = ::testing::TempDir() + "mcap_writer_test.mcap";
};

TEST_F(WriterTest, WritesMagicsFooterAndValidCrcs) {
  Writer writer;
  WriterOptions options;
  options.chunk_size_bytes = 256;  // several chunks
  ASSERT_EQ(writer.Open(path_, options), "");
  const uint16_t schema = writer.AddSchema("test.Blob", "protobuf", "descriptor");
  const uint16_t a = writer.AddChannel(schema, "/a", "protobuf");
  const uint16_t b = writer.AddChannel(schema, "/b", "protobuf", {{"k", "v"}});
  for (uint64_t t = 0; t < 50; ++t) writer.Write(t % 2 ? a : b, 1000 + t, std::string(40, 'x'));
  writer.AddMetadata("run", {{"mode", "test"}});
  EXPECT_EQ(writer.Close(), "");
  EXPECT_EQ(writer.statistics().message_count, 50u);
  EXPECT_GT(writer.statistics().chunk_count, 3u);
  EXPECT_EQ(writer.statistics().channel_message_counts.at(a), 25u);
  EXPECT_EQ(writer.statistics().message_start_time, 1000u);
  EXPECT_EQ(writer.statistics().message_end_time, 1049u);

  const std::string bytes = ReadAll(path_);
  ASSERT_EQ(bytes.size(), writer.bytes_written());
  EXPECT_EQ(bytes.substr(0, 8), kMagic);
  EXPECT_EQ(bytes.substr(bytes.size() - 8), kMagic);
  const size_t footer = bytes.size() - 8 - 29;
  ASSERT_EQ(bytes[footer], 0x02);
  const uint64_t summary_start = U64At(bytes, footer + 9);
  EXPECT_EQ(U32At(bytes, footer + 25),
            Crc32(bytes.data() + summary_start, footer + 25 - summary_start));
  const size_t data_end = summary_start - 13;
  ASSERT_EQ(bytes[data_end], 0x0F);
  EXPECT_EQ(U32At(bytes, data_end + 9), Crc32(bytes.data(), data_end));
  EXPECT_EQ(bytes[8], 0x01);  // header right after the magic
}

TEST_F(WriterTest, UnknownChannelIsAnError) {
  Writer writer;
  ASSERT_EQ(writer.Open(path_), "");
  writer.Write(7, 0, "x");
  EXPECT_NE(writer.Close().find("unknown channel 7"), std::string::npos);
}

TEST_F(WriterTest, OpenFailsWithTheReason) {
  Writer writer;
  EXPECT_NE(writer.Open("/nonexistent-dir/x.mcap").find("cannot create"), std::string::npos);
}

}  // namespace
}  // namespace swarm::mcap
