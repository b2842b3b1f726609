// Scoring as the field paper does it: signed lateral error to the closest teach segment, GPS gaps not
// bridged, RMSE / max, pooling over repeats, the metrics.json keys and the table layout.
#include <gtest/gtest.h>

#include "sim/scoring.hpp"

namespace rtr::sim {
namespace {

TEST(LateralReference, SignedDistanceToClosestSegment) {
  // An L: east 10 m, then north 10 m.
  const LateralReference ref({{Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)}});
  EXPECT_NEAR(*ref.lateralError(Vec2(5, 0.3)), 0.3, 1e-12);    // left of travel: +
  EXPECT_NEAR(*ref.lateralError(Vec2(5, -0.2)), -0.2, 1e-12);  // right: -
  EXPECT_NEAR(*ref.lateralError(Vec2(10.4, 5)), -0.4, 1e-12);  // second leg, outside the turn
  EXPECT_NEAR(*ref.lateralError(Vec2(9.5, 5)), 0.5, 1e-12);
}

TEST(LateralReference, RepeatedPositionsAndEmptyPaths) {
  EXPECT_FALSE(LateralReference(std::vector<std::vector<Vec2>>{}).lateralError(Vec2(0, 0)).has_value());
  EXPECT_TRUE(LateralReference({{Vec2(1, 1), Vec2(1, 1)}}).empty());
  // A robot standing still at the start repeats its position: no zero-length segment.
  const LateralReference ref({{Vec2(0, 0), Vec2(0, 0), Vec2(0, 0), Vec2(4, 0)}});
  EXPECT_NEAR(*ref.lateralError(Vec2(2, 0.1)), 0.1, 1e-12);
}

TEST(LateralReference, GapsAreNotBridged) {
  // Two GPS runs with an outage between x = 4 and x = 6 along a path that turned meanwhile.
  const LateralReference ref({{Vec2(0, 0), Vec2(4, 0)}, {Vec2(6, 2), Vec2(10, 2)}});
  // A point under the missing part is scored against the nearest real run, not a made-up chord.
  EXPECT_NEAR(std::abs(*ref.lateralError(Vec2(8, 2.1))), 0.1, 1e-12);
  EXPECT_NEAR(std::abs(*ref.lateralError(Vec2(2, -0.05))), 0.05, 1e-12);
}

TEST(ErrorStats, RmseAndMax) {
  const ErrorStats s = errorStats({0.1, -0.3, 0.2});
  EXPECT_EQ(s.samples, 3);
  EXPECT_NEAR(s.rmse_m, std::sqrt((0.01 + 0.09 + 0.04) / 3.0), 1e-12);
  EXPECT_NEAR(s.max_m, 0.3, 1e-12);
  EXPECT_EQ(errorStats({}).samples, 0);
}

RepeatScore score(int index, std::vector<double> gt, double dist, double auto_dist, int interventions) {
  RepeatScore r;
  r.index = index;
  r.gt_errors = std::move(gt);
  r.est_errors = {0.01, -0.02};
  r.distance_m = dist;
  r.autonomous_distance_m = auto_dist;
  r.interventions = interventions;
  r.sim_time_s = dist;
  r.wall_time_s = dist / 20.0;
  r.completed = true;
  r.outcome = "completed";
  return r;
}

TEST(Scores, PoolingConcatenatesSamplesAndSumsDistances) {
  const std::vector<RepeatScore> reps = {score(1, {0.1, 0.1}, 100, 100, 0), score(2, {0.3}, 100, 90, 1)};
  const RepeatScore all = poolScores(reps);
  EXPECT_EQ(all.gt().samples, 3);
  EXPECT_NEAR(all.gt().rmse_m, std::sqrt((0.01 + 0.01 + 0.09) / 3.0), 1e-12);
  EXPECT_NEAR(all.autonomyRate(), 0.95, 1e-12);
  EXPECT_EQ(all.interventions, 1);
  EXPECT_TRUE(all.completed);
}

TEST(Scores, TimingHasTheSimulationThreadWaitsSummedOverRepeats) {
  std::vector<RepeatScore> reps = {score(1, {0.1}, 100, 100, 0), score(2, {0.3}, 100, 100, 0)};
  reps[0].sim_thread_wait_s = 1.5;
  reps[0].render_wait_s = 0.5;
  reps[1].sim_thread_wait_s = 2.0;
  reps[1].render_wait_s = 0.25;
  reps[1].command_wait_s = 1.0;
  RunInfo info;
  info.scenario = "s";
  const nlohmann::json j = metricsJson(info, reps);
  EXPECT_DOUBLE_EQ(j["timing"]["repeats"][1]["simulation_thread_wait_s"]["total"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["timing"]["summary"]["simulation_thread_wait_s"]["total"].get<double>(), 3.5);
  EXPECT_DOUBLE_EQ(
      j["timing"]["summary"]["simulation_thread_wait_s"]["radar_render"].get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(
      j["timing"]["summary"]["simulation_thread_wait_s"]["in_commands"].get<double>(), 1.0);
  EXPECT_FALSE(j["summary"].contains("simulation_thread_wait_s"));  // timing only
}

TEST(Scores, MetricsJsonHasThePaperKeysAndNullWithoutGps) {
  RunInfo info;
  info.scenario = "s";
  info.route_length_m = 100;
  const nlohmann::json j = metricsJson(info, {score(1, {0.1}, 50, 50, 0)});
  for (const char* key : {"gt_lateral_rmse_m", "gt_lateral_max_m", "gps_lateral_rmse_m",
                          "gps_lateral_max_m", "est_lateral_rmse_m", "est_lateral_max_m",
                          "autonomy_rate", "interventions", "distance_m", "sim_time_s"}) {
    EXPECT_TRUE(j["summary"].contains(key)) << key;
    EXPECT_TRUE(j["repeats"][0].contains(key)) << key;
  }
  EXPECT_TRUE(j["summary"]["gps_lateral_rmse_m"].is_null());  // no RTK fix at all
  EXPECT_FALSE(j["summary"].contains("wall_time_s"));          // wall time only under timing
  EXPECT_NEAR(j["timing"]["summary"]["real_time_factor"].get<double>(), 20.0, 1e-9);
}

TEST(Scores, TableHasOneRowPerRepeatAndAnAllRow) {
  RunInfo info;
  info.scenario = "parking_loop";
  info.teach_distance_m = 368;
  info.route_length_m = 368;
  const std::string t = metricsTable(info, {score(1, {0.1}, 50, 50, 0), score(2, {0.2}, 50, 50, 0)});
  EXPECT_NE(t.find("| Repeat | Ground truth | GPS-measured | T&R-estimated |"), std::string::npos);
  EXPECT_NE(t.find("| 1 | 0.100 / 0.100 | n/a | 0.016 / 0.020 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| all | 0.158 / 0.200 |"), std::string::npos) << t;
}

}  // namespace
}  // namespace rtr::sim
