#pragma once
// Navigator: the teach-and-repeat state machine (docs/method.md §1, docs/architecture.md §1).
// Messages in (RadarScan or LidarScan, GyroSample), commands and status out: what a robot's
// driver calls. NavigatorConfig::sensor chooses the sensor pipeline (sensor_pipeline.hpp: scan
// in, odometry settings, submap payload, localizer); everything below is the same for both.
//
// States:
//   kIdle    no route; command() halts (0, 0).
//   kTeach   startTeach(map_path): each scan is extracted (the pipeline's extract()), fed to the
//            odometry (odometry::IcpGyroOdometry, 100 Hz gyro extrapolation between scans) and
//            to the map builder (mapping::TeachMapBuilder); every vertex added is written at once
//            (mapping::MapWriter, one transaction per vertex). The robot is driven by someone
//            else: command() halts. finishTeach() closes the file and returns to kIdle.
//   kRepeat  startRepeat(map_path): loads the map, builds the control path from the vertices'
//            T_world_vertex, starts a fresh odometry and a Localizer at vertex 0 (the robot is
//            assumed at the teach start). Each scan: extraction, odometry, localization with the
//            odometry prior. command(t) every 100 ms: PathTrackingMpc from the pose
//            T_teach_robot(t) = T_teach_robot(t_loc) * T_odom_robot(t_loc)^-1 * T_odom_robot(t)
//            (the last localized pose chained with the odometry's gyro extrapolation since).
//            Until the first localization result is usable the command is (0, 0).
//            Reaching the path end (remaining < goal_tolerance_m) returns to kIdle.
//   kHalted  the MPC reported the corridor infeasible (or another failure, see HaltReason), or the
//            localizer is lost: the command is (0, 0) and the halt is counted; the simulator counts
//            it as an intervention. resumeRepeat() (after the robot was brought back) re-enters
//            kRepeat at the closest vertex; stop() returns to kIdle.
//
// Compute latency is modelled, never measured: in a repeat, a scan's odometry result becomes
// usable `odometry_latency` after the scan's last azimuth (the time the driver delivered it), its
// localization `localization_latency` after it, or both when the next scan arrives if that is
// sooner; a command before then still chains from the previous state (the last localization,
// the odometry since, extrapolated by the gyro). Both run on a background thread meanwhile
// (background_localization), with the same results as inline. Solve times
// reported by the MPC are for reporting only. Nothing here reads a clock; same messages ->
// identical commands. Map-file errors throw mapping::MapStoreError from startTeach/startRepeat (not
// per message).
#include <cstdint>
#include <deque>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>

#include "autonomy/common/messages.hpp"
#include "autonomy/common/serialize.hpp"
#include "autonomy/control/path_tracking_mpc.hpp"
#include "autonomy/control/teach_path.hpp"
#include "autonomy/lidar/lidar_config.hpp"
#include "autonomy/localization/localizer.hpp"
#include "autonomy/mapping/map_store.hpp"
#include "autonomy/mapping/teach_map_builder.hpp"
#include "autonomy/navigation/sensor_pipeline.hpp"
#include "autonomy/navigation/serial_worker.hpp"
#include "autonomy/odometry/icp_gyro_odometry.hpp"
#include "autonomy/radar/point_extractor.hpp"

namespace rtr::navigation {

/// The sensor the stack teaches and repeats with.
enum class Sensor { kRadar, kLidar };
inline std::span<const EnumName<Sensor>> enumNames(Sensor) {
  static constexpr EnumName<Sensor> kNames[] = {{Sensor::kRadar, "radar"},
                                                {Sensor::kLidar, "lidar"}};
  return kNames;
}

struct NavigatorConfig {
  /// The sensor pipeline: radar (detector, extraction, odometry, localization below) or LiDAR
  /// (`lidar`). Teach map, MPC and latencies are shared.
  Sensor sensor = Sensor::kRadar;
  radar::DetectorConfig detector;
  radar::PointExtractorConfig extraction;
  /// The radar odometry; T_robot_sensor is the radar extrinsic (also used to put scans in the
  /// robot frame).
  odometry::OdometryConfig odometry;
  mapping::TeachMapConfig teach_map;
  localization::LocalizerConfig localization;
  control::MpcConfig mpc;
  /// Control period (docs/method.md §6: the MPC runs at 10 Hz). command() calls closer than this
  /// to the last solve repeat the last command.
  Time control_period = Time::fromMillis(100);
  /// Modelled time from a repeat scan's delivery (last azimuth) to its odometry result
  /// (extraction and the radar-gyro ICP): 100 ms, a conservative bound for the published stack's
  /// per-scan odometry on a laptop CPU at 4 Hz (the scan period is 250 ms). In a teach the
  /// odometry is used at once (nothing is driven from it).
  Time odometry_latency = Time::fromMillis(100);
  /// Modelled time from a repeat scan's delivery to its localization result (the localization
  /// ICP against the teach submap, which starts from the scan's odometry): at least
  /// odometry_latency; 100 ms, both results together. A longer one models the published stack,
  /// which localizes in its own thread behind the odometry while its controller chains the
  /// latest localization with the odometry since (as command() does). 100 ms is the default
  /// because a localization that lags the odometry lets the sparse east of the Mars Dome Loop
  /// lose it; 200 ms runs faster, as the commands then wait only for the odometry
  /// (docs/performance.md §1). A scan's results are used when the next scan arrives at the
  /// latest (the odometry takes one scan at a time), so a latency above the scan period acts as
  /// one scan period.
  Time localization_latency = Time::fromMillis(100);
  /// Runs each repeat scan's odometry ICP and localization on a background thread while the
  /// caller goes on (the results are used only when their time comes, so they are the same
  /// either way; false runs them inside onRadar()).
  bool background_localization = true;
  /// The repeat ends when the robot's projection is this close to the path end (m).
  double goal_tolerance_m = 0.15;
  /// Name recorded in the map's metadata.
  std::string map_name = "teach";
  std::string software_version = "unknown";

  /// The LiDAR pipeline (sensor: lidar); its odometry's T_robot_sensor is the LiDAR extrinsic.
  lidar::LidarConfig lidar;

  template <class Archive>
  void serialize(Archive& a) {
    RTR_FIELD(a, sensor, "the sensor pipeline: radar or lidar");
    RTR_FIELD(a, detector, "the radar's peak detector along each azimuth");
    RTR_FIELD(a, extraction, "the range gate of the radar point extraction");
    RTR_FIELD(a, odometry, "radar-gyro odometry");
    RTR_FIELD(a, teach_map, "vertices, submaps and edges of the teach map");
    RTR_FIELD(a, localization, "localization against the teach map");
    RTR_FIELD(a, mpc, "the path-tracking MPC");
    RTR_FIELD(a, lidar, "the LiDAR pipeline (sensor: lidar)");
    a.field("control_period_s", control_period, "commands closer to the last solve repeat it");
    a.field("odometry_latency_s", odometry_latency, "modelled scan-to-odometry latency (repeat)");
    a.field("localization_latency_s", localization_latency,
            "modelled scan-to-localization latency (repeat), at least odometry_latency_s");
    RTR_FIELD(a, background_localization, "run each scan's ICPs on a background thread");
    RTR_FIELD(a, goal_tolerance_m, "the repeat ends this close to the path end");
    RTR_DERIVED(a, map_name, "the scenario's name");
    RTR_DERIVED(a, software_version, "the program's version");
  }
  void validate() const;
};

enum class NavigatorState { kIdle, kTeach, kRepeat, kHalted };
const char* toString(NavigatorState s);

enum class HaltReason {
  kNone,
  kMpcInfeasible,   ///< The corridor cannot be kept (intervention).
  kMpcFailure,      ///< Solver error or an iteration limit without a feasible point.
  kLocalizationLost,///< Localizer lost for max_consecutive_poor scans.
};
const char* toString(HaltReason r);

struct NavigatorStatus {
  NavigatorState state = NavigatorState::kIdle;
  HaltReason halt_reason = HaltReason::kNone;
  /// True from a halt until resumeRepeat()/stop(): the simulator counts one intervention per halt.
  bool intervention_requested = false;
  bool repeat_completed = false;  ///< The last repeat reached the path end.
  std::optional<odometry::OdometryResult> last_odometry;
  std::optional<localization::LocalizationResult> last_localization;  ///< incl. lateral_error_m
  std::optional<control::MpcStatus> last_mpc_status;
  double last_mpc_lateral_error_m = 0.0;  ///< From the MPC's pose estimate at the last solve.
  double path_remaining_m = 0.0;
  int map_vertices = 0;         ///< Vertices written (teach) or loaded (repeat).
  int scans = 0;                ///< Radar scans received (all states).
  int scans_processed = 0;      ///< Scans of the pipeline's sensor it extracted points from.
  /// Points the pipeline extracted from them (radar: the detector's; LiDAR: after cropping and
  /// voxel downsampling), for the points per scan of a drive.
  std::int64_t scan_points = 0;
  int gyro_samples = 0;
  int odometry_failures = 0;    ///< Scans the odometry rejected (in a repeat: counted when used).
  int localization_failures = 0;///< Scans not localized (poor match or lost), counted when used.
  int mpc_solves = 0;
  int mpc_failures = 0;         ///< Solves whose command was not used.
  int halts = 0;                ///< Transitions into kHalted.
};

class Navigator {
 public:
  explicit Navigator(const NavigatorConfig& config);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  /// Starts a teach writing a new map file at `map_path` (an existing file is an error).
  void startTeach(const std::filesystem::path& map_path);
  /// Ends the teach: closes the file; returns the number of vertices written.
  int finishTeach();
  /// Starts a repeat of the map at `map_path`; the robot is at the teach start (vertex 0) with
  /// T_vertex0_robot (identity by default) as the localizer's initial guess.
  void startRepeat(const std::filesystem::path& map_path, const SE3& T_vertex0_robot = SE3());
  /// After a halt, once the robot is back near the path: resumes the repeat (MPC warm start reset)
  /// from the pose estimated at the latest message received (the localizer kept tracking while
  /// the robot was driven back).
  void resumeRepeat();
  /// Leaves any state for kIdle (an open teach is finished first).
  void stop();

  /// A scan of the configured sensor (the other sensor's scans are counted and ignored).
  void onRadar(const RadarScan& scan);
  void onLidar(const LidarScan& scan);
  void onGyro(const GyroSample& sample);
  /// The velocity command at time t (call every control period; (0, 0) unless repeating).
  VelocityCommand command(Time t);
  /// Applies the localization results that are ready by t without solving the MPC (command() does
  /// this too): for a repeat driven by someone else, where the stack only localizes.
  void update(Time t);
  /// The points extracted from the last scan (sensor frame, per-point azimuth/column stamps).
  const PointCloud& lastPoints() const { return last_points_; }

  NavigatorStatus status() const { return status_; }
  NavigatorState state() const { return status_.state; }
  /// The pose the MPC uses at time t in the teach frame (repeat only; identity otherwise).
  SE3 estimatedPose(Time t) const;
  /// The teach map of the current repeat / the map being taught (nullptr in idle).
  const mapping::TeachMap* map() const;
  const control::TeachPath& controlPath() const { return control_path_; }
  /// The last MPC result (predicted trajectory, diagnostics), if any.
  const std::optional<control::MpcResult>& lastMpc() const { return last_mpc_; }

  /// The control path of a map: the vertices' T_world_vertex projected on the plane.
  static control::TeachPath controlPathOf(const mapping::TeachMap& map);

 private:
  /// What the background worker makes of one repeat scan, in two jobs: the odometry's solution
  /// and, unless the odometry ignored the scan, its localization (started from that solution).
  struct PendingScan {
    Time odometry_ready, localization_ready;
    std::shared_ptr<odometry::ScanSolution> solution;  // written by the odometry job
    std::future<void> odometry;                        // the odometry job has run
    std::future<std::optional<localization::LocalizationResult>> localization;
    std::optional<SE3> T_odom_robot;  // set when the odometry is applied: the chain's anchor
  };
  /// Whether scans are processed now (teach, repeat, halted).
  bool processesScans() const;
  /// A scan of either sensor after its pipeline's extract().
  void onScan(std::optional<SensorPoints> points, Time scan_stamp);
  void onTeachScan(const SensorPoints& points);
  void onRepeatScan(const SensorPoints& points, Time scan_stamp);
  /// Applies the odometry and localization of the pending scans ready by t (all with `all`).
  void applyReadyScans(Time t, bool all = false);
  /// Applies a pending scan's odometry; false when the odometry ignored the scan (out of order).
  bool applyOdometry(PendingScan& p);
  void applyLocalization(const localization::LocalizationResult& result, const SE3& T_odom_robot);
  /// Waits until no scan is being processed (before the localizer is reset or destroyed).
  void finishLocalizations();
  void halt(HaltReason reason);

  NavigatorConfig config_;
  std::unique_ptr<SensorPipeline> pipeline_;
  std::unique_ptr<odometry::IcpGyroOdometry> odometry_;
  std::unique_ptr<mapping::TeachMapBuilder> builder_;
  std::unique_ptr<mapping::MapWriter> writer_;
  std::unique_ptr<mapping::TeachMap> repeat_map_;
  std::unique_ptr<localization::ScanLocalizer> localizer_;
  std::unique_ptr<control::PathTrackingMpc> mpc_;
  control::TeachPath control_path_;
  std::deque<PendingScan> pending_;
  // The next repeat scan's ICP map, built on the background thread after the last applyScan()
  // (invalid: none built; the scan's job then builds it).
  std::future<std::shared_ptr<const odometry::IcpMap>> next_icp_map_;
  // The localization the MPC chains from (teach frame) and the odometry pose at its stamp.
  std::optional<SE3> T_teach_robot_loc_;
  SE3 T_odom_robot_loc_;
  SE3 T_teach_odom_start_;  // used before the first localization: the initial guess
  std::optional<Time> last_solve_;
  VelocityCommand last_command_;
  std::optional<control::MpcResult> last_mpc_;
  PointCloud last_points_;
  Time last_message_;  // stamp of the latest gyro sample or radar scan
  NavigatorStatus status_;
  // Last: destroyed first, so no localization still runs when the localizer and map go.
  std::unique_ptr<SerialWorker> localization_worker_;
};

}  // namespace rtr::navigation
