#include "mavex/sim/mission/run_files.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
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
  Open(timeseries_) << "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,"
                       "coverage_observable_fraction,map_faces_observed\n";
  Written(timeseries_);
  Open(iterations_) << "iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,"
                       "path_length_m,status,plan_outcomes,path_planning_ms\n";
  Written(iterations_);
  Open(trajectory_) << "# t x y z qx qy qz qw\n";
  Written(trajectory_);
}

std::ostream& RunFiles::Open(RowFile& file) {
  file.out.open(dir_ / file.name, std::ios::binary | std::ios::trunc);
  if (!file.out) throw RuntimeError((dir_ / file.name).string() + ": cannot write (" + std::strerror(errno) + ")");
  file.out << std::setprecision(10);
  return file.out;
}

void RunFiles::Written(RowFile& file) {
  try {
    FlushChecked(file.out, dir_ / file.name);
  } catch (...) {
    failed_ = true;
    throw;
  }
  ++file.rows;
  file.bytes = static_cast<std::int64_t>(file.out.tellp());
}

void RunFiles::Close() {
  for (RowFile* file : {&timeseries_, &iterations_, &trajectory_}) {
    file->out.close();
    if (failed_) continue;
    if (file->out.fail()) {
      failed_ = true;
      throw RuntimeError((dir_ / file->name).string() + ": cannot write (closing it failed)");
    }
    SyncFile(dir_ / file->name);
  }
}

nlohmann::ordered_json RunFiles::Record() const {
  nlohmann::ordered_json record;
  for (const RowFile* file : {&timeseries_, &iterations_, &trajectory_})
    record[file->name] = {{"rows", std::max<std::int64_t>(0, file->rows)}, {"bytes", file->bytes}};
  return record;
}

void RunFiles::WriteText(const std::string& name, const std::string& text) const {
  WriteFileAtomically(dir_ / name, text);
}

void RunFiles::Frame(const FrameRow& row, const Pose& pose) {
  std::ostream& timeseries = timeseries_.out;
  timeseries << row.t_s << ',' << row.explored_volume_m3 << ',' << row.explored_fraction << ',' << row.coverage_fraction
             << ',' << row.path_length_m << ',' << row.coverage_observable_fraction << ','
             << (row.map_faces_observed ? std::to_string(*row.map_faces_observed) : std::string("nan")) << '\n';
  const Eigen::Quaterniond q(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
  trajectory_.out << row.t_s << ' ' << pose.position_W.x() << ' ' << pose.position_W.y() << ' ' << pose.position_W.z()
                  << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
  Written(timeseries_);
  Written(trajectory_);
}

void RunFiles::Iteration(std::size_t iteration, double t_s, double planning_ms, double path_planning_ms,
                         const GoalResult& goal) {
  std::string outcomes;
  for (const GoalCandidate& c : goal.candidates) {
    if (!outcomes.empty()) outcomes += ' ';
    outcomes += ToString(c.plan_status);
  }
  std::ostream& iterations = iterations_.out;
  iterations << iteration << ',' << t_s << ',' << planning_ms << ',' << goal.candidates.size() << ',';
  if (goal.status == GoalResult::Status::kFound) {
    const Pose& g = goal.goal_W;
    iterations << g.position_W.x() << ',' << g.position_W.y() << ',' << g.position_W.z() << ',' << g.yaw_rad << ','
               << goal.utility << ',' << goal.path_W.LengthM();
  } else {
    iterations << ",,,,,";
  }
  iterations << ',' << ToString(goal.status) << ',' << outcomes << ',' << path_planning_ms << '\n';
  Written(iterations_);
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

void CheckReplaceable(const std::filesystem::path& run_dir, bool replace_finished) {
  if (replace_finished || !std::filesystem::exists(run_dir / "summary.json")) return;
  throw ConfigError(run_dir.string() +
                    " holds a finished run (summary.json); choose another --out, or pass --force to replace it");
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

// The map: OctoMap's .bt where the backend writes it, else PLY of the occupied voxels (null: not
// written). A backend that writes neither is logged; a write that fails is the run's error.
nlohmann::ordered_json SaveMap(const Map& map, const std::filesystem::path& dir, Logger& logger) {
  try {
    map.Save(dir / "map.bt");
    return "map.bt";
  } catch (const UsageError&) {
  }
  try {
    map.Save(dir / "map.ply");
    return "map.ply";
  } catch (const UsageError& e) {
    logger.Log(LogLevel::kWarning, std::string("the final map was not written: ") + e.what());
    return nullptr;
  }
}

}  // namespace mavex::sim
