// TruthWindow: a reader on another thread, asking while the samples are still being appended, gets
// exactly what it would read from the complete window; abandoning releases a waiting reader.
#include "sim/truth_window.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>
#include <vector>

namespace rtr::sim {
namespace {

TruthSample sample(std::int64_t us, double x, double yaw, double w) {
  TruthSample s;
  s.stamp = Time::fromMicros(us);
  s.T_world_robot = SE3::fromXyYaw(x, 0.1 * x, yaw);
  s.twist_robot << 1.0, 0, 0, 0, 0, w;
  return s;
}

/// 2 ms physics samples with a varying turn rate (so the interpolation differs between steps).
std::vector<TruthSample> physics(int steps) {
  std::vector<TruthSample> out;
  double yaw = 0.0;
  for (int k = 0; k <= steps; ++k) {
    const double w = 0.5 * std::sin(0.07 * k);
    yaw += 0.002 * w;
    out.push_back(sample(2000 * k, 0.002 * k, yaw, w));
  }
  return out;
}

TEST(TruthWindow, LiveReaderGetsTheValuesOfTheCompleteWindow) {
  const std::vector<TruthSample> steps = physics(200);  // 0 .. 400 ms
  TruthHistory all;
  for (const TruthSample& s : steps) all.push(s);
  const Time from = Time::fromMicros(100300), to = Time::fromMicros(349700);
  const TruthHistory reference = all.window(from, to);
  // Times a radar scan asks for: before `from`, through the window, past `to` (clamped).
  std::vector<Time> times;
  for (std::int64_t us = 99000; us <= 352000; us += 625) times.push_back(Time::fromMicros(us));

  // Live: created when the physics has reached 102 ms (as the simulator does once a scan's first
  // azimuth has passed); the writer appends the later samples while the reader reads.
  TruthWindow live(all.window(from, Time::fromMicros(102000)), to);
  EXPECT_FALSE(live.complete());
  std::vector<SE3> poses(times.size());
  std::vector<Vec6> twists(times.size());
  std::thread reader([&] {
    for (std::size_t i = 0; i < times.size(); ++i) {
      poses[i] = live.poseAt(times[i]);
      twists[i] = live.twistAt(times[i]);
    }
  });
  bool complete = false;
  for (std::size_t k = 52; k < steps.size() && !complete; ++k) {  // 104 ms onwards
    complete = live.append(steps[k]);
    if (k % 10 == 0) std::this_thread::yield();
  }
  reader.join();
  EXPECT_TRUE(complete);
  EXPECT_FALSE(live.abandoned());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const SE3 ref = reference.poseAt(times[i]);
    EXPECT_EQ(poses[i].translation(), ref.translation()) << times[i].seconds();
    EXPECT_EQ(poses[i].rotation().matrix(), ref.rotation().matrix()) << times[i].seconds();
    EXPECT_EQ(twists[i], reference.twistAt(times[i])) << times[i].seconds();
  }
}

TEST(TruthWindow, AbandonReleasesAWaitingReaderAndMarksTheWindow) {
  TruthHistory initial;
  initial.push(sample(0, 0.0, 0.0, 0.0));
  initial.push(sample(2000, 0.002, 0.0, 0.0));
  TruthWindow live(initial, Time::fromMillis(250));
  SE3 pose;
  std::thread reader([&] { pose = live.poseAt(Time::fromMillis(100)); });
  live.append(sample(4000, 0.004, 0.0, 0.0));
  live.abandon();
  reader.join();
  EXPECT_TRUE(live.abandoned());
  EXPECT_FALSE(live.complete());
  EXPECT_NEAR(pose.translation().x(), 0.004, 1e-12);  // the clamped last state
  EXPECT_FALSE(live.append(sample(6000, 0.006, 0.0, 0.0)));  // ignored after abandon
}

TEST(TruthWindow, ACompleteWindowIsNotAbandoned) {
  TruthHistory initial;
  initial.push(sample(0, 0.0, 0.0, 0.0));
  TruthWindow live(initial, Time::fromMillis(4));
  EXPECT_FALSE(live.append(sample(2000, 0.002, 0.0, 0.0)));
  EXPECT_TRUE(live.append(sample(4000, 0.004, 0.0, 0.0)));
  live.abandon();
  EXPECT_FALSE(live.abandoned());
  TruthHistory ten;
  for (const TruthSample& s : physics(10)) ten.push(s);
  EXPECT_TRUE(TruthWindow(ten, Time::fromMillis(20)).complete());
}

}  // namespace
}  // namespace rtr::sim
