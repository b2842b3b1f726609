// rtr localization score RUN_DIR [--json]: the localization's own error in a run directory of
// `rtr run` (the "localization lateral error against ground truth"). Per repeat and per
// localized scan (repeat_<k>/estimate.csv):
//   loc_lateral = est_lateral_m - gt_lateral(t)
// the lateral error the stack believed minus the true one at the scan's time, the true one
// computed as `rtr run` does (the repeat's true base_link position, interpolated in
// repeat_<k>/truth.csv, against the teach's true path in teach/truth.csv), with two exceptions
// where a lateral error does not exist: the teach path drops truth samples within 5 cm of the
// previous one kept (the robot at rest at the end of the teach: millimetre segments whose
// direction is noise), and scans whose closest point of the teach path is one of its two ends
// are left out (a repeat that runs past where the teach stopped; on a loop the distance to the
// end point is along the path, not across it). Both once turned the last scans of the Grassy
// Loop's right-offset repeats into 0.4-0.9 m "errors". It is what the
// controller acts on wrongly: with the Navigator driving, ground-truth error = -loc_lateral once
// the stack believes it is on the path. Also reported, for reference only: the world-frame error
// of the estimate (x_m, y_m of estimate.csv against the truth, across the true heading), which
// contains the teach odometry's drift since the start: the teach map's frame is not the world,
// and teach and repeat still agree wherever the map is locally right.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <sstream>

#include "sim/scenario.hpp"
#include "autonomy/mapping/teach_path.hpp"
#include "sim/scoring.hpp"
#include "tools/cli/command.hpp"

namespace rtr::cli {
namespace {
namespace fs = std::filesystem;

constexpr double kMinTeachSpacingM = 0.05;  // half a 10 Hz truth step at 1 m/s
constexpr double kEndToleranceM = 1e-6;     // a foot this close to an end is clamped to it

/// A CSV file with a header: the columns asked for, one vector per column, as text.
std::vector<std::vector<std::string>> readColumns(const fs::path& file, const std::vector<std::string>& names) {
  std::ifstream in(file);
  if (!in) throw CommandFailure(file.string() + ": cannot read");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::size_t> idx;
  for (const std::string& n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) throw CommandFailure(file.string() + ": no column " + n);
    idx.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  std::vector<std::vector<std::string>> cols(names.size());
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    cells.resize(header.size());
    for (std::size_t k = 0; k < idx.size(); ++k) cols[k].push_back(cells[idx[k]]);
  }
  return cols;
}

std::vector<double> numbers(const std::vector<std::string>& col) {
  std::vector<double> out;
  out.reserve(col.size());
  for (const std::string& s : col) out.push_back(s.empty() ? NAN : std::stod(s));
  return out;
}

struct Truth {
  std::vector<double> t, x, y, yaw;
  /// Linear interpolation at t (clamped to the ends); yaw unwrapped over the step.
  Vec3 at(double tq) const {
    const auto it = std::lower_bound(t.begin(), t.end(), tq);
    std::size_t i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - t.begin(), 1, static_cast<std::ptrdiff_t>(t.size()) - 1));
    const double u = std::clamp((tq - t[i - 1]) / std::max(1e-9, t[i] - t[i - 1]), 0.0, 1.0);
    const double dyaw = std::remainder(yaw[i] - yaw[i - 1], 2.0 * std::numbers::pi);
    return {x[i - 1] + u * (x[i] - x[i - 1]), y[i - 1] + u * (y[i] - y[i - 1]), yaw[i - 1] + u * dyaw};
  }
};

Truth readTruth(const fs::path& file) {
  const auto c = readColumns(file, {"t_s", "x_m", "y_m", "yaw_rad"});
  Truth t{numbers(c[0]), numbers(c[1]), numbers(c[2]), numbers(c[3])};
  if (t.t.size() < 2) throw CommandFailure(file.string() + ": fewer than two rows");
  return t;
}

struct Stats {
  std::vector<double> e;
  nlohmann::json json() const {
    const sim::ErrorStats s = sim::errorStats(e);
    double mean = 0.0;
    for (double v : e) mean += v;
    return {{"samples", s.samples},
            {"rmse_m", s.samples > 0 ? nlohmann::json(s.rmse_m) : nlohmann::json(nullptr)},
            {"max_m", s.samples > 0 ? nlohmann::json(s.max_m) : nlohmann::json(nullptr)},
            {"mean_m", s.samples > 0 ? nlohmann::json(mean / s.samples) : nlohmann::json(nullptr)}};
  }
};

class LocalizationScoreCommand : public Command {
 public:
  void configure(CLI::App& app) override {
    app.add_option("run", run_dir_, "run directory of rtr run")->required()->check(CLI::ExistingDirectory);
    app.add_flag("--json", json_, "one JSON object on stdout");
  }

  int run() override {
    const fs::path dir(run_dir_);
    const sim::Scenario sc = sim::loadScenario(dir / "scenario.yaml");
    const Truth teach = readTruth(dir / "teach" / "truth.csv");
    std::vector<Vec2> line;
    for (std::size_t i = 0; i < teach.t.size(); ++i) {
      const Vec2 p(teach.x[i], teach.y[i]);
      if (line.empty() || (p - line.back()).norm() >= kMinTeachSpacingM) line.push_back(p);
    }
    const mapping::TeachPath reference(line);

    nlohmann::json repeats = nlohmann::json::array();
    Stats all_loc, all_world;
    int k = 0;
    for (const sim::Phase& phase : sc.phases) {
      if (phase.kind != sim::PhaseKind::kRepeat) continue;
      for (int i = 0; i < phase.repeat_count; ++i) {
        ++k;
        const fs::path rdir = dir / ("repeat_" + std::to_string(k));
        if (!fs::is_directory(rdir)) throw CommandFailure(rdir.string() + ": missing (an interrupted run?)");
        const Truth truth = readTruth(rdir / "truth.csv");
        const auto est = readColumns(rdir / "estimate.csv", {"t_s", "x_m", "y_m", "est_lateral_m", "localization"});
        const std::vector<double> t = numbers(est[0]), x = numbers(est[1]), y = numbers(est[2]),
                                  lat = numbers(est[3]);
        Stats loc, world;
        int scans = 0, beyond_ends = 0;
        for (std::size_t j = 0; j < t.size(); ++j) {
          ++scans;
          if (est[4][j] != "localized" || t[j] > truth.t.back()) continue;
          const Vec3 p = truth.at(t[j]);
          const mapping::PathProjection gt = reference.project(p.head<2>());
          if (gt.segment < 0) continue;
          if (gt.along_m <= kEndToleranceM || gt.along_m >= reference.lengthM() - kEndToleranceM) {
            ++beyond_ends;
            continue;
          }
          loc.e.push_back(lat[j] - gt.lateral_m);
          const Vec2 d(x[j] - p.x(), y[j] - p.y());
          world.e.push_back(-std::sin(p.z()) * d.x() + std::cos(p.z()) * d.y());
        }
        all_loc.e.insert(all_loc.e.end(), loc.e.begin(), loc.e.end());
        all_world.e.insert(all_world.e.end(), world.e.begin(), world.e.end());
        const bool pilot = phase.driver == sim::RepeatDriver::kPilot;
        repeats.push_back({{"index", k},
                           {"label", phase.label},
                           {"driver", pilot ? "pilot" : "navigator"},
                           {"pilot_lateral_offset_m", pilot ? nlohmann::json(phase.pilot.lateral_offset_m) : nlohmann::json(nullptr)},
                           {"scans", scans},
                           {"beyond_path_ends", beyond_ends},
                           {"loc_lateral", loc.json()},
                           {"world_lateral", world.json()}});
      }
    }
    const nlohmann::json j = {{"run", run_dir_},
                              {"scenario", sc.name},
                              {"repeats", repeats},
                              {"summary", {{"loc_lateral", all_loc.json()}, {"world_lateral", all_world.json()}}}};
    if (json_) {
      std::cout << j.dump() << "\n";
      return 0;
    }
    auto cell = [](const nlohmann::json& s) {
      char buf[64];
      if (s["rmse_m"].is_null()) return std::string("-");
      std::snprintf(buf, sizeof buf, "%.3f / %.3f (%+.3f)", s["rmse_m"].get<double>(), s["max_m"].get<double>(),
                    s["mean_m"].get<double>());
      return std::string(buf);
    };
    std::printf("### localization error of %s\n\n", sc.name.c_str());
    std::printf("Believed minus true lateral error, RMSE / max (mean) in m, over localized scans beside the\n"
                "teach path (not beyond its ends); world-frame error for reference (includes the teach\n"
                "odometry's drift).\n\n");
    std::printf("| Repeat | Driver | Offset (m) | Localization lateral | World-frame lateral | Scans |\n");
    std::printf("|---|---|---|---|---|---|\n");
    for (const auto& r : repeats) {
      const std::string offset = r["pilot_lateral_offset_m"].is_null()
                                     ? "-"
                                     : (std::ostringstream() << r["pilot_lateral_offset_m"].get<double>()).str();
      std::printf("| %d%s | %s | %s | %s | %s | %d/%d |\n", r["index"].get<int>(),
                  r["label"].get<std::string>().empty() ? "" : (" " + r["label"].get<std::string>()).c_str(),
                  r["driver"].get<std::string>().c_str(), offset.c_str(), cell(r["loc_lateral"]).c_str(),
                  cell(r["world_lateral"]).c_str(), r["loc_lateral"]["samples"].get<int>(), r["scans"].get<int>());
    }
    std::printf("| all | | | %s | %s | |\n", cell(j["summary"]["loc_lateral"]).c_str(),
                cell(j["summary"]["world_lateral"]).c_str());
    return 0;
  }

 private:
  std::string run_dir_;
  bool json_ = false;
};

}  // namespace

RTR_REGISTER_COMMAND(LocalizationScoreCommand, "localization score",
                     "localization lateral error (believed minus true) of a run directory's repeats");

}  // namespace rtr::cli
