#pragma once
// Little-endian field access for the wire codecs: explicit byte shifts, so the layout does not
// depend on the host's byte order or alignment.

#include <bit>
#include <cstdint>

namespace furrow::udp::wire {

inline void put_u16(std::uint8_t* at, std::uint16_t value) noexcept {
  at[0] = static_cast<std::uint8_t>(value);
  at[1] = static_cast<std::uint8_t>(value >> 8);
}

inline void put_u32(std::uint8_t* at, std::uint32_t value) noexcept {
  for (int i = 0; i < 4; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

inline void put_u64(std::uint8_t* at, std::uint64_t value) noexcept {
  for (int i = 0; i < 8; ++i) at[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

inline void put_f64(std::uint8_t* at, double value) noexcept {
  put_u64(at, std::bit_cast<std::uint64_t>(value));
}

inline std::uint16_t get_u16(const std::uint8_t* at) noexcept {
  return static_cast<std::uint16_t>(at[0] | (at[1] << 8));
}

inline std::uint32_t get_u32(const std::uint8_t* at) noexcept {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(at[i]) << (8 * i);
  return value;
}

inline std::uint64_t get_u64(const std::uint8_t* at) noexcept {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) value |= static_cast<std::uint64_t>(at[i]) << (8 * i);
  return value;
}

inline double get_f64(const std::uint8_t* at) noexcept {
  return std::bit_cast<double>(get_u64(at));
}

}  // namespace furrow::udp::wire
