#include "sim/simulator.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <queue>
#include <variant>

#include "autonomy/common/config_error.hpp"
#include "sim/cpu_clock.hpp"
#include "sim/truth_window.hpp"

namespace rtr::sim {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Event periods: at most 10 kHz (a shorter period only makes a run endless) and at most an hour.
void checkPeriod(double v, const char* key) {
  checkConfig(std::isfinite(v) && v >= 1e-4 && v <= 3600.0, key,
              std::string("must be in [0.0001, 3600] s, got ") + num(v));
}
void checkLatency(double v, const char* key) {
  checkConfig(std::isfinite(v) && v >= 0.0 && v <= 10.0, key,
              std::string("must be in [0, 10] s, got ") + num(v));
}

// A scan of scan stream `stream` (0 radar, 1 LiDAR), looked up by its index when delivered (it may
// still be rendering when it is queued).
struct ScanRef {
  int stream;
  std::int64_t index;
};

// A message waiting for its delivery time.
struct Delivery {
  Time at;
  std::uint64_t seq;
  std::variant<ScanRef, GyroSample, GpsFix> message;
  bool operator>(const Delivery& o) const { return at != o.at ? at > o.at : seq > o.seq; }
};

// The models behind the scheduler's one ScanSensor interface.
class RadarStreamSensor : public ScanSensor {
 public:
  explicit RadarStreamSensor(std::unique_ptr<RadarSensor> radar) : radar_(std::move(radar)) {}
  SensorScan scan(const sensors::Trajectory& truth, Time start, std::int64_t index) override {
    return radar_->scan(truth, start, index);
  }
  Time lastSampleTime() const override { return radar_->scanPeriod() - radar_->azimuthPeriod(); }
  Time scanPeriod() const override { return radar_->scanPeriod(); }

 private:
  std::unique_ptr<RadarSensor> radar_;
};

class LidarStreamSensor : public ScanSensor {
 public:
  explicit LidarStreamSensor(std::unique_ptr<LidarSensor> lidar) : lidar_(std::move(lidar)) {}
  SensorScan scan(const sensors::Trajectory& truth, Time start, std::int64_t index) override {
    return lidar_->scan(truth, start, index);
  }
  Time lastSampleTime() const override { return lidar_->lastColumnTime(); }
  Time scanPeriod() const override { return lidar_->scanPeriod(); }

 private:
  std::unique_ptr<LidarSensor> lidar_;
};

template <class Sensor, class Stream>
std::vector<std::unique_ptr<ScanSensor>> asScanSensors(std::vector<std::unique_ptr<Sensor>>& in) {
  std::vector<std::unique_ptr<ScanSensor>> out;
  for (auto& s : in) out.push_back(std::make_unique<Stream>(std::move(s)));
  in.clear();
  return out;
}

}  // namespace

void LatencyConfig::validate() const {
  checkLatency(radar_s, "radar_s");
  checkLatency(lidar_s, "lidar_s");
  checkLatency(gyro_s, "gyro_s");
  checkLatency(gps_s, "gps_s");
  checkLatency(command_s, "command_s");
}

void SimulatorConfig::validate() const {
  checkPeriod(control_period_s, "control_period_s");
  checkPeriod(gyro_period_s, "gyro_period_s");
  checkPeriod(gps_period_s, "gps_period_s");
  checkPeriod(truth_period_s, "truth_period_s");
  // Up to 11 days of simulated time: far beyond any run, well inside rtr::Time (292 years).
  checkConfig(std::isfinite(max_sim_time_s) && max_sim_time_s > 0.0 && max_sim_time_s <= 1e6,
              "max_sim_time_s", "must be in (0, 1e6] s, got " + num(max_sim_time_s));
  checkPeriod(progress_period_s, "progress_period_s");
  checkConfig(radar_workers >= 0 && radar_workers <= 64, "radar_workers",
              "must be in [0, 64], got " + std::to_string(radar_workers));
  checkConfig(dataset_radar_workers >= 0 && dataset_radar_workers <= 64, "dataset_radar_workers",
              "must be in [0, 64], got " + std::to_string(dataset_radar_workers));
  checkConfig(lidar_workers >= 0 && lidar_workers <= 64, "lidar_workers",
              "must be in [0, 64], got " + std::to_string(lidar_workers));
  checkConfig(radar_nice >= 0 && radar_nice <= 19, "radar_nice",
              "must be in [0, 19], got " + std::to_string(radar_nice));
  checkConfig(lidar_nice >= 0 && lidar_nice <= 19, "lidar_nice",
              "must be in [0, 19], got " + std::to_string(lidar_nice));
  try {
    latency.validate();
  } catch (const ConfigError& e) {
    throw ConfigError("latency." + e.key(), e.message());
  }
}

// One scanning sensor's scans: their render pool, timing and the deliveries still to come.
// Scans of a stream tile time: scan i starts at t0 + i * scan_period, and its last sample is
// last_sample_offset after that.
struct ScanStream {
  std::unique_ptr<RenderPool> pool;
  Time scan_period, last_sample_offset, latency;
  std::int64_t next_scan = 0;      // next scan to submit for rendering
  std::int64_t next_delivery = 0;  // next scan whose last sample has not passed yet
  std::map<std::int64_t, SensorScan> for_delivery;  // collected scans still to be delivered
};

struct Simulator::Impl {
  std::vector<ScanStream> streams;  // [0] radar, [1] LiDAR (either may have no pool)
  std::priority_queue<Delivery, std::vector<Delivery>, std::greater<>> deliveries;
  std::deque<std::shared_ptr<TruthWindow>> open_windows;  // submitted scans still being simulated
  std::deque<VelocityCommand> pending_commands;           // in apply-time order
  std::deque<Time> pending_apply_at;
  std::uint64_t seq = 0;
};

Simulator::Simulator(const SimulatorConfig& config, SimulatorParts parts)
    : impl_(std::make_unique<Impl>()), config_(config), parts_(std::move(parts)) {
  config_.validate();
  if (parts_.plant == nullptr) throw ConfigError("vehicle", "the simulator needs a vehicle");
  const PlantState s = parts_.plant->state();
  truth_.push(TruthSample{s.stamp, s.T_world_robot, s.twist_robot});
}

Simulator::~Simulator() = default;

/// One call of run(): the schedules, the counters and a function per part of a physics tick.
class Simulator::Loop {
 public:
  Loop(Simulator& sim, const std::atomic<bool>* stop);
  RunResult run();

 private:
  /// Hands the radar and LiDAR models to their render pools and takes the scan timing from them.
  void startScans();
  void startStream(ScanStream& stream, std::vector<std::unique_ptr<ScanSensor>> sensors,
                   int workers, const char* workers_key, Time latency, int nice);
  /// Asks the command source at the control ticks due by now and applies the commands whose
  /// latency has passed; true when the source is done.
  bool commands();
  void stepPhysics();
  /// Truth, gyro and GPS samples due by now, each at its own time.
  void sampleSensors();
  /// Submits the scans whose rendering can start and queues the deliveries of those complete.
  void scheduleScans(int stream);
  void deliverDue(bool wait);
  /// True once the scan is rendered; waits for it when `wait`.
  bool scanRendered(const ScanRef& ref, bool wait);
  void deliver(const Delivery& d);
  void notifyScan(RenderedScan&& r);
  void collect(int stream, bool wait_all);
  void collectAll(bool wait_all);
  void reportProgress();
  void finish();
  Time scanStart(const ScanStream& s, std::int64_t i) const {
    return t0_ + Time{s.scan_period.ns * i};
  }

  // Physics CPU is timed on every kPhysicsCpuSampling-th step and scaled: reading a thread's CPU
  // clock is a system call (1.6 us here), and timing all 500 steps per simulated second cost
  // 1.6 ms, a fortieth of the simulation thread's work.
  static constexpr int kPhysicsCpuSampling = 16;

  Simulator& sim_;
  Impl& im_;
  Plant& plant_;
  const std::atomic<bool>* stop_;
  const Time dt_, t0_;
  const Time control_period_, gyro_period_, gps_period_, truth_period_, progress_period_;
  const Time end_limit_;
  const Time lat_gyro_, lat_gps_, lat_cmd_;
  const bool deliver_;
  Time keep_;  // the truth history must cover the oldest window still needed
  RunResult result_;
  Time t_, next_gyro_, next_gps_, next_truth_, next_control_, next_progress_;
  Vec3 last_position_;
  std::int64_t physics_steps_ = 0;
  double physics_cpu_sampled_s_ = 0.0;
};

Simulator::Loop::Loop(Simulator& sim, const std::atomic<bool>* stop)
    : sim_(sim),
      im_(*sim.impl_),
      plant_(*sim.parts_.plant),
      stop_(stop),
      dt_(plant_.physicsStep()),
      t0_(sim.truth_.latest().stamp),
      control_period_(Time::fromSeconds(sim.config_.control_period_s)),
      gyro_period_(Time::fromSeconds(sim.config_.gyro_period_s)),
      gps_period_(Time::fromSeconds(sim.config_.gps_period_s)),
      truth_period_(Time::fromSeconds(sim.config_.truth_period_s)),
      progress_period_(Time::fromSeconds(sim.config_.progress_period_s)),
      end_limit_(t0_ + Time::fromSeconds(sim.config_.max_sim_time_s)),
      lat_gyro_(Time::fromSeconds(sim.config_.latency.gyro_s)),
      lat_gps_(Time::fromSeconds(sim.config_.latency.gps_s)),
      lat_cmd_(Time::fromSeconds(sim.config_.latency.command_s)),
      deliver_(!sim.consumers_.empty()),
      t_(t0_),
      next_gyro_(t0_),
      next_gps_(t0_),
      next_truth_(t0_),
      next_control_(t0_),
      next_progress_(t0_ + progress_period_),
      last_position_(sim.truth_.latest().T_world_robot.translation()) {
  startScans();
}

void Simulator::Loop::startScans() {
  SimulatorParts& parts = sim_.parts_;
  const SimulatorConfig& config = sim_.config_;
  im_.streams.clear();
  im_.streams.resize(2);
  startStream(im_.streams[0], asScanSensors<RadarSensor, RadarStreamSensor>(parts.radars),
              config.radar_workers, "radar_workers", Time::fromSeconds(config.latency.radar_s),
              config.radar_nice);
  startStream(im_.streams[1], asScanSensors<LidarSensor, LidarStreamSensor>(parts.lidars),
              config.lidar_workers, "lidar_workers", Time::fromSeconds(config.latency.lidar_s),
              config.lidar_nice);
  // The truth history must reach back to the start of the oldest scan not yet rendered.
  keep_ = Time::fromSeconds(2.0);
  for (const ScanStream& s : im_.streams) {
    if (s.pool) keep_ = std::max(keep_, s.scan_period + s.latency + Time::fromSeconds(2.0));
  }
}

// Each scan's last sample's time after its start comes from the model.
void Simulator::Loop::startStream(ScanStream& stream,
                                  std::vector<std::unique_ptr<ScanSensor>> sensors, int workers,
                                  const char* workers_key, Time latency, int nice) {
  if (sensors.empty()) return;
  stream.scan_period = sensors.front()->scanPeriod();
  stream.last_sample_offset = sensors.front()->lastSampleTime();
  stream.latency = latency;
  const bool threaded = workers > 0;
  if (threaded && static_cast<int>(sensors.size()) != workers) {
    throw ConfigError(workers_key, "one sensor model per render worker is needed");
  }
  stream.pool = std::make_unique<RenderPool>(std::move(sensors), threaded, sim_.after_render_,
                                             std::size_t{8}, nice);
}

RunResult Simulator::Loop::run() {
  for (;;) {
    if (stop_ != nullptr && stop_->load(std::memory_order_relaxed)) {
      result_.status = RunStatus::kInterrupted;
      break;
    }
    if (sim_.source_ != nullptr && commands()) break;
    if (t_ >= end_limit_) {
      result_.status = RunStatus::kTimeLimit;
      break;
    }
    stepPhysics();
    sampleSensors();
    for (int i = 0; i < static_cast<int>(im_.streams.size()); ++i) scheduleScans(i);
    deliverDue(false);
    sim_.truth_.trimBefore(t_ - keep_);
    reportProgress();
  }
  finish();
  return result_;
}

bool Simulator::Loop::commands() {
  CommandSource& source = *sim_.source_;
  if (next_control_ <= t_) deliverDue(true);
  while (next_control_ <= t_) {
    VelocityCommand cmd = source.command(t_);
    cmd.stamp = t_;
    for (SimObserver* o : sim_.observers_) o->onCommand(cmd);
    im_.pending_commands.push_back(cmd);
    im_.pending_apply_at.push_back(t_ + lat_cmd_);
    ++result_.commands;
    next_control_ += control_period_;
  }
  while (!im_.pending_apply_at.empty() && im_.pending_apply_at.front() <= t_) {
    plant_.command(im_.pending_commands.front());
    im_.pending_commands.pop_front();
    im_.pending_apply_at.pop_front();
  }
  return source.done();
}

void Simulator::Loop::stepPhysics() {
  t_ += dt_;
  if (++physics_steps_ % kPhysicsCpuSampling == 0) {
    ScopedCpu cpu(physics_cpu_sampled_s_);
    plant_.advanceTo(t_);
  } else {
    plant_.advanceTo(t_);
  }
  const PlantState s = plant_.state();
  TruthHistory& truth = sim_.truth_;
  truth.push(TruthSample{t_, s.T_world_robot, s.twist_robot});
  // append() tells when a window has its last sample: it then leaves the list.
  std::erase_if(im_.open_windows, [&](const auto& w) { return w->append(truth.latest()); });
  const Vec3 p = s.T_world_robot.translation();
  result_.distance_m += (p - last_position_).norm();
  last_position_ = p;
}

void Simulator::Loop::sampleSensors() {
  const TruthHistory& truth = sim_.truth_;
  const SimulatorParts& parts = sim_.parts_;
  while (next_truth_ <= t_) {
    const TruthSample ts = truth.at(next_truth_);
    for (SimObserver* o : sim_.observers_) o->onTruth(ts);
    next_truth_ += truth_period_;
  }
  while (parts.gyro != nullptr && next_gyro_ <= t_) {
    const TruthSample ts = truth.at(next_gyro_);
    const Vec3 rate = parts.T_robot_gyro.rotation().inverse() * Vec3(ts.twist_robot.tail<3>());
    const GyroSample g = parts.gyro->sample(next_gyro_, rate);
    for (SimObserver* o : sim_.observers_) o->onGyro(g, rate);
    if (deliver_) im_.deliveries.push(Delivery{next_gyro_ + lat_gyro_, im_.seq++, g});
    ++result_.gyro_samples;
    next_gyro_ += gyro_period_;
  }
  while (parts.gps != nullptr && next_gps_ <= t_) {
    const Vec3 antenna = truth.poseAt(next_gps_) * parts.T_robot_gps.translation();
    const GpsFix f = parts.gps->fix(next_gps_, antenna);
    for (SimObserver* o : sim_.observers_) o->onGps(f, antenna);
    if (deliver_) im_.deliveries.push(Delivery{next_gps_ + lat_gps_, im_.seq++, f});
    ++result_.gps_fixes;
    next_gps_ += gps_period_;
  }
}

// With render workers a scan is submitted as soon as its first sample's time has passed and is
// rendered from a live TruthWindow; rendering inline needs the whole scan simulated first.
void Simulator::Loop::scheduleScans(int stream) {
  ScanStream& s = im_.streams[static_cast<std::size_t>(stream)];
  if (!s.pool) return;
  const bool live_windows = s.pool->threaded();
  for (;;) {
    const Time start = scanStart(s, s.next_scan);
    const Time complete = start + s.last_sample_offset;
    if ((live_windows ? start : complete) > t_) break;
    auto window = std::make_shared<TruthWindow>(sim_.truth_.window(start, t_), complete);
    if (!window->complete()) im_.open_windows.push_back(window);
    s.pool->submit(s.next_scan, start, std::move(window));
    ++s.next_scan;
  }
  // Delivery is due a latency after the last sample, whenever the scan was submitted.
  for (;;) {
    const Time complete = scanStart(s, s.next_delivery) + s.last_sample_offset;
    if (complete > t_) break;
    if (deliver_) {
      im_.deliveries.push(
          Delivery{complete + s.latency, im_.seq++, ScanRef{stream, s.next_delivery}});
    }
    ++s.next_delivery;
  }
  collect(stream, false);
}

// Deliveries due by t, in (time, production) order. A scan still being rendered holds back
// itself and every message after it (the order never changes) unless `wait`: the physics then
// runs on while the render finishes. The consumers' state is observed only by the commands, so
// everything due is delivered (waiting for the render) before each control tick and at the
// end: the consumers see the same calls in the same order as with immediate delivery.
void Simulator::Loop::deliverDue(bool wait) {
  while (!im_.deliveries.empty() && im_.deliveries.top().at <= t_) {
    const Delivery& d = im_.deliveries.top();
    const auto* ref = std::get_if<ScanRef>(&d.message);
    if (ref != nullptr && !scanRendered(*ref, wait)) return;
    deliver(d);
    im_.deliveries.pop();
  }
}

bool Simulator::Loop::scanRendered(const ScanRef& ref, bool wait) {
  ScanStream& s = im_.streams[static_cast<std::size_t>(ref.stream)];
  if (s.for_delivery.count(ref.index) != 0) return true;
  collect(ref.stream, false);
  if (s.for_delivery.count(ref.index) == 0 && !wait) return false;
  const auto wait_start = std::chrono::steady_clock::now();
  while (s.for_delivery.count(ref.index) == 0) notifyScan(*s.pool->takeNext(true));
  result_.render_wait_s +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wait_start).count();
  return true;
}

void Simulator::Loop::deliver(const Delivery& d) {
  const std::vector<SensorConsumer*>& consumers = sim_.consumers_;
  if (const auto* ref = std::get_if<ScanRef>(&d.message)) {
    auto& pending = im_.streams[static_cast<std::size_t>(ref->stream)].for_delivery;
    auto it = pending.find(ref->index);
    if (const auto* radar = std::get_if<RadarScan>(&it->second)) {
      for (SensorConsumer* c : consumers) c->onRadar(*radar);
    } else {
      for (SensorConsumer* c : consumers) c->onLidar(std::get<LidarScan>(it->second));
    }
    pending.erase(it);
  } else if (const auto* g = std::get_if<GyroSample>(&d.message)) {
    for (SensorConsumer* c : consumers) c->onGyro(*g);
  } else {
    for (SensorConsumer* c : consumers) c->onGps(std::get<GpsFix>(d.message));
  }
}

void Simulator::Loop::notifyScan(RenderedScan&& r) {
  if (r.abandoned) return;  // the run ended before its last sample
  const bool radar = std::holds_alternative<RadarScan>(r.scan);
  for (SimObserver* o : sim_.observers_) {
    if (radar) {
      o->onRadar(std::get<RadarScan>(r.scan), r.truth_at_stamp);
    } else {
      o->onLidar(std::get<LidarScan>(r.scan), r.truth_at_stamp);
    }
  }
  ++(radar ? result_.scans : result_.lidar_scans);
  if (deliver_) im_.streams[radar ? 0 : 1].for_delivery.emplace(r.index, std::move(r.scan));
}

void Simulator::Loop::collect(int stream, bool wait_all) {
  ScanStream& s = im_.streams[static_cast<std::size_t>(stream)];
  if (!s.pool) return;
  while (auto r = s.pool->takeNext(wait_all)) notifyScan(std::move(*r));
}

void Simulator::Loop::collectAll(bool wait_all) {
  for (int i = 0; i < static_cast<int>(im_.streams.size()); ++i) collect(i, wait_all);
}

void Simulator::Loop::reportProgress() {
  if (!sim_.progress_ || t_ < next_progress_) return;
  sim_.progress_(Progress{t_, result_.distance_m, result_.scans + result_.lidar_scans});
  next_progress_ += progress_period_;
}

void Simulator::Loop::finish() {
  deliverDue(true);
  // Scans whose last azimuth was not simulated are dropped; those already complete are finished
  // and recorded, not delivered.
  for (const auto& w : im_.open_windows) w->abandon();
  im_.open_windows.clear();
  collectAll(true);
  result_.sim_time = t_;
  result_.physics_cpu_s = physics_cpu_sampled_s_ * kPhysicsCpuSampling;
  result_.final_state = plant_.state();
  if (sim_.progress_) {
    sim_.progress_(Progress{t_, result_.distance_m, result_.scans + result_.lidar_scans});
  }
}

RunResult Simulator::run(const std::atomic<bool>* stop) { return Loop(*this, stop).run(); }

}  // namespace rtr::sim
