// The closed loop under injected faults: scenarios/ci/faults.yaml shows each injected fault's
// written-down behaviour (keep going, or halt with an intervention) and never leaves the corridor
// by more than 0.1 m while the Navigator drives. Nine repeats (minutes): label slow, so that it
// runs in the default set but not in the sanitizer job (tools/test --sanitize).
#include <map>

#include "tests/scenarios/closed_loop.hpp"

namespace rtr::sim {
namespace {
using namespace rtr::sim::test;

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
