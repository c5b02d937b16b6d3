#include "v2vlp/evaluation/inputs.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"

namespace v2vlp::evaluation {

namespace {

using io::CsvError;
using io::CsvReader;
using io::CsvRow;

constexpr long long kMaxStation = std::numeric_limits<std::uint32_t>::max();

// A covariance may come out of a solver with rounding: a determinant this far below zero
// (relative to xx*yy) is still accepted as positive semi-definite.
constexpr double kCovarianceDeterminantTolerance = 1e-9;

CsvReader open_reader(std::istream& in, const std::string& source) {
  try {
    return CsvReader(in, source);
  } catch (const CsvError& e) {
    throw InputError(e.what());
  }
}

std::size_t require(const CsvReader& r, const char* name) {
  try {
    return r.require_column(name);
  } catch (const CsvError& e) {
    throw InputError(e.what());
  }
}

// A number that may be absent: empty or nan -> nullopt; inf or text -> error.
std::optional<double> number_or_absent(const CsvReader& r, const CsvRow& row, std::optional<std::size_t> col) {
  if (!col) return std::nullopt;
  const auto t = r.text(row, *col);
  if (t.empty()) return std::nullopt;
  const auto v = io::parse_double(t);
  if (!v) r.fail(row, *col, "not a number: '" + std::string(t) + "'");
  if (std::isnan(*v)) return std::nullopt;
  if (!std::isfinite(*v)) r.fail(row, *col, "not finite: '" + std::string(t) + "'");
  return v;
}

std::string required_text(const CsvReader& r, const CsvRow& row, std::size_t col) {
  const auto t = r.text(row, col);
  if (t.empty()) r.fail(row, col, col < row.fields.size() ? "empty" : "missing (row has too few fields)");
  return std::string(t);
}

// Reads every row with `parse`; a CsvError (bad field, bad quoting) rejects that row only.
template <class Row, class Parse>
void read_rows(CsvReader& r, Table<Row>& table, Parse parse) {
  CsvRow row;
  for (;;) {
    try {
      if (!r.next(row)) break;
      table.rows.push_back(parse(row));
    } catch (const CsvError& e) {
      table.errors.emplace_back(e.what());
    }
  }
}

template <class Read>
auto read_file(const std::string& path, Read read) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open");
  return read(f, path);
}

}  // namespace

Table<PoseRow> read_poses(std::istream& in, const std::string& source) {
  CsvReader r = open_reader(in, source);
  const std::size_t c_time = require(r, "time_s"), c_ego = require(r, "ego_station_id"),
                    c_nb = require(r, "neighbour_station_id"), c_x = require(r, "x_forward_m"),
                    c_y = require(r, "y_left_m"), c_method = require(r, "method"), c_status = require(r, "status");
  const auto c_heading = r.column("relative_heading_deg"), c_range = r.column("range_m");
  const auto c_cxx = r.column("cov_xx"), c_cxy = r.column("cov_xy"), c_cyy = r.column("cov_yy");
  const auto c_crlb = r.column("crlb_m"), c_cand = r.column("candidate_correct");
  // The record command writes both; a file without them is not what `v2vlp record` writes.
  require(r, "relative_heading_deg");
  require(r, "range_m");

  Table<PoseRow> t;
  t.source = source;
  read_rows(r, t, [&](const CsvRow& row) {
    PoseRow p;
    p.line = row.line;
    p.time_s = r.finite(row, c_time);
    p.ego = static_cast<std::uint32_t>(r.integer(row, c_ego, 0, kMaxStation));
    p.neighbour = static_cast<std::uint32_t>(r.integer(row, c_nb, 0, kMaxStation));
    p.method = required_text(r, row, c_method);
    p.status = required_text(r, row, c_status);
    const auto x = number_or_absent(r, row, c_x), y = number_or_absent(r, row, c_y);
    if (x.has_value() != y.has_value())
      r.fail(row, x ? c_y : c_x, "missing while " + std::string(x ? "x_forward_m" : "y_left_m") + " is given");
    if (!x && p.status == "ok") r.fail(row, c_x, "missing for a pose with status ok");
    if (x) {
      p.has_position = true;
      p.x_forward_m = *x;
      p.y_left_m = *y;
    }
    p.relative_heading_deg = number_or_absent(r, row, c_heading);
    p.range_m = number_or_absent(r, row, c_range);
    if (p.range_m && *p.range_m < 0.0) r.fail(row, *c_range, "negative");
    if (c_cxx || c_cxy || c_cyy) {
      const auto xx = number_or_absent(r, row, c_cxx), xy = number_or_absent(r, row, c_cxy),
                 yy = number_or_absent(r, row, c_cyy);
      if (xx || xy || yy) {
        if (!xx || !xy || !yy) r.fail(row, !xx ? *c_cxx : !xy ? *c_cxy : *c_cyy, "missing while another cov_ field is given");
        if (*xx < 0.0) r.fail(row, *c_cxx, "negative variance");
        if (*yy < 0.0) r.fail(row, *c_cyy, "negative variance");
        if (*xx * *yy - *xy * *xy < -kCovarianceDeterminantTolerance * *xx * *yy)
          r.fail(row, *c_cxy, "covariance not positive semi-definite (cov_xy^2 > cov_xx*cov_yy)");
        p.cov_xx = xx;
        p.cov_xy = xy;
        p.cov_yy = yy;
      }
    }
    p.crlb_m = number_or_absent(r, row, c_crlb);
    if (p.crlb_m && *p.crlb_m < 0.0) r.fail(row, *c_crlb, "negative");
    if (c_cand && !r.empty(row, *c_cand)) {
      const auto v = r.text(row, *c_cand);
      if (v == "1" || v == "true") p.candidate_correct = true;
      else if (v == "0" || v == "false") p.candidate_correct = false;
      else r.fail(row, *c_cand, "expected 0, 1, true or false: '" + std::string(v) + "'");
    }
    return p;
  });
  return t;
}

Table<TruthRow> read_truth(std::istream& in, const std::string& source) {
  CsvReader r = open_reader(in, source);
  const std::size_t c_time = require(r, "time_s"), c_station = require(r, "station_id"),
                    c_east = require(r, "east_m"), c_north = require(r, "north_m"),
                    c_heading = require(r, "heading_deg");
  Table<TruthRow> t;
  t.source = source;
  std::map<std::pair<std::uint32_t, double>, std::size_t> seen;  // (station, time) -> line
  read_rows(r, t, [&](const CsvRow& row) {
    TruthRow s;
    s.line = row.line;
    s.time_s = r.finite(row, c_time);
    s.station = static_cast<std::uint32_t>(r.integer(row, c_station, 0, kMaxStation));
    s.east_m = r.finite(row, c_east);
    s.north_m = r.finite(row, c_north);
    const double heading = r.finite(row, c_heading);
    if (heading < 0.0 || heading >= 360.0) r.fail(row, c_heading, "outside [0, 360): " + std::string(r.text(row, c_heading)));
    s.yaw_rad = heading_deg_to_yaw(heading);
    const auto [it, fresh] = seen.emplace(std::make_pair(s.station, s.time_s), s.line);
    if (!fresh) r.fail(row, c_time, "duplicate of line " + std::to_string(it->second) + " (same station_id and time_s)");
    return s;
  });
  return t;
}

Table<LinkRow> read_links(std::istream& in, const std::string& source) {
  CsvReader r = open_reader(in, source);
  const std::size_t c_time = require(r, "time_s"), c_ego = require(r, "ego_station_id"),
                    c_nb = require(r, "neighbour_station_id");
  Table<LinkRow> t;
  t.source = source;
  read_rows(r, t, [&](const CsvRow& row) {
    LinkRow l;
    l.line = row.line;
    l.time_s = r.finite(row, c_time);
    l.ego = static_cast<std::uint32_t>(r.integer(row, c_ego, 0, kMaxStation));
    l.neighbour = static_cast<std::uint32_t>(r.integer(row, c_nb, 0, kMaxStation));
    return l;
  });
  return t;
}

Table<GnssRow> read_gnss(std::istream& in, const std::string& source) {
  CsvReader r = open_reader(in, source);
  const std::size_t c_time = require(r, "time_s"), c_station = require(r, "station_id"),
                    c_east = require(r, "east_m"), c_north = require(r, "north_m");
  Table<GnssRow> t;
  t.source = source;
  std::map<std::pair<std::uint32_t, double>, std::size_t> seen;  // (station, time) -> line
  read_rows(r, t, [&](const CsvRow& row) {
    GnssRow g;
    g.line = row.line;
    g.time_s = r.finite(row, c_time);
    g.station = static_cast<std::uint32_t>(r.integer(row, c_station, 0, kMaxStation));
    g.east_m = r.finite(row, c_east);
    g.north_m = r.finite(row, c_north);
    const auto [it, fresh] = seen.emplace(std::make_pair(g.station, g.time_s), g.line);
    if (!fresh) r.fail(row, c_time, "duplicate of line " + std::to_string(it->second) + " (same station_id and time_s)");
    return g;
  });
  return t;
}

Table<FixRow> read_fixes(std::istream& in, const std::string& source) {
  CsvReader r = open_reader(in, source);
  const std::size_t c_time = require(r, "time_s"), c_station = require(r, "station_id"),
                    c_east = require(r, "east_m"), c_north = require(r, "north_m"), c_method = require(r, "method"),
                    c_status = require(r, "status");
  const auto c_cee = r.column("cov_ee"), c_cen = r.column("cov_en"), c_cnn = r.column("cov_nn");
  const auto c_used = r.column("lights_used");
  Table<FixRow> t;
  t.source = source;
  std::map<std::tuple<std::uint32_t, double, std::string>, std::size_t> seen;  // (station, time, method) -> line
  read_rows(r, t, [&](const CsvRow& row) {
    FixRow f;
    f.line = row.line;
    f.time_s = r.finite(row, c_time);
    f.station = static_cast<std::uint32_t>(r.integer(row, c_station, 0, kMaxStation));
    // A published fix always has a position: nan or empty here is a bad row, not "no fix".
    f.east_m = r.finite(row, c_east);
    f.north_m = r.finite(row, c_north);
    f.method = required_text(r, row, c_method);
    f.status = required_text(r, row, c_status);
    if (c_cee || c_cen || c_cnn) {
      const auto ee = number_or_absent(r, row, c_cee), en = number_or_absent(r, row, c_cen),
                 nn = number_or_absent(r, row, c_cnn);
      if (ee || en || nn) {
        if (!ee || !en || !nn) r.fail(row, !ee ? *c_cee : !en ? *c_cen : *c_cnn, "missing while another cov_ field is given");
        if (*ee < 0.0) r.fail(row, *c_cee, "negative variance");
        if (*nn < 0.0) r.fail(row, *c_cnn, "negative variance");
        if (*ee * *nn - *en * *en < -kCovarianceDeterminantTolerance * *ee * *nn)
          r.fail(row, *c_cen, "covariance not positive semi-definite (cov_en^2 > cov_ee*cov_nn)");
        f.cov_ee = ee;
        f.cov_en = en;
        f.cov_nn = nn;
      }
    }
    if (c_used && !r.empty(row, *c_used))
      f.lights_used = static_cast<std::uint32_t>(r.integer(row, *c_used, 0, kMaxStation));
    const auto [it, fresh] = seen.emplace(std::make_tuple(f.station, f.time_s, f.method), f.line);
    if (!fresh)
      r.fail(row, c_time, "duplicate of line " + std::to_string(it->second) + " (same station_id, time_s and method)");
    return f;
  });
  return t;
}

Table<PoseRow> read_poses_file(const std::string& path) {
  return read_file(path, [](std::istream& in, const std::string& s) { return read_poses(in, s); });
}
Table<TruthRow> read_truth_file(const std::string& path) {
  return read_file(path, [](std::istream& in, const std::string& s) { return read_truth(in, s); });
}
Table<LinkRow> read_links_file(const std::string& path) {
  return read_file(path, [](std::istream& in, const std::string& s) { return read_links(in, s); });
}
Table<GnssRow> read_gnss_file(const std::string& path) {
  return read_file(path, [](std::istream& in, const std::string& s) { return read_gnss(in, s); });
}

Table<FixRow> read_fixes_file(const std::string& path) {
  return read_file(path, [](std::istream& in, const std::string& s) { return read_fixes(in, s); });
}

}  // namespace v2vlp::evaluation
