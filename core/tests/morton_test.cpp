#include "mavex/core/morton.h"

#include <gtest/gtest.h>

#include <random>

namespace mavex {
namespace {

TEST(Morton, InterleavesXLowest) {
  const std::uint64_t origin = MortonEncode({0, 0, 0});
  EXPECT_EQ(MortonEncode({1, 0, 0}) - origin, 1u);
  EXPECT_EQ(MortonEncode({0, 1, 0}) - origin, 2u);
  EXPECT_EQ(MortonEncode({0, 0, 1}) - origin, 4u);
}

TEST(Morton, RoundTripsTheWholeRange) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> coordinate(kMortonMinCoordinate, kMortonMaxCoordinate);
  for (int i = 0; i < 10000; ++i) {
    const Eigen::Vector3i c(coordinate(rng), coordinate(rng), coordinate(rng));
    EXPECT_EQ(MortonDecode(MortonEncode(c)), c);
  }
  const Eigen::Vector3i lo(kMortonMinCoordinate, kMortonMinCoordinate, kMortonMinCoordinate);
  const Eigen::Vector3i hi(kMortonMaxCoordinate, kMortonMaxCoordinate, kMortonMaxCoordinate);
  EXPECT_EQ(MortonEncode(lo), 0u);
  EXPECT_EQ(MortonDecode(MortonEncode(hi)), hi);
}

TEST(Morton, OrdersNegativeBelowPositive) { EXPECT_LT(MortonEncode({-1, -1, -1}), MortonEncode({0, 0, 0})); }

}  // namespace
}  // namespace mavex
