#include "orienteering.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace mavex::lattice {

std::string OrienteeringInstance::Check() const {
  const int n = size();
  if (n < 2) return "an instance needs its two ends";
  if (static_cast<int>(cost.size()) != n)
    return "the cost matrix has " + std::to_string(cost.size()) + " rows for " + std::to_string(n) + " nodes";
  for (int i = 0; i < n; ++i) {
    if (static_cast<int>(cost[i].size()) != n)
      return "cost row " + std::to_string(i) + " has " + std::to_string(cost[i].size()) + " entries";
    if (!std::isfinite(weight[i]) || weight[i] < 0.0)
      return "weight " + std::to_string(i) + " is negative or not finite";
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(cost[i][j]) || cost[i][j] < 0.0)
        return "cost " + std::to_string(i) + "," + std::to_string(j) + " is negative or not finite";
    }
  }
  if (!(budget >= cost[0][n - 1])) return "the budget is below the cost of going straight to the end";
  return "";
}

double RouteCost(const OrienteeringInstance& instance, const std::vector<int>& route) {
  double c = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) c += instance.cost[route[i - 1]][route[i]];
  return c;
}

std::string InstanceToJson(const OrienteeringInstance& instance) {
  nlohmann::json j;
  j["weights"] = instance.weight;
  j["costs"] = instance.cost;
  j["budget"] = instance.budget;
  return j.dump() + "\n";
}

OrienteeringInstance InstanceFromJson(const std::string& text, const std::string& source) {
  OrienteeringInstance in;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    in.weight = j.at("weights").get<std::vector<double>>();
    in.cost = j.at("costs").get<std::vector<std::vector<double>>>();
    in.budget = j.at("budget").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(source +
                             ": not an orienteering instance ({\"weights\", \"costs\", \"budget\"}): " + e.what());
  }
  if (const std::string why = in.Check(); !why.empty()) throw std::runtime_error(source + ": " + why);
  return in;
}

namespace {

double Objective(const OrienteeringInstance& instance, const std::vector<int>& route) {
  double w = 0.0;
  for (std::size_t i = 1; i + 1 < route.size(); ++i) w += instance.weight[route[i]];
  return w;
}

// 2-opt: reverse inner segments while one shortens the route (asymmetric costs: the whole route
// is re-costed).
void TwoOpt(const OrienteeringInstance& instance, std::vector<int>& route) {
  double best = RouteCost(instance, route);
  bool improved = true;
  while (improved) {
    improved = false;
    for (std::size_t i = 1; i + 2 < route.size(); ++i) {
      for (std::size_t j = i + 1; j + 1 < route.size(); ++j) {
        std::reverse(route.begin() + static_cast<std::ptrdiff_t>(i),
                     route.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        const double c = RouteCost(instance, route);
        if (c < best - 1e-12) {
          best = c;
          improved = true;
        } else {
          std::reverse(route.begin() + static_cast<std::ptrdiff_t>(i),
                       route.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        }
      }
    }
  }
}

// The cheapest place to insert `node` into the route: the added cost and the position.
std::pair<double, std::size_t> CheapestInsertion(const OrienteeringInstance& instance, const std::vector<int>& route,
                                                 int node) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t at = 1;
  for (std::size_t p = 1; p < route.size(); ++p) {
    const double delta =
        instance.cost[route[p - 1]][node] + instance.cost[node][route[p]] - instance.cost[route[p - 1]][route[p]];
    if (delta < best) best = delta, at = p;
  }
  return {best, at};
}

}  // namespace

OrienteeringSolution SolveOrienteeringHeuristic(const OrienteeringInstance& instance) {
  const int n = instance.size();
  std::vector<int> route{0, n - 1};
  std::vector<char> in(n, 0);
  in[0] = in[n - 1] = 1;
  double cost = RouteCost(instance, route);
  // Insertion by weight per added cost.
  while (true) {
    int pick = -1;
    std::size_t pick_at = 0;
    double pick_ratio = -1.0, pick_delta = 0.0;
    for (int i = 1; i < n - 1; ++i) {
      if (in[i] || instance.weight[i] <= 0.0) continue;
      const auto [delta, at] = CheapestInsertion(instance, route, i);
      if (cost + delta > instance.budget + 1e-9) continue;
      const double ratio = instance.weight[i] / std::max(delta, 1e-9);
      if (ratio > pick_ratio) pick = i, pick_at = at, pick_ratio = ratio, pick_delta = delta;
    }
    if (pick < 0) break;
    route.insert(route.begin() + static_cast<std::ptrdiff_t>(pick_at), pick);
    in[pick] = 1;
    cost += pick_delta;
    TwoOpt(instance, route);
    cost = RouteCost(instance, route);
  }
  // Swaps: a visited node for an unvisited heavier one, where that fits.
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t p = 1; p + 1 < route.size() && !improved; ++p) {
      const int out = route[p];
      std::vector<int> without = route;
      without.erase(without.begin() + static_cast<std::ptrdiff_t>(p));
      const double base = RouteCost(instance, without);
      for (int i = 1; i < n - 1 && !improved; ++i) {
        if (in[i] || instance.weight[i] <= instance.weight[out]) continue;
        const auto [delta, at] = CheapestInsertion(instance, without, i);
        if (base + delta > instance.budget + 1e-9) continue;
        without.insert(without.begin() + static_cast<std::ptrdiff_t>(at), i);
        route = without;
        in[out] = 0;
        in[i] = 1;
        TwoOpt(instance, route);
        improved = true;
      }
    }
  }
  OrienteeringSolution s;
  s.route = route;
  s.cost = RouteCost(instance, route);
  s.objective = Objective(instance, route);
  return s;
}

OrienteeringSolution SolveOrienteeringExactly(const OrienteeringInstance& instance) {
  const int n = instance.size();
  if (n > 9) throw std::invalid_argument("SolveOrienteeringExactly: at most 9 nodes");
  OrienteeringSolution best;
  best.route = {0, n - 1};
  best.cost = RouteCost(instance, best.route);
  std::vector<int> route{0};
  std::vector<char> used(n, 0);
  std::function<void(double)> extend = [&](double cost) {
    route.push_back(n - 1);
    const double total = cost + instance.cost[route[route.size() - 2]][n - 1];
    const double objective = Objective(instance, route);
    if (total <= instance.budget + 1e-9 &&
        (objective > best.objective + 1e-12 || (objective >= best.objective - 1e-12 && total < best.cost - 1e-12))) {
      best.route = route, best.cost = total, best.objective = objective;
    }
    route.pop_back();
    for (int i = 1; i < n - 1; ++i) {
      if (used[i]) continue;
      const double c = cost + instance.cost[route.back()][i];
      if (c > instance.budget + 1e-9) continue;
      used[i] = 1;
      route.push_back(i);
      extend(c);
      route.pop_back();
      used[i] = 0;
    }
  };
  extend(0.0);
  return best;
}

}  // namespace mavex::lattice
