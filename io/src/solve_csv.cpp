#include "v2vlp/io/solve_csv.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "v2vlp/localization/angles.hpp"

namespace v2vlp::io {

SolveColumns solve_columns(const CsvReader& reader) {
  SolveColumns col;
  std::string missing;
  const auto need = [&](const char* name) -> std::size_t {
    if (auto c = reader.column(name)) return *c;
    missing += missing.empty() ? name : std::string(", ") + name;
    return 0;
  };
  col.power = need("tx_power_w");
  col.order = need("lambertian_order");
  col.area = need("rx_area_m2");
  col.gain = need("rx_gain");
  col.tx1 = need("tx_heading1_deg");
  col.rx1 = need("rx_heading1_deg");
  col.rss1 = need("rss1_w");
  col.tx2 = need("tx_heading2_deg");
  col.rx2 = need("rx_heading2_deg");
  col.rss2 = need("rss2_w");
  if (!missing.empty()) throw CsvError(reader.source(), 1, "", "required column(s) missing from the header: " + missing);
  col.id = reader.column("id");
  col.noise = reader.column("noise_w");
  col.fov = reader.column("rx_fov_deg");
  col.range_change = reader.column("range_change_m");
  return col;
}

SolveRow parse_solve_row(const CsvReader& reader, const SolveColumns& col, const CsvRow& row) {
  const auto positive = [&](std::size_t c) {
    const double v = reader.finite(row, c);
    if (!(v > 0.0)) reader.fail(row, c, "must be > 0 (got " + format_double(v) + ")");
    return v;
  };
  Emitter led;
  led.power_w = positive(col.power);
  led.lambertian_order = positive(col.order);
  Detector pd;
  pd.area_m2 = positive(col.area);
  pd.gain = positive(col.gain);
  pd.noise_w = reader.optional_finite(row, col.noise).value_or(0.0);
  const double fov_deg = reader.optional_finite(row, col.fov).value_or(90.0);
  if (!(fov_deg > 0.0 && fov_deg <= 90.0))
    reader.fail(row, *col.fov, "must be in (0, 90] deg (got " + format_double(fov_deg) + ")");
  // 90 deg in radians can round one ulp above pi/2; the admissible range is (0, pi/2].
  pd.fov_rad = std::min(deg_to_rad(fov_deg), kPi / 2.0);
  TwoSampleMeasurement meas;
  meas.led_yaw1 = heading_deg_to_yaw(reader.finite(row, col.tx1));
  meas.pd_yaw1 = heading_deg_to_yaw(reader.finite(row, col.rx1));
  meas.rss1_w = reader.finite(row, col.rss1);
  meas.led_yaw2 = heading_deg_to_yaw(reader.finite(row, col.tx2));
  meas.pd_yaw2 = heading_deg_to_yaw(reader.finite(row, col.rx2));
  meas.rss2_w = reader.finite(row, col.rss2);
  meas.range_change_m = reader.optional_finite(row, col.range_change);
  // Each factor passed its own check, so only their product K = P_t A g (m + 1) / (2 pi) can
  // still be out of range (overflow to inf, underflow to 0).
  const char* const k_fields = "tx_power_w, rx_area_m2, rx_gain, lambertian_order";
  std::optional<Channel> channel;
  try {
    channel.emplace(led, pd);  // K from the one model
  } catch (const std::invalid_argument& e) {
    throw CsvError(reader.source(), row.line, k_fields, std::string("their channel constant K is out of range: ") + e.what());
  }
  if (!(std::isfinite(channel->k()) && channel->k() > 0.0))
    throw CsvError(reader.source(), row.line, k_fields,
                   "their channel constant K = P_t A g (m + 1) / (2 pi) is " + format_double(channel->k()) +
                       ", not a finite positive number");
  return {*channel, meas};
}

}  // namespace v2vlp::io
