// WarthogConfig: the defaults are valid, every bad value is reported with its key, and the Warthog
// refuses bad configs and worlds without terrain.
#include <gtest/gtest.h>

#include "autonomy/common/config_error.hpp"
#include "vehicle/test_scenes.hpp"
#include "vehicle/warthog.hpp"

namespace rtr::vehicle {
namespace {

std::string errorOf(const WarthogConfig& c) {
  try {
    c.validate();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(WarthogConfig, DefaultsAreValidAndMatchThePublishedRobot) {
  const WarthogConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.step_s, 0.002);
  EXPECT_EQ(c.controlPeriodSteps(), 10);  // 50 Hz on 500 Hz physics
  EXPECT_TRUE(c.wheelHubRobot(kFrontLeft).isApprox(Vec3(0.46, 0.56, 0.0)));
  EXPECT_TRUE(c.wheelHubRobot(kRearRight).isApprox(Vec3(-0.46, -0.56, 0.0)));
  EXPECT_GE(c.effective_track_m, 1.5);
  EXPECT_LE(c.effective_track_m, 1.7);
}

TEST(WarthogConfig, BadValuesNameTheirKey) {
  auto with = [](auto edit) {
    WarthogConfig c;
    edit(c);
    return errorOf(c);
  };
  EXPECT_EQ(with([](WarthogConfig& c) { c.step_s = 0.0; }),
            "step_s: must be in [0.0001, 0.02] s (a shorter step never finishes a run)");
  EXPECT_EQ(with([](WarthogConfig& c) { c.step_s = 1e-300; }),
            "step_s: must be in [0.0001, 0.02] s (a shorter step never finishes a run)");
  EXPECT_EQ(with([](WarthogConfig& c) { c.history_s = 1.0; }),
            "history_s: must be at least 2 s (sensors sample up to 2 s in the past)");
  EXPECT_EQ(with([](WarthogConfig& c) { c.tyre_rays = 4; }),
            "tyre_rays: must be odd and in [1, 31] (one ray points straight down)");
  EXPECT_EQ(with([](WarthogConfig& c) { c.control_rate_hz = 33.0; }),
            "control_rate_hz: the control period must be a whole number of physics steps");
  EXPECT_EQ(with([](WarthogConfig& c) { c.wheel_mass_kg = 80.0; }),
            "wheel_mass_kg: must be > 0 and the four wheels lighter than mass_kg");
  EXPECT_EQ(with([](WarthogConfig& c) { c.inertia_kgm2.y() = -1.0; }),
            "inertia_kgm2: every principal moment must be > 0");
  EXPECT_EQ(with([](WarthogConfig& c) { c.motor_max_torque_nm = std::nan(""); }),
            "motor_max_torque_nm: must be > 0");
}

TEST(WarthogConfig, WarthogRejectsBadConfigAndMissingTerrain) {
  WarthogConfig bad;
  bad.solver_iterations = 0;
  try {
    Warthog robot(flatWorld(), bad, SE3());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "solver_iterations");
  }
  worlds::WorldDescription empty;
  try {
    Warthog robot(empty, WarthogConfig{}, SE3());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "terrain: the world needs a terrain heightfield of at least 2 x 2 heights");
  }
}

}  // namespace
}  // namespace rtr::vehicle
