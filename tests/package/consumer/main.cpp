// Solves one RX-rotation case through the installed library; exit 0 when the truth is found.
#include <cmath>
#include <cstdio>

#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/two_sample.hpp"

int main() {
  using namespace v2vlp;
  const Channel ch = Channel::from_constants(1e-4, 1.0, 0.0, 1.2);
  TwoSampleMeasurement m;
  m.led_yaw1 = m.led_yaw2 = kPi;
  m.pd_yaw1 = 0.1;
  m.pd_yaw2 = -0.2;
  m.rss1_w = *ch.received_power(4.0, link_angles(0.0, m.led_yaw1, m.pd_yaw1));
  m.rss2_w = *ch.received_power(4.0, link_angles(0.0, m.led_yaw2, m.pd_yaw2));
  const auto s = TwoSampleSolver(ch).solve(m);
  const bool ok = s.status == SolveStatus::ok && std::abs(s.candidates.at(0).position.x() - 4.0) < 1e-9;
  std::printf("consumer: %s, %s\n", to_string(s.method), ok ? "found the truth" : "FAILED");
  return ok ? 0 : 1;
}
