#include "tools/render/run_renderer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "autonomy/common/config_error.hpp"
#include "sim/scenario.hpp"
#include "sim/world_file.hpp"
#include "tools/render/gl_context.hpp"
#include "tools/render/run_data.hpp"

namespace rtr::render {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

bool isVideoPath(const fs::path& output) {
  std::string ext = output.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".mp4") return true;
  if (!ext.empty() && !fs::is_directory(output)) {
    throw ConfigError("output", "expected a .mp4 file or a directory for PNG frames, got " + output.string());
  }
  return false;
}

void outlinedText(cv::Mat& img, const std::string& text, cv::Point at, double scale) {
  const int thick = std::max(1, static_cast<int>(std::lround(scale * 2)));
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), thick + 2, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
}

cv::Scalar bgr(const Rgb& c) { return cv::Scalar(c[2], c[1], c[0]); }

}  // namespace

void RunRenderOptions::validate() const {
  checkConfig(repeat >= 1, "repeat", "must be >= 1");
  checkConfig(start_s >= 0.0, "start_s", "must be >= 0");
  checkConfig(duration_s < 0.0 || duration_s > 0.0, "duration_s", "must be > 0 (or negative: to the end)");
  checkConfig(fps > 0.0 && fps <= 240.0, "fps", "must be in (0, 240]");
  checkConfig(speed > 0.0 && speed <= 1000.0, "speed", "must be in (0, 1000]");
  checkConfig(width >= 16 && height >= 16 && width <= 8192 && height <= 8192, "size",
              "must be within 16x16 .. 8192x8192 pixels");
  checkConfig(lateral_scale_m > 0.0, "lateral_scale_m", "must be > 0");
  checkConfig(max_scan_age_s >= 0.0, "max_scan_age_s", "must be >= 0");
  chase.validate();
  bev.validate();
  style.validate();
}

Rgb lateralErrorColor(double abs_error_m, double scale_m) {
  const double f = std::isfinite(abs_error_m) ? std::clamp(std::abs(abs_error_m) / scale_m, 0.0, 1.0) : 1.0;
  auto u8 = [](double v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 255.0))); };
  if (f <= 0.5) return {u8(510.0 * f), 255, 0};
  return {255, u8(510.0 * (1.0 - f)), 0};
}

RunRenderResult renderRun(const fs::path& run_dir, const fs::path& output, const RunRenderOptions& options,
                          const std::function<void(int, int)>& progress) {
  const auto t0 = Clock::now();
  options.validate();
  const bool video = isVideoPath(output);
  if (video && (options.width % 2 != 0 || options.height % 2 != 0)) {
    throw ConfigError("size", "an MP4 needs an even width and height");
  }
  const RunData run = loadRunData(run_dir, options.repeat);
  const sim::Scenario scenario = sim::loadScenario(run.scenario_file);
  const worlds::WorldDescription world = sim::loadWorldFile(scenario.world_file);
  const double radar_height_m = scenario.modules.radar.T_robot_radar.translation().z();

  const double end_s = run.repeat_truth.back().t_s;
  if (options.start_s > end_s) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%.2f s is after the end of repeat %d (%.2f s)", options.start_s, options.repeat, end_s);
    throw ConfigError("start_s", buf);
  }
  const double duration = options.duration_s < 0.0 ? end_s - options.start_s
                                                    : std::min(options.duration_s, end_s - options.start_s);
  const double step_s = options.speed / options.fps;  // repeat time between frames
  const int frames = std::max(1, static_cast<int>(std::floor(duration / step_s + 1e-6)));

  GlContext context;
  SceneRenderer renderer(options.width, options.height, options.style);
  renderer.setWorld(world, materialColors(world));
  auto ground = [&](double x, double y) { return world.terrain.heights.empty() ? 0.0 : world.terrain.height(x, y); };
  std::vector<PathPoint> teach, repeat;
  teach.reserve(run.teach.size());
  for (const auto& s : run.teach) teach.push_back({{s.x_m, s.y_m, ground(s.x_m, s.y_m)}, options.style.teach_path_color});
  for (const auto& s : run.repeat_truth) {
    repeat.push_back({{s.x_m, s.y_m, ground(s.x_m, s.y_m)}, lateralErrorColor(s.gt_lateral_m, options.lateral_scale_m)});
  }
  renderer.setTeachPath(teach);
  renderer.setRepeatPath(repeat);

  cv::VideoWriter writer;
  if (video) {
    if (output.has_parent_path()) fs::create_directories(output.parent_path());
    writer.open(output.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), options.fps,
                cv::Size(options.width, options.height));
    if (!writer.isOpened()) throw std::runtime_error(output.string() + ": cannot open an MP4 writer (OpenCV videoio, mp4v)");
  } else {
    fs::create_directories(output);
  }

  RunRenderResult result;
  result.renderer = context.description();
  result.video = video;
  result.points_missing = run.points_missing;
  result.load_s = seconds(t0, Clock::now());
  ChaseCamera chase(options.chase);
  const double aspect = static_cast<double>(options.width) / options.height;
  const double text_scale = 0.55 * options.height / 720.0;
  const int line_px = static_cast<int>(std::lround(30.0 * options.height / 720.0));
  for (int i = 0; i < frames; ++i) {
    const double t = options.start_s + i * step_s;
    const auto td = Clock::now();
    const TruthSample now = truthAt(run.repeat_truth, t);
    FrameContent frame;
    frame.T_world_robot = poseOf(now);
    frame.overlays_on_top = options.view == View::kBev;
    frame.repeat_points = static_cast<std::size_t>(
        std::upper_bound(run.repeat_truth.begin(), run.repeat_truth.end(), t,
                         [](double v, const TruthSample& s) { return v < s.t_s; }) -
        run.repeat_truth.begin());
    // The last scan stamped at or before t, if recent enough.
    const auto scan = std::upper_bound(run.scans.begin(), run.scans.end(), t,
                                       [](double v, const ScanPoints& s) { return v < s.t_s; });
    if (scan != run.scans.begin() && t - (scan - 1)->t_s <= options.max_scan_age_s) {
      const ScanPoints& s = *(scan - 1);
      const SE3 T_world_robot = poseOf(truthAt(run.repeat_truth, s.t_s));
      frame.radar_points_world.reserve(s.points_robot.size());
      for (const auto& p : s.points_robot) frame.radar_points_world.push_back(T_world_robot * Vec3(p.x(), p.y(), radar_height_m));
    }
    const FollowTarget target{Eigen::Vector3d(now.x_m, now.y_m, now.z_m), now.yaw_rad};
    const Camera camera = options.view == View::kChase ? chase.update(target, i == 0 ? 0.0 : step_s, aspect)
                                                       : bevCamera(options.bev, target, aspect);
    cv::Mat img = renderer.render(camera, frame);
    const auto tw = Clock::now();
    result.draw_s += seconds(td, tw);

    if (options.hud) {
      char line[256];
      std::snprintf(line, sizeof line, "%s  repeat %d  t %.1f s  (%s view)", scenario.name.c_str(), options.repeat, t,
                    options.view == View::kChase ? "chase" : "bev");
      outlinedText(img, line, cv::Point(12, line_px), text_scale);
      std::snprintf(line, sizeof line, "lateral error %+.3f m   v %.2f m/s   %s", now.gt_lateral_m, now.v_mps,
                    now.driver.c_str());
      outlinedText(img, line, cv::Point(12, 2 * line_px), text_scale);
      // Colour scale of the repeat path, bottom left.
      const int bar_w = static_cast<int>(std::lround(200.0 * options.height / 720.0)), bar_h = std::max(6, line_px / 3);
      const int x0 = 12, y0 = options.height - line_px - bar_h;
      for (int k = 0; k < bar_w; ++k) {
        const Rgb c = lateralErrorColor(options.lateral_scale_m * k / (bar_w - 1), options.lateral_scale_m);
        cv::line(img, cv::Point(x0 + k, y0), cv::Point(x0 + k, y0 + bar_h), bgr(c));
      }
      cv::rectangle(img, cv::Rect(x0 - 1, y0 - 1, bar_w + 2, bar_h + 2), cv::Scalar(0, 0, 0), 1);
      std::snprintf(line, sizeof line, "|lateral| 0 .. %.2f m", options.lateral_scale_m);
      outlinedText(img, line, cv::Point(x0, y0 + bar_h + line_px * 2 / 3), text_scale * 0.8);
      if (options.view == View::kBev) {
        const int px10 = static_cast<int>(std::lround(10.0 * options.height / options.bev.view_height_m));
        const cv::Point a(options.width - 12 - px10, options.height - line_px), b(options.width - 12, options.height - line_px);
        cv::line(img, a, b, cv::Scalar(0, 0, 0), 5);
        cv::line(img, a, b, cv::Scalar(255, 255, 255), 3);
        outlinedText(img, "10 m", cv::Point(a.x, a.y - line_px / 3), text_scale * 0.8);
      }
    }
    if (video) {
      writer.write(img);
    } else {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      const fs::path file = output / name;
      if (!cv::imwrite(file.string(), img, {cv::IMWRITE_PNG_COMPRESSION, 1})) {
        throw std::runtime_error(file.string() + ": cannot write the frame");
      }
    }
    result.write_s += seconds(tw, Clock::now());
    result.frames = i + 1;
    if (progress) progress(i + 1, frames);
  }
  if (video) writer.release();
  result.wall_s = seconds(t0, Clock::now());
  const double busy = result.draw_s + result.write_s;
  result.frames_per_s = busy > 0.0 ? result.frames / busy : 0.0;
  return result;
}

}  // namespace rtr::render
