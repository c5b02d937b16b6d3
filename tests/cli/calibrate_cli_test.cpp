// `v2vlp calibrate` as a user runs it, on calibration readings generated with the forward model
// for a known Lambertian order and A*g.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/noise.hpp"

namespace v2vlp::cli_test {
namespace calibrate_cli_test {  // the file's own names: test files share unity batches
namespace {

// Noiseless readings written with round-trip precision, read back into the same doubles, and
// converted with the same deg_to_rad: the fits see exactly the model's numbers and converge to
// ~1e-14. 1e-9 relative keeps margin for the conditioning of the order fit while any model or
// parsing error (a dropped N, P_t or degree conversion) shows up far above it.
constexpr double kNoiselessRelTol = 1e-9;

const std::vector<std::string> kColumns = {"id",          "kind",       "series",  "distance_m", "irradiance_deg",
                                           "incidence_deg", "tx_power_w", "noise_w", "rss_w"};
const char* const kOutputHeader =
    "quantity,status,estimate,std_error,rms_residual_w,rms_relative_residual,samples,groups,message";

struct Truth {
  double order = Emitter::lambertian_order_from_half_angle(deg_to_rad(35.0));  // ~3.45: not an integer
  double area_m2 = 39.7e-6;
  double gain = 1.8;
  double power_w = 0.8;
  double noise_w = 2e-8;
};

double reading(const Truth& t, double power_w, double distance, double irradiance_deg, double incidence_deg) {
  Emitter e;
  e.power_w = power_w;
  e.lambertian_order = t.order;
  Detector d;
  d.area_m2 = t.area_m2;
  d.gain = t.gain;
  d.noise_w = t.noise_w;
  const Channel ch(e, d);
  // The photodiode at the origin, turned by the incidence angle; the LED `distance` east,
  // facing back and turned by the irradiance angle.
  return ch.received_power(Eigen::Vector2d(distance, 0.0), kPi + deg_to_rad(irradiance_deg), Eigen::Vector2d::Zero(),
                           deg_to_rad(incidence_deg))
      .value();
}

using Row = std::map<std::string, std::string>;

Row order_row(const Truth& t, const std::string& id, const std::string& series, double distance, double angle_deg,
              double incidence_deg = 0.0) {
  using io::format_double;
  return {{"id", id},
          {"kind", "order"},
          {"series", series},
          {"distance_m", format_double(distance)},
          {"irradiance_deg", format_double(angle_deg)},
          {"incidence_deg", format_double(incidence_deg)},
          {"noise_w", format_double(t.noise_w)},
          {"rss_w", format_double(reading(t, t.power_w, distance, angle_deg, incidence_deg))}};
}

Row gain_row(const Truth& t, const std::string& id, double power, double distance, double irradiance_deg = 0.0,
             double incidence_deg = 0.0) {
  using io::format_double;
  return {{"id", id},
          {"kind", "gain"},
          {"distance_m", format_double(distance)},
          {"irradiance_deg", format_double(irradiance_deg)},
          {"incidence_deg", format_double(incidence_deg)},
          {"tx_power_w", format_double(power)},
          {"noise_w", format_double(t.noise_w)},
          {"rss_w", format_double(reading(t, power, distance, irradiance_deg, incidence_deg))}};
}

// Two angular sweeps (0.5 m and 1.2 m) and aligned and off-axis readings at known distances.
std::vector<Row> calibration_rows(const Truth& t) {
  std::vector<Row> rows;
  int k = 0;
  for (double d : {0.5, 1.2})
    for (double a : {0.0, 10.0, -20.0, 30.0, 40.0, -50.0, 60.0, 70.0})
      rows.push_back(order_row(t, "o" + std::to_string(k++), d < 1 ? "near" : "far", d, a, d < 1 ? 0.0 : 15.0));
  for (double d : {0.25, 0.5, 0.75, 1.0, 1.5, 2.0}) rows.push_back(gain_row(t, "g" + std::to_string(k++), t.power_w, d));
  rows.push_back(gain_row(t, "g-off", 1.6, 0.8, 25.0, -10.0));
  return rows;
}

std::string csv_of(const std::vector<Row>& rows, const std::vector<std::string>& columns = kColumns) {
  std::string s = csv_line(columns);
  for (const auto& r : rows) {
    std::vector<std::string> f;
    for (const auto& c : columns) f.push_back(r.count(c) ? r.at(c) : "");
    s += csv_line(f);
  }
  return s;
}

struct Output {
  Table t;
  std::size_t order_row = 0, gain_row = 1;
};

Output parse_output(const RunResult& run) {
  EXPECT_EQ(run.out.substr(0, run.out.find('\n')), kOutputHeader);
  Output o{parse_table(run.out)};
  EXPECT_EQ(o.t.rows.size(), 2u) << run.out;
  EXPECT_EQ(o.t.at(0, "quantity"), "lambertian_order");
  EXPECT_EQ(o.t.at(1, "quantity"), "rx_area_gain_m2");
  return o;
}

void expect_truth(const Output& o, const Truth& t) {
  ASSERT_EQ(o.t.at(o.order_row, "status"), "ok") << o.t.at(o.order_row, "message");
  ASSERT_EQ(o.t.at(o.gain_row, "status"), "ok") << o.t.at(o.gain_row, "message");
  EXPECT_NEAR(o.t.number(o.order_row, "estimate"), t.order, kNoiselessRelTol * t.order);
  const double ag = t.area_m2 * t.gain;
  EXPECT_NEAR(o.t.number(o.gain_row, "estimate"), ag, kNoiselessRelTol * ag);
}

TEST(Calibrate, RecoversTheOrderAndAreaGainOfTheForwardModel) {
  const Truth t;
  TempDir dir;
  const RunResult run = run_cli({"calibrate", dir.write("cal.csv", csv_of(calibration_rows(t)))});
  EXPECT_EQ(run.exit_status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const Output o = parse_output(run);
  expect_truth(o, t);
  EXPECT_EQ(o.t.at(0, "samples"), "16");
  EXPECT_EQ(o.t.at(0, "groups"), "2");
  EXPECT_EQ(o.t.at(1, "samples"), "7");
  EXPECT_LT(o.t.number(0, "rms_relative_residual"), kNoiselessRelTol);
  EXPECT_LT(o.t.number(1, "rms_relative_residual"), kNoiselessRelTol);
}

TEST(Calibrate, FindsColumnsByNameInAnyOrderAndIgnoresUnknownColumns) {
  const Truth t;
  auto rows = calibration_rows(t);
  for (auto& r : rows) r["operator"] = "\"J. Doe, lab 2\"";
  std::vector<std::string> cols = kColumns;
  cols.push_back("operator");
  Rng rng(1);
  std::shuffle(cols.begin(), cols.end(), rng);
  const RunResult plain = run_cli({"calibrate", "-"}, csv_of(calibration_rows(t)));
  const RunResult moved = run_cli({"calibrate", "-"}, csv_of(rows, cols));
  EXPECT_EQ(moved.exit_status, 0) << moved.err;
  EXPECT_EQ(moved.out, plain.out);
  expect_truth(parse_output(moved), t);
}

TEST(Calibrate, GroupsOrderReadingsByDistanceWhenThereIsNoSeriesColumn) {
  const Truth t;
  std::vector<std::string> cols = kColumns;
  cols.erase(std::find(cols.begin(), cols.end(), "series"));
  const RunResult by_distance = run_cli({"calibrate", "-"}, csv_of(calibration_rows(t), cols));
  const Output o = parse_output(by_distance);
  expect_truth(o, t);
  EXPECT_EQ(o.t.at(0, "groups"), "2");
  // Without series and distance, both sweeps form one series: the scale differs between them,
  // so the fit cannot match the readings.
  cols.erase(std::find(cols.begin(), cols.end(), "distance_m"));
  std::vector<Row> order_only;
  for (const auto& r : calibration_rows(t))
    if (r.at("kind") == "order") order_only.push_back(r);
  const Output merged = parse_output(run_cli({"calibrate", "-"}, csv_of(order_only, cols)));
  EXPECT_EQ(merged.t.at(0, "groups"), "1");
  EXPECT_GT(merged.t.number(0, "rms_relative_residual"), 1e-2);
}

struct Rejection {
  const char* name;
  const char* row_id;  // the row to spoil
  const char* field;
  const char* value;
};

// Test names print the case's name, not its bytes.
void PrintTo(const Rejection& r, std::ostream* os) { *os << r.name; }

class CalibrateRejects : public ::testing::TestWithParam<Rejection> {};

TEST_P(CalibrateRejects, TheRowNamingItsIdAndFieldAndFitsTheOthers) {
  const Rejection& rej = GetParam();
  const Truth t;
  auto rows = calibration_rows(t);
  std::size_t line = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i]["id"] == rej.row_id) {
      rows[i][rej.field] = rej.value;
      line = i + 2;
    }
  ASSERT_GT(line, 0u) << "no row " << rej.row_id;
  // A spare copy of the spoilt row, intact, keeps the sample counts and the fit unchanged.
  auto spare = calibration_rows(t)[line - 2];
  spare["id"] = "spare";
  rows.push_back(spare);
  const RunResult run = run_cli({"calibrate", "-"}, csv_of(rows));
  EXPECT_EQ(run.exit_status, 1);
  const auto lines = run.err_lines();
  ASSERT_EQ(lines.size(), 1u) << run.err;
  EXPECT_NE(lines[0].find("<stdin>:" + std::to_string(line) + ":"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::string("row '") + rej.row_id + "'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::string("field '") + rej.field + "'"), std::string::npos) << lines[0];
  expect_truth(parse_output(run), t);
}

INSTANTIATE_TEST_SUITE_P(
    EachReason, CalibrateRejects,
    ::testing::Values(Rejection{"UnknownKind", "o3", "kind", "sweep"}, Rejection{"EmptyKind", "g20", "kind", ""},
                      Rejection{"NanRss", "o1", "rss_w", "nan"}, Rejection{"NonNumericRss", "g17", "rss_w", "1mW"},
                      Rejection{"EmptyRss", "o2", "rss_w", ""}, Rejection{"IrradianceAt90", "o4", "irradiance_deg", "90"},
                      Rejection{"IrradianceBelowMinus90", "g-off", "irradiance_deg", "-95"},
                      Rejection{"EmptyIrradianceForOrder", "o5", "irradiance_deg", ""},
                      Rejection{"InfIncidence", "o6", "incidence_deg", "inf"},
                      Rejection{"IncidenceAt90", "g18", "incidence_deg", "-90"},
                      Rejection{"ZeroDistance", "g16", "distance_m", "0"},
                      Rejection{"EmptyDistanceForGain", "g19", "distance_m", ""},
                      Rejection{"NegativeDistanceForOrder", "o7", "distance_m", "-1"},
                      Rejection{"NegativePower", "g21", "tx_power_w", "-1"},
                      Rejection{"EmptyPowerForGain", "g16", "tx_power_w", ""},
                      Rejection{"NanNoise", "o0", "noise_w", "NaN"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Calibrate, UsesTxPowerOptionForGainRowsWithoutPower) {
  const Truth t;
  std::vector<Row> rows;
  for (const auto& r : calibration_rows(t))
    if (r.at("id") != "g-off") rows.push_back(r);  // the one row at another power
  std::vector<std::string> cols = kColumns;
  cols.erase(std::find(cols.begin(), cols.end(), "tx_power_w"));
  const RunResult without = run_cli({"calibrate", "-"}, csv_of(rows, cols));
  EXPECT_EQ(without.exit_status, 1) << "gain rows need a power";
  EXPECT_EQ(without.err_lines().size(), 6u) << without.err;
  const RunResult with = run_cli({"calibrate", "--tx-power", io::format_double(t.power_w), "-"}, csv_of(rows, cols));
  EXPECT_EQ(with.exit_status, 0) << with.err;
  expect_truth(parse_output(with), t);
}

TEST(Calibrate, UsesAGivenOrderForTheAreaGainFit) {
  const Truth t;
  std::vector<Row> gains;
  for (const auto& r : calibration_rows(t))
    if (r.at("kind") == "gain") gains.push_back(r);
  const RunResult skipped = run_cli({"calibrate", "-"}, csv_of(gains));
  EXPECT_EQ(skipped.exit_status, 0) << skipped.err;
  const Output s = parse_output(skipped);
  EXPECT_EQ(s.t.at(0, "status"), "not_enough_samples");
  EXPECT_EQ(s.t.at(1, "status"), "skipped");
  EXPECT_EQ(s.t.at(1, "estimate"), "");

  const RunResult given = run_cli({"calibrate", "--order", io::format_double(t.order), "-"}, csv_of(gains));
  EXPECT_EQ(given.exit_status, 0) << given.err;
  const Output g = parse_output(given);
  EXPECT_EQ(g.t.at(0, "status"), "given");
  const double ag = t.area_m2 * t.gain;
  EXPECT_NEAR(g.t.number(1, "estimate"), ag, kNoiselessRelTol * ag);
  // The off-axis row depends on m: a wrong order gives a wrong A*g and a visible residual.
  const Output wrong = parse_output(run_cli({"calibrate", "--order", "1", "-"}, csv_of(gains)));
  EXPECT_GT(std::abs(wrong.t.number(1, "estimate") - ag), 1e-3 * ag);
  EXPECT_GT(wrong.t.number(1, "rms_relative_residual"), 1e-3);
}

TEST(Calibrate, ReportsFitStatusesForValidButUninformativeRows) {
  const Truth t;
  const std::vector<Row> one_angle = {order_row(t, "a", "s", 1.0, 20.0), order_row(t, "b", "s", 1.0, -20.0),
                                      gain_row(t, "c", t.power_w, 1.0)};
  const RunResult run = run_cli({"calibrate", "-"}, csv_of(one_angle));
  EXPECT_EQ(run.exit_status, 0) << "valid rows; the fit outcome is a status, not an exit status";
  const Output o = parse_output(run);
  EXPECT_EQ(o.t.at(0, "status"), "degenerate_geometry");
  EXPECT_EQ(o.t.at(1, "status"), "skipped");
}

TEST(Calibrate, WritesFittedReadingsAndResidualsOfEveryValidRow) {
  const Truth t;
  auto rows = calibration_rows(t);
  rows[3]["rss_w"] = "bad";
  TempDir dir;
  const std::string res_path = dir.file("residuals.csv");
  const RunResult run = run_cli({"calibrate", "--residuals", res_path, dir.write("cal.csv", csv_of(rows))});
  EXPECT_EQ(run.exit_status, 1);
  const Table res = parse_table(slurp(res_path));
  EXPECT_EQ(res.header, (std::vector<std::string>{"line", "id", "kind", "rss_w", "fitted_w", "residual_w"}));
  ASSERT_EQ(res.rows.size(), rows.size() - 1);
  for (std::size_t r = 0; r < res.rows.size(); ++r) {
    const double rss = res.number(r, "rss_w");
    EXPECT_NEAR(res.number(r, "fitted_w"), rss, kNoiselessRelTol * rss) << res.at(r, "id");
    EXPECT_NE(res.at(r, "id"), "o3");
  }
}

TEST(Calibrate, ExitsTwoWhenTheInputCannotBeRead) {
  TempDir dir;
  EXPECT_EQ(run_cli({"calibrate", dir.path() + "/missing.csv"}).exit_status, 2);
  EXPECT_EQ(run_cli({"calibrate"}).exit_status, 2) << "no input argument";
  EXPECT_EQ(run_cli({"calibrate", "-"}, std::string()).exit_status, 2) << "empty input";
  for (const char* dropped : {"kind", "rss_w"}) {
    std::vector<std::string> cols = kColumns;
    cols.erase(std::find(cols.begin(), cols.end(), dropped));
    const RunResult run = run_cli({"calibrate", "-"}, csv_of(calibration_rows(Truth{}), cols));
    EXPECT_EQ(run.exit_status, 2) << dropped;
    EXPECT_NE(run.err.find(dropped), std::string::npos) << run.err;
  }
  EXPECT_EQ(run_cli({"calibrate", "--order=-1", "-"}, csv_of({})).exit_status, 2);
  EXPECT_EQ(run_cli({"calibrate", "--tx-power=0", "-"}, csv_of({})).exit_status, 2);
}

TEST(Calibrate, HelpDocumentsEveryColumnAndTheOutput) {
  const RunResult run = run_cli({"calibrate", "--help"});
  EXPECT_EQ(run.exit_status, 0);
  for (const auto& col : kColumns) EXPECT_NE(run.out.find(col), std::string::npos) << col;
  EXPECT_NE(run.out.find(kOutputHeader), std::string::npos);
}

}  // namespace
}  // namespace calibrate_cli_test
}  // namespace v2vlp::cli_test
