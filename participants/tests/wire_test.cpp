// The conversions to the wire types: what a RelativePose says on the wire.
#include "v2vlp/participants/wire.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "v2vlp/localization/angles.hpp"

namespace wire_test {  // the file's own names: test files share unity batches
namespace {

using namespace v2vlp;
using namespace v2vlp::participants;

// A few double operations on the published numbers.
constexpr double kRelTol = 1e-12;

TEST(Wire, APoseGoesOnTheWireWithItsRangeAndClockwiseBearing) {
  RelativePoseEstimate p;
  p.position_body = {3.0, 4.0};  // 4 m to the left
  const msg::RelativePose m = to_msg(p);
  EXPECT_NEAR(m.range_m(), 5.0, 5.0 * kRelTol);
  EXPECT_NEAR(m.bearing_deg(), -v2vlp::rad_to_deg(std::atan2(4.0, 3.0)), kRelTol * 180.0);
}

// Found by fuzz/frame_matcher_fuzz: the range was Eigen's norm(), which squares the components and
// overflowed to inf for a (finite) position beyond ~1e154 m that the solvers had accepted.
TEST(Wire, AFinitePoseFarAwayStillHasAFiniteRangeOnTheWire) {
  RelativePoseEstimate p;
  p.position_body = {3e200, 4e200};
  const msg::RelativePose m = to_msg(p);
  ASSERT_TRUE(std::isfinite(m.range_m()));
  EXPECT_NEAR(m.range_m(), 5e200, 5e200 * kRelTol);
}

}  // namespace
}  // namespace wire_test
