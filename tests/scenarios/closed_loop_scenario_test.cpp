// The closed loop through the real models (world file, Embree radar, gyro, GPS, Bullet Warthog,
// the whole autonomy stack): scenarios/ci/short_repeat.yaml completes both repeats autonomously
// within the field paper's error class and is deterministic; scenarios/ci/faults.yaml shows each
// injected fault's written-down behaviour (keep going, or halt with an intervention) and never
// leaves the corridor by more than 0.1 m while the Navigator drives.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim/scenario.hpp"
#include "sim/session.hpp"

namespace rtr::sim {
namespace {
namespace fs = std::filesystem;

const fs::path kRepo = RTR_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / "rtr_closed_loop_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  return dir;
}

std::string readFile(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json readJson(const fs::path& f) { return nlohmann::json::parse(readFile(f)); }

SessionResult run(const fs::path& scenario_file, const fs::path& out) {
  const Scenario sc = loadScenario(scenario_file);
  SessionOptions options;
  options.output = out;
  options.software_version = "test";
  return runSession(sc, options);
}

TEST(ClosedLoop, ShortRepeatIsAutonomousAccurateAndDeterministic) {
  const fs::path file = kRepo / "scenarios/ci/short_repeat.yaml";
  const fs::path a = scratch("short_a"), b = scratch("short_b");
  const SessionResult ra = run(file, a);
  ASSERT_EQ(ra.status, RunStatus::kFinished);
  ASSERT_EQ(ra.directory, a);

  for (const char* f : {"scenario.yaml", "metrics.json", "table.md", "map.sqlite", "teach/truth.csv",
                        "teach/gps.csv", "repeat_1/truth.csv", "repeat_1/gps.csv",
                        "repeat_1/estimate.csv", "repeat_1/commands.csv", "repeat_1/points.csv",
                        "repeat_2/truth.csv"}) {
    EXPECT_TRUE(fs::is_regular_file(a / f)) << f;
  }
  EXPECT_EQ(readFile(a / "repeat_1/truth.csv").substr(0, 55),
            "t_s,x_m,y_m,z_m,yaw_rad,v_mps,gt_lateral_m,driver\n0.00,");

  const nlohmann::json m = readJson(a / "metrics.json");
  const nlohmann::json& s = m["summary"];
  for (const char* key : {"gt_lateral_rmse_m", "gt_lateral_max_m", "gps_lateral_rmse_m",
                          "gps_lateral_max_m", "est_lateral_rmse_m", "est_lateral_max_m",
                          "autonomy_rate", "interventions", "distance_m", "sim_time_s"}) {
    EXPECT_TRUE(s.contains(key)) << key;
    EXPECT_TRUE(m["repeats"][0].contains(key)) << key;
  }
  EXPECT_TRUE(m["timing"]["summary"].contains("wall_time_s"));
  EXPECT_TRUE(m["timing"]["summary"].contains("real_time_factor"));
  EXPECT_EQ(m["repeats"].size(), 2u);
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_DOUBLE_EQ(s["autonomy_rate"].get<double>(), 1.0);
  EXPECT_EQ(s["interventions"].get<int>(), 0);
  EXPECT_EQ(s["corridor_breaches"].get<int>(), 0);
  EXPECT_GT(s["distance_m"].get<double>(), 2 * 24.0);
  // The field paper's class (REFERENCE.md §5): errors of centimetres to a decimetre.
  EXPECT_LT(s["gt_lateral_rmse_m"].get<double>(), 0.15);
  EXPECT_LT(s["gt_lateral_max_m"].get<double>(), 0.4);
  EXPECT_GT(s["gps_samples"].get<int>(), 400);   // open sky: RTK all along
  EXPECT_GT(s["est_samples"].get<int>(), 150);   // 4 Hz localizations

  // Same scenario and seed: identical results apart from the timing section.
  const SessionResult rb = run(file, b);
  ASSERT_EQ(rb.status, RunStatus::kFinished);
  nlohmann::json ma = readJson(a / "metrics.json"), mb = readJson(b / "metrics.json");
  ma.erase("timing");
  mb.erase("timing");
  EXPECT_EQ(ma.dump(), mb.dump());
  for (const char* f : {"table.md", "repeat_1/truth.csv", "repeat_2/estimate.csv", "repeat_2/commands.csv",
                        "repeat_1/points.csv", "teach/gps.csv"}) {
    EXPECT_EQ(readFile(a / f), readFile(b / f)) << f;
  }
}

TEST(ClosedLoop, FaultsBehaveAsWrittenDown) {
  const fs::path out = scratch("faults");
  const SessionResult r = run(kRepo / "scenarios/ci/faults.yaml", out);
  ASSERT_EQ(r.status, RunStatus::kFinished);
  ASSERT_EQ(r.repeats.size(), 9u);
  // label -> (interventions expected, the counter that shows the fault was injected)
  const std::map<std::string, std::pair<int, std::string>> expected = {
      {"radar dropout", {0, "fault_radar_dropped"}},
      {"corrupted scans", {0, "fault_radar_corrupted"}},
      {"gyro bias step", {0, "fault_gyro_biased"}},
      {"gyro dropout", {0, "fault_gyro_dropped"}},
      {"gps outage", {0, "fault_gps_blocked"}},
      {"nan command", {0, "rejected_commands"}},
      {"start 0.8 m off", {1, "halts"}},
      {"low friction", {0, "world_edits"}},
      {"car moved", {0, "world_edits"}},
  };
  for (const RepeatScore& rep : r.repeats) {
    SCOPED_TRACE(rep.label);
    ASSERT_EQ(expected.count(rep.label), 1u);
    const auto& [interventions, counter] = expected.at(rep.label);
    EXPECT_TRUE(rep.completed) << rep.outcome;
    EXPECT_EQ(rep.interventions, interventions);
    EXPECT_GT(rep.counters.at(counter), 0);
    EXPECT_EQ(rep.corridor_breaches, 0);
    EXPECT_LT(rep.gt().rmse_m, interventions == 0 ? 0.25 : 1.0);
  }
  // Dropped scans (20% and a 2 s burst) reach the stack as gaps, not as failures.
  EXPECT_GE(r.repeats[0].counters.at("fault_radar_dropped"), 15);
  EXPECT_EQ(r.repeats[5].counters.at("fault_nan_commands"), 2);
}

}  // namespace
}  // namespace rtr::sim
