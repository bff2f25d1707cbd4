#pragma once

#include <cstddef>
#include <cstdint>

namespace swarm::mcap {

// CRC-32 as MCAP uses it (IEEE 802.3: reflected polynomial 0xEDB88320, initial value and final
// XOR 0xFFFFFFFF), computed by zlib's crc32. Incremental: start from 0 and feed each result back
// in; a running value is always the CRC of everything fed so far.
//   uint32_t crc = Crc32Update(0, a, n); crc = Crc32Update(crc, b, m);
uint32_t Crc32Update(uint32_t crc, const void* data, size_t size);
// CRC-32 of `size` bytes at `data`.
inline uint32_t Crc32(const void* data, size_t size) { return Crc32Update(0, data, size); }

}  // namespace swarm::mcap
