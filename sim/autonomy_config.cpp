#include "sim/autonomy_config.hpp"

#include "autonomy/common/config_error.hpp"

namespace rtr::sim {
namespace {

// Reads key `name` into member `name` of `c`.
#define RTR_READ(reader, c, name) (reader).read(#name, (c).name)

void readDetector(const YamlReader& r, radar::DetectorConfig& c) {
  std::string method;
  if (r.read("method", method)) {
    const auto m = radar::parseDetectorMethod(method);
    if (!m) r.fail("method", "expected bfar, cacfar, gocfar or kstrongest, got \"" + method + "\"");
    c.method = *m;
  }
  RTR_READ(r, c, training_cells);
  RTR_READ(r, c, guard_cells);
  RTR_READ(r, c, bfar_a);
  RTR_READ(r, c, bfar_b);
  RTR_READ(r, c, cacfar_pfa);
  RTR_READ(r, c, gocfar_a);
  RTR_READ(r, c, gocfar_b);
  RTR_READ(r, c, kstrongest_k);
  RTR_READ(r, c, kstrongest_min_byte);
  r.validate(c);
}

void readOdometry(const YamlReader& r, odometry::OdometryConfig& c) {
  RTR_READ(r, c, use_gyro);
  RTR_READ(r, c, gyro_variance_rad2);
  RTR_READ(r, c, gyro_rate_variance);
  RTR_READ(r, c, gyro_rate_in_scan);
  RTR_READ(r, c, estimate_gyro_bias);
  RTR_READ(r, c, gyro_bias_sigma_radps);
  RTR_READ(r, c, gyro_bias_walk_radps_per_sqrt_s);
  RTR_READ(r, c, map_voxel_m);
  RTR_READ(r, c, map_lifetime_scans);
  RTR_READ(r, c, scan_voxel_m);
  if (auto icp = r.optionalChild("icp")) {
    RTR_READ(*icp, c.icp, max_iterations);
    RTR_READ(*icp, c.icp, initial_pairing_m);
    RTR_READ(*icp, c.icp, final_pairing_m);
    RTR_READ(*icp, c.icp, pairing_shrink);
    RTR_READ(*icp, c.icp, pairing_step_margin);
    RTR_READ(*icp, c.icp, cauchy_k);
    RTR_READ(*icp, c.icp, point_sigma_m);
    RTR_READ(*icp, c.icp, line_radius_m);
    RTR_READ(*icp, c.icp, line_eigen_ratio);
    RTR_READ(*icp, c.icp, persistence_points);
    icp->validate(c.icp);  // an error names autonomy.odometry.icp.<key>
  }
  r.validate(c);
}

void readTeachMap(const YamlReader& r, mapping::TeachMapConfig& c) {
  RTR_READ(r, c, vertex_translation_m);
  RTR_READ(r, c, vertex_rotation_deg);
  RTR_READ(r, c, submap_translation_m);
  RTR_READ(r, c, submap_rotation_deg);
  RTR_READ(r, c, submap_max_range_m);
  std::string source;
  if (r.read("submap_source", source)) {
    if (source == "recent_scans") {
      c.submap_source = mapping::TeachMapConfig::SubmapSource::kRecentScans;
    } else if (source == "sliding_map") {
      c.submap_source = mapping::TeachMapConfig::SubmapSource::kSlidingMap;
    } else {
      r.fail("submap_source", "expected recent_scans or sliding_map, got \"" + source + "\"");
    }
  }
  RTR_READ(r, c, submap_scans);
  RTR_READ(r, c, submap_voxel_m);
  RTR_READ(r, c, submap_max_points);
  r.validate(c);
}

void readLocalization(const YamlReader& r, localization::LocalizerConfig& c) {
  RTR_READ(r, c, min_matched_points);
  RTR_READ(r, c, min_matched_ratio);
  RTR_READ(r, c, max_consecutive_poor);
  RTR_READ(r, c, prior_longitudinal_sigma_m);
  RTR_READ(r, c, prior_lateral_sigma_m);
  RTR_READ(r, c, prior_rotation_sigma_rad);
  RTR_READ(r, c, scan_voxel_m);
  RTR_READ(r, c, scan_min_range_m);
  RTR_READ(r, c, nearest_submap);
  if (auto s = r.optionalChild("search")) {
    RTR_READ(*s, c.search, window_back);
    RTR_READ(*s, c.search, window_ahead);
    RTR_READ(*s, c.search, rotation_weight_m);
  }
  if (auto icp = r.optionalChild("icp")) {
    RTR_READ(*icp, c.icp, max_iterations);
    RTR_READ(*icp, c.icp, initial_max_pair_m);
    RTR_READ(*icp, c.icp, final_max_pair_m);
    RTR_READ(*icp, c.icp, cauchy_k);
    RTR_READ(*icp, c.icp, point_sigma_m);
    RTR_READ(*icp, c.icp, surface_radius_m);
    RTR_READ(*icp, c.icp, surface_min_points);
    RTR_READ(*icp, c.icp, surface_max_ratio);
    RTR_READ(*icp, c.icp, surface_tangent_sigma_m);
    RTR_READ(*icp, c.icp, pair_shrink);
    RTR_READ(*icp, c.icp, converged_translation_m);
    RTR_READ(*icp, c.icp, converged_rotation_rad);
    icp->validate(c.icp);  // an error names autonomy.localization.icp.<key>
  }
  r.validate(c);
}

void readMpc(const YamlReader& r, control::MpcConfig& c) {
  if (auto w = r.optionalChild("weights")) {
    RTR_READ(*w, c.weights, position);
    RTR_READ(*w, c.weights, heading);
    RTR_READ(*w, c.weights, v);
    RTR_READ(*w, c.weights, w);
    RTR_READ(*w, c.weights, dv);
    RTR_READ(*w, c.weights, dw);
  }
  if (auto m = r.optionalChild("model")) {
    RTR_READ(*m, c.model, horizon);
    RTR_READ(*m, c.model, dt_s);
    RTR_READ(*m, c.model, lag_alpha);
    RTR_READ(*m, c.model, v_max_mps);
    RTR_READ(*m, c.model, w_max_radps);
    RTR_READ(*m, c.model, corridor_m);
  }
  if (auto s = r.optionalChild("speed")) {
    RTR_READ(*s, c.speed, target_mps);
    RTR_READ(*s, c.speed, min_mps);
    RTR_READ(*s, c.speed, end_ramp_m);
    RTR_READ(*s, c.speed, yaw_rate_budget_radps);
  }
  RTR_READ(r, c, feedforward);
  RTR_READ(r, c, warm_start);
  RTR_READ(r, c, max_iterations);
  r.validate(c);
}

#undef RTR_READ

}  // namespace

void readAutonomyConfig(const YamlReader& r, navigation::NavigatorConfig& c) {
  if (auto d = r.optionalChild("detector")) readDetector(*d, c.extraction.detector);
  if (auto e = r.optionalChild("extraction")) {
    e->read("min_range_m", c.extraction.min_range_m);
    e->read("max_range_m", c.extraction.max_range_m);
    e->validate(c.extraction);
  }
  if (auto o = r.optionalChild("odometry")) readOdometry(*o, c.odometry);
  if (auto t = r.optionalChild("teach_map")) readTeachMap(*t, c.teach_map);
  if (auto l = r.optionalChild("localization")) readLocalization(*l, c.localization);
  if (auto m = r.optionalChild("mpc")) readMpc(*m, c.mpc);
  if (auto n = r.optionalChild("navigator")) {
    double odometry_s = c.odometry_latency.seconds();
    if (n->read("odometry_latency_s", odometry_s, Range<double>::between(0.0, 2.0))) {
      c.odometry_latency = Time::fromSeconds(odometry_s);
    }
    double latency_s = c.localization_latency.seconds();
    if (n->read("localization_latency_s", latency_s, Range<double>::between(0.0, 2.0))) {
      c.localization_latency = Time::fromSeconds(latency_s);
    }
    n->read("goal_tolerance_m", c.goal_tolerance_m, Range<double>::between(0.01, 5.0));
  }
  r.validate(c);
}

}  // namespace rtr::sim
