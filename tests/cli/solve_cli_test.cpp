// `v2vlp solve` as a user runs it: CSV files in, CSV out, messages on stderr, exit status.
// Valid rows come from the forward model (known poses -> readings with v2vlp::Channel), so the
// expected output is the drawn truth, not a recorded answer.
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
#include "v2vlp/localization/two_sample.hpp"

namespace v2vlp::cli_test {
namespace solve_cli_test {  // the file's own names: test files share unity batches
namespace {

// The acceptance criterion of the solve command: every admissible case answered to within
// 1e-6 of the range. The solvers reach ~1e-9 m; the CSV round trip is exact (shortest
// round-trip decimals), so the slack covers the conditioning of small rotations (2 deg here).
constexpr double kRelTol = 1e-6;
// Drawn geometries keep this far inside the LED's hemisphere and the photodiode's field of view
// (0.5 deg): the CLI tests are about the command; the solvers' own tests cover the edges.
constexpr double kEdgeMarginRad = 0.5 * kPi / 180.0;
constexpr int kRandomCasesPerMethod = 150;

const std::vector<std::string> kColumns = {"id",          "tx_power_w",      "lambertian_order", "rx_area_m2",
                                           "rx_gain",     "noise_w",         "rx_fov_deg",       "tx_heading1_deg",
                                           "rx_heading1_deg", "rss1_w",      "tx_heading2_deg",  "rx_heading2_deg",
                                           "rss2_w",      "range_change_m"};
const char* const kOutputHeader = "id,status,method,candidate,n_candidates,east_m,north_m,range_m,bearing_deg";

struct Case {
  std::map<std::string, std::string> fields;  // column -> text
  Eigen::Vector2d truth = Eigen::Vector2d::Zero();  // LED minus photodiode at sample 2
  std::string method;
};

std::string csv_of(const std::vector<Case>& cases, const std::vector<std::string>& columns = kColumns) {
  std::string s = csv_line(columns);
  for (const auto& c : cases) {
    std::vector<std::string> f;
    for (const auto& col : columns) f.push_back(c.fields.count(col) ? c.fields.at(col) : "");
    s += csv_line(f);
  }
  return s;
}

struct LinkDraw {
  double power = 1, order = 1, area = 1e-4, gain = 1, noise = 0, fov_deg = 90;
};

LinkDraw draw_link(Rng& rng) {
  static const double kOrders[] = {1.0, 1.5, 2.0, 3.0, 4.7, 11.0};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  LinkDraw l;
  l.power = 0.1 + 4.9 * u(rng);
  l.order = u(rng) < 0.5 ? kOrders[rng() % 6] : 0.5 + 19.5 * u(rng);
  l.area = std::exp(std::log(1e-6) + u(rng) * std::log(1e3));
  l.gain = 0.5 + 9.5 * u(rng);
  l.noise = 0.0;  // set per case by with_offset(), relative to the readings
  l.fov_deg = u(rng) < 0.25 ? 90.0 : 20.0 + 69.5 * u(rng);
  return l;
}

Channel channel_of(const LinkDraw& l) {
  Emitter e;
  e.power_w = l.power;
  e.lambertian_order = l.order;
  Detector d;
  d.area_m2 = l.area;
  d.gain = l.gain;
  d.noise_w = l.noise;
  d.fov_rad = std::min(deg_to_rad(l.fov_deg), kPi / 2.0);
  return Channel(e, d);
}

// Gives a drawn link a noise offset N of up to the weaker of the two signals: N > 0 is
// exercised while (P - N) keeps most of its digits (an N a million times the signal would
// leave the solvers rounding noise, whatever their quality).
void with_offset(LinkDraw& l, double signal1, double signal2, Rng& rng) {
  l.noise = std::uniform_real_distribution<double>(0.0, 1.0)(rng) * std::min(signal1, signal2);
}

bool well_inside(const Channel& ch, const LinkAngles& a) {
  return std::abs(a.irradiance) < kPi / 2.0 - kEdgeMarginRad && std::abs(a.incidence) < ch.fov_rad() - kEdgeMarginRad;
}

void put_link(Case& c, const LinkDraw& l) {
  using io::format_double;
  c.fields["tx_power_w"] = format_double(l.power);
  c.fields["lambertian_order"] = format_double(l.order);
  c.fields["rx_area_m2"] = format_double(l.area);
  c.fields["rx_gain"] = format_double(l.gain);
  c.fields["noise_w"] = format_double(l.noise);
  c.fields["rx_fov_deg"] = format_double(l.fov_deg);
}

struct Headings {
  double tx1, rx1, tx2, rx2;  // degrees clockwise from north, as written to the CSV
};

// A rotation case: both samples at one relative position; the headings turn as given (or as
// drawn for `method` when `fixed` is empty). Readings from the forward model.
Case rotation_case(const std::string& id, const std::string& method, Rng& rng, std::optional<Headings> fixed = {},
                   std::optional<LinkDraw> link = {}) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    LinkDraw l = link ? *link : draw_link(rng);
    Channel ch = channel_of(l);
    Headings h{};
    if (fixed) {
      h = *fixed;
    } else {
      h.tx1 = 360.0 * u(rng);
      h.rx1 = 360.0 * u(rng);
      const auto turn = [&] { return (u(rng) < 0.5 ? -1.0 : 1.0) * (2.0 + 38.0 * u(rng)); };
      h.tx2 = method == "rx_rotation" ? h.tx1 : wrap_360(h.tx1 + turn());
      h.rx2 = method == "tx_rotation" ? h.rx1 : wrap_360(h.rx1 + turn());
    }
    const double l1 = heading_deg_to_yaw(h.tx1), d1 = heading_deg_to_yaw(h.rx1);
    const double l2 = heading_deg_to_yaw(h.tx2), d2 = heading_deg_to_yaw(h.rx2);
    const double b = kPi * (2.0 * u(rng) - 1.0);
    if (!well_inside(ch, link_angles(b, l1, d1)) || !well_inside(ch, link_angles(b, l2, d2))) continue;
    const double d = std::exp(std::log(0.1) + u(rng) * std::log(500.0));  // 0.1 m .. 50 m
    const Eigen::Vector2d pd(1000.0 * u(rng) - 500.0, 1000.0 * u(rng) - 500.0);
    const Eigen::Vector2d led = pd + d * Eigen::Vector2d(std::cos(b), std::sin(b));
    auto p1 = ch.received_power(led, l1, pd, d1), p2 = ch.received_power(led, l2, pd, d2);
    if (!p1 || !p2) continue;
    if (!link) {
      with_offset(l, *p1, *p2, rng);
      ch = channel_of(l);
      p1 = ch.received_power(led, l1, pd, d1);
      p2 = ch.received_power(led, l2, pd, d2);
    }
    Case c;
    c.method = method;
    c.truth = led - pd;
    c.fields["id"] = id;
    put_link(c, l);
    using io::format_double;
    c.fields["tx_heading1_deg"] = format_double(h.tx1);
    c.fields["rx_heading1_deg"] = format_double(h.rx1);
    c.fields["tx_heading2_deg"] = format_double(h.tx2);
    c.fields["rx_heading2_deg"] = format_double(h.rx2);
    c.fields["rss1_w"] = format_double(*p1);
    c.fields["rss2_w"] = format_double(*p2);
    return c;
  }
  ADD_FAILURE() << "no admissible geometry for " << id;
  return {};
}

// A range-change case: fixed boresights, the LED moves along the line of sight by eps.
// `fixed` headings may write one direction two ways (0 and 360), which must not count as a turn.
Case range_change_case(const std::string& id, Rng& rng, std::optional<Headings> fixed = {},
                       std::optional<LinkDraw> link = {}) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    LinkDraw l = link ? *link : draw_link(rng);
    Channel ch = channel_of(l);
    Headings h{};
    if (fixed) {
      h = *fixed;
    } else {
      h.tx1 = h.tx2 = 360.0 * u(rng);
      h.rx1 = h.rx2 = 360.0 * u(rng);
    }
    const double led_yaw = heading_deg_to_yaw(h.tx2), pd_yaw = heading_deg_to_yaw(h.rx2);
    const double b = kPi * (2.0 * u(rng) - 1.0);
    if (!well_inside(ch, link_angles(b, led_yaw, pd_yaw))) continue;
    const double d1 = std::exp(std::log(0.2) + u(rng) * std::log(150.0));  // 0.2 m .. 30 m
    const double d2 = d1 * (1.0 + (u(rng) < 0.5 ? -1.0 : 1.0) * (0.02 + 0.4 * u(rng)));
    const Eigen::Vector2d dir(std::cos(b), std::sin(b));
    const Eigen::Vector2d pd1(1000.0 * u(rng) - 500.0, 1000.0 * u(rng) - 500.0);
    const Eigen::Vector2d pd2 = pd1 + Eigen::Vector2d(2.0 * u(rng) - 1.0, 2.0 * u(rng) - 1.0);  // the follower moved
    auto p1 = ch.received_power(pd1 + d1 * dir, led_yaw, pd1, pd_yaw);
    auto p2 = ch.received_power(pd2 + d2 * dir, led_yaw, pd2, pd_yaw);
    if (!p1 || !p2) continue;
    if (!link) {
      with_offset(l, *p1, *p2, rng);
      ch = channel_of(l);
      p1 = ch.received_power(pd1 + d1 * dir, led_yaw, pd1, pd_yaw);
      p2 = ch.received_power(pd2 + d2 * dir, led_yaw, pd2, pd_yaw);
    }
    Case c;
    c.method = "range_change";
    c.truth = d2 * dir;
    c.fields["id"] = id;
    put_link(c, l);
    using io::format_double;
    c.fields["tx_heading1_deg"] = format_double(h.tx1);
    c.fields["rx_heading1_deg"] = format_double(h.rx1);
    c.fields["tx_heading2_deg"] = format_double(h.tx2);
    c.fields["rx_heading2_deg"] = format_double(h.rx2);
    c.fields["rss1_w"] = format_double(*p1);
    c.fields["rss2_w"] = format_double(*p2);
    c.fields["range_change_m"] = format_double(d2 - d1);
    return c;
  }
  ADD_FAILURE() << "no admissible geometry for " << id;
  return {};
}

// The case as its CSV row (with column names) and its truth, for failure messages.
std::string describe(const Case& c) {
  std::string s = c.method + " truth (" + io::format_double(c.truth.x()) + ", " + io::format_double(c.truth.y()) + "):";
  for (const auto& col : kColumns)
    if (c.fields.count(col)) s += " " + col + "=" + c.fields.at(col);
  return s;
}

// The largest |incidence angle| of a case's two samples [deg].
double max_incidence_deg(const Case& c) {
  const double b = std::atan2(c.truth.y(), c.truth.x());
  double widest = 0.0;
  for (const char* col : {"rx_heading1_deg", "rx_heading2_deg"})
    widest = std::max(widest, std::abs(rad_to_deg(wrap_pi(b - heading_deg_to_yaw(*io::parse_double(c.fields.at(col)))))));
  return widest;
}

// Every case solved with its method, the truth among the candidates to kRelTol of the range.
void expect_truth_among_candidates(const std::vector<Case>& cases, const RunResult& run, bool expect_unique) {
  ASSERT_EQ(run.exit_status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  ASSERT_EQ(run.out.substr(0, run.out.find('\n')), kOutputHeader);
  const Table t = parse_table(run.out);
  std::map<std::string, std::vector<std::size_t>> rows_of;
  for (std::size_t r = 0; r < t.rows.size(); ++r) rows_of[t.at(r, "id")].push_back(r);
  ASSERT_EQ(rows_of.size(), cases.size());
  for (const auto& c : cases) {
    const std::string& id = c.fields.at("id");
    const auto& rows = rows_of[id];
    ASSERT_FALSE(rows.empty()) << id;
    const std::size_t n = rows.size();
    double best = INFINITY;
    std::size_t best_row = rows.front();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t r = rows[k];
      ASSERT_EQ(t.at(r, "status"), "ok") << describe(c);
      ASSERT_EQ(t.at(r, "method"), c.method) << id;
      ASSERT_EQ(t.at(r, "candidate"), std::to_string(k)) << id;
      ASSERT_EQ(t.at(r, "n_candidates"), std::to_string(n)) << id;
      const Eigen::Vector2d p(t.number(r, "east_m"), t.number(r, "north_m"));
      const double err = (p - c.truth).norm();
      if (err < best) {
        best = err;
        best_row = r;
      }
    }
    const double range = c.truth.norm();
    EXPECT_LE(best, kRelTol * range) << describe(c);
    // The range and bearing columns describe the same candidate.
    EXPECT_NEAR(t.number(best_row, "range_m"), range, kRelTol * range) << id;
    const double truth_heading = yaw_to_heading_deg(std::atan2(c.truth.y(), c.truth.x()));
    EXPECT_LE(std::abs(wrap_pi(deg_to_rad(t.number(best_row, "bearing_deg") - truth_heading))), kRelTol) << id;
    if (expect_unique) {
      EXPECT_EQ(n, 1u) << id;
    }
  }
}

class SolveMethod : public ::testing::TestWithParam<const char*> {};

TEST_P(SolveMethod, FindsTheTruthOfForwardModelRowsIncludingHeadingWrap) {
  const std::string method = GetParam();
  Rng rng(std::hash<std::string>{}(method));
  std::vector<Case> cases;
  const bool range = method == "range_change";
  for (int i = 0; i < kRandomCasesPerMethod; ++i) {
    const std::string id = method + "-" + std::to_string(i);
    cases.push_back(range ? range_change_case(id, rng) : rotation_case(id, method, rng));
  }
  // Heading wrap: a 2 deg turn written 359 -> 1 (not a 358 deg one), and for the range change
  // the same boresight written 0 and 360 (no turn at all).
  for (int i = 0; i < 10; ++i) {
    const std::string id = method + "-wrap-" + std::to_string(i);
    if (method == "rx_rotation") cases.push_back(rotation_case(id, method, rng, Headings{200, 359, 200, 1}));
    if (method == "tx_rotation") cases.push_back(rotation_case(id, method, rng, Headings{359, 170, 1, 170}));
    // both: the LED's heading wraps 359 -> 1 while the photodiode's yaw wraps at +-pi
    // (heading 270) -- or the other way round.
    if (method == "both_rotation")
      cases.push_back(rotation_case(id, method, rng, i % 2 ? Headings{359, 268, 1, 273} : Headings{88, 1, 93, 359}));
    if (range) cases.push_back(range_change_case(id, rng, Headings{0, 180, 360, -180}));
  }
  TempDir dir;
  const std::string path = dir.write("in.csv", csv_of(cases));
  const RunResult run = run_cli({"solve", path});
  expect_truth_among_candidates(cases, run, method == "rx_rotation" || method == "tx_rotation");
}

INSTANTIATE_TEST_SUITE_P(EachMethod, SolveMethod,
                         ::testing::Values("rx_rotation", "tx_rotation", "both_rotation", "range_change"),
                         [](const auto& info) { return std::string(info.param); });

// Rejections ---------------------------------------------------------------------------

struct Rejection {
  const char* name;
  const char* field;  // the field to spoil, and the one the message must name
  const char* value;  // its new text
};

// Test names print the case's name, not its bytes.
void PrintTo(const Rejection& r, std::ostream* os) { *os << r.name; }

class SolveRejects : public ::testing::TestWithParam<Rejection> {};

TEST_P(SolveRejects, TheRowNamingItsIdAndFieldAndSolvesTheOthers) {
  const Rejection& rej = GetParam();
  Rng rng(42);
  Case good1 = rotation_case("good1", "rx_rotation", rng);
  Case bad = rotation_case("bad", "rx_rotation", rng);
  Case good2 = rotation_case("good2", "both_rotation", rng);
  bad.fields[rej.field] = rej.value;
  TempDir dir;
  const RunResult run = run_cli({"solve", dir.write("in.csv", csv_of({good1, bad, good2}))});
  EXPECT_EQ(run.exit_status, 1);
  const auto lines = run.err_lines();
  ASSERT_EQ(lines.size(), 1u) << run.err;
  EXPECT_NE(lines[0].find("in.csv:3:"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("'bad'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::string("field '") + rej.field + "'"), std::string::npos) << lines[0];

  const Table t = parse_table(run.out);
  std::vector<std::string> statuses;
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (t.at(r, "id") == "bad") {
      EXPECT_EQ(t.at(r, "status"), "invalid");
      EXPECT_EQ(t.at(r, "method"), "") << "a rejected row is not dispatched";
      EXPECT_EQ(t.at(r, "n_candidates"), "0");
      for (const char* num : {"candidate", "east_m", "north_m", "range_m", "bearing_deg"}) EXPECT_EQ(t.at(r, num), "");
      statuses.push_back("bad");
    }
  EXPECT_EQ(statuses.size(), 1u);
  // The rows around it are solved as if the bad row were not there.
  std::vector<Case> goods = {good1, good2};
  std::string good_out = std::string(kOutputHeader) + "\n";
  std::istringstream all(run.out);
  std::string line;
  std::getline(all, line);
  while (std::getline(all, line))
    if (line.rfind("bad,", 0) != 0) good_out += line + "\n";
  RunResult good_only = run;
  good_only.exit_status = 0;
  good_only.err.clear();
  good_only.out = good_out;
  expect_truth_among_candidates(goods, good_only, false);
}

INSTANTIATE_TEST_SUITE_P(
    EachReason, SolveRejects,
    ::testing::Values(Rejection{"EmptyPower", "tx_power_w", ""}, Rejection{"EmptyHeading", "rx_heading1_deg", ""},
                      Rejection{"NonNumericOrder", "lambertian_order", "two"},
                      Rejection{"NonNumericRss", "rss1_w", "1.0e-6W"}, Rejection{"NanRss", "rss1_w", "nan"},
                      Rejection{"InfRss", "rss2_w", "inf"}, Rejection{"MinusInfHeading", "rx_heading2_deg", "-inf"},
                      Rejection{"NanHeading", "tx_heading1_deg", "NaN"}, Rejection{"ZeroPower", "tx_power_w", "0"},
                      Rejection{"NegativePower", "tx_power_w", "-1"}, Rejection{"ZeroOrder", "lambertian_order", "0"},
                      Rejection{"NegativeOrder", "lambertian_order", "-2"}, Rejection{"ZeroArea", "rx_area_m2", "0"},
                      Rejection{"NegativeArea", "rx_area_m2", "-1e-4"}, Rejection{"ZeroGain", "rx_gain", "0"},
                      Rejection{"NegativeGain", "rx_gain", "-0.5"}, Rejection{"FovZero", "rx_fov_deg", "0"},
                      Rejection{"FovAbove90", "rx_fov_deg", "90.5"}, Rejection{"FovNegative", "rx_fov_deg", "-30"},
                      Rejection{"FovNan", "rx_fov_deg", "nan"}, Rejection{"NanNoise", "noise_w", "nan"},
                      Rejection{"NonNumericNoise", "noise_w", "x"}, Rejection{"InfRangeChange", "range_change_m", "inf"},
                      Rejection{"NonNumericRangeChange", "range_change_m", "1m"},
                      Rejection{"InfPower", "tx_power_w", "1e400"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Solve, RejectsARowWithTooFewFieldsNamingTheFirstMissingField) {
  Rng rng(3);
  const std::string good = csv_of({rotation_case("good", "rx_rotation", rng)});
  const std::string text = good + "short,1,1,1e-4,1,0,90,10,20,1e-6\n";  // stops after rss1_w
  const RunResult run = run_cli({"solve", "-"}, text);
  EXPECT_EQ(run.exit_status, 1);
  const auto lines = run.err_lines();
  ASSERT_EQ(lines.size(), 1u) << run.err;
  EXPECT_NE(lines[0].find("'short'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("field 'tx_heading2_deg'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("missing"), std::string::npos) << lines[0];
  const Table t = parse_table(run.out);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.at(0, "status"), "ok");
  EXPECT_EQ(t.at(1, "status"), "invalid");
}

TEST(Solve, RejectsARowWhoseChannelConstantOverflowsNamingTheFactors) {
  Rng rng(4);
  Case bad = rotation_case("huge", "rx_rotation", rng);
  bad.fields["tx_power_w"] = "1e200";
  bad.fields["rx_area_m2"] = "1e200";  // each finite and positive, their product is not
  Case tiny = rotation_case("tiny", "rx_rotation", rng);
  tiny.fields["tx_power_w"] = "1e-200";
  tiny.fields["rx_gain"] = "1e-200";  // the product underflows to 0
  const RunResult run = run_cli({"solve", "-"}, csv_of({bad, tiny}));
  EXPECT_EQ(run.exit_status, 1);
  const auto lines = run.err_lines();
  ASSERT_EQ(lines.size(), 2u) << run.err;
  EXPECT_NE(lines[0].find("'huge'"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("tx_power_w"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("'tiny'"), std::string::npos) << lines[1];
  const Table t = parse_table(run.out);
  EXPECT_EQ(t.at(0, "status"), "invalid");
  EXPECT_EQ(t.at(1, "status"), "invalid");
}

TEST(Solve, RejectsALineWithBrokenQuotingAndSolvesTheRest) {
  Rng rng(5);
  const Case a = rotation_case("a", "tx_rotation", rng), b = rotation_case("b", "tx_rotation", rng);
  std::string text = csv_of({a});
  text += "\"unterminated,1,1,1,1,0,90,0,0,1,0,0,1,\n";
  text += csv_of({b}).substr(csv_of({}).size());
  const RunResult run = run_cli({"solve", "-"}, text);
  EXPECT_EQ(run.exit_status, 1);
  ASSERT_EQ(run.err_lines().size(), 1u) << run.err;
  EXPECT_NE(run.err.find("<stdin>:3:"), std::string::npos) << run.err;
  const Table t = parse_table(run.out);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.at(0, "status"), "ok");
  EXPECT_EQ(t.at(1, "id"), "3") << "no id could be read: the line number stands in";
  EXPECT_EQ(t.at(1, "status"), "invalid");
  EXPECT_EQ(t.at(2, "status"), "ok");
}

// Exit statuses ------------------------------------------------------------------------

TEST(Solve, ExitsTwoWhenTheFileCannotBeOpened) {
  TempDir dir;
  const RunResult run = run_cli({"solve", dir.path() + "/does-not-exist.csv"});
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("does-not-exist.csv"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(Solve, ExitsTwoOnEmptyInput) {
  const RunResult run = run_cli({"solve"}, std::string());
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("<stdin>"), std::string::npos) << run.err;
}

TEST(Solve, ExitsTwoWhenARequiredColumnIsMissingAndNamesIt) {
  for (const char* dropped : {"tx_power_w", "lambertian_order", "rx_area_m2", "rx_gain", "tx_heading1_deg",
                              "rx_heading1_deg", "rss1_w", "tx_heading2_deg", "rx_heading2_deg", "rss2_w"}) {
    Rng rng(6);
    std::vector<std::string> cols = kColumns;
    cols.erase(std::find(cols.begin(), cols.end(), dropped));
    const RunResult run = run_cli({"solve", "-"}, csv_of({rotation_case("x", "rx_rotation", rng)}, cols));
    EXPECT_EQ(run.exit_status, 2) << dropped;
    EXPECT_NE(run.err.find(dropped), std::string::npos) << run.err;
    EXPECT_EQ(run.out, "") << dropped;
  }
}

TEST(Solve, ExitsTwoOnADuplicateColumnOrABadOption) {
  EXPECT_EQ(run_cli({"solve", "-"}, "id,id\n1,2\n").exit_status, 2);
  EXPECT_EQ(run_cli({"solve", "--no-such-option"}, "id\n").exit_status, 2);
  EXPECT_EQ(run_cli({"solve", "--min-range=-1"}, csv_of({})).exit_status, 2);
}

TEST(Solve, ExitsZeroForAHeaderWithoutRows) {
  const RunResult run = run_cli({"solve"}, csv_of({}));
  EXPECT_EQ(run.exit_status, 0) << run.err;
  EXPECT_EQ(run.out, std::string(kOutputHeader) + "\n");
}

TEST(Solve, ReportsDegenerateAndNoSolutionRowsAsValidWithEmptyNumbers) {
  Rng rng(8);
  Case still = rotation_case("still", "rx_rotation", rng);
  still.fields["rx_heading2_deg"] = still.fields["rx_heading1_deg"];  // nothing turned, no eps
  Case dark = rotation_case("dark", "rx_rotation", rng);
  dark.fields["noise_w"] = dark.fields["rss1_w"];  // reading 1 at the offset: no signal
  // The closed form's only root is the truth; a field of view narrower than the truth's
  // incidence angle filters it out.
  LinkDraw wide;
  wide.fov_deg = 90.0;
  Case narrow = rotation_case("narrow", "rx_rotation", rng, Headings{180.0, 0.0, 180.0, 30.0}, wide);
  {
    const double b = std::atan2(narrow.truth.y(), narrow.truth.x());
    const double inc1 = std::abs(rad_to_deg(wrap_pi(b - heading_deg_to_yaw(0.0))));  // photodiode headings 0, 30
    const double inc2 = std::abs(rad_to_deg(wrap_pi(b - heading_deg_to_yaw(30.0))));
    ASSERT_GT(std::max(inc1, inc2), 1.0);
    narrow.fields["rx_fov_deg"] = io::format_double(std::max(inc1, inc2) / 2.0);
  }
  const RunResult run = run_cli({"solve"}, csv_of({still, dark, narrow}));
  EXPECT_EQ(run.exit_status, 0) << run.err;
  const Table t = parse_table(run.out);
  ASSERT_EQ(t.rows.size(), 3u) << run.out;
  EXPECT_EQ(t.at(0, "status"), "degenerate");
  EXPECT_EQ(t.at(1, "status"), "degenerate");
  EXPECT_EQ(t.at(2, "status"), "no_solution");
  EXPECT_EQ(t.at(2, "method"), "rx_rotation");
  for (std::size_t r = 0; r < 3; ++r) {
    EXPECT_EQ(t.at(r, "n_candidates"), "0");
    for (const char* num : {"candidate", "east_m", "north_m", "range_m", "bearing_deg"}) EXPECT_EQ(t.at(r, num), "");
  }
}

// Columns ------------------------------------------------------------------------------

TEST(Solve, FindsColumnsByNameInAnyOrderAndIgnoresUnknownColumns) {
  Rng rng(9);
  std::vector<Case> cases;
  for (int i = 0; i < 20; ++i) cases.push_back(rotation_case("r" + std::to_string(i), "both_rotation", rng));
  for (auto& c : cases) c.fields["zz_extra"] = "123";
  const RunResult plain = run_cli({"solve"}, csv_of(cases));
  std::vector<std::string> shuffled = kColumns;
  shuffled.push_back("zz_extra");
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  shuffled.insert(shuffled.begin() + 3, "unused");
  for (auto& c : cases) c.fields["unused"] = "\"quoted, with comma\"";
  const RunResult moved = run_cli({"solve"}, csv_of(cases, shuffled));
  EXPECT_EQ(plain.exit_status, 0) << plain.err;
  EXPECT_EQ(moved.exit_status, 0) << moved.err;
  EXPECT_EQ(moved.out, plain.out);
  expect_truth_among_candidates(cases, moved, false);
}

TEST(Solve, DefaultsNoiseToZeroAndFieldOfViewTo90WhenAbsentOrEmpty) {
  Rng rng(10);
  LinkDraw l;  // noise 0, FoV 90: the defaults
  l.order = 2.5;
  std::vector<Case> cases;
  for (int i = 0; i < 40; ++i) {
    const std::string id = "d" + std::to_string(i);
    cases.push_back(i % 2 ? rotation_case(id, "rx_rotation", rng, std::nullopt, l) : range_change_case(id, rng, std::nullopt, l));
  }
  // A narrower default field of view would filter out the truth of rows seen far off axis:
  // make sure the draw has such rows.
  double widest = 0.0;
  for (const auto& c : cases) widest = std::max(widest, max_incidence_deg(c));
  ASSERT_GT(widest, 75.0);
  std::vector<std::string> without = kColumns;
  without.erase(std::find(without.begin(), without.end(), "noise_w"));
  without.erase(std::find(without.begin(), without.end(), "rx_fov_deg"));
  const RunResult absent = run_cli({"solve"}, csv_of(cases, without));
  expect_truth_among_candidates(cases, absent, false);
  auto empty = cases;
  for (auto& c : empty) c.fields["noise_w"] = c.fields["rx_fov_deg"] = "";
  const RunResult blank = run_cli({"solve"}, csv_of(empty));
  EXPECT_EQ(blank.exit_status, 0) << blank.err;
  EXPECT_EQ(blank.out, absent.out);
  const RunResult explicit_defaults = run_cli({"solve"}, csv_of(cases));
  EXPECT_EQ(explicit_defaults.out, absent.out);
}

TEST(Solve, ANonZeroNoiseOffsetMattersSoTheDefaultIsReallyApplied) {
  // Guards the defaults test: with the offset of the forward model dropped, the answer moves.
  Rng rng(12);
  LinkDraw l;
  l.noise = 1e-6;
  l.power = 0.2;
  l.area = 1e-5;
  std::vector<Case> cases = {rotation_case("n", "rx_rotation", rng, std::nullopt, l)};
  std::vector<std::string> without = kColumns;
  without.erase(std::find(without.begin(), without.end(), "noise_w"));
  const RunResult run = run_cli({"solve"}, csv_of(cases, without));
  ASSERT_EQ(run.exit_status, 0) << run.err;
  const Table t = parse_table(run.out);
  // Either no answer, or one far from the truth (the offset is a sizeable part of the reading).
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    if (t.at(r, "status") != "ok") continue;
    const Eigen::Vector2d p(t.number(r, "east_m"), t.number(r, "north_m"));
    EXPECT_GT((p - cases[0].truth).norm(), 1e3 * kRelTol * cases[0].truth.norm());
  }
}

TEST(Solve, ReadsStdinWithADashOrWithoutAFileArgument) {
  Rng rng(13);
  std::vector<Case> cases;
  for (int i = 0; i < 5; ++i) cases.push_back(rotation_case("s" + std::to_string(i), "tx_rotation", rng));
  const std::string text = csv_of(cases);
  TempDir dir;
  const RunResult file = run_cli({"solve", dir.write("in.csv", text)});
  const RunResult dash = run_cli({"solve", "-"}, text);
  const RunResult none = run_cli({"solve"}, text);
  EXPECT_EQ(file.exit_status, 0);
  EXPECT_EQ(dash.out, file.out);
  EXPECT_EQ(none.out, file.out);
  expect_truth_among_candidates(cases, none, true);
}

TEST(Solve, UsesTheLineNumberWhenThereIsNoIdAndQuotesIdsThatNeedIt) {
  Rng rng(14);
  Case a = rotation_case("with, comma", "rx_rotation", rng);
  Case b = rotation_case("", "rx_rotation", rng);
  b.fields["rss1_w"] = "oops";
  a.fields["id"] = "\"with, comma\"";
  const RunResult run = run_cli({"solve"}, csv_of({a, b}));
  EXPECT_EQ(run.exit_status, 1);
  const Table t = parse_table(run.out);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.at(0, "id"), "with, comma");
  EXPECT_EQ(t.at(1, "id"), "3");
  EXPECT_NE(run.err.find("<stdin>:3: field 'rss1_w'"), std::string::npos) << run.err;

  std::vector<std::string> no_id(kColumns.begin() + 1, kColumns.end());
  const RunResult anon = run_cli({"solve"}, csv_of({a}, no_id));
  EXPECT_EQ(anon.exit_status, 0) << anon.err;
  EXPECT_EQ(parse_table(anon.out).at(0, "id"), "2");
}

TEST(Solve, MinRangeOptionFiltersCandidates) {
  Rng rng(15);
  const Case c = rotation_case("c", "rx_rotation", rng);
  const double range = c.truth.norm();
  const RunResult kept = run_cli({"solve", "--min-range", io::format_double(range / 2)}, csv_of({c}));
  const RunResult cut = run_cli({"solve", "--min-range", io::format_double(range * 2)}, csv_of({c}));
  EXPECT_EQ(parse_table(kept.out).at(0, "status"), "ok");
  EXPECT_EQ(parse_table(cut.out).at(0, "status"), "no_solution");
  EXPECT_EQ(cut.exit_status, 0);
}

TEST(Solve, HelpDocumentsEveryColumnAndTheOutput) {
  const RunResult run = run_cli({"solve", "--help"});
  EXPECT_EQ(run.exit_status, 0);
  for (const auto& col : kColumns) EXPECT_NE(run.out.find(col), std::string::npos) << col;
  EXPECT_NE(run.out.find(kOutputHeader), std::string::npos);
}

}  // namespace
}  // namespace solve_cli_test
}  // namespace v2vlp::cli_test
