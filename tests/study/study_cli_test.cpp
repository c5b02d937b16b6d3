// `v2vlp study` as a user runs it: a short run into a scratch directory, then its files are read
// back and checked against what the model says must hold (not against recorded numbers).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace v2vlp::cli_test {
namespace {

namespace fs = std::filesystem;

// Trials per scenario of the short run: enough for every kind of geometry to occur (1 in 200
// both-rotation draws has three candidates), small enough for a test (about a second).
constexpr int kTrials = 200;
// Noiseless solves must reproduce the drawn positions to rounding: DESIGN.md expects ~1e-9 m or
// below; the closed forms land near 1e-14 m, so 1e-9 m fails only on a real error.
constexpr double kNoiselessRmseM = 1e-9;
// The angle-freedom thresholds are found by TOMS 748 to full double precision on the channel
// model; 1e-9 deg leaves room for the conversion to degrees only.
constexpr double kAngleTolDeg = 1e-9;
constexpr double kPiValue = 3.14159265358979323846;

const std::vector<std::string> kTables = {"fig6a_noiseless_rmse", "fig6b_angle_freedom", "fig7a_solutions",
                                          "fig7b_unique",         "sec521_compass_noise", "sec53_range_change"};

bool have_gnuplot() { return V2VLP_HAVE_GNUPLOT; }

// A scratch directory removed with everything in it.
struct ScratchDir {
  ScratchDir() {
    std::string tmpl = (fs::temp_directory_path() / "v2vlp-study-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

class StudyCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    std::vector<std::string> args = {"study", "--trials", std::to_string(kTrials), "--seed", "7", "--out",
                                     (dir_->path / "out").string()};
    if (!have_gnuplot()) args.push_back("--no-plots");
    run_ = new RunResult(run_cli(args));
  }
  static void TearDownTestSuite() {
    delete run_;
    delete dir_;
  }
  static fs::path out() { return dir_->path / "out"; }
  static Table table(const std::string& name) { return parse_table(slurp((out() / (name + ".csv")).string())); }

  static ScratchDir* dir_;
  static RunResult* run_;
};
ScratchDir* StudyCommand::dir_ = nullptr;
RunResult* StudyCommand::run_ = nullptr;

TEST_F(StudyCommand, WritesTheReportOneCsvPerFigureAndThePlots) {
  ASSERT_EQ(run_->exit_status, 0) << run_->err;
  EXPECT_TRUE(fs::exists(out() / "study.md"));
  for (const auto& name : kTables) {
    EXPECT_TRUE(fs::exists(out() / (name + ".csv"))) << name;
    EXPECT_EQ(table(name).rows.size(), 10u) << name << ": one row per default Lambertian order 1..10";
    if (have_gnuplot()) {
      const std::string png = slurp((out() / (name + ".png")).string());
      EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << name << ".png is not a PNG";
      EXPECT_NE(run_->out.find((out() / (name + ".png")).string()), std::string::npos) << "stdout names " << name;
    }
  }
}

TEST_F(StudyCommand, PrintsEveryTableWithTheSeedsStatementBesideIt) {
  ASSERT_EQ(run_->exit_status, 0) << run_->err;
  const std::string md = slurp((out() / "study.md").string());
  for (const char* title : {"Fig. 6a", "Fig. 6b", "Fig. 7a", "Fig. 7b", "Section 5.2.1", "Section 5.3"}) {
    EXPECT_NE(run_->out.find(std::string("## ") + title), std::string::npos) << title;
    EXPECT_NE(md.find(std::string("## ") + title), std::string::npos) << title;
  }
  std::size_t seed_lines = 0;
  for (std::size_t p = md.find("> seed:"); p != std::string::npos; p = md.find("> seed:", p + 1)) ++seed_lines;
  EXPECT_EQ(seed_lines, kTables.size());
}

TEST_F(StudyCommand, ShowsProgressOnStderr) {
  EXPECT_NE(run_->err.find("% overall"), std::string::npos) << run_->err;
}

TEST_F(StudyCommand, NoiselessSingleRotationsReproduceThePositionToRounding) {
  const Table t = table("fig6a_noiseless_rmse");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    EXPECT_LE(t.number(r, "rx_rmse_m"), kNoiselessRmseM) << "m = " << t.at(r, "m");
    EXPECT_LE(t.number(r, "tx_rmse_m"), kNoiselessRmseM) << "m = " << t.at(r, "m");
    EXPECT_EQ(t.number(r, "rx_unique_pct"), 100.0) << "RX-only has one solution, m = " << t.at(r, "m");
    EXPECT_EQ(t.number(r, "tx_unique_pct"), 100.0) << "TX-only has one solution, m = " << t.at(r, "m");
  }
}

TEST_F(StudyCommand, NoiselessRangeChangeFindsTheRangeAndKeepsTheTruthAmongTheMirrors) {
  const Table t = table("sec53_range_change");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    EXPECT_LE(t.number(r, "range_rmse_m"), kNoiselessRmseM) << "m = " << t.at(r, "m");
    EXPECT_LE(t.number(r, "position_rmse_m"), kNoiselessRmseM) << "m = " << t.at(r, "m");
    EXPECT_EQ(t.number(r, "truth_found_pct"), 100.0) << "m = " << t.at(r, "m");
  }
}

TEST_F(StudyCommand, BothRotatingKeepsTheTruthAndTheFiltersOnlyEverRemoveWrongSolutions) {
  const Table u = table("fig7b_unique");
  const Table s = table("fig7a_solutions");
  for (std::size_t r = 0; r < u.rows.size(); ++r) {
    const std::string m = u.at(r, "m");
    EXPECT_EQ(u.number(r, "truth_found_pct"), 100.0) << "m = " << m;
    EXPECT_LE(u.number(r, "nearest_rmse_m"), kNoiselessRmseM) << "m = " << m;
    // One real solution is the truth, and the filters never drop the truth: unique stays unique.
    EXPECT_GE(u.number(r, "unique_with_pct"), u.number(r, "unique_without_pct")) << "m = " << m;
    // The truth is a real solution, so there is always at least one; filtered ones are a subset.
    EXPECT_GE(s.number(r, "real_solutions_max"), 1.0) << "m = " << m;
    EXPECT_LE(s.number(r, "filtered_max"), s.number(r, "real_solutions_max")) << "m = " << m;
    EXPECT_LE(s.number(r, "real_solutions_max"), s.number(r, "real_roots_max")) << "m = " << m;
  }
}

TEST_F(StudyCommand, CountsNoMoreRealRootsThanThePolynomialDegree) {
  // For natural m the equation is a polynomial of degree m + 1 in k = cos e - tan(phi1) sin e.
  const Table s = table("fig7a_solutions");
  for (std::size_t r = 0; r < s.rows.size(); ++r) {
    const double m = s.number(r, "m");
    EXPECT_EQ(s.number(r, "possible"), m + 1.0);
    EXPECT_LE(s.number(r, "real_roots_max"), m + 1.0) << "m = " << m;
    EXPECT_GE(s.number(r, "real_roots_mean"), 1.0) << "the truth is always a root, m = " << m;
  }
}

TEST_F(StudyCommand, AngleFreedomFollowsTheLambertianPatternAtHalfTheCoverage) {
  // 20 dB of path loss: aligned coverage 10 m; at 5 m the link has a factor 4 to spare, so the LED
  // can turn until cos^m(phi) = 1/4 and the photodiode until cos(theta) = 1/4.
  const Table t = table("fig6b_angle_freedom");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const double m = t.number(r, "m");
    EXPECT_NEAR(t.number(r, "coverage_m"), 10.0, 1e-9);
    EXPECT_NEAR(t.number(r, "tx_max_deviation_deg"), std::acos(std::pow(0.25, 1.0 / m)) * 180.0 / kPiValue, kAngleTolDeg)
        << "m = " << m;
    EXPECT_NEAR(t.number(r, "rx_max_deviation_deg"), std::acos(0.25) * 180.0 / kPiValue, kAngleTolDeg) << "m = " << m;
  }
}

TEST_F(StudyCommand, CompassNoiseShowsInTheErrorsOfEveryMethod) {
  // sigma = 5 deg on every compass reading moves positions by decimetres at metres of range: far
  // above rounding, and never beyond the 10 m coverage that bounds every solution.
  constexpr double kVisibleNoiseM = 1e-3, kCoverageM = 10.0;
  const Table t = table("sec521_compass_noise");
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    for (const char* c : {"rx_range_rmse_m", "tx_range_rmse_m", "both_range_rmse_m", "rx_position_rmse_m",
                          "tx_position_rmse_m", "both_position_rmse_m"}) {
      EXPECT_GT(t.number(r, c), kVisibleNoiseM) << c << ", m = " << t.at(r, "m");
      EXPECT_LT(t.number(r, c), kCoverageM) << c << ", m = " << t.at(r, "m");
    }
  }
}

TEST(StudyCommandRuns, RepeatExactlyForOneSeedWhateverTheThreadCount) {
  ScratchDir dir;
  const auto run = [&](const std::string& name, const char* seed, const char* threads) {
    const RunResult r = run_cli({"study", "--trials", "40", "--orders", "1,4.7", "--seed", seed, "--threads", threads,
                                 "--no-plots", "--out", (dir.path / name).string()});
    EXPECT_EQ(r.exit_status, 0) << r.err;
    return slurp((dir.path / name / "fig7b_unique.csv").string()) +
           slurp((dir.path / name / "sec521_compass_noise.csv").string());
  };
  const std::string a = run("a", "3", "1"), b = run("b", "3", "2"), c = run("c", "4", "2");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c) << "another seed draws other geometries";
}

TEST(StudyCommandRuns, RejectsBadOptionsNamingTheOption) {
  ScratchDir dir;
  const std::string out = (dir.path / "out").string();
  struct Bad {
    std::vector<std::string> args;
    const char* named;
  };
  for (const Bad& bad : {Bad{{"--trials", "0"}, "--trials"}, Bad{{"--orders", "1,x"}, "--orders"},
                         Bad{{"--orders", "-2"}, "--orders"}, Bad{{"--orders", "2000"}, "--orders"}, Bad{{"--compass-sigma-deg", "nan"}, "--compass-sigma-deg"},
                         Bad{{"--threads", "0"}, "--threads"}}) {
    std::vector<std::string> args = {"study", "--no-plots", "--out", out};
    args.insert(args.end(), bad.args.begin(), bad.args.end());
    const RunResult r = run_cli(args);
    EXPECT_EQ(r.exit_status, 2) << bad.named;
    EXPECT_NE(r.err.find(bad.named), std::string::npos) << r.err;
  }
}

TEST(StudyCommandRuns, HelpListsEveryOption) {
  const RunResult r = run_cli({"study", "--help"});
  EXPECT_EQ(r.exit_status, 0);
  for (const char* option : {"--trials", "--seed", "--out", "--no-plots", "--orders", "--threads"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
}

}  // namespace
}  // namespace v2vlp::cli_test
