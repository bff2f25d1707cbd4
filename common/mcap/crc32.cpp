#include "common/mcap/crc32.h"

#include <zlib.h>

namespace swarm::mcap {

// Out of line so that zlib.h (and its macros) stays out of the writer's includers.
uint32_t Crc32Update(uint32_t crc, const void* data, size_t size) {
  return static_cast<uint32_t>(crc32_z(crc, static_cast<const Bytef*>(data), size));
}

}  // namespace swarm::mcap
