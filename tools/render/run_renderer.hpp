#pragma once
// renderRun: the video of one repeat of a run directory (`rtr render`). Loads the scenario and its
// world, the teach and repeat truth and the radar points (run_data.hpp), then for each frame time
// t = start + i * speed / fps draws the world, the teach path, the repeat path up to t coloured
// green -> yellow -> red by |gt_lateral_m|, the robot at its truth pose, and the points of the last
// radar scan (robot frame at the scan's stamp -> world with the truth pose then, at the radar's
// mounting height), from the chase or the bird's-eye camera, with a text overlay. Writes an MP4
// (OpenCV VideoWriter, mp4v) or numbered PNGs.
#include <filesystem>
#include <functional>
#include <string>

#include "tools/render/camera.hpp"
#include "tools/render/scene_renderer.hpp"

namespace rtr::render {

enum class View { kChase, kBev };

struct RunRenderOptions {
  View view = View::kChase;
  int repeat = 1;             ///< repeat_<k> of the run.
  double start_s = 0.0;       ///< Repeat time of the first frame (s).
  double duration_s = -1.0;   ///< Repeat time covered (s); < 0: to the end of the repeat.
  double fps = 30.0;          ///< Frames per second of video.
  double speed = 1.0;         ///< Repeat seconds per video second (2 = twice as fast).
  int width = 1280, height = 720;
  /// |gt_lateral_m| shown red (and beyond); green at 0, yellow at half. 0.5 m is the MPC's
  /// corridor half-width, so red means "at the edge of the allowed corridor".
  double lateral_scale_m = 0.5;
  /// A scan's points are shown until the next scan, but at most this long (s): when the radar
  /// stops (the robot halted), old points disappear rather than hang in the air.
  double max_scan_age_s = 1.0;
  bool hud = true;            ///< Text overlay (time, repeat, error, driver) and the colour scale.
  ChaseCameraConfig chase;
  BevCameraConfig bev;
  RenderStyle style;
  void validate() const;
};

struct RunRenderResult {
  int frames = 0;
  double wall_s = 0.0;       ///< Whole call, loading included.
  double load_s = 0.0;       ///< Scenario, world, CSV files and the GPU upload.
  double draw_s = 0.0;       ///< Drawing and reading the pixels back, all frames.
  double write_s = 0.0;      ///< Overlay, encoding and writing, all frames.
  double frames_per_s = 0.0; ///< frames / (draw_s + write_s).
  std::string renderer;      ///< GL_RENDERER | GL_VERSION.
  bool video = false;        ///< An MP4 (else PNG frames).
  bool points_missing = false;  ///< The repeat has no points.csv: no radar points drawn.
};

/// Colour of an absolute lateral error: green (0, 255, 0) at 0, yellow at scale / 2, red
/// (255, 0, 0) at scale and beyond (linear in between).
Rgb lateralErrorColor(double abs_error_m, double scale_m);

/// Renders `run_dir` to `output`: a file ending in .mp4, or a directory of 000000.png, ...
/// (created if needed). `progress(done, total)` is called after each frame. Throws ConfigError for
/// bad options and run directory problems, RenderUnavailable when headless GL cannot start,
/// std::runtime_error when the output cannot be written.
RunRenderResult renderRun(const std::filesystem::path& run_dir, const std::filesystem::path& output,
                          const RunRenderOptions& options,
                          const std::function<void(int done, int total)>& progress = {});

}  // namespace rtr::render
