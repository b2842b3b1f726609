#include "sim/pilot.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/common/config_error.hpp"

namespace rtr::sim {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void checkPositive(double v, const char* key, const char* unit) {
  checkConfig(std::isfinite(v) && v > 0.0, key, std::string("must be > 0 ") + unit + ", got " + num(v));
}

}  // namespace

void PilotConfig::validate() const {
  checkPositive(speed_mps, "speed_mps", "m/s");
  checkConfig(speed_mps <= 5.0, "speed_mps", "must be <= 5 m/s (the Warthog's top speed), got " + num(speed_mps));
  checkPositive(min_speed_mps, "min_speed_mps", "m/s");
  checkConfig(min_speed_mps <= speed_mps, "min_speed_mps",
              "must be <= speed_mps (" + num(speed_mps) + "), got " + num(min_speed_mps));
  checkPositive(max_yaw_rate_radps, "max_yaw_rate_radps", "rad/s");
  checkPositive(accel_mps2, "accel_mps2", "m/s^2");
  checkPositive(lookahead_m, "lookahead_m", "m");
  checkConfig(std::isfinite(curvature_preview_m) && curvature_preview_m >= 0.0, "curvature_preview_m",
              "must be >= 0 m, got " + num(curvature_preview_m));
  checkConfig(std::isfinite(lateral_offset_m) && std::abs(lateral_offset_m) <= 5.0, "lateral_offset_m",
              "must be in [-5, 5] m, got " + num(lateral_offset_m));
  checkConfig(std::isfinite(offset_clearance_margin_m) && offset_clearance_margin_m >= 0.0,
              "offset_clearance_margin_m", "must be >= 0 m, got " + num(offset_clearance_margin_m));
  checkConfig(std::isfinite(offset_clearance_back_m) && offset_clearance_back_m >= 0.0, "offset_clearance_back_m",
              "must be >= 0 m, got " + num(offset_clearance_back_m));
  checkConfig(std::isfinite(offset_clearance_ahead_m) && offset_clearance_ahead_m >= 0.0,
              "offset_clearance_ahead_m", "must be >= 0 m, got " + num(offset_clearance_ahead_m));
  checkConfig(std::isfinite(wander_m) && wander_m >= 0.0 && wander_m <= 1.0, "wander_m",
              "must be in [0, 1] m, got " + num(wander_m));
  checkPositive(wander_time_s, "wander_time_s", "s");
  checkPositive(stall_time_s, "stall_time_s", "s");
  checkConfig(std::isfinite(distance_m) && distance_m >= 0.0, "distance_m",
              "must be >= 0 m (0 = the whole route), got " + num(distance_m));
}

RoutePilot::RoutePilot(const PilotConfig& config, const RoutePath& route, const TruthHistory& truth,
                       std::uint64_t seed, double control_period_s)
    : config_(config), route_(route), truth_(truth), rng_(makeRng(seed, "sim/pilot")),
      dt_(control_period_s) {
  config_.validate();
  goal_ = config_.distance_m > 0.0 ? config_.distance_m : route_.length();
}

VelocityCommand RoutePilot::command(Time t) {
  VelocityCommand cmd;
  cmd.stamp = t;
  if (done_) return cmd;
  const TruthSample& now = truth_.latest();
  if (stopping_) {
    // Brake and wait until the robot stands still (a human ends the teach at rest).
    done_ = std::abs(now.twist_robot(0)) < 0.01 && std::abs(now.twist_robot(5)) < 0.01;
    return cmd;
  }
  const SE3& T = now.T_world_robot;
  const Eigen::Vector2d p = T.translation().head<2>();
  const double yaw = T.yaw();
  if (!started_) {
    s_ = s_start_ = stall_check_s_ = route_.projectGlobal(p);
    stall_check_time_ = t;
    started_ = true;
  } else {
    s_ = route_.project(p, s_, 1.0, 3.0);
  }
  if (s_ - stall_check_s_ >= 0.2) {
    stall_check_s_ = s_;
    stall_check_time_ = t;
  } else if ((t - stall_check_time_).seconds() > config_.stall_time_s) {
    stuck_ = done_ = true;
    return cmd;
  }
  const double remaining = s_start_ + goal_ - s_;

  // Lateral wander: Ornstein-Uhlenbeck, exact discretisation, stationary sigma = wander_m.
  const double a = std::exp(-dt_ / config_.wander_time_s);
  wander_ = a * wander_ + config_.wander_m * std::sqrt(1.0 - a * a) * rng_.normal();

  // Speed: target, limited by the curvature ahead and by the distance left to stop in.
  double v_target = config_.speed_mps;
  const double kappa = route_.maxCurvatureAhead(s_, config_.curvature_preview_m);
  if (kappa > 1e-6) v_target = std::min(v_target, config_.max_yaw_rate_radps / kappa);
  v_target = std::max(v_target, config_.min_speed_mps);
  const double v_stop = std::sqrt(2.0 * config_.accel_mps2 * std::max(remaining, 0.0));
  v_target = std::min(v_target, v_stop);
  const double dv = config_.accel_mps2 * dt_;
  v_ = std::clamp(v_target, v_ - dv, v_ + dv);
  if (remaining <= 0.02 || (v_target < 1e-3 && v_ <= dv)) {
    v_ = 0.0;
    stopping_ = true;
    return cmd;
  }

  // Pure pursuit towards the offset route point one look-ahead ahead.
  const double s_target = s_ + config_.lookahead_m;
  double offset = config_.lateral_offset_m + wander_;
  if (config_.offset_follows_clearance) {
    const double room = route_.minClearance(s_target - config_.offset_clearance_back_m,
                                            s_target + config_.offset_clearance_ahead_m) -
                        config_.offset_clearance_margin_m;
    const double limit = std::max(room, 0.0);
    offset = std::clamp(offset, -limit, limit);
  }
  target_offset_ = offset;
  const Eigen::Vector2d target = route_.point(s_target) + route_.normal(s_target) * offset;
  const Eigen::Vector2d d = target - p;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double x_r = c * d.x() + s * d.y(), y_r = -s * d.x() + c * d.y();
  const double l2 = std::max(x_r * x_r + y_r * y_r, 1e-6);
  const double curvature = 2.0 * y_r / l2;
  cmd.v_mps = v_;
  cmd.w_radps = v_ * curvature;
  return cmd;
}

CommandScript::CommandScript(std::vector<CommandSegment> segments) : segments_(std::move(segments)) {
  Time end;
  for (const auto& seg : segments_) {
    end += Time::fromSeconds(seg.duration_s);
    ends_.push_back(end);
  }
}

VelocityCommand CommandScript::command(Time t) {
  VelocityCommand cmd;
  cmd.stamp = t;
  if (!started_) {
    start_ = t;
    started_ = true;
  }
  const Time elapsed = t - start_;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (elapsed < ends_[i]) {
      cmd.v_mps = segments_[i].v_mps;
      cmd.w_radps = segments_[i].w_radps;
      return cmd;
    }
  }
  done_ = true;
  return cmd;
}

}  // namespace rtr::sim
