#include "common/io/png_writer.h"

#include <png.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>

namespace swarm::io {

std::vector<uint8_t> EncodeGrayscalePng(int width, int height, std::span<const uint8_t> pixels) {
  if (width <= 0 || height <= 0) return {};
  const std::size_t row_bytes = static_cast<std::size_t>(width);
  if (pixels.size() / row_bytes != static_cast<std::size_t>(height) ||
      pixels.size() % row_bytes != 0) {
    return {};
  }
  // libpng's simplified API: it reports errors through `image.message` (no setjmp here).
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  // First call sizes the output, the second writes it.
  if (png_image_write_get_memory_size(image, size, 0, pixels.data(), 0, nullptr) == 0) {
    png_image_free(&image);
    return {};
  }
  std::vector<uint8_t> png(size);
  if (png_image_write_to_memory(&image, png.data(), &size, 0, pixels.data(), 0, nullptr) == 0) {
    png_image_free(&image);
    return {};
  }
  png.resize(size);
  return png;
}

bool WriteGrayscalePng(const std::string& path, int width, int height,
                       std::span<const uint8_t> pixels, std::string* error) {
  const std::vector<uint8_t> png = EncodeGrayscalePng(width, height, pixels);
  if (png.empty()) {
    if (error != nullptr) {
      *error = "cannot encode " + path + ": image is " + std::to_string(width) + " x " +
               std::to_string(height) + " but " + std::to_string(pixels.size()) +
               " pixels were given (need width, height > 0 and width * height pixels)";
    }
    return false;
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    if (error != nullptr) {
      *error = "cannot open " + path + " for writing: " + std::strerror(errno) +
               " (does the directory exist?)";
    }
    return false;
  }
  file.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  file.close();
  if (!file) {
    if (error != nullptr) *error = "write to " + path + " failed (disk full?)";
    return false;
  }
  return true;
}

}  // namespace swarm::io
