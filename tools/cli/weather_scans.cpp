#include "tools/cli/weather_scans.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "sensors/constant_twist_trajectory.hpp"
#include "sensors/radar/polar_render.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor_suite.hpp"
#include "sim/session_context.hpp"
#include "tools/cli/command.hpp"
#include "tools/cli/pose_option.hpp"

namespace rtr::cli {
namespace {

// Picture geometry (pixels and metres).
constexpr double kLidarHalfWidthM = 40.0;  // the LiDAR views show +-40 m
constexpr double kLidarPxPerM = 6.0;
constexpr double kSideCorridorM = 8.0;  // the side view keeps |y| < 8 m
constexpr double kSideZMinM = -2.0;     // lidar frame: the ground is about 1.25 m below
constexpr double kSideZMaxM = 6.0;
constexpr double kSideZScale = 2.0;        // height drawn at twice the horizontal scale
constexpr double kRadarHalfWidthM = 75.0;  // the radar's last bin (RadarConfig::max_range_m)
constexpr int kTitleH = 26;
constexpr int kGap = 6;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kGrey(90, 90, 90);

// Range colours: 0 m blue ... kLidarHalfWidthM red (OpenCV's Turbo map).
cv::Mat rangeColours() {
  cv::Mat ramp(1, 256, CV_8UC1);
  for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
  cv::Mat colours;
  cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
  return colours;
}

cv::Vec3b colourOf(const cv::Mat& colours, double range_m) {
  const int i = std::clamp(static_cast<int>(255.0 * range_m / kLidarHalfWidthM), 0, 255);
  return colours.at<cv::Vec3b>(0, i);
}

void label(cv::Mat& img, const std::string& text, cv::Point at, double scale = 0.45) {
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, kWhite, 1, cv::LINE_AA);
}

// Points far to near, so that the near ones (where weather returns are) stay visible.
std::vector<const LidarPoint*> farToNear(const LidarScan& scan) {
  std::vector<const LidarPoint*> pts;
  pts.reserve(scan.points.size());
  for (const LidarPoint& p : scan.points) pts.push_back(&p);
  std::sort(pts.begin(), pts.end(), [](const LidarPoint* a, const LidarPoint* b) {
    return a->xyz.squaredNorm() > b->xyz.squaredNorm();
  });
  return pts;
}

cv::Mat lidarTop(const std::vector<const LidarPoint*>& pts, const cv::Mat& colours) {
  const int n = static_cast<int>(2.0 * kLidarHalfWidthM * kLidarPxPerM);
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Point c(n / 2, n / 2);
  for (int r = 10; r <= 40; r += 10) {
    cv::circle(img, c, static_cast<int>(r * kLidarPxPerM), kGrey, 1, cv::LINE_AA);
  }
  for (const LidarPoint* p : pts) {
    // x forward is up, y left is to the left.
    const int u = c.x - static_cast<int>(std::lround(p->xyz.y() * kLidarPxPerM));
    const int v = c.y - static_cast<int>(std::lround(p->xyz.x() * kLidarPxPerM));
    if (u < 0 || v < 0 || u >= n || v >= n) continue;
    img.at<cv::Vec3b>(v, u) = colourOf(colours, p->xyz.norm());
  }
  label(img, "LiDAR from above, rings every 10 m", {6, n - 8});
  return img;
}

cv::Mat lidarSide(const std::vector<const LidarPoint*>& pts, const cv::Mat& colours) {
  const int w = static_cast<int>(2.0 * kLidarHalfWidthM * kLidarPxPerM);
  const double v_px_per_m = kLidarPxPerM * kSideZScale;
  const int h = static_cast<int>((kSideZMaxM - kSideZMinM) * v_px_per_m);
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  const int v0 = static_cast<int>(kSideZMaxM * v_px_per_m);  // the sensor's height
  cv::line(img, {0, v0}, {w - 1, v0}, kGrey, 1);
  for (const LidarPoint* p : pts) {
    if (std::abs(p->xyz.y()) >= kSideCorridorM) continue;
    const int u = w / 2 + static_cast<int>(std::lround(p->xyz.x() * kLidarPxPerM));
    const int v = v0 - static_cast<int>(std::lround(p->xyz.z() * v_px_per_m));
    if (u < 0 || v < 0 || u >= w || v >= h) continue;
    img.at<cv::Vec3b>(v, u) = colourOf(colours, p->xyz.norm());
  }
  label(img, "LiDAR from the side, |y| < 8 m, height x2 (grey: sensor height)", {6, 14});
  return img;
}

cv::Mat radarTop(const RadarScan& scan) {
  sensors::CartesianRenderConfig config;
  config.max_range_m = kRadarHalfWidthM;
  config.resolution_m = kRadarHalfWidthM / (kLidarHalfWidthM * kLidarPxPerM);
  cv::Mat grey = sensors::renderCartesian(scan, config);
  cv::Mat img;
  cv::cvtColor(grey, img, cv::COLOR_GRAY2BGR);
  label(img, "radar, +-75 m, same pose", {6, img.rows - 8});
  return img;
}

// The range colour bar, 0 to 40 m.
cv::Mat legend(int w, int h, const cv::Mat& colours) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
  const int x0 = 10, x1 = w - 10, y0 = 30, y1 = 46;
  for (int x = x0; x < x1; ++x) {
    const double r = kLidarHalfWidthM * (x - x0) / (x1 - x0);
    cv::line(img, {x, y0}, {x, y1}, cv::Scalar(colourOf(colours, r)), 1);
  }
  label(img, "LiDAR point colour: range from the sensor", {x0, 20});
  label(img, "0 m", {x0, y1 + 16});
  label(img, "20 m", {(x0 + x1) / 2 - 14, y1 + 16});
  label(img, "40 m+", {x1 - 44, y1 + 16});
  return img;
}

std::string rowTitle(const WeatherScanRow& row) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s: %zu LiDAR points (%llu from the medium, %llu from particles)",
                row.label.c_str(), row.lidar_points,
                static_cast<unsigned long long>(row.medium_returns),
                static_cast<unsigned long long>(row.particle_returns));
  return buf;
}

cv::Mat composeRow(const WeatherScanRow& row, const cv::Mat& top, const cv::Mat& side,
                   const cv::Mat& radar, const cv::Mat& key) {
  const int w = top.cols + kGap + radar.cols;
  const int h = kTitleH + std::max(top.rows, radar.rows) + kGap + side.rows;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(30, 30, 30));
  label(img, rowTitle(row), {6, kTitleH - 8}, 0.55);
  top.copyTo(img(cv::Rect(0, kTitleH, top.cols, top.rows)));
  radar.copyTo(img(cv::Rect(top.cols + kGap, kTitleH, radar.cols, radar.rows)));
  const int y = kTitleH + std::max(top.rows, radar.rows) + kGap;
  side.copyTo(img(cv::Rect(0, y, side.cols, side.rows)));
  const cv::Mat k = key(cv::Rect(0, 0, std::min(key.cols, radar.cols), key.rows));
  k.copyTo(img(cv::Rect(top.cols + kGap, y, k.cols, k.rows)));
  return img;
}

}  // namespace

std::vector<WeatherScanRow> writeWeatherScans(const sensors::LidarConfig& lidar,
                                              const sensors::RadarConfig& radar,
                                              const std::shared_ptr<sim::SimWorld>& world,
                                              const SE3& T_world_robot,
                                              const std::vector<WeatherScanCase>& cases,
                                              std::uint64_t seed,
                                              const std::filesystem::path& png) {
  const sensors::ConstantTwistTrajectory standing(T_world_robot, Vec6::Zero());
  const cv::Mat colours = rangeColours();
  std::vector<WeatherScanRow> rows;
  std::vector<cv::Mat> pictures;
  for (const WeatherScanCase& c : cases) {
    sim::DriveWeather weather = c.weather;
    const std::shared_ptr<sim::SimWorld> day = sim::withGroundState(world, weather);
    sensors::LidarModel lidar_model(lidar, *day->caster, day->world, seed);
    sensors::RadarModel radar_model(radar, *day->caster, day->world, seed);
    if (weather.weather.present()) {
      lidar_model.setWeather(weather.weather, weather.seed, Time{});
      radar_model.setWeather(weather.weather, weather.seed, Time{});
    }
    const LidarScan lscan = lidar_model.scan(standing, Time{}, 0);
    const RadarScan rscan = radar_model.scan(standing, Time{}, 0);
    WeatherScanRow row{c.label, lscan.points.size(), lidar_model.lastStats().soft_returns,
                       lidar_model.lastStats().particle_returns};
    const auto pts = farToNear(lscan);
    const cv::Mat side = lidarSide(pts, colours);
    pictures.push_back(composeRow(row, lidarTop(pts, colours), side, radarTop(rscan),
                                  legend(side.cols, side.rows, colours)));
    rows.push_back(row);
  }
  cv::Mat all;
  cv::vconcat(pictures, all);
  std::filesystem::create_directories(png.parent_path().empty() ? "." : png.parent_path());
  // JPEG at quality 85 for documents (the radar's speckle makes PNGs of several MB); PNG exact.
  const std::string ext = png.extension().string();
  const std::vector<int> params = ext == ".jpg" || ext == ".jpeg"
                                      ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, 85}
                                      : std::vector<int>{};
  if (!cv::imwrite(png.string(), all, params)) {
    throw CommandFailure("cannot write " + png.string());
  }
  return rows;
}

}  // namespace rtr::cli

namespace rtr::cli {
namespace {

struct PathSample {
  double x = 0, y = 0, yaw = 0;
};

// The teach's true path (x_m, y_m, yaw_rad of truth.csv).
std::vector<PathSample> readTeachPath(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string line;
  if (!in || !std::getline(in, line)) throw CommandFailure(csv.string() + ": cannot read it");
  std::vector<std::string> header;
  std::istringstream h(line);
  for (std::string name; std::getline(h, name, ',');) header.push_back(name);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw CommandFailure(csv.string() + ": no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t cx = column("x_m"), cy = column("y_m"), cyaw = column("yaw_rad");
  std::vector<PathSample> path;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    if (cells.size() < header.size()) continue;
    path.push_back({std::stod(cells[cx]), std::stod(cells[cy]), std::stod(cells[cyaw])});
  }
  if (path.empty()) throw CommandFailure(csv.string() + ": no samples");
  return path;
}

// Over the first dust cloud's centre, else halfway along the path.
PathSample picturePose(const std::vector<PathSample>& path,
                       const std::vector<WeatherScanCase>& cases) {
  for (const WeatherScanCase& c : cases) {
    if (c.weather.weather.dust.empty()) continue;
    const Vec2 centre = c.weather.weather.dust.front().center;
    return *std::min_element(
        path.begin(), path.end(), [&](const PathSample& a, const PathSample& b) {
          return (Vec2(a.x, a.y) - centre).squaredNorm() < (Vec2(b.x, b.y) - centre).squaredNorm();
        });
  }
  double length = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    length += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
  }
  double s = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    s += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    if (s >= 0.5 * length) return path[i];
  }
  return path.back();
}

}  // namespace

bool writeRunWeatherScans(const sim::Scenario& scenario, const worlds::WorldDescription& world,
                          const std::filesystem::path& dir) {
  std::vector<WeatherScanCase> cases(1);
  cases[0].label = "clear";
  int repeat = 0;  // phaseSeed's drive index: the teach 0, repeats 1, 2, ...
  for (const sim::Phase& phase : scenario.phases) {
    const int first = phase.kind == sim::PhaseKind::kTeach ? 0 : repeat + 1;
    if (phase.kind != sim::PhaseKind::kTeach) repeat += phase.repeat_count;
    if (!phase.weather.present()) continue;
    WeatherScanCase c;
    c.weather = sim::driveWeather(phase.weather, world, sim::phaseSeed(scenario.seed, first));
    c.label = c.weather.summary();
    const bool seen = std::any_of(cases.begin(), cases.end(),
                                  [&](const WeatherScanCase& o) { return o.label == c.label; });
    if (!seen) cases.push_back(c);
  }
  if (cases.size() == 1) return false;
  const PathSample p = picturePose(readTeachPath(dir / "teach" / "truth.csv"), cases);
  writeWeatherScans(scenario.modules.lidar, scenario.modules.radar, sim::buildSimWorld(world),
                    standingPose(world, p.x, p.y, p.yaw), cases, scenario.seed,
                    dir / "weather_scans.png");
  return true;
}

}  // namespace rtr::cli
