// rtr lidar simulate WORLD.yaml --pose x,y,yaw [--speed v] [--count N] [--columns C] [--seed S]
// -o DIR: Boreas LiDAR files (DIR/lidar/<us>.bin) of the default LiDAR on a standing (speed 0) or
// straight-driving robot, each with a range image beside it (DIR/lidar/<us>.png: one row per
// beam, the highest on top, one column per measurement column, the view ahead in the middle;
// brightness falls with range, black where no return came back).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/lidar/boreas_lidar_bin.hpp"
#include "sensors/lidar/lidar_model.hpp"
#include "sensors/raycast/embree_scene.hpp"
#include "sim/world_file.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/pose_option.hpp"

namespace rtr::cli {
namespace {

// 8-bit range image: 255 at the sensor falling to 1 at max_range_m, 0 for no return.
cv::Mat rangeImage(const LidarScan& scan, double max_range_m) {
  cv::Mat img(scan.num_beams, scan.num_columns, CV_8UC1, cv::Scalar(0));
  for (const LidarPoint& p : scan.points) {
    const double r = std::min(p.xyz.norm(), max_range_m);
    img.at<std::uint8_t>(p.beam, p.column) =
        static_cast<std::uint8_t>(std::lround(255.0 - 254.0 * r / max_range_m));
  }
  return img;
}

class LidarSimulateCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("world", world_, "world YAML file (e.g. scenarios/worlds/parking_loop.yaml)")
        ->required();
    app.add_option("--pose", pose_, "start pose of the robot: x,y,yaw (m, m, rad)")->required();
    app.add_option("--speed", speed_, "forward speed (m/s), 0 = standing");
    app.add_option("--count", count_, "number of scans")->check(CLI::Range(1, 100000));
    app.add_option("--columns", columns_, "columns per rotation: 512, 1024 or 2048");
    app.add_option("--seed", seed_, "LiDAR noise seed");
    app.add_option("-o,--output", output_, "output folder (scans go to OUTPUT/lidar/)")->required();
  }

  int run() override {
    const worlds::WorldDescription world = sim::loadWorldFile(world_);
    const auto scene = sensors::makeEmbreeScene(world);
    sensors::LidarConfig config;
    config.columns = columns_;
    sensors::LidarModel model(config, *scene, world, seed_);
    const SE3 start = standingPose(world, pose_);
    Vec6 twist = Vec6::Zero();
    twist(0) = speed_;
    const sensors::ConstantTwistTrajectory truth(start, twist);
    const std::filesystem::path dir = std::filesystem::path(output_) / "lidar";
    std::filesystem::create_directories(dir);
    for (int i = 0; i < count_; ++i) {
      const LidarScan scan = model.scan(truth, Time::fromNanos(model.scanPeriod().ns * i), i);
      const auto file = dir / sensors::boreasLidarFileName(scan);
      sensors::writeBoreasLidarBin(file, scan);
      auto png = file;
      png.replace_extension(".png");
      if (!cv::imwrite(png.string(), rangeImage(scan, config.max_range_m)))
        throw CommandFailure("lidar simulate: cannot write " + png.string());
      std::printf("%s (%zu points)\n", file.string().c_str(), scan.points.size());
    }
    std::fprintf(stderr, "lidar simulate: %d scans of %s (%zu triangles) in %s\n", count_,
                 world.name.c_str(), world.triangleCount(), dir.string().c_str());
    return 0;
  }

 private:
  std::string world_, pose_, output_;
  double speed_ = 0.0;
  int count_ = 1;
  int columns_ = 512;
  std::uint64_t seed_ = 1;
};

}  // namespace

RTR_REGISTER_COMMAND(LidarSimulateCommand, "lidar simulate",
                     "Boreas LiDAR scans (.bin) and range images (.png) of the simulated LiDAR "
                     "from a standing or straight-moving robot");

}  // namespace rtr::cli
