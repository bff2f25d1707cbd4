#include "common/io/png_writer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace swarm::io {
namespace {

uint32_t ReadBigEndian32(const std::vector<uint8_t>& bytes, std::size_t at) {
  return (uint32_t{bytes[at]} << 24) | (uint32_t{bytes[at + 1]} << 16) |
         (uint32_t{bytes[at + 2]} << 8) | uint32_t{bytes[at + 3]};
}

// Bit-at-a-time CRC-32 from its definition, independent of the encoder.
uint32_t SlowCrc32(const uint8_t* data, std::size_t size) {
  uint32_t crc = 0xFFFFFFFFU;
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ (0xEDB88320U & (0U - (crc & 1U)));
  }
  return ~crc;
}

struct Chunk {
  std::string type;
  std::vector<uint8_t> data;
};

// Splits a PNG into chunks, checking signature and every CRC on the way.
std::vector<Chunk> ParseChunks(const std::vector<uint8_t>& png) {
  const std::vector<uint8_t> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  EXPECT_GE(png.size(), 8U);
  EXPECT_TRUE(std::equal(signature.begin(), signature.end(), png.begin()));
  std::vector<Chunk> chunks;
  std::size_t at = 8;
  while (at + 12 <= png.size()) {
    const uint32_t length = ReadBigEndian32(png, at);
    EXPECT_LE(at + 12 + length, png.size());
    Chunk chunk;
    chunk.type.assign(png.begin() + static_cast<std::ptrdiff_t>(at + 4),
                      png.begin() + static_cast<std::ptrdiff_t>(at + 8));
    chunk.data.assign(png.begin() + static_cast<std::ptrdiff_t>(at + 8),
                      png.begin() + static_cast<std::ptrdiff_t>(at + 8 + length));
    EXPECT_EQ(ReadBigEndian32(png, at + 8 + length), SlowCrc32(png.data() + at + 4, length + 4))
        << chunk.type;
    chunks.push_back(std::move(chunk));
    at += 12 + length;
  }
  EXPECT_EQ(at, png.size());
  return chunks;
}

// Inflates the image's zlib stream (zlib checks its header and Adler-32 trailer).
std::vector<uint8_t> Inflate(const std::vector<uint8_t>& zlib, std::size_t expected_size) {
  std::vector<uint8_t> out(expected_size + 1);  // one spare byte: a longer stream is caught
  uLongf size = static_cast<uLongf>(out.size());
  const int result = uncompress(out.data(), &size, zlib.data(), static_cast<uLong>(zlib.size()));
  EXPECT_EQ(result, Z_OK) << "zlib stream of " << zlib.size() << " bytes";
  out.resize(result == Z_OK ? size : 0);
  return out;
}

// Undoes PNG's per-row filters (PNG spec 9.2; one byte per pixel, so the left neighbour is one
// byte back). libpng picks a filter per row, so all five types are handled.
std::vector<uint8_t> Unfilter(const std::vector<uint8_t>& raw, uint32_t width, uint32_t height) {
  std::vector<uint8_t> pixels(static_cast<std::size_t>(width) * height);
  for (std::size_t row = 0; row < height; ++row) {
    const uint8_t filter = raw[row * (width + 1)];
    const uint8_t* in = raw.data() + row * (width + 1) + 1;
    uint8_t* out = pixels.data() + row * width;
    const uint8_t* up = row > 0 ? out - width : nullptr;
    for (std::size_t x = 0; x < width; ++x) {
      const int a = x > 0 ? out[x - 1] : 0;
      const int b = up != nullptr ? up[x] : 0;
      const int c = (x > 0 && up != nullptr) ? up[x - 1] : 0;
      int predicted = 0;
      switch (filter) {
        case 0: predicted = 0; break;
        case 1: predicted = a; break;
        case 2: predicted = b; break;
        case 3: predicted = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c;
          const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predicted = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default:
          ADD_FAILURE() << "filter type " << int{filter} << " of row " << row;
          return {};
      }
      out[x] = static_cast<uint8_t>(in[x] + predicted);
    }
  }
  return pixels;
}

// Decodes our own output: IHDR first, consecutive IDATs, IEND last; ancillary chunks (lower-case
// first letter, such as sRGB) may stand between IHDR and the IDATs.
std::vector<uint8_t> Decode(const std::vector<uint8_t>& png, uint32_t* width, uint32_t* height) {
  const std::vector<Chunk> chunks = ParseChunks(png);
  EXPECT_GE(chunks.size(), 3U);
  EXPECT_EQ(chunks.front().type, "IHDR");
  EXPECT_EQ(chunks.back().type, "IEND");
  EXPECT_TRUE(chunks.back().data.empty());
  const std::vector<uint8_t>& ihdr = chunks.front().data;
  EXPECT_EQ(ihdr.size(), 13U);
  *width = ReadBigEndian32(ihdr, 0);
  *height = ReadBigEndian32(ihdr, 4);
  EXPECT_EQ(ihdr[8], 8);   // bit depth
  EXPECT_EQ(ihdr[9], 0);   // grayscale
  EXPECT_EQ(ihdr[10], 0);  // deflate
  EXPECT_EQ(ihdr[11], 0);  // adaptive filtering
  EXPECT_EQ(ihdr[12], 0);  // not interlaced

  std::vector<uint8_t> zlib;
  bool idat_seen = false;
  bool idat_ended = false;
  for (std::size_t i = 1; i + 1 < chunks.size(); ++i) {
    if (chunks[i].type == "IDAT") {
      EXPECT_FALSE(idat_ended) << "IDAT chunks must be consecutive";
      idat_seen = true;
      zlib.insert(zlib.end(), chunks[i].data.begin(), chunks[i].data.end());
    } else {
      EXPECT_TRUE(std::islower(static_cast<unsigned char>(chunks[i].type[0])))
          << "unexpected critical chunk " << chunks[i].type;
      idat_ended = idat_seen;
    }
  }
  EXPECT_TRUE(idat_seen);
  const std::size_t stride = *width + 1;  // filter-type byte, then the row
  const std::vector<uint8_t> raw = Inflate(zlib, static_cast<std::size_t>(*height) * stride);
  EXPECT_EQ(raw.size(), static_cast<std::size_t>(*height) * stride);
  if (raw.size() != static_cast<std::size_t>(*height) * stride) return {};
  return Unfilter(raw, *width, *height);
}

std::vector<uint8_t> Gradient(int width, int height) {
  std::vector<uint8_t> pixels(static_cast<std::size_t>(width) * height);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 7 + i / 13);
  return pixels;
}

TEST(EncodeGrayscalePng, SmallImageRoundTrips) {
  const std::vector<uint8_t> pixels = Gradient(5, 3);
  const std::vector<uint8_t> png = EncodeGrayscalePng(5, 3, pixels);
  ASSERT_FALSE(png.empty());
  uint32_t width = 0, height = 0;
  EXPECT_EQ(Decode(png, &width, &height), pixels);
  EXPECT_EQ(width, 5U);
  EXPECT_EQ(height, 3U);
}

TEST(EncodeGrayscalePng, LargeImageRoundTrips) {
  // 300 x 300 plus filter bytes is 90300 bytes: more than one deflate block and IDAT chunk.
  const std::vector<uint8_t> pixels = Gradient(300, 300);
  const std::vector<uint8_t> png = EncodeGrayscalePng(300, 300, pixels);
  uint32_t width = 0, height = 0;
  EXPECT_EQ(Decode(png, &width, &height), pixels);
  EXPECT_EQ(width, 300U);
}

TEST(EncodeGrayscalePng, RejectsInconsistentSizes) {
  const std::vector<uint8_t> pixels(10, 0);
  EXPECT_TRUE(EncodeGrayscalePng(3, 3, pixels).empty());
  EXPECT_TRUE(EncodeGrayscalePng(0, 10, pixels).empty());
  EXPECT_TRUE(EncodeGrayscalePng(-2, -5, pixels).empty());
  EXPECT_FALSE(EncodeGrayscalePng(2, 5, pixels).empty());
}

TEST(WriteGrayscalePng, WritesTheEncodedBytes) {
  const std::vector<uint8_t> pixels = Gradient(4, 4);
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "swarm_png_writer_test.png";
  std::string error;
  ASSERT_TRUE(WriteGrayscalePng(path.string(), 4, 4, pixels, &error)) << error;
  std::ifstream file(path, std::ios::binary);
  const std::vector<uint8_t> written((std::istreambuf_iterator<char>(file)),
                                     std::istreambuf_iterator<char>());
  EXPECT_EQ(written, EncodeGrayscalePng(4, 4, pixels));
  std::filesystem::remove(path);
}

TEST(WriteGrayscalePng, ReportsWhyItFailed) {
  const std::vector<uint8_t> pixels(4, 0);
  std::string error;
  EXPECT_FALSE(WriteGrayscalePng("/nonexistent_dir/x.png", 2, 2, pixels, &error));
  EXPECT_NE(error.find("/nonexistent_dir/x.png"), std::string::npos);
  error.clear();
  EXPECT_FALSE(WriteGrayscalePng("/tmp/unused.png", 3, 2, pixels, &error));
  EXPECT_NE(error.find("3 x 2"), std::string::npos);
  EXPECT_FALSE(WriteGrayscalePng("/nonexistent_dir/x.png", 2, 2, pixels, nullptr));
}

}  // namespace
}  // namespace swarm::io
