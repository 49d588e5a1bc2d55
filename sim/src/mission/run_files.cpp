#include "mavex/sim/mission/run_files.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>

#include "mavex/core/errors.h"
#include "mavex/sim/files.h"

namespace mavex::sim {
namespace fs = std::filesystem;

RunFiles::RunFiles(const fs::path& dir, bool progress) : dir_(dir), progress_(progress) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RuntimeError(dir.string() + ": cannot create the run directory (" + ec.message() + ")");
  fs::remove(dir / "summary.json", ec);  // a stale summary never stands for this run
  Open(timeseries_, "timeseries.csv") << "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,"
                                         "coverage_observable_fraction,map_faces_observed\n";
  Open(iterations_, "iterations.csv") << "iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,"
                                         "path_length_m,status,plan_outcomes,path_planning_ms\n";
  Open(trajectory_, "trajectory.tum") << "# t x y z qx qy qz qw\n";
}

std::ofstream& RunFiles::Open(std::ofstream& out, const std::string& name) {
  out.open(dir_ / name);
  if (!out) throw RuntimeError((dir_ / name).string() + ": cannot write");
  out << std::setprecision(10);
  return out;
}

void RunFiles::WriteText(const std::string& name, const std::string& text) const {
  WriteFileAtomically(dir_ / name, text);
}

void RunFiles::Frame(const FrameRow& row, const Pose& pose) {
  timeseries_ << row.t_s << ',' << row.explored_volume_m3 << ',' << row.explored_fraction << ','
              << row.coverage_fraction << ',' << row.path_length_m << ',' << row.coverage_observable_fraction << ','
              << (row.map_faces_observed ? std::to_string(*row.map_faces_observed) : std::string("nan")) << '\n';
  const Eigen::Quaterniond q(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  trajectory_ << row.t_s << ' ' << pose.position_W.x() << ' ' << pose.position_W.y() << ' ' << pose.position_W.z()
              << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  timeseries_.flush();
  trajectory_.flush();
}

void RunFiles::Iteration(std::size_t iteration, double t_s, double planning_ms, double path_planning_ms,
                         const GoalResult& goal) {
  std::string outcomes;
  for (const GoalCandidate& c : goal.candidates) {
    if (!outcomes.empty()) outcomes += ' ';
    outcomes += ToString(c.plan_status);
  }
  iterations_ << iteration << ',' << t_s << ',' << planning_ms << ',' << goal.candidates.size() << ',';
  if (goal.status == GoalResult::Status::kFound) {
    const Pose& g = goal.goal_W;
    iterations_ << g.position_W.x() << ',' << g.position_W.y() << ',' << g.position_W.z() << ',' << g.yaw_rad << ','
                << goal.utility << ',' << goal.path_W.LengthM();
  } else {
    iterations_ << ",,,,,";
  }
  iterations_ << ',' << ToString(goal.status) << ',' << outcomes << ',' << path_planning_ms << '\n';
  iterations_.flush();
}

void RunFiles::Progress(const ProgressRow& row, bool final) {
  if (!progress_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!final && now - last_progress_ < std::chrono::milliseconds(200)) return;
  last_progress_ = now;
  const int width = 24;
  const int filled = static_cast<int>(std::clamp(row.t_s / row.max_time_s, 0.0, 1.0) * width);
  std::fprintf(stderr,
               "\r[%s%s] t %6.1f / %.0f s | explored %5.1f %% | coverage %5.1f %% | iteration %zu | %.1fx real time ",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), row.t_s, row.max_time_s,
               100.0 * row.explored_fraction, 100.0 * row.coverage_fraction, row.iterations, row.real_time_factor);
  if (final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

nlohmann::ordered_json Stats(std::vector<double> values) {
  using Json = nlohmann::ordered_json;
  if (values.empty()) return Json{{"mean", nullptr}, {"median", nullptr}, {"p95", nullptr}, {"max", nullptr}};
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  auto quantile = [&](double q) { return values[static_cast<std::size_t>(std::ceil(q * values.size())) - 1]; };
  const std::size_t n = values.size();
  const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return Json{{"mean", sum / n}, {"median", median}, {"p95", quantile(0.95)}, {"max", values.back()}};
}

}  // namespace mavex::sim
