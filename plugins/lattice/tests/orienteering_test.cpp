#include "orienteering.h"

#include <gtest/gtest.h>

#include <random>

namespace mavex::lattice {
namespace {

// Points in the plane, Euclidean costs; the two ends apart.
OrienteeringInstance RandomInstance(int n, unsigned seed, double budget_factor) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 10.0), w(0.0, 5.0);
  std::vector<std::pair<double, double>> p(n);
  for (auto& q : p) q = {u(rng), u(rng)};
  p.front() = {0.0, 0.0};
  p.back() = {10.0, 0.0};
  OrienteeringInstance in;
  in.weight.resize(n);
  in.cost.assign(n, std::vector<double>(n, 0.0));
  for (int i = 0; i < n; ++i) {
    in.weight[i] = (i == 0 || i == n - 1) ? 0.0 : w(rng);
    for (int j = 0; j < n; ++j) in.cost[i][j] = std::hypot(p[i].first - p[j].first, p[i].second - p[j].second);
  }
  in.budget = budget_factor * in.cost[0][n - 1];
  return in;
}

TEST(Orienteering, TheHeuristicIsFeasibleAndNearTheOptimumOnSmallInstances) {
  double sum_heuristic = 0.0, sum_exact = 0.0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const OrienteeringInstance in = RandomInstance(9, seed, 1.5);
    ASSERT_EQ(in.Check(), "");
    const OrienteeringSolution h = SolveOrienteeringHeuristic(in), e = SolveOrienteeringExactly(in);
    EXPECT_EQ(h.route.front(), 0);
    EXPECT_EQ(h.route.back(), 8);
    EXPECT_LE(h.cost, in.budget + 1e-9);
    EXPECT_NEAR(h.cost, RouteCost(in, h.route), 1e-9);
    EXPECT_LE(h.objective, e.objective + 1e-9);
    sum_heuristic += h.objective;
    sum_exact += e.objective;
  }
  EXPECT_GE(sum_heuristic, 0.95 * sum_exact);
}

TEST(Orienteering, ATightBudgetGoesStraightAndMalformedInstancesAreNamed) {
  OrienteeringInstance in = RandomInstance(6, 3, 1.0);
  const OrienteeringSolution s = SolveOrienteeringHeuristic(in);
  EXPECT_EQ(s.route, (std::vector<int>{0, 5}));
  EXPECT_EQ(s.objective, 0.0);
  in.budget = 0.5 * in.cost[0][5];
  EXPECT_EQ(in.Check(), "the budget is below the cost of going straight to the end");
  in.budget = 20.0;
  in.cost[2][3] = -1.0;
  EXPECT_EQ(in.Check(), "cost 2,3 is negative or not finite");
  const OrienteeringInstance lone{{0.0}, {{0.0}}, 1.0};
  EXPECT_EQ(lone.Check(), "an instance needs its two ends");
}

TEST(Orienteering, TheMipFindsTheOptimumAndNeverLosesItsWarmStart) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const OrienteeringInstance in = RandomInstance(9, seed, 1.6);
    const OrienteeringSolution h = SolveOrienteeringHeuristic(in), e = SolveOrienteeringExactly(in);
    const MipSolution m = SolveOrienteeringMip(in, h, MipOptions{100000, 30.0});
    EXPECT_TRUE(m.optimal) << seed;
    EXPECT_NEAR(m.solution.objective, e.objective, 1e-6) << seed;
    EXPECT_GE(m.solution.objective, h.objective - 1e-9);
    EXPECT_LE(m.solution.cost, in.budget + 1e-6);
    EXPECT_GE(m.bound, m.solution.objective - 1e-6);
    EXPECT_EQ(m.solution.route.front(), 0);
    EXPECT_EQ(m.solution.route.back(), 8);
  }
  // No node to branch on: the warm start comes back.
  const OrienteeringInstance in = RandomInstance(12, 3, 1.4);
  const OrienteeringSolution h = SolveOrienteeringHeuristic(in);
  const MipSolution m = SolveOrienteeringMip(in, h, MipOptions{0, 30.0});
  EXPECT_GE(m.solution.objective, h.objective - 1e-9);
  EXPECT_LE(m.solution.cost, in.budget + 1e-6);
}

}  // namespace
}  // namespace mavex::lattice
