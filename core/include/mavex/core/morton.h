#pragma once
// Morton (Z-order) codes of block coordinates: the keys of the frontier-block lists, so that
// blocks close in space are close in the list (seed 001 §IV-C samples the list at a stride).
#include <Eigen/Core>
#include <cstdint>

namespace mavex {

/// Coordinates in [-2^20, 2^20) per axis (over 10,000 km at 1 cm voxels in 8^3 blocks).
constexpr int kMortonMinCoordinate = -(1 << 20);
constexpr int kMortonMaxCoordinate = (1 << 20) - 1;

namespace detail {
inline std::uint64_t SpreadBits(std::uint64_t x) {  // 21 bits -> every third bit
  x &= 0x1fffffull;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}
inline std::uint64_t CompactBits(std::uint64_t x) {
  x &= 0x1249249249249249ull;
  x = (x ^ (x >> 2)) & 0x10c30c30c30c30c3ull;
  x = (x ^ (x >> 4)) & 0x100f00f00f00f00full;
  x = (x ^ (x >> 8)) & 0x1f0000ff0000ffull;
  x = (x ^ (x >> 16)) & 0x1f00000000ffffull;
  x = (x ^ (x >> 32)) & 0x1fffffull;
  return x;
}
}  // namespace detail

/// Interleaves x, y, z (x in the lowest bit) after shifting each into [0, 2^21).
/// Coordinates outside [kMortonMinCoordinate, kMortonMaxCoordinate] are a caller bug.
inline std::uint64_t MortonEncode(const Eigen::Vector3i& c) {
  const auto shift = [](int v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) - kMortonMinCoordinate);
  };
  return detail::SpreadBits(shift(c.x())) | detail::SpreadBits(shift(c.y())) << 1 |
         detail::SpreadBits(shift(c.z())) << 2;
}

inline Eigen::Vector3i MortonDecode(std::uint64_t code) {
  const auto unshift = [](std::uint64_t v) {
    return static_cast<int>(static_cast<std::int64_t>(v) + kMortonMinCoordinate);
  };
  return {unshift(detail::CompactBits(code)), unshift(detail::CompactBits(code >> 1)),
          unshift(detail::CompactBits(code >> 2))};
}

}  // namespace mavex
