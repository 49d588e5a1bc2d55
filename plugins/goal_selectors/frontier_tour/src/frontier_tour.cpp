// The tour: SolveOpenTour, StartTimes and SelectByTour (frontier_tour.h).
#include "frontier_tour.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <string>

#include "nearest_frontier.h"
#include "travel_yaws.h"

namespace mavex::frontier_tour {

double TourCost(const std::vector<int>& order, const std::vector<double>& from_start,
                const std::vector<std::vector<double>>& between) {
  if (order.empty()) return 0.0;
  double cost = from_start[order[0]];
  for (std::size_t k = 1; k < order.size(); ++k) cost += between[order[k - 1]][order[k]];
  return cost;
}

std::vector<int> SolveOpenTour(const std::vector<double>& from_start, const std::vector<std::vector<double>>& between,
                               int max_passes) {
  const int n = static_cast<int>(from_start.size());
  std::vector<int> order;
  std::vector<bool> visited(n, false);
  for (int step = 0; step < n; ++step) {
    int next = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      if (visited[j]) continue;
      const double c = order.empty() ? from_start[j] : between[order.back()][j];
      if (next < 0 || c < best) next = j, best = c;
    }
    visited[next] = true;
    order.push_back(next);
  }
  // Improvements of the open path start, o_0, ..., o_{n-1}, with e(start, x) = from_start[x] and
  // nothing after the last node: 2-opt (reverse o_i..o_j) and or-opt (move o_i..o_j, up to three
  // nodes, either way round, into another gap), each applied when it shortens the tour.
  const auto e = [&](int x, int y) { return y < 0 ? 0.0 : x < 0 ? from_start[y] : between[x][y]; };
  const auto at = [&](int position) { return position < 0 || position >= n ? -1 : order[position]; };
  for (int pass = 0; pass < max_passes; ++pass) {
    bool improved = false;
    for (int i = 0; i < n - 1; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double before = e(at(i - 1), order[i]) + e(order[j], at(j + 1));
        const double after = e(at(i - 1), order[j]) + e(order[i], at(j + 1));
        if (after < before - 1e-9) {
          std::reverse(order.begin() + i, order.begin() + j + 1);
          improved = true;
        }
      }
    }
    for (int length = 1; length <= 3 && !improved; ++length) {
      for (int i = 0; i + length <= n && !improved; ++i) {
        const int j = i + length - 1;
        const double removed = e(at(i - 1), at(j + 1)) - e(at(i - 1), order[i]) - e(order[j], at(j + 1));
        for (int g = 0; g <= n && !improved; ++g) {
          if (g >= i && g <= j + 1) continue;  // the segment's own gaps
          const int a = at(g - 1), b = at(g);
          for (const bool reversed : {false, true}) {
            const int first = reversed ? order[j] : order[i], last = reversed ? order[i] : order[j];
            const double delta = removed + e(a, first) + e(last, b) - e(a, b);
            if (delta >= -1e-9) continue;
            std::vector<int> segment(order.begin() + i, order.begin() + j + 1);
            if (reversed) std::reverse(segment.begin(), segment.end());
            std::vector<int> rest;
            for (int k = 0; k < n; ++k) {
              if (k == g) rest.insert(rest.end(), segment.begin(), segment.end());
              if (k < i || k > j) rest.push_back(order[k]);
            }
            if (g == n) rest.insert(rest.end(), segment.begin(), segment.end());
            order = std::move(rest);
            improved = true;
            break;
          }
        }
      }
    }
    if (!improved) break;
  }
  return order;
}

std::vector<std::vector<double>> StartTimes(const Map& map, const Pose& start, const std::vector<Cluster>& clusters,
                                            const Vehicle& vehicle, const SamplingRegion& area,
                                            const StartTimeOptions& o) {
  std::vector<Eigen::Vector3d> goals;
  for (const Cluster& c : clusters) {
    for (const Viewpoint& v : c.viewpoints) goals.push_back(v.pose_W.position_W);
  }
  nearest_frontier::WavefrontOptions w;
  // No finer than the voxels: at 0.5 m a 0.25 m lattice held 8 times the points for the same space,
  // and its 20,000 reached about 20 m along the mine's tunnels.
  w.step_m = std::max(o.step_m, map.specs().resolution_m);
  w.radius_m = o.radius_m;
  w.bounds_W = area.bounds_W;
  w.reach_m = 1.5 * w.step_m;
  w.min_z_m = area.min_z_m;
  w.max_z_m = area.max_z_m;
  w.max_elevation_rad = 89.0 * M_PI / 180.0;
  w.min_view_distance_m = 0.0;
  w.max_expanded = o.max_expanded;
  w.lattice_in_band = true;
  std::optional<nearest_frontier::Wavefront> wavefront;
  wavefront.emplace(map, start.position_W, goals, w);
  // A lattice coarser than the voxels can miss a passage the sphere only just fits: once more at
  // a voxel's spacing when it ran out of space with viewpoints unreached.
  const auto unreached = [&] {
    return std::any_of(wavefront->costs().begin(), wavefront->costs().end(),
                       [](double c) { return !std::isfinite(c); });
  };
  if (wavefront->exhausted() && unreached() && w.step_m > map.specs().resolution_m) {
    w.step_m = map.specs().resolution_m;
    wavefront.emplace(map, start.position_W, goals, w);
  }
  const double v_max = vehicle.specs().max_speed_mps;
  std::vector<std::vector<double>> times(clusters.size());
  std::size_t k = 0;
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (const Viewpoint& v : clusters[c].viewpoints) {
      const double straight = vehicle.SegmentTimeS(start, v.pose_W);
      const double cost = wavefront->costs()[k++];
      const double beyond = std::max(straight, wavefront->searched_m() / v_max);
      if (std::isfinite(cost)) {
        times[c].push_back(std::max(cost / v_max, straight));
      } else {
        times[c].push_back(wavefront->exhausted() ? kUnreachedS + beyond : beyond);
      }
    }
  }
  return times;
}

GoalResult SelectByTour(const std::vector<Cluster>& clusters, const GoalRequest& request, PathPlanner& planner,
                        const Vehicle& vehicle, const TourOptions& options, const StopCondition& stop,
                        const std::vector<std::vector<double>>* start_times) {
  GoalResult result;
  if (clusters.empty()) {
    result.status = GoalResult::Status::kExhausted;
    result.message = "no usable frontier block";
    return result;
  }
  const Pose& start = request.current_W;
  // The time from the vehicle to a cluster's viewpoint.
  const auto time_to = [&](std::size_t cluster, std::size_t viewpoint) {
    return start_times ? (*start_times)[cluster][viewpoint]
                       : vehicle.SegmentTimeS(start, clusters[cluster].viewpoints[viewpoint].pose_W);
  };
  std::vector<int> nodes;    // clusters with viewpoints the vehicle can reach
  std::vector<int> primary;  // each one's best such viewpoint: how the tour enters it
  const auto report = [&](std::size_t cluster, const Pose& pose_W, PlanResult::Status status) {
    GoalCandidate c;
    c.pose_W = pose_W;
    c.plan_status = status;
    c.counts_against_block = true;  // no viewpoint sees it: against each of its blocks
    for (const auto& [block, count] : clusters[cluster].members) {
      c.block = block;
      result.candidates.push_back(c);
    }
  };
  int unreachable = 0;
  for (std::size_t i = 0; i < clusters.size(); ++i) {
    if (clusters[i].viewpoints.empty()) {
      report(i, Pose(clusters[i].centre_W, start.yaw_rad), PlanResult::Status::kStopped);  // not planned
      continue;
    }
    std::size_t first = 0;
    while (first < clusters[i].viewpoints.size() && !std::isfinite(time_to(i, first))) ++first;
    if (first == clusters[i].viewpoints.size()) {
      report(i, clusters[i].viewpoints.front().pose_W, PlanResult::Status::kNoPath);
      ++unreachable;
      continue;
    }
    nodes.push_back(static_cast<int>(i));
    primary.push_back(static_cast<int>(first));
  }
  if (nodes.empty()) {
    result.status = GoalResult::Status::kNoReachable;
    result.message = unreachable > 0
                         ? "no way through known free space to a viewpoint of the " + std::to_string(unreachable) +
                               " frontier clusters seen"
                         : "no viewpoint sees any of the " + std::to_string(clusters.size()) + " frontier clusters";
    return result;
  }
  // Moves the nodes for which wait(i) holds (i: their index in `nodes`) to `waiting`, in order.
  std::vector<int> waiting;
  const auto set_aside = [&](const auto& wait) {
    std::vector<int> kept_nodes, kept_primary;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (wait(i)) {
        waiting.push_back(nodes[i]);
        continue;
      }
      kept_nodes.push_back(nodes[i]);
      kept_primary.push_back(primary[i]);
    }
    nodes = std::move(kept_nodes);
    primary = std::move(kept_primary);
  };
  // Small clusters wait while a larger one can be toured: each costs a visit for little frontier.
  std::vector<int> voxels(nodes.size(), 0);
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (const auto& [block, count] : clusters[nodes[i]].members) voxels[i] += count;
  }
  const int least =
      static_cast<int>(std::ceil(options.min_cluster_fraction * *std::max_element(voxels.begin(), voxels.end())));
  set_aside([&](std::size_t i) { return voxels[i] < least; });
  // The tour's heuristics cost O(n^2) a pass, or-opt O(n^3) at worst: far clusters wait (the mine
  // at 700 s: 800 clusters, 83 % of the wall time in SolveOpenTour, 0.6-1.1 s a selection).
  if (static_cast<int>(nodes.size()) > options.max_clusters) {
    std::vector<int> by_time(nodes.size());
    std::iota(by_time.begin(), by_time.end(), 0);
    std::stable_sort(by_time.begin(), by_time.end(),
                     [&](int a, int b) { return time_to(nodes[a], primary[a]) < time_to(nodes[b], primary[b]); });
    std::vector<bool> keep(nodes.size(), false);
    for (int k = 0; k < options.max_clusters; ++k) keep[by_time[k]] = true;
    set_aside([&](std::size_t i) { return !keep[i]; });
  }
  const auto view = [&](int node, int choice) -> const Pose& {
    return clusters[nodes[node]].viewpoints[choice].pose_W;
  };
  const int n = static_cast<int>(nodes.size());
  std::vector<double> from_start(n);
  std::vector<std::vector<double>> between(n, std::vector<double>(n, 0.0));
  for (int a = 0; a < n; ++a) {
    from_start[a] = time_to(nodes[a], primary[a]);
    for (int b = a + 1; b < n; ++b)
      between[a][b] = between[b][a] = vehicle.SegmentTimeS(view(a, primary[a]), view(b, primary[b]));
  }
  const std::vector<int> order = SolveOpenTour(from_start, between);

  // The first clusters' viewpoints chosen together: the shortest way from the vehicle through one
  // viewpoint of each to the next cluster's best (layers of a DAG, in tour order).
  std::vector<int> choice = primary;
  const int layers = std::min(options.refine_clusters, n);
  if (layers > 0) {
    std::vector<std::vector<double>> cost(layers);
    std::vector<std::vector<int>> from(layers);
    for (int l = 0; l < layers; ++l) {
      const int options_here = static_cast<int>(clusters[nodes[order[l]]].viewpoints.size());
      cost[l].assign(options_here, std::numeric_limits<double>::infinity());
      from[l].assign(options_here, -1);
      for (int o = 0; o < options_here; ++o) {
        if (l == 0) {
          cost[l][o] = time_to(nodes[order[l]], o);
          continue;
        }
        for (int p = 0; p < static_cast<int>(cost[l - 1].size()); ++p) {
          const double c = cost[l - 1][p] + vehicle.SegmentTimeS(view(order[l - 1], p), view(order[l], o));
          if (c < cost[l][o]) cost[l][o] = c, from[l][o] = p;
        }
      }
    }
    int best = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    for (int o = 0; o < static_cast<int>(cost[layers - 1].size()); ++o) {
      const double rest =
          layers < n ? vehicle.SegmentTimeS(view(order[layers - 1], o), view(order[layers], primary[order[layers]]))
                     : 0.0;
      if (cost[layers - 1][o] + rest < best_cost) best = o, best_cost = cost[layers - 1][o] + rest;
    }
    for (int l = layers - 1; l >= 0; --l) {
      choice[order[l]] = best;
      best = from[l][best];
    }
  }

  int plans = 0;
  std::size_t rank = 0;
  for (; rank < order.size(); ++rank) {
    if (plans >= options.max_plans || stop.ShouldStop(plans)) break;
    const int node = order[rank];
    const Cluster& cluster = clusters[nodes[node]];
    const Viewpoint& viewpoint = cluster.viewpoints[choice[node]];
    PlanRequest plan_request;
    plan_request.start_W = start;
    plan_request.start_velocity_W = request.velocity_W;
    plan_request.goal_W = viewpoint.pose_W;
    plan_request.allow_partial = true;
    PlanResult plan = planner.Plan(plan_request, stop);
    ++plans;
    GoalCandidate candidate;
    candidate.pose_W = viewpoint.pose_W;
    candidate.plan_status = plan.status;
    candidate.block = cluster.block;
    candidate.gain = viewpoint.sees;
    if (!plan.ok() || plan.path_W.empty()) {
      // Against every block of the cluster, so the mission gives the cluster up as a whole.
      for (const auto& [block, count] : cluster.members) {
        candidate.block = block;
        result.candidates.push_back(candidate);
      }
      continue;
    }
    const VehicleSpecs& specs = vehicle.specs();
    lattice::AssignTravelYaws(plan.path_W, cluster.centre_W,
                              options.spread_turns ? specs.max_yaw_rate_radps / specs.max_speed_mps : 0.0);
    candidate.pose_W = plan.path_W.waypoints_W.back();
    candidate.cost_s = vehicle.PathTimeS(plan.path_W, request.velocity_W);
    candidate.utility = 1.0 / (1.0 + candidate.cost_s);
    result.candidates.push_back(candidate);
    result.status = GoalResult::Status::kFound;
    result.path_W = plan.path_W;
    result.goal_W = plan.path_W.waypoints_W.back();
    result.utility = candidate.utility;
    result.target_block = cluster.block;
    result.message = std::string(ToString(plan.status)) + " path to the tour's cluster " + std::to_string(rank + 1) +
                     " of " + std::to_string(n) + " (tour " + std::to_string(TourCost(order, from_start, between)) +
                     " s)";
    ++rank;
    break;
  }
  for (; rank < order.size(); ++rank) {  // not planned: never counted against their blocks
    GoalCandidate skipped;
    skipped.pose_W = view(order[rank], choice[order[rank]]);
    skipped.plan_status = PlanResult::Status::kStopped;
    skipped.block = clusters[nodes[order[rank]]].block;
    result.candidates.push_back(skipped);
  }
  for (const int cluster : waiting) {
    GoalCandidate later;
    later.pose_W = clusters[cluster].viewpoints.front().pose_W;
    later.plan_status = PlanResult::Status::kStopped;
    later.block = clusters[cluster].block;
    result.candidates.push_back(later);
  }
  if (result.status != GoalResult::Status::kFound) {
    result.status = stop.ShouldStop(plans) ? GoalResult::Status::kStopped : GoalResult::Status::kNoReachable;
    result.message =
        "no path to the first " + std::to_string(plans) + " of the tour's " + std::to_string(n) + " clusters";
  }
  return result;
}

}  // namespace mavex::frontier_tour
