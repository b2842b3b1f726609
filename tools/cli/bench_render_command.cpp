// rtr bench render: frames per second of the headless renderer (tools/render/) on a field world,
// without a run directory: a robot driving the world's route at 1 m/s, the route as the teach
// path, an offset copy as the repeat path, and a ring of synthetic radar points. Reports, per
// view, the draw + read-back time and the PNG and MP4 encoding times per frame, wall clock and
// process CPU (llvmpipe renders on worker threads), and the machine load at the start.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <unistd.h>

#include "autonomy/common/config_error.hpp"
#include "sim/world_file.hpp"
#include "tools/cli/command.hpp"
#include "tools/render/gl_context.hpp"
#include "tools/render/run_renderer.hpp"
#include "tools/render/scene_renderer.hpp"

namespace rtr::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double cpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// Position and heading at arclength s along a closed polyline.
struct RouteWalker {
  explicit RouteWalker(const std::vector<Eigen::Vector2d>& pts) : p(pts) {
    s.push_back(0.0);
    for (std::size_t k = 0; k < p.size(); ++k) s.push_back(s.back() + (p[(k + 1) % p.size()] - p[k]).norm());
  }
  std::pair<Eigen::Vector2d, double> at(double arc) const {
    arc = std::fmod(arc, s.back());
    std::size_t k = 0;
    while (k + 2 < s.size() && s[k + 1] < arc) ++k;
    const Eigen::Vector2d a = p[k], b = p[(k + 1) % p.size()];
    const double f = s[k + 1] > s[k] ? (arc - s[k]) / (s[k + 1] - s[k]) : 0.0;
    return {a + f * (b - a), std::atan2(b.y() - a.y(), b.x() - a.x())};
  }
  std::vector<Eigen::Vector2d> p;
  std::vector<double> s;
};

class BenchRenderCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("--world", world_, "world YAML")->capture_default_str();
    app.add_option("--frames", frames_, "frames per view")->check(CLI::Range(1, 100000))->capture_default_str();
    app.add_option("--size", size_, "picture size WxH")->capture_default_str();
    app.add_option("--samples", samples_, "MSAA samples")->check(CLI::Range(1, 16))->capture_default_str();
    app.add_option("--terrain-max-vertices", terrain_max_vertices_, "terrain vertex cap (the grid is subsampled to fit)")
        ->check(CLI::Range(4, 100000000))->capture_default_str();
    app.add_option("--save", save_, "directory to write the last frame of each view to (chase.png, bev.png)");
    app.add_flag("--json", json_, "print one JSON object");
  }

  int run() override {
    int w = 0, h = 0;
    char extra = 0;
    if (std::sscanf(size_.c_str(), "%dx%d%c", &w, &h, &extra) != 2 || w <= 0 || h <= 0) {
      throw ConfigError("--size", "expected WxH in pixels (e.g. 1280x720), got '" + size_ + "'");
    }
    if (!fs::exists(world_)) throw CommandFailure(world_ + ": world file not found");
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    const worlds::WorldDescription world = sim::loadWorldFile(world_);
    render::GlContext context;
    render::RenderStyle style;
    style.samples = samples_;
    style.terrain_max_vertices = terrain_max_vertices_;
    render::SceneRenderer renderer(w, h, style);
    const auto t_upload = Clock::now();
    renderer.setWorld(world, render::materialColors(world));
    const RouteWalker route(world.route.points);
    auto ground = [&](const Eigen::Vector2d& p) { return world.terrain.height(p.x(), p.y()); };
    std::vector<render::PathPoint> teach, repeat;
    for (double s = 0.0; s < route.s.back(); s += 0.1) {  // 10 Hz at 1 m/s, as truth.csv
      const auto [p, yaw] = route.at(s);
      teach.push_back({{p.x(), p.y(), ground(p)}, style.teach_path_color});
      const double lat = 0.25 * std::sin(0.05 * s);
      const Eigen::Vector2d q = p + lat * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
      repeat.push_back({{q.x(), q.y(), ground(q)}, render::lateralErrorColor(lat, 0.5)});
    }
    renderer.setTeachPath(teach);
    renderer.setRepeatPath(repeat);
    const double upload_s = since(t_upload);

    nlohmann::json out = {{"world", world_},
                          {"renderer", context.description()},
                          {"width", w},
                          {"height", h},
                          {"samples", samples_},
                          {"frames", frames_},
                          {"triangles", renderer.triangleCount()},
                          {"terrain_step", renderer.terrainStep()},
                          {"upload_s", upload_s},
                          {"load_average_1min", load[0]},
                          {"cpus", sysconf(_SC_NPROCESSORS_ONLN)}};
    const fs::path tmp = fs::temp_directory_path() / ("rtr_bench_render_" + std::to_string(::getpid()) + ".mp4");
    for (const auto view : {render::View::kChase, render::View::kBev}) {
      render::ChaseCamera chase(render::ChaseCameraConfig{});
      cv::VideoWriter video(tmp.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 30.0, cv::Size(w, h));
      double draw_wall = 0, draw_cpu = 0, png_s = 0, mp4_s = 0;
      std::size_t png_bytes = 0;
      for (int i = 0; i < frames_; ++i) {
        const double s = 20.0 + i / 30.0;  // 30 frames per second of a 1 m/s drive
        const auto [p, yaw] = route.at(s);
        const Eigen::Vector3d pos(p.x(), p.y(), ground(p) + 0.3);
        render::FrameContent frame;
        frame.T_world_robot = SE3(SE3::fromXyYaw(0, 0, yaw).rotation(), pos);
        frame.repeat_points = static_cast<std::size_t>(s / 0.1);
        frame.overlays_on_top = view == render::View::kBev;
        for (int k = 0; k < 400; ++k) {  // a scan's worth of points on rings 5..45 m
          const double a = 2.0 * 3.14159265358979 * k / 400.0, r = 5.0 + 40.0 * ((k * 37) % 400) / 400.0;
          frame.radar_points_world.push_back(pos + Eigen::Vector3d(r * std::cos(a), r * std::sin(a), 0.9));
        }
        const render::FollowTarget target{pos, yaw};
        const double aspect = static_cast<double>(w) / h;
        const render::Camera cam = view == render::View::kChase ? chase.update(target, i == 0 ? 0.0 : 1.0 / 30.0, aspect)
                                                                : render::bevCamera(render::BevCameraConfig{}, target, aspect);
        const auto t0 = Clock::now();
        const double c0 = cpuSeconds();
        const cv::Mat img = renderer.render(cam, frame);
        draw_wall += since(t0);
        draw_cpu += cpuSeconds() - c0;
        const auto t1 = Clock::now();
        std::vector<unsigned char> png;
        cv::imencode(".png", img, png, {cv::IMWRITE_PNG_COMPRESSION, 1});
        png_bytes += png.size();
        png_s += since(t1);
        const auto t2 = Clock::now();
        video.write(img);
        mp4_s += since(t2);
        if (!save_.empty() && i + 1 == frames_) {
          fs::create_directories(save_);
          const fs::path file = fs::path(save_) / (view == render::View::kChase ? "chase.png" : "bev.png");
          if (!cv::imwrite(file.string(), img)) throw CommandFailure(file.string() + ": cannot write the picture");
        }
      }
      video.release();
      const double n = frames_;
      out[view == render::View::kChase ? "chase" : "bev"] = {
          {"draw_ms", 1e3 * draw_wall / n},       {"draw_cpu_ms", 1e3 * draw_cpu / n},
          {"png_ms", 1e3 * png_s / n},            {"mp4_ms", 1e3 * mp4_s / n},
          {"png_kb", png_bytes / n / 1024.0},
          {"draw_fps", n / draw_wall},            {"mp4_fps", n / (draw_wall + mp4_s)},
          {"png_fps", n / (draw_wall + png_s)}};
    }
    fs::remove(tmp);
    if (json_) {
      std::cout << out.dump() << "\n";
    } else {
      std::cout << "render " << w << "x" << h << " (" << samples_ << "x MSAA) of " << world_ << " on "
                << out["renderer"].get<std::string>() << "\n  " << out["triangles"] << " triangles (terrain every "
                << out["terrain_step"] << " cells), upload " << upload_s << " s; load average " << load[0] << " on "
                << out["cpus"] << " CPUs\n";
      for (const char* v : {"chase", "bev"}) {
        const auto& j = out[v];
        std::printf("  %-5s draw + read back %.1f ms (CPU %.1f ms), PNG %.1f ms (%.0f KB), MP4 %.1f ms: %.1f frames/s to MP4, %.1f to PNG\n",
                    v, j["draw_ms"].get<double>(), j["draw_cpu_ms"].get<double>(), j["png_ms"].get<double>(),
                    j["png_kb"].get<double>(), j["mp4_ms"].get<double>(), j["mp4_fps"].get<double>(),
                    j["png_fps"].get<double>());
      }
    }
    return 0;
  }

 private:
  std::string world_ = "scenarios/worlds/parking_loop.yaml", size_ = "1280x720", save_;
  int frames_ = 60, samples_ = 4, terrain_max_vertices_ = render::RenderStyle{}.terrain_max_vertices;
  bool json_ = false;
};

}  // namespace

RTR_REGISTER_COMMAND(BenchRenderCommand, "bench render",
                     "frames per second of the headless renderer on a field world (chase and bev views)");

}  // namespace rtr::cli
