#include "grid_search.h"

#include <gtest/gtest.h>

#include <set>

namespace mavex::lattice {
namespace {

TEST(LatticeKey, RoundTripsNegativeIndicesAndLayers) {
  for (const Eigen::Vector3i& i :
       {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(-5, 7, -1), Eigen::Vector3i(200000, -200000, 3)}) {
    for (int layer : {0, 5, 15, 63}) {
      const LatticeKey k = PackKey(i, layer);
      EXPECT_EQ(KeyIndex(k), i);
      EXPECT_EQ(KeyLayer(k), layer);
    }
  }
  EXPECT_NE(PackKey({1, 0, 0}), PackKey({0, 1, 0}));
  EXPECT_TRUE(FitsKey({1000, -1000, 5}));
  EXPECT_FALSE(FitsKey({1 << 20, 0, 0}));
}

// A 2D grid 10 x 10 with a wall at x = 5 except at y = 9: 4-connected, unit costs.
struct Grid {
  bool Blocked(const Eigen::Vector3i& i) const {
    return i.x() < 0 || i.y() < 0 || i.x() >= 10 || i.y() >= 10 || (i.x() == 5 && i.y() != 9);
  }
  template <class Emit>
  void operator()(LatticeKey key, const Emit& emit) const {
    const Eigen::Vector3i i = KeyIndex(key);
    for (const Eigen::Vector3i& d :
         {Eigen::Vector3i(1, 0, 0), Eigen::Vector3i(-1, 0, 0), Eigen::Vector3i(0, 1, 0), Eigen::Vector3i(0, -1, 0)}) {
      if (!Blocked(i + d)) emit(PackKey(i + d), 1.0);
    }
  }
};

double Solve(BestFirstSearch& search, LatticeKey goal) {
  search.AddStart(PackKey({0, 0, 0}), 0.0);
  while (const auto s = search.Next(Grid{})) {
    if (s->key == goal) return s->cost;
  }
  return -1.0;
}

TEST(BestFirstSearch, DijkstraAndAStarFindTheShortestPathAroundAWall) {
  const LatticeKey goal = PackKey({9, 0, 0});
  BestFirstSearch dijkstra;
  EXPECT_DOUBLE_EQ(Solve(dijkstra, goal), 9.0 + 9.0 + 9.0);  // up to y = 9, across, down
  BestFirstSearch astar([&](LatticeKey k) { return (KeyIndex(k) - Eigen::Vector3i(9, 0, 0)).cwiseAbs().sum(); });
  EXPECT_DOUBLE_EQ(Solve(astar, goal), 27.0);
  EXPECT_LT(astar.settled(), dijkstra.settled());
  const std::vector<LatticeKey> path = astar.PathTo(goal);
  ASSERT_EQ(path.size(), 28u);
  EXPECT_EQ(KeyIndex(path.front()), Eigen::Vector3i(0, 0, 0));
  for (std::size_t i = 1; i < path.size(); ++i) {
    EXPECT_EQ((KeyIndex(path[i]) - KeyIndex(path[i - 1])).cwiseAbs().sum(), 1);
    EXPECT_FALSE(Grid{}.Blocked(KeyIndex(path[i])));
  }
}

TEST(BestFirstSearch, SettlesInOrderOfCostAndIsDeterministic) {
  auto run = [] {
    BestFirstSearch search;
    search.AddStart(PackKey({0, 0, 0}), 0.0);
    std::vector<LatticeKey> order;
    double last = 0.0;
    while (const auto s = search.Next(Grid{})) {
      EXPECT_GE(s->cost, last);
      last = s->cost;
      order.push_back(s->key);
    }
    return order;
  };
  const std::vector<LatticeKey> a = run();
  EXPECT_EQ(a.size(), 91u);  // every cell but the wall's nine
  EXPECT_EQ(a, run());
}

TEST(ShortcutPath, JumpsToTheFarthestPointInSight) {
  const std::vector<int> points{0, 1, 2, 3, 4, 5, 6};
  const auto free = [](int a, int b) { return b - a <= 3; };  // sight reaches three points on
  EXPECT_EQ(ShortcutPath(points, free), (std::vector<int>{0, 3, 6}));
  EXPECT_EQ(ShortcutPath(points, free, 2), (std::vector<int>{0, 2, 4, 6}));
  EXPECT_EQ(ShortcutPath(points, free, 0, true), (std::vector<int>{0, 1, 4, 6}));
  EXPECT_EQ(ShortcutPath(std::vector<int>{0, 1}, free), (std::vector<int>{0, 1}));
}

}  // namespace
}  // namespace mavex::lattice
