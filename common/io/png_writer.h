#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace swarm::io {

// Encodes an 8-bit grayscale image, row-major with row 0 at the top, as a PNG (libpng,
// deflate-compressed, tagged sRGB). Returns an empty vector unless `width`, `height` > 0 and
// pixels.size() == width * height.
std::vector<uint8_t> EncodeGrayscalePng(int width, int height, std::span<const uint8_t> pixels);

// Writes EncodeGrayscalePng(...) to `path`. On failure returns false and, if `error` is not
// null, sets it to a reason that names the path.
bool WriteGrayscalePng(const std::string& path, int width, int height,
                       std::span<const uint8_t> pixels, std::string* error);

}  // namespace swarm::io
