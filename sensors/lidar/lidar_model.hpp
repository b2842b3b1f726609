#pragma once
// LidarModel: a spinning multi-beam LiDAR (an Ouster OS1-128 by default, docs/method.md §11)
// cast against any RayCaster. Output is the autonomy's LidarScan: the valid returns of one
// rotation in the lidar frame, each with its beam, column and column time.
//
// Timing and frames: column c is measured at t_c = start + c * scanPeriod() / columns from the
// pose T_world_lidar(t_c) = truth.poseAt(t_c) * T_robot_lidar (motion distortion). Its azimuth in
// the lidar frame (REP-103: x forward, z up) is pi - 2 pi c / columns: the Ouster spins clockwise
// seen from above and starts each frame at the back, at its connector (Ouster OS1 user manual,
// "Lidar Range to XYZ"). Beam b looks up at elevation top - b (top - bottom) / (beams - 1):
// beam 0 is the highest. LidarScan::stamp is t_(columns/2).
//
// Per beam (each effect a switch in LidarConfig, constants cited there):
//  1. The beam's central ray is cast (a column is one fan: RayCaster::intersectFan).
//  2. Where it matters the beam is resolved into sub-rays over its Gaussian footprint
//     (beam_divergence): beams whose central ray meets a surface with gaps (vegetation, fences)
//     or an edge (a miss beside a hit, or ranges bending across the beam). Each sub-ray
//     carries 1/N of the power and passes a gap surface with its nir_gap_fraction.
//  3. Returns: sub-ray hits are grouped by range; a group's power is
//     P = sum_i w_i rho_i cos(theta_i) / r_i^2 (Lambertian), compared with the detection floor
//     P_floor = rho_ref / r_ref^2 (80% at 120 m: the datasheet's range; this also gives its 10%
//     figure, 120 m sqrt(0.1 / 0.8) = 42 m). The first group above the floor is the return (first
//     return), at its power-weighted mean range; closer than min_range_m it is dropped.
//  4. Range noise: Gaussian with the datasheet's repeatability at the return's SNR,
//     SNR = snr_at_floor * P / P_floor; intensity = 100 * sum_i w_i rho_i cos(theta_i) (the
//     range-corrected reflectivity channel of the Ouster, percent for a Lambertian target).
// Randomness: one stream per (seed, scan_index, column), from makeRng(seed, "sensors/lidar"):
// scans are identical whatever the thread count. scan() runs on `threads` threads (the caller
// included), kept in a pool for the model's lifetime.
#include <cstdint>
#include <memory>
#include <vector>

#include "autonomy/common/messages.hpp"
#include "autonomy/common/se3.hpp"
#include "autonomy/common/serialize.hpp"
#include "autonomy/common/time.hpp"
#include "sensors/lidar/lidar_weather.hpp"
#include "sensors/raycast/ray_caster.hpp"
#include "sensors/trajectory.hpp"
#include "worlds/weather.hpp"
#include "worlds/world_description.hpp"

namespace rtr::sensors {

struct LidarConfig {
  // --- Scanning geometry and timing (Ouster OS1-128 datasheet, Gen 1) ---
  int num_beams = 128;
  /// Elevations of the highest and the lowest beam, beams spaced uniformly between them (the
  /// datasheet's +/-22.5 deg vertical field of view for the 128-beam model; a unit's measured
  /// beam_altitude_angles are close to uniform).
  double elevation_top_deg = 22.5;
  double elevation_bottom_deg = -22.5;
  /// Columns per rotation: 512, 1024 or 2048 (2048 only at 10 Hz). 512 at 10 Hz is the mode the
  /// published Warthog configuration implies (0.703 deg horizontal).
  int columns = 512;
  double rotation_hz = 10.0;  ///< 10 or 20 Hz.
  /// Lidar in the robot frame (base_link on the axle plane); the robot calibration's
  /// T_robot_lidar replaces it.
  SE3 T_robot_lidar = SE3(SO3(), Vec3(0.0, 0.0, 0.95));
  /// Range window (datasheet: 0.8-120 m). Returns closer than min_range_m are dropped; rays are
  /// cast to max_range_m.
  double min_range_m = 0.8;
  double max_range_m = 120.0;

  // --- Effects ---
  /// Each column from the pose at its own time; off: every column from the pose at the scan's
  /// middle time (a sensor with a global shutter).
  bool motion_distortion = true;
  /// Lambertian cos(theta) in the return power and the intensity; off: every surface is seen at
  /// normal incidence.
  bool incidence_dependence = true;
  /// Drop returns whose power is below the detection floor; off: every hit within
  /// max_range_m is a return (and its SNR is at least snr_at_floor).
  bool detection_floor = true;
  /// The floor: a Lambertian target of floor_reflectivity at floor_range_m, normal incidence,
  /// is just detected (datasheet: 120 m at 80%, 100 klx sunlight, false positive rate 1e-4).
  double floor_reflectivity = 0.8;
  double floor_range_m = 120.0;
  /// SNR of a return at the floor. The datasheet quotes repeatability down to SNR 12 only, so
  /// the floor lies below; 4 is the threshold of a 1e-4 false-alarm rate on Gaussian noise
  /// (3.7 sigma).
  double snr_at_floor = 4.0;
  /// Gaussian range noise with the datasheet's 1-sigma repeatability, interpolated in log-log
  /// between its points: SNR > 250: 1.5 cm, SNR 100: 3 cm, SNR 12: 10 cm (extrapolated below
  /// 12 with the 12-100 slope, constant above 250).
  bool range_noise = true;
  double repeatability_snr250_m = 0.015;
  double repeatability_snr100_m = 0.03;
  double repeatability_snr12_m = 0.10;
  /// Beam divergence: resolve a beam into divergence_rays sub-rays over its Gaussian footprint
  /// (FWHM beam_divergence_deg, datasheet 0.18 deg for the 128-beam model) where its central
  /// ray meets a surface with gaps or an edge; elsewhere the beam is assumed filled by one
  /// surface. Off: one ray per beam, gaps still let the central ray pass.
  bool beam_divergence = true;
  double beam_divergence_deg = 0.18;
  /// Diameter of a beam where it leaves the sensor: the OS1 datasheet's "beam diameter exiting
  /// sensor", 10 mm, read as a full width at half maximum like the divergence. Near the sensor it,
  /// not the divergence, sets how wide a beam is (a flake 1 m out meets a 10 mm beam, not a 3 mm
  /// one); the falling-snow model uses it (lidar_weather.hpp).
  double beam_exit_diameter_m = 0.010;
  int divergence_rays = 8;
  /// Resolve every beam into sub-rays, not only at gaps and edges (exact, divergence_rays times
  /// the rays; for tests and reference runs).
  bool divergence_everywhere = false;
  /// An edge, where a beam is resolved: a neighbouring beam (in its column or its row) misses
  /// where this one hits (or the other way round), or the central ranges bend by more than this
  /// across the beam (|r_prev + r_next - 2 r|: centimetres on a plane at any incidence up to
  /// about 80 deg, the step's height at a step).
  double edge_range_jump_m = 0.3;
  /// Sub-ray hits closer than this in range form one return (the pulse's range spread).
  double return_merge_m = 0.3;
  /// Most gap surfaces a ray passes before it stops (each costs one more cast).
  int max_gap_crossings = 4;

  /// Worker threads of scan(), the caller included. 0: the simulator chooses (2 when the model
  /// is used alone). Scans are identical at any count.
  int threads = 0;
  /// Nice level of the workers scan() starts (sensors::lowerThreadPriority(); 0: default
  /// priority). The simulator sets it from SimulatorConfig::lidar_nice; scans do not depend on it.
  int thread_nice = 0;

  /// Weather physics (lidar_weather.hpp): extinction, soft returns of fog and dust, particles of
  /// snow and rain. Only applies once LidarModel::setWeather has been given weather.
  LidarWeatherConfig weather_effects;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_DERIVED(a, T_robot_lidar, "the robot calibration's T_robot_lidar");
    RTR_FIELD(a, num_beams, "beams (rows of the range image; OS1-128: 128)");
    RTR_FIELD(a, elevation_top_deg, "elevation of beam 0, the highest (OS1-128: +22.5 deg)");
    RTR_FIELD(a, elevation_bottom_deg, "elevation of the lowest beam (OS1-128: -22.5 deg)");
    RTR_FIELD(a, columns, "columns per rotation: 512, 1024 or 2048 (2048 only at 10 Hz)");
    RTR_FIELD(a, rotation_hz, "rotations per second: 10 or 20");
    RTR_FIELD(a, min_range_m, "returns closer than this are dropped (OS1: 0.8 m)");
    RTR_FIELD(a, max_range_m, "rays are cast to this range (OS1: 120 m)");
    RTR_FIELD(a, motion_distortion,
              "cast each column from the pose at its own time; off: all from the middle pose");
    RTR_FIELD(a, incidence_dependence,
              "Lambertian cos(incidence) in return power and intensity; off: normal incidence");
    RTR_FIELD(a, detection_floor, "drop returns whose power is below the detection floor");
    RTR_FIELD(a, floor_reflectivity,
              "reflectivity of the target detected at floor_range_m (OS1 datasheet: 0.8)");
    RTR_FIELD(a, floor_range_m,
              "range at which a floor_reflectivity target is just detected (OS1: 120 m)");
    RTR_FIELD(a, snr_at_floor, "SNR of a return at the detection floor (1e-4 false alarms: 4)");
    RTR_FIELD(a, range_noise, "add Gaussian range noise with the datasheet's repeatability");
    RTR_FIELD(a, repeatability_snr250_m, "1-sigma range repeatability at SNR 250 and above");
    RTR_FIELD(a, repeatability_snr100_m, "1-sigma range repeatability at SNR 100");
    RTR_FIELD(a, repeatability_snr12_m, "1-sigma range repeatability at SNR 12");
    RTR_FIELD(a, beam_divergence,
              "resolve beams into sub-rays over their footprint at gaps and edges");
    RTR_FIELD(a, beam_divergence_deg, "full width at half maximum of a beam (OS1-128: 0.18 deg)");
    RTR_FIELD(a, beam_exit_diameter_m,
              "beam diameter leaving the sensor, full width at half maximum (OS1: 10 mm)");
    RTR_FIELD(a, divergence_rays, "sub-rays of a resolved beam");
    RTR_FIELD(a, divergence_everywhere,
              "resolve every beam into sub-rays, not only at gaps and edges (reference)");
    RTR_FIELD(a, edge_range_jump_m,
              "ranges bending by more than this across a beam (second difference) mark an edge");
    RTR_FIELD(a, return_merge_m, "sub-ray hits closer than this in range form one return");
    RTR_FIELD(a, max_gap_crossings, "most gap surfaces a ray passes before it stops");
    RTR_FIELD(a, threads, "worker threads of scan() (0: 2; scans do not depend on it)");
    RTR_DERIVED(a, thread_nice, "simulation.lidar_nice");
    RTR_FIELD(a, weather_effects, "the weather's effects on the LiDAR (each a switch)");
  }
  void validate() const;

  double columnAzimuthRad(int column) const;
  double beamElevationRad(int beam) const;
};

/// Diagnostics of the last scan (for benchmarks).
struct LidarScanStats {
  std::uint64_t rays = 0;               ///< Rays cast: central, sub-rays and gap continuations.
  std::uint64_t central_rays = 0;       ///< One per beam.
  std::uint64_t resolved_beams = 0;     ///< Beams resolved into sub-rays.
  std::uint64_t weather_particles = 0;  ///< Snow flakes or rain drops drawn in the beams.
  std::uint64_t particle_returns = 0;   ///< Returns from a particle.
  std::uint64_t soft_returns = 0;       ///< Returns from fog or dust (the medium's backscatter).
};

class WorkerPool;
struct LidarColumnScratch;

class LidarModel {
 public:
  /// Validates `config`; `world` supplies the materials (indexed by MaterialId); `caster` and
  /// `world` must outlive the model.
  LidarModel(const LidarConfig& config, const RayCaster& caster,
             const worlds::WorldDescription& world, std::uint64_t seed);
  ~LidarModel();
  LidarModel(const LidarModel&) = delete;
  LidarModel& operator=(const LidarModel&) = delete;

  /// The weather the beams pass through from now on. `seed` keys its randomness (the particles'
  /// streams, makeRng(seed, "weather/lidar"), keyed further by scan index and column);
  /// `drive_start` is the time from which dust clouds drift. Clear weather (the default, or only
  /// a ground state) leaves every scan as without weather, bit for bit. `weather` must be valid.
  void setWeather(const worlds::Weather& weather, std::uint64_t seed, Time drive_start);
  /// The weather's physics at this sensor; nullptr while the weather is clear.
  const LidarWeather* weather() const { return weather_.get(); }

  /// One rotation from `start`; `scan_index` keys the randomness (use the scan count).
  LidarScan scan(const Trajectory& truth, Time start, std::int64_t scan_index);

  Time scanPeriod() const;
  /// Time of column c from the start of its scan.
  Time columnTime(int column) const;
  const LidarConfig& config() const { return config_; }
  const LidarScanStats& lastStats() const { return stats_; }
  /// 1-sigma range noise at a given SNR (the datasheet's repeatability curve).
  double rangeSigma(double snr) const;

 private:
  void castCentral(int column, int worker);
  void resolveColumn(int column, int worker, std::int64_t scan_index, std::vector<LidarPoint>& out);
  struct BeamReturn;
  // Weather on one beam: draws its particles and attenuates its echoes (sorted by range) ...
  void attenuateEchoes(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_s,
                       Rng& rng, LidarColumnScratch& s) const;
  // ... then lets a particle or the medium's soft return take the place of the hard return.
  void weatherReturn(const LidarColumnScratch& s, double limit_m, BeamReturn& ret) const;

  LidarConfig config_;
  const RayCaster& caster_;
  std::vector<worlds::Material> materials_;
  std::uint64_t seed_ = 0;
  std::vector<Eigen::Vector3d> beam_dir_lidar_;  // [beam x column], unit, lidar frame
  // Per scan: column poses, central hits [column * beams + beam], points per column.
  std::vector<SE3> T_world_lidar_;
  std::vector<RayHit> central_;
  std::vector<std::vector<LidarPoint>> column_points_;
  std::vector<std::unique_ptr<LidarColumnScratch>> scratch_;  // per worker
  std::unique_ptr<WorkerPool> pool_;
  LidarScanStats stats_;
  std::unique_ptr<LidarWeather> weather_;  // null: clear
  std::uint64_t weather_seed_ = 0;
  Time drive_start_;
  Time scan_start_;
};

}  // namespace rtr::sensors
