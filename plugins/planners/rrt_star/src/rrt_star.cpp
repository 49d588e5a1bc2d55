#include "rrt_star.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "grid_search.h"
#include "lattice_search.h"

namespace mavex::rrt_star {
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Eigen::Vector3d ToVector(const ob::State* state) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  return Eigen::Vector3d(s->values[0], s->values[1], s->values[2]);
}

void FromVector(const Eigen::Vector3d& p, ob::State* state) {
  auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  for (int i = 0; i < 3; ++i) s->values[i] = p[i];
}

// SplitMix64 step: decorrelates (seed, plan) pairs into 32-bit OMPL seeds (0 is not allowed).
std::uint32_t MixSeed(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<std::uint32_t>(z) | 1u;
}

class Motions final : public ob::MotionValidator {
 public:
  Motions(const ob::SpaceInformationPtr& si, const SphereCollision& collision)
      : ob::MotionValidator(si), collision_(collision) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    return collision_.IsSegmentFree(ToVector(a), ToVector(b));
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    // Only RRT-Connect-like planners ask where a motion stops being valid; bisect for it.
    if (checkMotion(a, b)) return true;
    const Eigen::Vector3d pa = ToVector(a), pb = ToVector(b);
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 20; ++i) {
      const double mid = 0.5 * (lo + hi);
      (collision_.IsSegmentFree(pa, pa + mid * (pb - pa)) ? lo : hi) = mid;
    }
    if (last_valid.first) FromVector(pa + lo * (pb - pa), last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const SphereCollision& collision_;
};

// Uniform samples from the prolate spheroid {x : |x - start| + |x - goal| <= c} intersected with
// the bounds (Gammell et al., Informed RRT*), from the plan's own seeded generator.
class SpheroidSampler final : public ob::InformedSampler {
 public:
  SpheroidSampler(const ob::ProblemDefinitionPtr& problem, unsigned int max_calls, const Aabb& bounds_W,
                  const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, std::uint32_t seed)
      : ob::InformedSampler(problem, max_calls), bounds_W_(bounds_W), start_W_(start_W), goal_W_(goal_W), rng_(seed) {
    c_min_ = (goal_W - start_W).norm();
    centre_W_ = 0.5 * (start_W + goal_W);
    const Eigen::Vector3d axis =
        c_min_ > 1e-9 ? Eigen::Vector3d((goal_W - start_W) / c_min_) : Eigen::Vector3d::UnitX();
    rotation_ = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), axis).toRotationMatrix();
  }

  bool sampleUniform(ob::State* state, const ob::Cost& max_cost) override {
    const double c = max_cost.value();
    const bool informed = std::isfinite(c) && SpheroidVolume(c) < bounds_W_.VolumeM3();
    for (unsigned int i = 0; i < numIters_; ++i) {
      const Eigen::Vector3d p = informed ? SpheroidPoint(c) : BoxPoint();
      if (!bounds_W_.Contains(p)) continue;
      if (std::isfinite(c) && (p - start_W_).norm() + (p - goal_W_).norm() > c) continue;
      FromVector(p, state);
      return true;
    }
    return false;
  }
  bool sampleUniform(ob::State* state, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (unsigned int i = 0; i < numIters_; ++i) {
      if (!sampleUniform(state, max_cost)) return false;
      const Eigen::Vector3d p = ToVector(state);
      if ((p - start_W_).norm() + (p - goal_W_).norm() >= min_cost.value()) return true;
    }
    return false;
  }
  bool hasInformedMeasure() const override { return true; }
  double getInformedMeasure(const ob::Cost& cost) const override {
    return std::isfinite(cost.value()) ? std::min(SpheroidVolume(cost.value()), bounds_W_.VolumeM3())
                                       : bounds_W_.VolumeM3();
  }

 private:
  double SpheroidVolume(double c) const {
    const double b2 = std::max(0.0, c * c - c_min_ * c_min_) / 4.0;
    return 4.0 / 3.0 * M_PI * (c / 2.0) * b2;
  }
  Eigen::Vector3d BoxPoint() {
    Eigen::Vector3d p;
    for (int i = 0; i < 3; ++i)
      p[i] = std::uniform_real_distribution<double>(bounds_W_.min_W[i], bounds_W_.max_W[i])(rng_);
    return p;
  }
  Eigen::Vector3d SpheroidPoint(double c) {
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Eigen::Vector3d ball;
    do {
      ball = Eigen::Vector3d(unit(rng_), unit(rng_), unit(rng_));
    } while (ball.squaredNorm() > 1.0);
    const double b = 0.5 * std::sqrt(std::max(0.0, c * c - c_min_ * c_min_));
    return centre_W_ + rotation_ * Eigen::Vector3d(0.5 * c * ball.x(), b * ball.y(), b * ball.z());
  }

  Aabb bounds_W_;
  Eigen::Vector3d start_W_, goal_W_, centre_W_;
  Eigen::Matrix3d rotation_;
  double c_min_ = 0.0;
  std::mt19937_64 rng_;
};

class SeededPathLength final : public ob::PathLengthOptimizationObjective {
 public:
  SeededPathLength(const ob::SpaceInformationPtr& si, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                   const Eigen::Vector3d& goal_W, std::uint32_t seed)
      : ob::PathLengthOptimizationObjective(si), bounds_W_(bounds_W), start_W_(start_W), goal_W_(goal_W), seed_(seed) {}
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& problem,
                                                   unsigned int max_calls) const override {
    return std::make_shared<SpheroidSampler>(problem, max_calls, bounds_W_, start_W_, goal_W_, seed_);
  }

 private:
  Aabb bounds_W_;
  Eigen::Vector3d start_W_, goal_W_;
  std::uint32_t seed_;
};

// RRT* whose own generator (goal biasing) is seeded per plan.
class SeededRrtStar final : public og::RRTstar {
 public:
  SeededRrtStar(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTstar(si) { rng_.setLocalSeed(seed); }
};

}  // namespace

SphereCollision::SphereCollision(const Map& map, double radius_m, UnknownSpace unknown)
    : map_(map),
      radius_m_(radius_m),
      spacing_m_(std::max(0.5 * radius_m, 0.5 * map.specs().resolution_m)),
      unknown_(unknown) {}

bool SphereCollision::IsSegmentFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const {
  const double length = (b_W - a_W).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(length / spacing_m_)));
  const double s = length / steps;
  const double covering = std::sqrt(radius_m_ * radius_m_ + 0.25 * s * s);
  // The ends at the radius itself (a valid state must be able to move), first: they fail most.
  if (!IsPointFree(b_W) || !IsPointFree(a_W)) return false;
  for (int i = 1; i < steps; ++i) {
    if (!map_.IsSphereFree(a_W + (b_W - a_W) * (static_cast<double>(i) / steps), covering, unknown_)) return false;
  }
  return true;
}

RrtStar::RrtStar(const Map& map, const Aabb& bounds_W, double radius_m, const RrtStarConfig& config, std::uint64_t seed,
                 std::optional<Aabb> goal_bounds_W)
    : bounds_W_(bounds_W),
      goal_bounds_W_(goal_bounds_W.value_or(bounds_W)),
      config_(config),
      collision_(map, radius_m, config.unknown_space == "free" ? UnknownSpace::kFree : UnknownSpace::kBlocked),
      map_(map),
      pockets_(config.LatticeKind()),
      reach_(config.LatticeKind()),
      seed_(seed) {
  if (const std::optional<double> radius = TreeReachRadiusM(collision_))
    tree_collision_.emplace(map, *radius, collision_.unknown());
  const Eigen::Vector3d voxel = Eigen::Vector3d::Constant(map.specs().resolution_m);
  tree_bounds_W_ = Aabb{bounds_W.min_W - voxel, bounds_W.max_W + voxel};
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
}

std::optional<double> TreeReachRadiusM(const SphereCollision& collision) {
  const double r = collision.resolution_m(), radius = collision.radius_m(), s = collision.segment_step_m();
  const double reach = radius - kVoxelHalfDiagonal * r - s * s / (32.0 * radius) - 1e-3;
  return reach > 0.0 ? std::optional(reach) : std::nullopt;
}

std::optional<Eigen::Vector3d> SphereCollision::NearestFreePoint(const Eigen::Vector3d& p_W, double max_distance_m,
                                                                 const Aabb& within_W) const {
  const double step = std::max(0.5 * radius_m_, map_.specs().resolution_m);
  const int n = static_cast<int>(std::ceil(max_distance_m / step));
  std::vector<std::pair<double, Eigen::Vector3d>> lattice;
  for (int z = -n; z <= n; ++z) {
    for (int y = -n; y <= n; ++y) {
      for (int x = -n; x <= n; ++x) {
        const Eigen::Vector3d d = step * Eigen::Vector3d(x, y, z);
        if (d.norm() <= max_distance_m && within_W.Contains(p_W + d)) lattice.emplace_back(d.norm(), p_W + d);
      }
    }
  }
  std::stable_sort(lattice.begin(), lattice.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [distance, q] : lattice) {
    if (IsPointFree(q) &&
        map_.IsSweptSphereFree(LeavingVoxel(p_W, q, map_.specs().resolution_m), q, 0.5 * map_.specs().resolution_m,
                               UnknownSpace::kFree) &&
        JoinsLattice(*this, within_W, q))
      return q;
  }
  return std::nullopt;
}

RrtStarOutcome RrtStar::Plan(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, bool allow_partial,
                             const StopCondition& stop) {
  using Status = PlanResult::Status;
  RrtStarOutcome out;
  // A blocked start, or one outside the bounds, is left first along the shortest free segment.
  Eigen::Vector3d from = start_W;
  if (!bounds_W_.Contains(start_W) || !collision_.IsPointFree(start_W) ||
      !JoinsLattice(collision_, bounds_W_, start_W)) {
    const std::optional<Eigen::Vector3d> escape =
        collision_.NearestFreePoint(start_W, 2.0 * collision_.radius_m(), bounds_W_);
    if (!escape) {
      out.status = Status::kStartBlocked;
      out.message = bounds_W_.Contains(start_W)
                        ? "the start's safety sphere is not free (or in a sliver of free space no segment leaves) "
                          "and no free point is near"
                        : "the start is outside the planning bounds and no free point inside them is near";
      return out;
    }
    from = *escape;
  }
  Eigen::Vector3d to = goal_W;
  const bool goal_free =
      bounds_W_.Contains(goal_W) && collision_.IsPointFree(goal_W) && JoinsLattice(collision_, bounds_W_, goal_W);
  if (!goal_free) {
    const char* why = !bounds_W_.Contains(goal_W)       ? "the goal is outside the planning bounds"
                      : !collision_.IsPointFree(goal_W) ? "the goal's safety sphere is not free"
                                                        : "the goal lies in a sliver of free space no segment reaches";
    const std::optional<Eigen::Vector3d> safe =
        allow_partial ? collision_.NearestFreePoint(goal_W, config_.partial_max_gap_m, goal_bounds_W_) : std::nullopt;
    if (!safe) {
      out.status = Status::kGoalBlocked;
      out.message = std::string(why) + (allow_partial ? " and no free point is near it" : "");
      return out;
    }
    to = *safe;
  }
  // A goal in a pocket already sealed off from this start on this map has no tree search: the
  // tree would fail too (but through an opening narrower than the lattice resolves); nor has one
  // that no tree reaches (NoTreeReaches).
  pockets_.Keep(map_.revision(), from);
  reach_.Keep(map_.revision(), from);
  bool sealed = config_.pocket_max_nodes > 0 && pockets_.Holds(collision_, bounds_W_, to);
  tree_reach_.Keep(map_.revision(), from);
  doors_.Keep(map_.revision(), from);
  const bool unreachable = !sealed && NoTreeReaches(to, stop);
  const bool past_door = !sealed && !unreachable && PastACubicDoor(to, stop);
  RrtStarOutcome found = Search(from, to, !sealed && !unreachable && !past_door, stop);
  if (unreachable && found.status == Status::kNoPath) {
    found.message = "no tree reaches the goal: it lies outside the " + std::to_string(tree_reach_.points()) +
                    " lattice points the start reaches with spheres of " + FormatNumber(tree_collision_->radius_m()) +
                    " m";
    sealed = true;
  }
  if (past_door && found.status == Status::kNoPath) {
    // The cubic lattice's searches would fail (its flood excludes the goal), and trees mostly do.
    const LatticeOutcome lattice =
        LatticeSearch(collision_, bounds_W_, from, to, config_.lattice_max_nodes, stop,
                      &doors_.Verdicts(map_, collision_, bounds_W_), SphereFlood::Lattice::kBodyCentred);
    found.message = "the goal lies past a door only the body-centred lattice passes; its search checked " +
                    std::to_string(lattice.nodes) + " points";
    if (!lattice.points_W.empty()) {
      found.status = Status::kFound;
      found.points_W = lattice.points_W;
      found.message += ", path found";
    }
    sealed = true;
  }
  if (found.status == Status::kNoPath && !sealed && config_.pocket_max_nodes > 0) {
    const std::size_t before = pockets_.points();
    SphereFlood& verdicts = reach_.Verdicts(map_, collision_, bounds_W_);
    const SealedPockets::Seal seal = pockets_.Flood(collision_, bounds_W_, to, config_.pocket_max_nodes, &verdicts);
    sealed = seal == SealedPockets::Seal::kSealed;
    if (sealed)
      found.message += "; the goal lies in a pocket of " + std::to_string(pockets_.points() - before) +
                       " lattice points sealed off from the start";
    // A pocket too large to seal: whether the start reaches the goal's lattice points decides,
    // from one flood for every such goal from this start on this map (no lattice search where it
    // would fail; the tree still tries each goal, as it may pass where the lattice does not).
    if (seal == SealedPockets::Seal::kTooLarge && config_.reach_max_nodes > 0) {
      if (!reach_.flooded()) reach_.Flood(map_, collision_, bounds_W_, config_.reach_max_nodes, stop);
      // The flood no tree passes, the hint for the goals after this one (NoTreeReaches).
      if (tree_collision_ && !tree_reach_.flooded())
        tree_reach_.Flood(map_, *tree_collision_, tree_bounds_W_, config_.reach_max_nodes, stop);
      sealed = reach_.Excludes(collision_, bounds_W_, to);
      if (sealed)
        found.message +=
            "; the goal lies outside the " + std::to_string(reach_.points()) + " lattice points the start reaches";
    }
  }
  if (found.status == Status::kNoPath && !sealed && config_.lattice_max_nodes > 0) {
    const LatticeOutcome lattice = LatticeSearch(collision_, bounds_W_, from, to, config_.lattice_max_nodes, stop,
                                                 &reach_.Verdicts(map_, collision_, bounds_W_), config_.LatticeKind());
    found.message += "; lattice search: " + std::to_string(lattice.nodes) + " points checked";
    if (!lattice.points_W.empty()) {
      found.status = Status::kFound;
      found.points_W = lattice.points_W;  // shortcut already
      found.message += ", path found";
    }
  }
  if (!found.points_W.empty()) {
    if (from != start_W) found.points_W.insert(found.points_W.begin(), start_W);
    if (!goal_free) {
      found.status = Status::kPartial;
      found.message += "; ends " + FormatNumber((to - goal_W).norm()) + " m before the unsafe goal";
    }
  }
  return found;
}

bool RrtStar::NoTreeReaches(const Eigen::Vector3d& goal_W, const StopCondition& stop) {
  if (!tree_collision_ || !tree_reach_.LastExcludes(*tree_collision_, tree_bounds_W_, goal_W)) return false;
  if (!tree_reach_.flooded()) tree_reach_.Flood(map_, *tree_collision_, tree_bounds_W_, config_.reach_max_nodes, stop);
  return tree_reach_.Excludes(*tree_collision_, tree_bounds_W_, goal_W);
}

bool RrtStar::PastACubicDoor(const Eigen::Vector3d& goal_W, const StopCondition& stop) {
  if (!config_.door_search || config_.LatticeKind() != SphereFlood::Lattice::kCubic || config_.reach_max_nodes == 0 ||
      !reach_.LastExcludes(collision_, bounds_W_, goal_W))
    return false;
  if (!reach_.flooded()) reach_.Flood(map_, collision_, bounds_W_, config_.reach_max_nodes, stop);
  if (!reach_.Excludes(collision_, bounds_W_, goal_W)) return false;
  if (!doors_.flooded()) doors_.Flood(map_, collision_, bounds_W_, config_.reach_max_nodes, stop);
  return doors_.Reaches(collision_, bounds_W_, goal_W);
}

RrtStarOutcome RrtStar::Search(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, bool tree,
                               const StopCondition& stop) {
  using Status = PlanResult::Status;
  RrtStarOutcome out;
  const std::uint32_t seed = MixSeed(seed_, plans_++);
  if (collision_.IsSegmentFree(start_W, goal_W)) {  // in plain sight: nothing to search
    out.status = Status::kFound;
    out.points_W = {start_W, goal_W};
    out.message = "straight line";
    return out;
  }
  if (!tree) {
    out.message = "the goal lies in a pocket sealed off from the start";
    return out;
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  for (int i = 0; i < 3; ++i) {
    bounds.setLow(i, bounds_W_.min_W[i]);
    bounds.setHigh(i, bounds_W_.max_W[i]);
  }
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([this](const ob::State* s) { return collision_.IsPointFree(ToVector(s)); });
  si->setMotionValidator(std::make_shared<Motions>(si, collision_));
  si->setup();

  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(space), goal(space);
  FromVector(start_W, start.get());
  FromVector(goal_W, goal.get());
  problem->setStartAndGoalStates(start, goal, 1e-6);
  problem->setOptimizationObjective(std::make_shared<SeededPathLength>(si, bounds_W_, start_W, goal_W, seed));

  auto planner = std::make_shared<SeededRrtStar>(si, seed);
  planner->setGoalBias(config_.goal_bias);
  planner->setInformedSampling(true);
  if (config_.range_m) planner->setRange(*config_.range_m);
  planner->setProblemDefinition(problem);
  planner->setup();

  std::int64_t iterations = 0, since_solution = -1;
  bool stopped = false;
  // RRTstar hands its solution to the problem only when solve() returns: its best cost tells
  // when the first exact solution exists (finite; NaN or infinite before).
  const ob::PlannerTerminationCondition ptc([&] {
    if (since_solution < 0 && std::isfinite(planner->bestCost().value())) since_solution = 0;
    if (since_solution >= 0 && since_solution++ >= config_.refine_iterations) return true;
    if (iterations >= config_.max_iterations) return true;
    if (stop.ShouldStop(iterations)) {
      stopped = true;
      return true;
    }
    ++iterations;
    return false;
  });
  const StopCondition budget =
      config_.solve_time_s ? StopCondition::AfterWallTime(*config_.solve_time_s) : StopCondition::Never();
  const ob::PlannerTerminationCondition timed =
      config_.solve_time_s ? ob::plannerOrTerminationCondition(
                                 ptc, ob::PlannerTerminationCondition([&] { return budget.ShouldStop(0); }))
                           : ptc;
  const ob::PlannerStatus status = planner->solve(timed);
  out.iterations = iterations;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    out.status = stopped ? Status::kStopped : Status::kNoPath;
    out.message = "no path within " + std::to_string(iterations) + " expansions";
    return out;
  }
  const auto& geometric = *problem->getSolutionPath()->as<og::PathGeometric>();
  for (std::size_t i = 0; i < geometric.getStateCount(); ++i) out.points_W.push_back(ToVector(geometric.getState(i)));
  out.status = Status::kFound;
  out.message = "found in " + std::to_string(iterations) + " expansions";
  if (config_.simplify) {
    out.points_W = lattice::ShortcutPath(out.points_W, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return collision_.IsSegmentFree(a, b);
    });
  }
  return out;
}

}  // namespace mavex::rrt_star
