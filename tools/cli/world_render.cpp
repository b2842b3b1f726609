#include "tools/cli/world_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "tools/cli/command.hpp"

namespace rtr::cli {
namespace {

using Vec2 = Eigen::Vector2d;

cv::Vec3b bgr(const std::string& name) {
  const auto c = materialColor(name);
  return cv::Vec3b(c[2], c[1], c[0]);
}

}  // namespace

MapGeoref writeMapPng(const worlds::WorldDescription& world, const std::filesystem::path& path,
                      const MapOptions& opt) {
  const Eigen::AlignedBox2d& b = world.bounds;
  double scale = opt.px_per_m;
  scale = std::min(scale, opt.max_px / std::max(b.sizes().x(), b.sizes().y()));
  const int W = std::max(1, static_cast<int>(b.sizes().x() * scale));
  const int H = std::max(1, static_cast<int>(b.sizes().y() * scale));
  auto toPx = [&](double x, double y) {
    return cv::Point2f(static_cast<float>((x - b.min().x()) * scale), static_cast<float>((b.max().y() - y) * scale));
  };

  // Terrain: material colour times a hill shade (light from the north-west, 45 deg up); shades
  // are quantised to 1/10 steps so the PNG stays small.
  cv::Mat img(H, W, CV_8UC3);
  const Eigen::Vector3d light = Eigen::Vector3d(-1, 1, 1.4).normalized();
  for (int r = 0; r < H; ++r) {
    for (int c = 0; c < W; ++c) {
      const double x = b.min().x() + (c + 0.5) / scale, y = b.max().y() - (r + 0.5) / scale;
      const double shade = std::clamp(world.terrain.normal(x, y).dot(light) / light.z() * 0.9, 0.55, 1.15);
      const double q = std::round(shade * 10.0) / 10.0;
      const cv::Vec3b base = bgr(world.materials.at(world.terrain.materialAt(x, y)).name);
      for (int k = 0; k < 3; ++k) img.at<cv::Vec3b>(r, c)[k] = cv::saturate_cast<uchar>(base[k] * q);
    }
  }

  // Meshes, lowest first (grass and cars under canopies); vegetation is drawn see-through.
  std::vector<std::size_t> order(world.meshes.size());
  std::iota(order.begin(), order.end(), 0);
  auto meanZ = [&](const worlds::Mesh& m) {
    double z = 0.0;
    for (const auto& v : m.vertices) z += v.z();
    return m.vertices.empty() ? 0.0 : z / static_cast<double>(m.vertices.size());
  };
  std::vector<double> z(world.meshes.size());
  for (std::size_t k = 0; k < z.size(); ++k) z[k] = meanZ(world.meshes[k]);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t c) { return z[a] < z[c]; });
  std::set<std::string> shown;
  for (std::size_t k : order) {
    const worlds::Mesh& m = world.meshes[k];
    const worlds::Material& mat = world.materials.at(m.material);
    shown.insert(mat.name);
    cv::Mat layer = img.clone();
    const cv::Vec3b col = bgr(mat.name);
    for (const auto& t : m.triangles) {
      cv::Point pts[3];
      for (int j = 0; j < 3; ++j) {
        const auto p = toPx(m.vertices[t[j]].x(), m.vertices[t[j]].y());
        pts[j] = cv::Point(static_cast<int>(std::lround(p.x * 4)), static_cast<int>(std::lround(p.y * 4)));
      }
      cv::fillConvexPoly(layer, pts, 3, cv::Scalar(col[0], col[1], col[2]), cv::LINE_8, 2);
      // Vertical faces (walls, fence panels, grass blades) have no area from above: draw the edges.
      cv::polylines(layer, std::vector<cv::Point>(pts, pts + 3), true, cv::Scalar(col[0], col[1], col[2]), 1, cv::LINE_8, 2);
    }
    const double alpha = render::materialOpacity(mat);
    cv::addWeighted(layer, alpha, img, 1.0 - alpha, 0.0, img);
  }

  // Route coloured by clearance (red < 0.3 m, orange < 1 m, yellow beyond), start as an arrow.
  if (opt.route) {
    const auto& pts = world.route.points;
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const auto& q = pts[(k + 1) % pts.size()];
      const double cl = k < world.route.clearance_m.size() ? world.route.clearance_m[k] : 10.0;
      const cv::Scalar col = cl < 0.3 ? cv::Scalar(30, 30, 230) : cl < 1.0 ? cv::Scalar(0, 140, 255) : cv::Scalar(0, 230, 255);
      cv::line(img, toPx(pts[k].x(), pts[k].y()), toPx(q.x(), q.y()), col, 2, cv::LINE_AA);
    }
    const auto s = toPx(world.start_pose.x(), world.start_pose.y());
    const double th = world.start_pose.theta();
    const auto tip = toPx(world.start_pose.x() + 8 * std::cos(th), world.start_pose.y() + 8 * std::sin(th));
    cv::circle(img, s, 6, cv::Scalar(255, 255, 255), -1, cv::LINE_AA);
    cv::circle(img, s, 6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::arrowedLine(img, s, tip, cv::Scalar(255, 255, 255), 2, cv::LINE_AA, 0, 0.35);
  }

  char title[200];
  std::snprintf(title, sizeof title, "%s  route %.0f m  (%.0f x %.0f m, 10 m bar)", world.name.c_str(),
                world.route.length(), b.sizes().x(), b.sizes().y());
  cv::putText(img, title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(img, title, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  cv::line(img, cv::Point(10, H - 12), cv::Point(10 + static_cast<int>(10 * scale), H - 12), cv::Scalar(255, 255, 255), 3);
  if (opt.legend) {
    shown.insert(world.materials.at(world.terrain.materialAt(world.start_pose.x(), world.start_pose.y())).name);
    int y = 40;
    for (const auto& name : shown) {
      const cv::Vec3b c = bgr(name);
      cv::rectangle(img, cv::Rect(10, y - 10, 12, 12), cv::Scalar(c[0], c[1], c[2]), -1);
      cv::rectangle(img, cv::Rect(10, y - 10, 12, 12), cv::Scalar(0, 0, 0), 1);
      cv::putText(img, name, cv::Point(28, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(img, name, cv::Point(28, y), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      y += 16;
    }
  }
  if (!cv::imwrite(path.string(), img, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    throw CommandFailure(path.string() + ": cannot write the picture");
  }
  return MapGeoref{b.min().x(), b.max().y(), scale, W, H};
}

void writeMapGeoref(const MapGeoref& g, const std::filesystem::path& json) {
  nlohmann::ordered_json j;
  j["x_min_m"] = g.x_min_m;
  j["y_max_m"] = g.y_max_m;
  j["px_per_m"] = g.px_per_m;
  j["width_px"] = g.width_px;
  j["height_px"] = g.height_px;
  std::ofstream out(json);
  out << j.dump(2) << '\n';
  if (!out) throw CommandFailure(json.string() + ": cannot write the map georeference");
}

void writeObj(const worlds::WorldDescription& world, const std::filesystem::path& path, int step) {
  std::filesystem::path mtl = path;
  mtl.replace_extension(".mtl");
  std::ofstream out(path), mout(mtl);
  if (!out || !mout) throw CommandFailure(path.string() + ": cannot write the OBJ file");
  std::set<std::string> used;
  out << "# " << world.name << " (rtr world export); z up, metres\nmtllib " << mtl.filename().string() << "\n";
  const auto& t = world.terrain;
  std::size_t base = 1;
  if (t.nx > 1 && t.ny > 1) {
    std::vector<int> is, js;
    for (int i = 0; i < t.nx; i += step) is.push_back(i);
    if (is.back() != t.nx - 1) is.push_back(t.nx - 1);
    for (int j = 0; j < t.ny; j += step) js.push_back(j);
    if (js.back() != t.ny - 1) js.push_back(t.ny - 1);
    out << "o terrain\n";
    for (int j : js) {
      for (int i : is) out << "v " << t.origin.x() + i * t.cell_m << ' ' << t.origin.y() + j * t.cell_m << ' ' << t.at(i, j) << '\n';
    }
    const std::string ground = world.materials.at(t.materials.empty() ? 0 : t.materials[0]).name;
    used.insert(ground);
    out << "usemtl " << ground << '\n';
    const std::size_t n = is.size();
    for (std::size_t j = 0; j + 1 < js.size(); ++j) {
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const std::size_t a = base + i + n * j, b = a + 1, c = a + n, d = c + 1;
        out << "f " << a << ' ' << b << ' ' << d << "\nf " << a << ' ' << d << ' ' << c << '\n';
      }
    }
    base += n * js.size();
  }
  for (const auto& m : world.meshes) {
    const std::string mat = world.materials.at(m.material).name;
    used.insert(mat);
    out << "o " << m.name << "\nusemtl " << mat << '\n';
    for (const auto& v : m.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& tr : m.triangles) {
      out << "f " << base + tr[0] << ' ' << base + tr[1] << ' ' << base + tr[2] << '\n';
    }
    base += m.vertices.size();
  }
  for (const auto& name : used) {
    const auto c = materialColor(name);
    const int idx = [&] {
      for (std::size_t k = 0; k < world.materials.size(); ++k) {
        if (world.materials[k].name == name) return static_cast<int>(k);
      }
      return 0;
    }();
    const double opacity = 1.0 - 0.7 * world.materials[idx].transmission;
    mout << "newmtl " << name << "\nKd " << c[0] / 255.0 << ' ' << c[1] / 255.0 << ' ' << c[2] / 255.0
         << "\nd " << opacity << "\n\n";
  }
  if (!out || !mout) throw CommandFailure(path.string() + ": error while writing the OBJ file");
}

}  // namespace rtr::cli
