#pragma once
// The `autonomy:` section of a scenario: overrides of the radar teach-and-repeat stack's configs
// (navigation::NavigatorConfig and the modules inside it). A key has the name of the struct member
// it sets, so a sweep can vary any of them (`autonomy: {detector: {bfar_b: 300}}`):
//
//   autonomy:
//     detector:     {method: bfar|cacfar|gocfar|kstrongest, training_cells, guard_cells, bfar_a,
//                    bfar_b, cacfar_pfa, gocfar_a, gocfar_b, kstrongest_k, kstrongest_min_byte}
//     extraction:   {min_range_m, max_range_m}
//     odometry:     {use_gyro, gyro_variance_rad2, gyro_rate_variance, map_voxel_m,
//                    map_lifetime_scans, scan_voxel_m, icp: {max_iterations, initial_pairing_m,
//                    final_pairing_m, cauchy_k, point_sigma_m}}
//     teach_map:    (vertex and submap spacing, see mapping::TeachMapConfig; submap_source:
//                    recent_scans|sliding_map, submap_scans, submap_voxel_m,
//                    submap_max_points)
//     localization: {min_matched_points, min_matched_ratio, max_consecutive_poor,
//                    prior_longitudinal_sigma_m, prior_lateral_sigma_m, prior_rotation_sigma_rad,
//                    scan_voxel_m,
//                    scan_min_range_m, nearest_submap,
//                    search: {window_back, window_ahead, rotation_weight_m},
//                    icp: {max_iterations, initial_max_pair_m, final_max_pair_m, cauchy_k,
//                    point_sigma_m, surface_radius_m, surface_min_points, surface_max_ratio,
//                    surface_tangent_sigma_m, pair_shrink, converged_translation_m,
//                    converged_rotation_rad}}
//     mpc:          {weights: {position, heading, v, w, dv, dw}, model: {horizon, dt_s, lag_alpha,
//                    v_max_mps, w_max_radps, corridor_m}, speed: {target_mps, min_mps, end_ramp_m,
//                    yaw_rate_budget_radps}, feedforward, warm_start, max_iterations}
//     navigator:    {odometry_latency_s, localization_latency_s, goal_tolerance_m}
//
// The robot's extrinsics (T_robot_radar, the gyro's rotation) are not here: the stack is given the
// same calibration the simulated sensors are mounted with (sensors.radar.T_robot_radar,
// sensors.T_robot_gyro), as a calibrated robot would be.
#include "autonomy/navigation/navigator.hpp"
#include "sim/yaml_reader.hpp"

namespace rtr::sim {

/// Reads the overrides of `autonomy` into `config` (validated, errors at file:line:column).
void readAutonomyConfig(const YamlReader& autonomy, navigation::NavigatorConfig& config);

}  // namespace rtr::sim
