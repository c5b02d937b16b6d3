#pragma once
// The evaluation's input files, read row by row: a malformed row becomes one error message
// naming the file, the line and the field, and every other row is kept.
//
//   poses.csv  (written by `v2vlp record`)
//     time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,
//     range_m,method,status
//     optional columns: cov_xx,cov_xy,cov_yy [m^2], crlb_m [m], candidate_correct (0/1)
//   truth.csv  (written by the bridge)
//     time_s,station_id,east_m,north_m,heading_deg   (vehicle centre, ENU; heading CW from north)
//   links.csv  (written by the bridge; optional)
//     time_s,ego_station_id,neighbour_station_id      (one row per time step and pair with at
//                                                      least one visible LED->photodiode link)
//   gnss.csv   (written by the bridge; optional: the gnss_diff baseline)
//     time_s,station_id,east_m,north_m                (each vehicle's simulated GNSS fix, ENU)
//   fixes.csv  (written by the demo; optional: the fixed_lights method)
//     time_s,station_id,east_m,north_m,cov_ee,cov_en,cov_nn,method,lights_used,status
//                       (each vehicle's own position from the fixed lights it sees: its
//                        centre, ENU [m]; cov_ the 2x2 covariance of (east, north) [m^2];
//                        lights_used the lights in the fit; the cov_ and lights_used
//                        columns may be absent, a cov_ field empty or nan = no covariance)
//
// Columns are found by name; unknown columns are ignored.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace v2vlp::evaluation {

// An input that cannot be evaluated at all: missing file, empty file, malformed header or a
// required column missing. Row-level problems are not thrown; they land in Table::errors.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct PoseRow {
  std::size_t line = 0;  // 1-based line in the source
  double time_s = 0.0;
  std::uint32_t ego = 0;
  std::uint32_t neighbour = 0;
  // The neighbour's centre in the ego's body frame (x forward, y left) [m]. An output whose
  // status is not "ok" may carry no position (empty or nan fields): has_position = false.
  bool has_position = false;
  double x_forward_m = 0.0;
  double y_left_m = 0.0;
  std::optional<double> relative_heading_deg;
  std::optional<double> range_m;
  std::string method;
  std::string status;
  // Optional columns; nullopt when the column is absent or the field empty.
  std::optional<double> cov_xx, cov_xy, cov_yy;  // [m^2], symmetric positive semi-definite
  std::optional<double> crlb_m;                  // bound's position standard deviation [m], >= 0
  std::optional<bool> candidate_correct;
};

struct TruthRow {
  std::size_t line = 0;
  double time_s = 0.0;
  std::uint32_t station = 0;
  double east_m = 0.0;
  double north_m = 0.0;
  double yaw_rad = 0.0;  // converted once from heading_deg with heading_deg_to_yaw
};

struct LinkRow {
  std::size_t line = 0;
  double time_s = 0.0;
  std::uint32_t ego = 0;
  std::uint32_t neighbour = 0;
};

struct GnssRow {
  std::size_t line = 0;
  double time_s = 0.0;
  std::uint32_t station = 0;
  double east_m = 0.0;
  double north_m = 0.0;
};

struct FixRow {
  std::size_t line = 0;
  double time_s = 0.0;  // time of the readings the fix was computed from
  std::uint32_t station = 0;
  double east_m = 0.0;  // estimated centre, world ENU [m]
  double north_m = 0.0;
  // Optional columns; nullopt when the column is absent or the field empty (or nan).
  std::optional<double> cov_ee, cov_en, cov_nn;  // [m^2], symmetric positive semi-definite
  std::optional<std::uint32_t> lights_used;
  std::string method;  // "fixed_lights"
  std::string status;  // "ok"
};

template <class Row>
struct Table {
  std::string source;               // file name as given, used in messages
  std::vector<Row> rows;            // the valid rows, in file order
  std::vector<std::string> errors;  // one "<source>:<line>: field '<f>': <reason>" per rejected row
  std::size_t rejected() const { return errors.size(); }
};

// Read from a stream; `source` names it in messages. Throw InputError when the header is
// unusable (see above).
Table<PoseRow> read_poses(std::istream& in, const std::string& source);
// Truth rows with a (station_id, time_s) already seen are rejected as duplicates.
Table<TruthRow> read_truth(std::istream& in, const std::string& source);
Table<LinkRow> read_links(std::istream& in, const std::string& source);
// GNSS rows with a (station_id, time_s) already seen are rejected as duplicates.
Table<GnssRow> read_gnss(std::istream& in, const std::string& source);
// Fix rows with a (station_id, time_s, method) already seen are rejected as duplicates.
Table<FixRow> read_fixes(std::istream& in, const std::string& source);

// Same from a file; InputError also when it cannot be opened.
Table<PoseRow> read_poses_file(const std::string& path);
Table<TruthRow> read_truth_file(const std::string& path);
Table<LinkRow> read_links_file(const std::string& path);
Table<GnssRow> read_gnss_file(const std::string& path);
Table<FixRow> read_fixes_file(const std::string& path);

}  // namespace v2vlp::evaluation
