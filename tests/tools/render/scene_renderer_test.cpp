// Pictures of known scenes through headless EGL, checked pixel by pixel where the geometry must
// project (an independent pinhole / metric model, not the renderer's matrices) and with the colour
// the lighting model gives: a red box in front of a camera on grey ground, the bird's-eye view of
// the teach and repeat paths, the robot, a radar point and a semi-transparent canopy, canopies
// fading near the eye and the bird's-eye overlays drawn over them, and a sloped terrain (normals
// and grid decimation).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "tools/render/gl_context.hpp"
#include "tools/render/scene_renderer.hpp"

namespace rtr::render {
namespace {

constexpr Rgb kGrey{128, 128, 128}, kRed{255, 0, 0}, kBlue{0, 0, 255};

std::unique_ptr<GlContext> g_context;

class SceneRendererTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!g_context) {
      try {
        g_context = std::make_unique<GlContext>();
      } catch (const RenderUnavailable& e) {
        GTEST_SKIP() << "EGL cannot initialise on this machine: " << e.what();
      }
    }
  }
};

/// 40 x 40 m of terrain centred on the origin (cell 0.25 m), height z(x, y), material 0.
worlds::WorldDescription world(const std::function<double(double, double)>& z) {
  worlds::WorldDescription w;
  w.materials.resize(3);
  w.materials[0].name = "test_ground";
  w.materials[1].name = "test_box";
  w.materials[2].name = "test_canopy";
  w.materials[2].vegetation = true;
  w.materials[2].collides = false;
  w.materials[2].transmission = 0.5;
  auto& t = w.terrain;
  t.origin = {-20.0, -20.0};
  t.cell_m = 0.25;
  t.nx = t.ny = 161;
  for (int j = 0; j < t.ny; ++j) {
    for (int i = 0; i < t.nx; ++i) t.heights.push_back(static_cast<float>(z(-20.0 + 0.25 * i, -20.0 + 0.25 * j)));
  }
  t.materials.assign(t.heights.size(), 0);
  return w;
}

worlds::Mesh box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, worlds::MaterialId material) {
  worlds::Mesh m;
  m.material = material;
  for (int k = 0; k < 8; ++k) {
    m.vertices.emplace_back(static_cast<float>(k & 1 ? hi.x() : lo.x()), static_cast<float>(k & 2 ? hi.y() : lo.y()),
                            static_cast<float>(k & 4 ? hi.z() : lo.z()));
  }
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

double shade(const RenderStyle& s, const Eigen::Vector3d& n) {
  return s.ambient + s.diffuse * std::max(0.0, n.normalized().dot(s.light_direction.normalized()));
}

/// Pixel (column u, row v) as RGB.
Rgb at(const cv::Mat& img, int u, int v) {
  const cv::Vec3b p = img.at<cv::Vec3b>(v, u);
  return {p[2], p[1], p[0]};
}

Rgb lit(const Rgb& c, double s) {
  return {static_cast<unsigned char>(std::lround(c[0] * s)), static_cast<unsigned char>(std::lround(c[1] * s)),
          static_cast<unsigned char>(std::lround(c[2] * s))};
}

::testing::AssertionResult near(const Rgb& actual, const Rgb& expected, int tolerance = 2) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(int(actual[k]) - int(expected[k])) > tolerance) {
      return ::testing::AssertionFailure() << "got (" << int(actual[0]) << ", " << int(actual[1]) << ", "
                                           << int(actual[2]) << "), expected (" << int(expected[0]) << ", "
                                           << int(expected[1]) << ", " << int(expected[2]) << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

TEST_F(SceneRendererTest, RedBoxInFrontOfTheCameraOnGreyGround) {
  auto w = world([](double, double) { return 0.0; });
  w.meshes.push_back(box({9, -1, 0}, {11, 1, 2}, 1));  // front face at x = 9
  const RenderStyle style;
  SceneRenderer r(320, 240, style);
  r.setWorld(w, {kGrey, kRed, kBlue});
  // Eye 1 m up at the origin looking along +x: camera right = -y, up = +z.
  Camera cam;
  cam.view = lookAt({0, 0, 1}, {10, 0, 1}, Eigen::Vector3d::UnitZ());
  cam.projection = perspective(60.0, 320.0 / 240.0, 0.5, 100.0);
  const cv::Mat img = r.render(cam, {});
  ASSERT_EQ(img.cols, 320);
  ASSERT_EQ(img.rows, 240);
  ASSERT_EQ(img.type(), CV_8UC3);

  // Pinhole: f = 120 / tan(30 deg) px; the front face (x = 9, |y| <= 1, 0 <= z <= 2) spans
  // u in 160 -+ f / 9 = [136.9, 183.1] and v in 120 -+ f / 9 = [96.9, 143.1].
  const Rgb face = lit(kRed, shade(style, {-1, 0, 0}));
  for (auto [u, v] : {std::pair{160, 120}, {139, 120}, {181, 120}, {160, 99}, {160, 141}, {140, 100}, {180, 140}}) {
    EXPECT_TRUE(near(at(img, u, v), face)) << "box at (" << u << ", " << v << ")";
  }
  // Beside and above the box on the horizon row: sky; below the horizon: lit grey ground.
  for (auto [u, v] : {std::pair{133, 120}, {187, 120}, {160, 94}, {20, 20}, {300, 110}}) {
    EXPECT_TRUE(near(at(img, u, v), style.sky, 0)) << "sky at (" << u << ", " << v << ")";
  }
  const Rgb ground = lit(kGrey, shade(style, {0, 0, 1}));
  for (auto [u, v] : {std::pair{160, 150}, {20, 200}, {300, 235}}) {
    EXPECT_TRUE(near(at(img, u, v), ground)) << "ground at (" << u << ", " << v << ")";
  }
}

TEST_F(SceneRendererTest, BirdsEyeViewOfPathsRobotRadarPointAndCanopy) {
  auto w = world([](double, double) { return 0.0; });
  worlds::Mesh canopy;  // a horizontal square 1 m up over x in [-6, -4], y in [-7, -5]
  canopy.material = 2;
  canopy.vertices = {{-6, -7, 1}, {-4, -7, 1}, {-4, -5, 1}, {-6, -5, 1}};
  canopy.triangles = {{0, 1, 2}, {0, 2, 3}};
  w.meshes.push_back(canopy);
  const RenderStyle style;
  SceneRenderer r(320, 320, style);
  r.setWorld(w, {kGrey, kRed, kBlue});
  std::vector<PathPoint> teach, repeat;
  for (int x = -6; x <= 6; ++x) {
    teach.push_back({{double(x), -3.0, 0.0}, style.teach_path_color});
    repeat.push_back({{double(x), 3.0, 0.0}, x <= 0 ? Rgb{0, 255, 0} : Rgb{255, 0, 0}});
  }
  r.setTeachPath(teach);
  r.setRepeatPath(repeat);
  BevCameraConfig bev;
  bev.view_height_m = 16.0;  // 20 px per metre: world (x, y) -> pixel (160 + 20 x, 160 - 20 y)
  const Camera cam = bevCamera(bev, {{0, 0, 0.3}, 0.0}, 1.0);
  FrameContent frame;
  frame.T_world_robot = SE3(SE3::fromXyYaw(0, 0, std::numbers::pi / 2).rotation(), Vec3(0, 0, 0.3));  // heading north
  frame.repeat_points = repeat.size();
  frame.radar_points_world = {Eigen::Vector3d(3, -6, 1.2)};
  auto px = [](double x, double y) { return std::pair{static_cast<int>(160 + 20 * x), static_cast<int>(160 - 20 * y)}; };
  auto pixel = [&](const cv::Mat& img, double x, double y) {
    const auto [u, v] = px(x, y);
    return at(img, u, v);
  };
  const cv::Mat img = r.render(cam, frame);
  const Rgb ground = lit(kGrey, shade(style, {0, 0, 1}));

  EXPECT_TRUE(near(pixel(img, -2, -3), style.teach_path_color, 0)) << "teach path (unlit)";
  EXPECT_TRUE(near(pixel(img, -4, 3), {0, 255, 0}, 0)) << "repeat path, zero error";
  EXPECT_TRUE(near(pixel(img, 4, 3), {255, 0, 0}, 0)) << "repeat path, large error";
  EXPECT_TRUE(near(pixel(img, -4, 2.75), ground)) << "beside the 0.2 m repeat ribbon";
  EXPECT_TRUE(near(pixel(img, 5, -5), ground)) << "empty ground";
  EXPECT_TRUE(near(pixel(img, 3, -6), style.radar_point_color, 0)) << "radar point";
  // The robot's top face (robot_bottom_m + height above base_link), 1.52 m long north-south.
  const Rgb top = lit(style.robot_color, shade(style, {0, 0, 1}));
  for (auto [x, y] : {std::pair{0.0, 0.0}, {0.0, 0.65}, {0.0, -0.65}, {0.6, 0.0}, {-0.6, 0.0}}) {
    EXPECT_TRUE(near(pixel(img, x, y), top)) << "robot at (" << x << ", " << y << ")";
  }
  for (auto [x, y] : {std::pair{0.0, 0.9}, {0.0, -0.9}, {0.85, 0.0}, {-0.85, 0.0}}) {
    EXPECT_TRUE(near(pixel(img, x, y), ground)) << "beside the robot at (" << x << ", " << y << ")";
  }
  // Canopy: 0.55 of its lit colour over the ground (vegetation the robot drives through).
  const Rgb c = lit(kBlue, shade(style, {0, 0, 1}));
  const Rgb blend{static_cast<unsigned char>(std::lround(0.55 * c[0] + 0.45 * ground[0])),
                  static_cast<unsigned char>(std::lround(0.55 * c[1] + 0.45 * ground[1])),
                  static_cast<unsigned char>(std::lround(0.55 * c[2] + 0.45 * ground[2]))};
  EXPECT_TRUE(near(pixel(img, -5, -6), blend, 3)) << "semi-transparent canopy";

  // Only the first 7 repeat points (x <= 0): the red half is not drawn yet; no robot, no points.
  FrameContent partial;
  partial.repeat_points = 7;
  const cv::Mat img2 = r.render(cam, partial);
  EXPECT_TRUE(near(pixel(img2, -4, 3), {0, 255, 0}, 0));
  EXPECT_TRUE(near(pixel(img2, 4, 3), ground)) << "repeat path beyond the current point";
  EXPECT_TRUE(near(pixel(img2, 0, 0), ground)) << "no robot";
  EXPECT_TRUE(near(pixel(img2, 3, -6), ground)) << "no radar point";
}

worlds::Mesh quad(std::initializer_list<Eigen::Vector3f> corners, worlds::MaterialId material) {
  worlds::Mesh m;
  m.material = material;
  m.vertices = corners;
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST_F(SceneRendererTest, CanopiesFadeNearTheEyeAndNeverHideTheBirdsEyeOverlays) {
  auto w = world([](double, double) { return 0.0; });
  w.meshes.push_back(box({9, -1, 0}, {11, 1, 2}, 1));
  w.meshes.push_back(quad({{3, -3, 0}, {3, 3, 0}, {3, 3, 3}, {3, -3, 3}}, 2));        // 3 m ahead: invisible
  w.meshes.push_back(quad({{30, -10, 4}, {30, 10, 4}, {30, 10, 14}, {30, -10, 14}}, 2));  // 30 m: full opacity
  w.meshes.push_back(quad({{8, 3, 0.5}, {8, 6, 0.5}, {8, 6, 3}, {8, 3, 3}}, 2));      // 8-9 m: on the ramp
  const RenderStyle style;
  SceneRenderer r(320, 240, style);
  r.setWorld(w, {kGrey, kRed, kBlue});
  Camera cam;
  cam.view = lookAt({0, 0, 1}, {10, 0, 1}, Eigen::Vector3d::UnitZ());
  cam.projection = perspective(60.0, 320.0 / 240.0, 0.5, 100.0);
  const cv::Mat img = r.render(cam, {});
  EXPECT_TRUE(near(at(img, 160, 120), lit(kRed, shade(style, {-1, 0, 0})))) << "box seen through the near canopy";
  const double f = 120.0 / std::tan(std::numbers::pi / 6.0);
  auto blendOver = [](const Rgb& front, double alpha, const Rgb& back) {
    Rgb out;
    for (int k = 0; k < 3; ++k) out[k] = static_cast<unsigned char>(std::lround(alpha * front[k] + (1 - alpha) * back[k]));
    return out;
  };
  const Rgb canopy = lit(kBlue, shade(style, {-1, 0, 0}));
  // (30, 0, 9) -> v = 120 - f 8 / 30 = 64.6: over the sky, alpha 0.55.
  EXPECT_TRUE(near(at(img, 160, 60), blendOver(canopy, 0.55, style.sky), 3)) << "far canopy";
  // The quad at x = 8 left of the box: alpha 0.55 (d - 4) / (12 - 4) at the fragment's distance d.
  const int u = 50, v = 110;  // the ray meets x = 8 at y = 4.2, z = 1.4
  const double right = (u + 0.5 - 160.0) / f, up = (120.0 - (v + 0.5)) / f;
  ASSERT_GT(-8 * right, 3.0);
  ASSERT_LT(-8 * right, 6.0);
  const double d = 8.0 * std::sqrt(1 + right * right + up * up);
  EXPECT_TRUE(near(at(img, u, v), blendOver(canopy, 0.55 * (d - 4.0) / 8.0, style.sky), 3)) << "canopy at " << d << " m";

  // Bird's eye: a canopy 5 m up over the robot and the path.
  auto w2 = world([](double, double) { return 0.0; });
  w2.meshes.push_back(quad({{-3, -3, 5}, {3, -3, 5}, {3, 3, 5}, {-3, 3, 5}}, 2));
  SceneRenderer bev_renderer(320, 320, style);
  bev_renderer.setWorld(w2, {kGrey, kRed, kBlue});
  bev_renderer.setRepeatPath({{{-2, 1, 0}, {0, 255, 0}}, {{2, 1, 0}, {0, 255, 0}}});
  BevCameraConfig bev;
  bev.view_height_m = 16.0;
  FrameContent frame;
  frame.T_world_robot = SE3(SO3(), Vec3(0, 0, 0.3));
  frame.repeat_points = 2;
  const Camera top = bevCamera(bev, {{0, 0, 0.3}, 0.0}, 1.0);
  const Rgb robot_top = lit(style.robot_color, shade(style, {0, 0, 1}));
  const cv::Mat under = bev_renderer.render(top, frame);
  EXPECT_FALSE(near(at(under, 160, 160), robot_top, 10)) << "depth-tested: the canopy tints the robot";
  frame.overlays_on_top = true;
  const cv::Mat over = bev_renderer.render(top, frame);
  EXPECT_TRUE(near(at(over, 160, 160), robot_top)) << "overlays on top: the robot as is";
  EXPECT_TRUE(near(at(over, 160 + 30, 160 - 20), {0, 255, 0}, 0)) << "repeat path at (1.5, 1) as is";
}

TEST_F(SceneRendererTest, SlopedTerrainIsShadedByItsNormalAfterDecimation) {
  // z = 0.5 x: normal (-0.5, 0, 1) / |.|, a plane every decimation represents exactly.
  const auto w = world([](double x, double) { return 0.5 * x; });
  RenderStyle style;
  style.terrain_max_vertices = 2000;  // 161 x 161 grid -> every 4th vertex (42 x 42)
  SceneRenderer r(200, 200, style);
  r.setWorld(w, {kGrey, kRed, kBlue});
  EXPECT_EQ(r.terrainStep(), 4);
  BevCameraConfig bev;
  bev.view_height_m = 20.0;
  const cv::Mat img = r.render(bevCamera(bev, {{0, 0, 0}, 0.0}, 1.0), {});
  const Rgb expected = lit(kGrey, shade(style, {-0.5, 0, 1}));
  for (auto [u, v] : {std::pair{100, 100}, {30, 170}, {170, 30}}) {
    EXPECT_TRUE(near(at(img, u, v), expected)) << "slope at (" << u << ", " << v << ")";
  }
}

}  // namespace
}  // namespace rtr::render
