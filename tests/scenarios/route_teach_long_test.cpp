// Seeds 1..5 of the four field route scenarios: the route pilot drives the Bullet Warthog around
// each whole loop without stalling or colliding (the seed changes the pilot's wander, and with it
// where the robot drives within a few centimetres of the route).
#include <gtest/gtest.h>

#include "tests/scenarios/route_teach.hpp"

namespace rtr::sim {
namespace {

class RouteTeachSeeds : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(RouteTeachSeeds, TeachCompletesWithTheWarthog) {
  const auto& [route, seed] = GetParam();
  const auto file = std::filesystem::path(RTR_SOURCE_DIR) / "scenarios" / (route + ".yaml");
  const test::TeachOutcome t = test::driveTeach(file, static_cast<std::uint64_t>(seed));
  EXPECT_TRUE(t.completed) << route << " seed " << seed << ": stuck at (" << t.final_position.x()
                           << ", " << t.final_position.y() << ") after " << t.progress_m << " m";
  EXPECT_NEAR(t.progress_m, t.route_length_m, 0.1);
  EXPECT_EQ(t.collisions, 0);
}

INSTANTIATE_TEST_SUITE_P(FieldRoutes, RouteTeachSeeds,
                         ::testing::Combine(::testing::Values("parking_loop", "mars_dome_loop",
                                                              "grassy_loop", "woody_loop"),
                                            ::testing::Range(1, 6)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_seed" + std::to_string(std::get<1>(info.param));
                         });

}  // namespace
}  // namespace rtr::sim
