// The joint-space path and its timing laws, and the two governors that use a path: the
// tracker plays it back, the assisted governor feeds its carrot to the ERG. Both steps must not
// allocate.
#include <gtest/gtest.h>

#include <cmath>

#include "allocation_counter.hpp"
#include "boomgov/runtime/planned_path_governors.hpp"
#include "paper_artifact.hpp"

namespace boomgov {
namespace {

ReferencePath ell() { return ReferencePath({{0.0, 0.0}, {1.0, 0.0}, {1.0, 0.0}, {1.0, 2.0}}); }

TEST(ReferencePath, ArcLengthAndPoints) {
  const ReferencePath p = ell();
  EXPECT_EQ(p.waypoints().size(), 3u);  // the duplicate is dropped
  EXPECT_DOUBLE_EQ(p.length(), 3.0);
  EXPECT_TRUE(p.point_at(0.5).isApprox(Vector2(0.5, 0.0)));
  EXPECT_TRUE(p.point_at(2.0).isApprox(Vector2(1.0, 1.0)));
  EXPECT_TRUE(p.point_at(-1.0).isApprox(Vector2(0.0, 0.0)));
  EXPECT_TRUE(p.point_at(9.0).isApprox(Vector2(1.0, 2.0)));
}

TEST(ReferencePath, ProjectionStaysInItsWindow) {
  const ReferencePath p = ell();
  EXPECT_NEAR(p.project({0.3, 0.2}, 0.0, 3.0), 0.3, 1e-12);
  EXPECT_NEAR(p.project({1.4, 1.5}, 0.0, 3.0), 2.5, 1e-12);
  // Near the second segment but the window ends on the first: the window's end.
  EXPECT_NEAR(p.project({1.4, 1.5}, 0.0, 0.8), 0.8, 1e-12);
}

TEST(ReferencePath, CarrotIsTheFirstPointAtTheRadius) {
  const ReferencePath p = ell();
  // The point at the progress is already far enough: it is the carrot (back to the path).
  EXPECT_NEAR(p.ahead({1.0, 0.5}, 0.9, 0.5), 0.9, 1e-12);
  const double s = p.ahead({0.2, 0.0}, 0.2, 0.3);
  EXPECT_NEAR(s, 0.5, 1e-12);
  EXPECT_NEAR(p.ahead({1.0, 1.9}, 2.0, 0.5), 3.0, 1e-12);  // no point that far: the end
}

TEST(TimingLaw, ConstantAndTrapezoidReachTheEndAtTheirDuration) {
  const double length = 2.0;
  const TimingLaw constant{TimingLaw::Profile::constant, 0.5, 0.0};
  EXPECT_DOUBLE_EQ(constant.duration(length), 4.0);
  EXPECT_DOUBLE_EQ(constant.arc_length_at(1.0, length), 0.5);
  EXPECT_DOUBLE_EQ(constant.arc_length_at(5.0, length), length);
  for (const TimingLaw law : {TimingLaw{TimingLaw::Profile::trapezoidal, 0.5, 0.25},    // cruises
                              TimingLaw{TimingLaw::Profile::trapezoidal, 5.0, 0.25}}) {  // a triangle
    const double T = law.duration(length);
    EXPECT_NEAR(law.arc_length_at(T, length), length, 1e-12);
    EXPECT_NEAR(law.arc_length_at(T * (1 - 1e-9), length), length, 1e-6);
    // Monotone, with speed at most the cruise speed and acceleration at most the bound.
    double previous = 0.0, previous_speed = 0.0;
    const double h = 1e-3;
    for (double t = h; t <= T; t += h) {
      const double s = law.arc_length_at(t, length);
      const double speed = (s - previous) / h;
      EXPECT_GE(s, previous - 1e-15);
      EXPECT_LE(speed, law.speed + 1e-9);
      EXPECT_LE(std::abs(speed - previous_speed) / h, law.acceleration * 1.01 + 1e-6);
      previous = s;
      previous_speed = speed;
    }
  }
  const TimingLaw cruising{TimingLaw::Profile::trapezoidal, 0.5, 0.25};
  EXPECT_NEAR(cruising.duration(length), 2.0 + 2.0 + (2.0 - 1.0) / 0.5, 1e-12);  // ramps 2 s each, cruise 2 s
}

TEST(PathTracker, PlaysEachLegAfterThePreviousOne) {
  std::vector<PlannedLeg> legs{{Vector2(1.0, 0.0), ReferencePath({{0, 0}, {1, 0}}), {TimingLaw::Profile::constant, 1.0, 0}},
                               {Vector2(1.0, 1.0), ReferencePath({{1, 0}, {1, 1}}), {TimingLaw::Profile::constant, 1.0, 0}}};
  PathTracker tracker(legs, 0.1);
  tracker.reset(Vector8::Zero(), Vector2::Zero());
  EXPECT_TRUE(tracker.step(Vector8::Zero(), Vector2::Zero()).applied.isApprox(Vector2::Zero()));  // no leg requested
  GovernorOutput out;
  for (int i = 0; i < 5; ++i) out = tracker.step(Vector8::Zero(), Vector2(1.0, 0.0));
  EXPECT_NEAR(out.applied(0), 0.5, 1e-12);
  // The second reference is requested before the first leg is played: it waits for it.
  for (int i = 0; i < 5; ++i) out = tracker.step(Vector8::Zero(), Vector2(1.0, 1.0));
  EXPECT_TRUE(out.applied.isApprox(Vector2(1.0, 0.0))) << out.applied.transpose();
  for (int i = 0; i < 20; ++i) out = tracker.step(Vector8::Zero(), Vector2(1.0, 1.0));
  EXPECT_TRUE(out.applied.isApprox(Vector2(1.0, 1.0)));
}

TEST(PathGovernors, StepsDoNotAllocate) {
  const Artifact& artifact = testing::paper_artifact();
  const Scenario& scenario = testing::paper_site().scenarios.front();
  const Vector2 start(scenario.initial_state(2), scenario.initial_state(3));
  const Vector2 goal = scenario.references.front().target;
  std::vector<PlannedLeg> legs{{goal, ReferencePath({start, Vector2(start(0), goal(1)), goal}), {TimingLaw::Profile::trapezoidal, 0.3, 0.1}}};
  PathTracker tracker(legs, 0.01);
  AssistedGovernor assisted(artifact, legs, 0.15);
  tracker.reset(scenario.initial_state, start);
  assisted.reset(scenario.initial_state, start);
  Vector8 x = scenario.initial_state;
  testing::CountAllocations guard;
  for (int i = 0; i < 200; ++i) {
    tracker.step(x, goal);
    x.segment<2>(2) = assisted.step(x, goal).applied;
  }
  EXPECT_EQ(guard.count(), 0u);
}

}  // namespace
}  // namespace boomgov
