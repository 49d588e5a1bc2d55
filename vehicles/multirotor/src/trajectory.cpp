#include "trajectory.h"

#include <algorithm>
#include <cmath>

namespace mavex::multirotor {
namespace {

constexpr double kMinLegM = 1e-9;           // shorter legs are turns in place
constexpr double kMinTurnRad = 1e-12;       // a leg that neither moves nor turns is left out
constexpr int kBisections = 60;             // halvings of a speed interval: far below a nanometre a second
constexpr int kYawPasses = 6;               // timings of the legs for the yaw rates through the waypoints
constexpr double kYawRateTolerance = 1e-3;  // rad/s: a rate that rises less is taken as it stands

// The largest speed in [lo, hi] for which fits(speed) holds, given fits(lo); fits is monotone.
template <class Fits>
double LargestFitting(double lo, double hi, const Fits& fits) {
  if (fits(hi)) return hi;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

double TurnBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

}  // namespace

SpeedRamp::SpeedRamp(double from_mps, double to_mps, double max_accel_mps2, double max_jerk_mps3)
    : v0(from_mps), v1(to_mps) {
  const double dv = std::abs(to_mps - from_mps);
  if (dv <= 0.0) return;
  const double sign = to_mps > from_mps ? 1.0 : -1.0;
  if (dv >= max_accel_mps2 * max_accel_mps2 / max_jerk_mps3) {  // the plateau reaches a_max
    t_jerk = max_accel_mps2 / max_jerk_mps3;
    t_plateau = dv / max_accel_mps2 - t_jerk;
    a_peak = sign * max_accel_mps2;
  } else {
    t_jerk = std::sqrt(dv / max_jerk_mps3);
    a_peak = sign * max_jerk_mps3 * t_jerk;
  }
  jerk = sign * max_jerk_mps3;
}

Eigen::Vector3d SpeedRamp::At(double tau_s) const {
  const double tau = std::clamp(tau_s, 0.0, DurationS());
  const double t1 = std::min(tau, t_jerk);
  double s = v0 * t1 + jerk * t1 * t1 * t1 / 6.0, v = v0 + 0.5 * jerk * t1 * t1, a = jerk * t1;
  if (tau <= t_jerk) return {s, v, a};
  const double t2 = std::min(tau - t_jerk, t_plateau);
  s += v * t2 + 0.5 * a_peak * t2 * t2;
  v += a_peak * t2;
  a = a_peak;
  if (tau <= t_jerk + t_plateau) return {s, v, a};
  const double t3 = tau - t_jerk - t_plateau;
  s += v * t3 + 0.5 * a_peak * t3 * t3 - jerk * t3 * t3 * t3 / 6.0;
  v += a_peak * t3 - 0.5 * jerk * t3 * t3;
  a = a_peak - jerk * t3;
  return {s, v, a};
}

double ReachableSpeed(double v0_mps, double distance_m, double cap_mps, const DynamicLimits& limits) {
  return LargestFitting(v0_mps, std::max(cap_mps, v0_mps), [&](double v) {
    return SpeedRamp(v0_mps, v, limits.max_accel_mps2, limits.max_jerk_mps3).DistanceM() <= distance_m;
  });
}

double CornerSpeed(double turn_rad, const DynamicLimits& limits) {
  const double c = std::cos(0.5 * std::clamp(turn_rad, 0.0, M_PI));
  if (c <= 1e-9) return 0.0;  // back the way it came (cos(pi / 2) is 6e-17, not 0)
  if (c >= 1.0) return limits.max_speed_mps;
  const double radius_m = limits.corner_deviation_m * c / (1.0 - c);
  return std::min(limits.max_speed_mps, std::sqrt(limits.max_accel_mps2 * radius_m));
}

double YawTurnTimeS(double dyaw_rad, double from_radps, double to_radps, const DynamicLimits& limits) {
  const double turn = std::abs(dyaw_rad), w = limits.max_yaw_rate_radps, alpha = limits.max_yaw_accel_radps2;
  const double ends = from_radps * from_radps + to_radps * to_radps;
  const double peak = std::sqrt(alpha * turn + 0.5 * ends);  // a triangle: (2 peak^2 - ends) / (2 alpha) = turn
  if (peak <= w) return (2.0 * peak - from_radps - to_radps) / alpha;
  return (2.0 * w - from_radps - to_radps) / alpha + (turn - (2.0 * w * w - ends) / (2.0 * alpha)) / w;
}

double YawTurnTimeS(double dyaw_rad, const DynamicLimits& limits) { return YawTurnTimeS(dyaw_rad, 0.0, 0.0, limits); }

double RestToRestTimeS(double length_m, const DynamicLimits& limits) {
  if (length_m <= 0.0) return 0.0;
  const double a = limits.max_accel_mps2, j = limits.max_jerk_mps3, v = limits.max_speed_mps;
  const SpeedRamp full(0.0, v, a, j);
  if (2.0 * full.DistanceM() <= length_m) return 2.0 * full.DurationS() + (length_m - 2.0 * full.DistanceM()) / v;
  // The peak p of two ramps that take the whole leg: each covers p / 2 * (its duration) = L / 2.
  double peak = std::cbrt(0.25 * length_m * length_m * j);  // a triangle: p sqrt(p / j) = L / 2
  if (peak >= a * a / j)
    peak = 0.5 * (-a * a / j + std::sqrt(a * a * a * a / (j * j) + 4.0 * a * length_m));  // p^2 / a + p a / j = L
  return 2.0 * SpeedRamp(0.0, peak, a, j).DurationS();
}

Trajectory::Trajectory(const Pose& hold_W) : end_W_(hold_W.position_W, WrapAngle(hold_W.yaw_rad)) {}

Trajectory::Trajectory(const Pose& start_W, const Eigen::Vector3d& start_velocity_W, const Path& path_W,
                       const DynamicLimits& limits)
    : end_W_(start_W.position_W, WrapAngle(start_W.yaw_rad)), path_size_(path_W.size()) {
  // The legs, straight or turns in place.
  Pose from = end_W_;
  double yaw = end_W_.yaw_rad;
  for (std::size_t i = 0; i < path_W.size(); ++i) {
    const Pose& to = path_W.waypoints_W[i];
    const Eigen::Vector3d delta = to.position_W - from.position_W;
    const double length = delta.norm(), dyaw = WrapAngle(to.yaw_rad - from.yaw_rad);
    if (length >= kMinLegM || std::abs(dyaw) >= kMinTurnRad) {
      Leg leg;
      leg.start_W = from.position_W;
      if (length >= kMinLegM) {
        leg.length_m = length;
        leg.direction_W = delta / length;
      } else {
        leg.direction_W.setZero();
      }
      leg.yaw0_rad = yaw;
      leg.dyaw_rad = dyaw;
      leg.end_index = i;
      legs_.push_back(leg);
      yaw += dyaw;
    }
    from = to;
  }
  if (!path_W.empty()) end_W_ = Pose(path_W.waypoints_W.back().position_W, WrapAngle(yaw));
  if (legs_.empty()) return;

  // The yaw rates through the waypoints and the legs' times depend on each other: time the legs
  // with the rates so far, take the rates those times allow, and again. Each pass shortens the
  // legs (higher rates, less yaw time), so the last rates still fit the last times.
  const std::size_t n = legs_.size();
  std::vector<double> rates(n + 1, 0.0);
  for (int pass = 0; pass < kYawPasses; ++pass) {
    TimeLegs(start_velocity_W, rates, limits);
    std::vector<double> next(n + 1, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const Leg &before = legs_[k - 1], &after = legs_[k];
      if (before.dyaw_rad * after.dyaw_rad > 0.0) {
        next[k] = std::min(std::abs(before.dyaw_rad) / before.duration_s, std::abs(after.dyaw_rad) / after.duration_s);
      }
    }
    bool fits = true;
    for (std::size_t k = 0; k < n; ++k) {
      fits = fits && YawTurnTimeS(legs_[k].dyaw_rad, next[k], next[k + 1], limits) <= legs_[k].duration_s;
    }
    if (!fits) break;
    double change = 0.0;
    for (std::size_t k = 0; k <= n; ++k) change = std::max(change, next[k] - rates[k]);
    rates = std::move(next);
    if (change < kYawRateTolerance) break;  // the rates only rise: adopted without a timing
    if (pass + 1 == kYawPasses) TimeLegs(start_velocity_W, rates, limits);
  }

  // Each leg's yaw: from rate to rate through the peak that turns it by |dyaw| in the leg's time
  // (the lower root of (peak - in)^2 + (peak - out)^2 = 2 alpha (peak T - |dyaw|)).
  double t = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    Leg& leg = legs_[k];
    leg.start_s = t;
    t += leg.duration_s;
    const double turn = std::abs(leg.dyaw_rad), alpha = limits.max_yaw_accel_radps2;
    if (turn == 0.0) continue;
    const double in = rates[k], out = rates[k + 1], sum = in + out + alpha * leg.duration_s;
    const double root = std::sqrt(std::max(0.0, sum * sum - 2.0 * (in * in + out * out + 2.0 * alpha * turn)));
    leg.yaw_in_radps = in;
    leg.yaw_out_radps = out;
    leg.yaw_peak_radps = std::max({in, out, 0.5 * (sum - root)});
    leg.yaw_accel_radps2 = alpha;
  }
  duration_s_ = t;
}

void Trajectory::TimeLegs(const Eigen::Vector3d& start_velocity_W, const std::vector<double>& yaw_rates,
                          const DynamicLimits& limits) {
  // Each leg's yaw time, and the speed cap that lets its translation take as long.
  const std::size_t n = legs_.size();
  std::vector<double> yaw_s(n), caps(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Leg& leg = legs_[k];
    yaw_s[k] = YawTurnTimeS(leg.dyaw_rad, yaw_rates[k], yaw_rates[k + 1], limits);
    caps[k] = leg.length_m == 0.0 ? 0.0
              : yaw_s[k] > 0.0    ? std::min(limits.max_speed_mps, leg.length_m / yaw_s[k])
                                  : limits.max_speed_mps;
  }

  // Speeds at the legs' ends: the start a corner with the motion, corners, a stop at the end;
  // then a pass each way so that every leg can make its speed change.
  std::vector<double> speed(n + 1, 0.0);
  const double start_speed = start_velocity_W.norm();
  if (legs_[0].length_m > 0.0 && start_speed > 0.0) {
    const double turn = TurnBetween(start_velocity_W / start_speed, legs_[0].direction_W);
    speed[0] = std::min({start_speed, CornerSpeed(turn, limits), caps[0]});
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (legs_[k - 1].length_m == 0.0 || legs_[k].length_m == 0.0) continue;
    const double turn = TurnBetween(legs_[k - 1].direction_W, legs_[k].direction_W);
    speed[k] = std::min({caps[k - 1], caps[k], CornerSpeed(turn, limits)});
  }
  for (std::size_t k = 0; k < n; ++k) {
    speed[k + 1] = std::min(speed[k + 1], ReachableSpeed(speed[k], legs_[k].length_m, speed[k + 1], limits));
  }
  for (std::size_t k = n; k-- > 0;) {
    speed[k] = std::min(speed[k], ReachableSpeed(speed[k + 1], legs_[k].length_m, speed[k], limits));
  }

  // Each leg: up to the highest peak that fits, cruise, down; at least as long as its yaw.
  for (std::size_t k = 0; k < n; ++k) {
    Leg& leg = legs_[k];
    const double v_in = speed[k], v_out = speed[k + 1];
    const auto ramp = [&](double from, double to) {
      return SpeedRamp(from, to, limits.max_accel_mps2, limits.max_jerk_mps3);
    };
    const auto ramps_m = [&](double peak) { return ramp(v_in, peak).DistanceM() + ramp(peak, v_out).DistanceM(); };
    const auto cruise_s = [&](double peak) {
      return peak > 0.0 ? std::max(0.0, (leg.length_m - ramps_m(peak)) / peak) : 0.0;
    };
    const auto translation_s = [&](double peak) {
      return ramp(v_in, peak).DurationS() + cruise_s(peak) + ramp(peak, v_out).DurationS();
    };
    const double lo = std::max(v_in, v_out);
    leg.duration_s = yaw_s[k];
    if (leg.length_m > 0.0) {
      // The highest peak the leg has room for; where the yaw needs longer, the highest that
      // leaves the translation as long as the yaw (the entry and exit speeds, at most L / yaw
      // time, leave it longer).
      double peak =
          LargestFitting(lo, std::max(limits.max_speed_mps, lo), [&](double p) { return ramps_m(p) <= leg.length_m; });
      if (translation_s(peak) < yaw_s[k]) {
        peak = LargestFitting(lo, peak, [&](double p) { return translation_s(p) >= yaw_s[k]; });
      }
      leg.up = ramp(v_in, peak);
      leg.down = ramp(peak, v_out);
      leg.cruise_s = cruise_s(peak);
      leg.duration_s = std::max(yaw_s[k], translation_s(peak));
    }
  }
}

const Trajectory::Leg* Trajectory::LegAt(double t_s) const {
  if (legs_.empty() || !(t_s < duration_s_)) return nullptr;
  const auto after =
      std::upper_bound(legs_.begin(), legs_.end(), t_s, [](double t, const Leg& leg) { return t < leg.start_s; });
  return after == legs_.begin() ? &legs_.front() : &*(after - 1);
}

ReferenceState Trajectory::Sample(const Leg& leg, double tau_s) {
  ReferenceState state;
  double s = 0.0, v = 0.0, a = 0.0;
  if (leg.length_m > 0.0) {
    const double up_s = leg.up.DurationS(), peak = leg.up.v1;
    if (tau_s <= up_s) {
      const Eigen::Vector3d r = leg.up.At(tau_s);
      s = r[0], v = r[1], a = r[2];
    } else if (tau_s <= up_s + leg.cruise_s) {
      s = leg.up.DistanceM() + peak * (tau_s - up_s), v = peak;
    } else {
      const Eigen::Vector3d r = leg.down.At(tau_s - up_s - leg.cruise_s);
      s = leg.up.DistanceM() + peak * leg.cruise_s + r[0], v = r[1], a = r[2];
    }
    s = std::min(s, leg.length_m);
  }
  state.position_W = leg.start_W + s * leg.direction_W;
  state.velocity_W = v * leg.direction_W;
  state.accel_W = a * leg.direction_W;
  double turned = 0.0;
  const double turn = std::abs(leg.dyaw_rad);
  if (turn > 0.0) {
    const double in = leg.yaw_in_radps, out = leg.yaw_out_radps, peak = leg.yaw_peak_radps;
    const double alpha = leg.yaw_accel_radps2, T = leg.duration_s;
    const double up_s = (peak - in) / alpha, down_s = (peak - out) / alpha;
    if (tau_s < up_s) {
      turned = in * tau_s + 0.5 * alpha * tau_s * tau_s;
    } else if (tau_s < T - down_s) {
      turned = 0.5 * (in + peak) * up_s + peak * (tau_s - up_s);
    } else {
      const double left_s = T - tau_s;
      turned = turn - out * left_s - 0.5 * alpha * left_s * left_s;
    }
    turned = std::clamp(turned, 0.0, turn);
  }
  state.yaw_rad = WrapAngle(leg.yaw0_rad + std::copysign(turned, leg.dyaw_rad));
  return state;
}

ReferenceState Trajectory::At(double t_s) const {
  const Leg* leg = LegAt(std::max(t_s, 0.0));
  if (!leg) {
    ReferenceState end;
    end.position_W = end_W_.position_W;
    end.yaw_rad = end_W_.yaw_rad;
    return end;
  }
  return Sample(*leg, std::max(t_s, 0.0) - leg->start_s);
}

std::size_t Trajectory::WaypointAt(double t_s) const {
  const Leg* leg = LegAt(std::max(t_s, 0.0));
  return leg ? leg->end_index : path_size_;
}

std::vector<double> Trajectory::EntrySpeeds() const {
  std::vector<double> speeds;
  for (const Leg& leg : legs_) speeds.push_back(leg.up.v0);
  return speeds;
}

}  // namespace mavex::multirotor
