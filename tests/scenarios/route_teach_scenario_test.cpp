// The committed Parking Loop scenario (seed 1) teach with the Bullet Warthog and the route pilot
// completes its lap. It used to stall 223 m along the route: the pilot's windowed route projection
// slid back 1 m per tick once its window started within rounding error below a route vertex
// (sim/route_path.cpp), so the robot was steered at a point behind it and never progressed.
#include <gtest/gtest.h>

#include "tests/scenarios/route_teach.hpp"

namespace rtr::sim {
namespace {

TEST(RouteTeach, ParkingLoopScenarioTeachCompletesWithTheWarthog) {
  const test::TeachOutcome t = test::driveTeach(std::filesystem::path(RTR_SOURCE_DIR) / "scenarios/parking_loop.yaml");
  EXPECT_TRUE(t.completed) << "stuck at (" << t.final_position.x() << ", " << t.final_position.y()
                           << ") after " << t.progress_m << " m";
  EXPECT_NEAR(t.progress_m, t.route_length_m, 0.1);
  EXPECT_NEAR(t.distance_m, t.route_length_m, 1.0);
  EXPECT_EQ(t.collisions, 0);
}

}  // namespace
}  // namespace rtr::sim
