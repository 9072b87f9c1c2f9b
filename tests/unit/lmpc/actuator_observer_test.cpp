// The LMPC's actuator observer: it predicts from the last command (the lag step itself is
// tests/unit/model/actuator_response_test.cpp) and blends in the measured positions.

#include "furrow/lmpc/actuator_observer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace furrow::lmpc {
namespace {

namespace fm = furrow::model;
namespace fr = furrow::runtime;

struct ObserverCase {
  ActuatorObserver observer;
  fr::Command previous;
  fr::Measurement measurement;
};

ObserverCase observer_with_gain(double gain) {
  ObserverCase c;
  ActuatorModels models;
  models.measurement_gain = gain;
  c.observer.configure(models, ActuatorBounds{}, 0.2);
  c.measurement.valid.fill(true);
  c.measurement.values(fm::output::delta_t) = 0.0;
  c.measurement.values(fm::output::delta_i) = 0.0;
  c.measurement.values(fm::output::hp) = 40.0;
  c.observer.update(nullptr, &c.measurement);  // First tick: the measurement as is.
  c.previous.input << 0.6, -0.6, 100.0;        // Steps far beyond one period's reach.
  return c;
}

TEST(ActuatorObserver, StartsFromTheMeasurementAndPredictsWithTheLagModel) {
  ObserverCase c = observer_with_gain(0.0);
  EXPECT_EQ(c.observer.positions(), fm::InputVector(0.0, 0.0, 40.0));
  // Gain 0: the model alone. The steering ramps at 0.5 rad/s, the hydrostat at 50 %/s.
  const fm::InputVector& p = c.observer.update(&c.previous, &c.measurement);
  EXPECT_DOUBLE_EQ(p(fm::input::delta_t), 0.1);
  EXPECT_DOUBLE_EQ(p(fm::input::delta_i), -0.1);
  EXPECT_DOUBLE_EQ(p(fm::input::hp), 50.0);
  // A target beyond the range is the range (the sim saturates its targets): +-25 deg for the
  // trailer; after many ticks the steering sits there, not at the commanded -0.6 rad.
  for (int k = 0; k < 50; ++k) c.observer.update(&c.previous, nullptr);
  EXPECT_NEAR(c.observer.positions()(fm::input::delta_i), -25.0 * M_PI / 180.0, 1e-9);
}

TEST(ActuatorObserver, BlendsInTheMeasuredPositionsByItsGain) {
  ObserverCase c = observer_with_gain(0.3);
  c.measurement.values(fm::output::delta_t) = 0.2;
  const fm::InputVector& p = c.observer.update(&c.previous, &c.measurement);
  EXPECT_DOUBLE_EQ(p(fm::input::delta_t), 0.1 + 0.3 * (0.2 - 0.1));
  // An invalid measurement leaves the model's prediction.
  ObserverCase d = observer_with_gain(1.0);
  d.measurement.valid[fm::output::delta_t] = false;
  d.measurement.values(fm::output::delta_t) = 0.2;
  EXPECT_DOUBLE_EQ(d.observer.update(&d.previous, &d.measurement)(fm::input::delta_t), 0.1);
  EXPECT_DOUBLE_EQ(d.observer.positions()(fm::input::hp), 40.0);  // Gain 1: measured.
}

TEST(ActuatorObserver, ASafeStopHoldsTheSteeringAndClosesTheHydrostat) {
  ObserverCase c = observer_with_gain(0.0);
  c.previous.mode = fr::CommandMode::safe_stop;
  const fm::InputVector& p = c.observer.update(&c.previous, nullptr);
  EXPECT_DOUBLE_EQ(p(fm::input::delta_t), 0.0);
  EXPECT_DOUBLE_EQ(p(fm::input::hp), 30.0);  // 40 % closing at 50 %/s.
}

}  // namespace
}  // namespace furrow::lmpc
