#include "coverage_path.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "orienteering.h"

namespace mavex::lattice {
namespace {

using Status = PlanResult::Status;
double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

CoveragePlanner::CoveragePlanner(const LatticeCoverageConfig& config, const LatticeSetup& setup, const Vehicle& vehicle,
                                 const Map& map, Utility& utility, std::uint64_t seed)
    : config_(config),
      vehicle_(vehicle),
      utility_(utility),
      lattice_(setup, vehicle),
      collision_(lattice_, map),
      rng_(seed) {}

// Dijkstra backwards: the least flight time from each state to `goal` (predecessors by the
// primitives that lead into a state), up to `bound` s.
std::unordered_map<LatticeKey, double> CoveragePlanner::CostsTo(const LatticeState& goal, double bound,
                                                                const StopCondition& stop) {
  BestFirstSearch search;
  search.AddStart(goal.key(), 0.0);
  std::unordered_map<LatticeKey, double> to;
  while (const auto s = search.Pop()) {
    if (s->cost > bound || static_cast<std::int64_t>(search.settled()) >= config_.max_states) break;
    if ((search.settled() & 1023) == 0 && stop.ShouldStop(static_cast<std::int64_t>(search.settled()))) break;
    to.emplace(s->key, s->cost);
    search.Expand(*s, [&](LatticeKey key, const auto& emit) {
      const LatticeState here = LatticeState::FromKey(key);
      for (const Primitive& p : lattice_.Primitives(here.heading)) {
        if (p.step == Eigen::Vector3i::Zero()) {  // a turn here came from the heading it leads to (turns are symmetric)
          emit(PackKey(here.index, p.to_heading), p.cost_s);
          continue;
        }
        const Eigen::Vector3i from = here.index - p.step;  // moves keep the heading
        if (!collision_.IsStateFree(from)) continue;
        if (const std::optional<double> cost = collision_.MoveCost(from, p)) emit(PackKey(from, here.heading), *cost);
      }
    });
  }
  return to;
}

// The shortest lattice path from a state's pose to a state (A*), or none.
std::optional<Path> CoveragePlanner::Segment(const Pose& from_W, const LatticeState& to, const StopCondition& stop) {
  LatticeSearch search(lattice_, collision_, vehicle_, from_W, TimeToHeuristic(lattice_, vehicle_, to));
  while (const auto s = search.Next()) {
    if (s->key == to.key()) return search.PathTo(s->key);
    if (static_cast<std::int64_t>(search.search().settled()) >= config_.max_states || stop.ShouldStop(0)) break;
  }
  return std::nullopt;
}

PlanResult CoveragePlanner::Plan(const PlanRequest& request, const StopCondition& stop) {
  const auto start_time = std::chrono::steady_clock::now();
  collision_.Reset();
  PlanResult result;
  const int heading = NearestHeading(request.goal_W.yaw_rad);
  const std::optional<Eigen::Vector3i> at = collision_.FreeStateAt(request.goal_W.position_W);
  if (!at) {
    result.status = Status::kGoalBlocked;
    result.message = lattice_.InLattice(lattice_.Nearest(request.goal_W.position_W))
                         ? "the goal's lattice state is not free"
                         : "the goal is off the lattice (bounds, levels)";
    return result;
  }
  const LatticeState goal{*at, heading};

  // Forward: l(a, s) for every state up to the budget, l_min when the goal settles.
  LatticeSearch forward(lattice_, collision_, vehicle_, request.start_W);
  if (!forward.started()) {
    result.status = Status::kStartBlocked;
    result.message = "no free lattice state joins the start";
    return result;
  }
  double l_min = -1.0, budget = std::numeric_limits<double>::infinity();
  while (const auto s = forward.Next()) {
    if (s->cost > budget) break;
    const auto settled = static_cast<std::int64_t>(forward.search().settled());
    if (settled >= config_.max_states) break;
    if ((settled & 1023) == 0 && stop.ShouldStop(settled)) {
      result.status = Status::kStopped;
      result.message = "stopped after " + std::to_string(settled) + " states";
      return result;
    }
    if (s->key == goal.key()) {
      l_min = s->cost;
      budget = std::isfinite(request.length_budget_m) ? request.length_budget_m / vehicle_.specs().max_speed_mps
                                                      : config_.kappa * l_min;
    }
  }
  if (l_min < 0.0) {
    result.status = Status::kNoPath;
    result.message = "no lattice path (" + std::to_string(forward.search().settled()) + " states settled)";
    return result;
  }
  const Path shortest = forward.PathTo(goal.key());
  if (budget < l_min)
    return Finish(
        shortest, request.goal_W, 0.0,
        "the budget " + FormatNumber(budget) + " s is below l_min " + FormatNumber(l_min) + " s: the shortest path",
        start_time);

  // The ellipse l(a, s) + l(s, b) <= B, less the goal, drawn without replacement.
  const std::unordered_map<LatticeKey, double> to = CostsTo(goal, budget, stop);
  const BestFirstSearch& from = forward.search();  // l(a, s): final for the settled states
  std::vector<LatticeKey> ellipse;
  for (const auto& [key, h] : to) {
    if (key != goal.key() && from.IsSettled(key) && from.Cost(key) + h <= budget) ellipse.push_back(key);
  }
  std::sort(ellipse.begin(), ellipse.end());
  for (std::size_t i = 0; i < ellipse.size() && static_cast<int>(i) < config_.samples; ++i) {
    std::swap(ellipse[i], ellipse[i + std::uniform_int_distribution<std::size_t>(0, ellipse.size() - 1 - i)(rng_)]);
  }
  ellipse.resize(std::min<std::size_t>(ellipse.size(), static_cast<std::size_t>(config_.samples)));
  if (ellipse.empty())
    return Finish(shortest, request.goal_W, 0.0, "no lattice state within the budget's ellipse: the shortest path",
                  start_time);

  // Weights: C(s_i | s_1 .. s_{i-1}), the modular surrogate.
  Utility& objective = request.objective && request.objective->specs().marginal ? *request.objective : utility_;
  const int n = static_cast<int>(ellipse.size()) + 2;
  OrienteeringInstance instance;
  instance.weight.assign(n, 0.0);
  instance.cost.assign(n, std::vector<double>(n, budget + 1.0));
  std::vector<Pose> poses, given;
  for (LatticeKey key : ellipse) poses.push_back(collision_.StatePose(LatticeState::FromKey(key)));
  for (int i = 0; i < static_cast<int>(ellipse.size()); ++i) {
    UtilityRequest view;
    view.view_W = poses[i];
    view.given_W = &given;
    instance.weight[i + 1] = objective.Evaluate(view).value;
    given.push_back(poses[i]);
  }
  // Costs: exact from a and to b (the two searches); between drawn states a lower bound (the
  // straight flight and turn, and what the two searches imply), checked when flown below.
  const VehicleSpecs& v = vehicle_.specs();
  instance.cost[0][n - 1] = l_min;
  for (int i = 1; i < n - 1; ++i) {
    const LatticeKey ki = ellipse[i - 1];
    instance.cost[0][i] = from.Cost(ki);
    instance.cost[i][n - 1] = to.at(ki);
    for (int j = 1; j < n - 1; ++j) {
      if (i == j) continue;
      const LatticeKey kj = ellipse[j - 1];
      const double straight = std::max((poses[j - 1].position_W - poses[i - 1].position_W).norm() / v.max_speed_mps,
                                       YawDistance(poses[i - 1].yaw_rad, poses[j - 1].yaw_rad) / v.max_yaw_rate_radps);
      instance.cost[i][j] = std::max({straight, from.Cost(kj) - from.Cost(ki), to.at(ki) - to.at(kj), 0.0});
    }
  }
  instance.budget = budget;
  if (const std::string why = instance.Check(); !why.empty())
    throw std::logic_error("lattice_coverage: a malformed instance: " + why);
  if (config_.record_dir) {
    const std::filesystem::path file =
        std::filesystem::path(*config_.record_dir) / ("instance-" + std::to_string(++recorded_) + ".json");
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << InstanceToJson(instance);
  }
  OrienteeringSolution solution = SolveOrienteeringHeuristic(instance);
  std::string solved = "heuristic";
  if (config_.solver == "cbc") {
    const MipSolution mip =
        SolveOrienteeringMip(instance, solution, MipOptions{config_.cbc_max_nodes, config_.cbc_time_limit_s});
    solution = mip.solution;
    solved = "cbc (bound " + FormatNumber(std::round(mip.bound)) + ", " + std::to_string(mip.nodes) + " nodes" +
             (mip.optimal ? ", optimal)" : ")");
  }

  // Fly it: shortest lattice paths between the route's states; while that is over the budget
  // (the costs between drawn states were bounds), the visit adding least per weight goes.
  while (solution.route.size() > 2) {
    Path path;
    path.waypoints_W.push_back(request.start_W);
    bool flown = true;
    for (std::size_t k = 1; k < solution.route.size() && flown; ++k) {
      const int node = solution.route[k];
      const LatticeState target = node == n - 1 ? goal : LatticeState::FromKey(ellipse[node - 1]);
      const std::optional<Path> leg = Segment(path.waypoints_W.back(), target, stop);
      flown = leg.has_value();
      if (flown) path.waypoints_W.insert(path.waypoints_W.end(), leg->waypoints_W.begin() + 1, leg->waypoints_W.end());
    }
    if (flown && vehicle_.PathTimeS(path) <= budget + 1e-9) {
      return Finish(path, request.goal_W, solution.objective,
                    "through " + std::to_string(solution.route.size() - 2) + " of " + std::to_string(ellipse.size()) +
                        " drawn states by " + solved,
                    start_time);
    }
    std::size_t drop = 1;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t k = 1; k + 1 < solution.route.size(); ++k) {
      const int a = solution.route[k - 1], b = solution.route[k], c = solution.route[k + 1];
      const double saved = instance.cost[a][b] + instance.cost[b][c] - instance.cost[a][c];
      const double per = instance.weight[b] / std::max(saved, 1e-9);
      if (per < least) least = per, drop = k;
    }
    solution.objective -= instance.weight[solution.route[drop]];
    solution.route.erase(solution.route.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  return Finish(shortest, request.goal_W, 0.0, "no drawn state fits the budget when flown: the shortest path",
                start_time);
}

PlanResult CoveragePlanner::Finish(const Path& path, const Pose& goal_W, double objective, const std::string& how,
                                   std::chrono::steady_clock::time_point start) const {
  PlanResult r;
  r.path_W = path;
  r.status = JoinGoal(r.path_W, goal_W, collision_.map(), lattice_.setup().safety_radius_m) ? Status::kFound
                                                                                            : Status::kPartial;
  r.cost_s = vehicle_.PathTimeS(r.path_W);
  r.objective = objective;
  r.message = "coverage path " + how + ": objective " + FormatNumber(std::round(objective)) + " faces, " +
              FormatNumber(std::round(Seconds(start) * 1e4) / 10.0) + " ms";
  return r;
}

}  // namespace mavex::lattice
