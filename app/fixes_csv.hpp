#pragma once
// fixes.csv: one row per v2vlp/absolute_pose sample (a vehicle's own position from fixed
// lights), written by `v2vlp record --fixes` and the demo, read by the evaluation.
#include <sstream>
#include <string>

#include "v2vlp/io/csv.hpp"
#include "v2vlp_types.h"

namespace v2vlp::app {

inline constexpr const char* kFixesCsvHeader =
    "time_s,station_id,east_m,north_m,cov_ee,cov_en,cov_nn,method,lights_used,status";

inline std::string fixes_csv_row(const msg::AbsolutePose& p) {
  using io::format_double;
  std::ostringstream row;
  row << format_double(p.time_s()) << ',' << p.station_id() << ',' << format_double(p.east_m()) << ','
      << format_double(p.north_m()) << ',';
  if (p.covariance_available())
    row << format_double(p.covariance()[0]) << ',' << format_double(p.covariance()[1]) << ','
        << format_double(p.covariance()[3]);
  else
    row << ",,";
  row << ',' << p.method() << ',' << p.lights_used() << ',' << p.status();
  return row.str();
}

}  // namespace v2vlp::app
