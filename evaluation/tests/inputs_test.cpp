// Reading poses.csv, truth.csv, links.csv and gnss.csv: each malformed row is rejected with a message
// naming the file, the line and the field, and every good row around it is kept.
#include "v2vlp/evaluation/inputs.hpp"

#include <gtest/gtest.h>

#include <iterator>
#include <sstream>
#include <string>

#include "fixture.hpp"

namespace v2vlp::evaluation {
namespace inputs_test {  // the file's own names: test files share unity batches
namespace {

// A heading of 0 or 90 deg converts to yaw pi/2 or 0 up to one rounding of pi.
constexpr double kYawRounding = 1e-15;

constexpr const char* kPoseHeader =
    "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,method,status";

Table<PoseRow> poses(const std::string& body, const std::string& header = kPoseHeader) {
  std::istringstream in(header + "\n" + body);
  return read_poses(in, "poses.csv");
}

void expect_one_error(const Table<PoseRow>& t, const std::string& line_and_field) {
  ASSERT_EQ(t.errors.size(), 1u);
  EXPECT_NE(t.errors[0].find("poses.csv:" + line_and_field), std::string::npos) << t.errors[0];
}

TEST(ReadPoses, ReadsEveryColumnOfAGoodRow) {
  const auto t = poses("1.5,3,4,10.25,-1.5,2.5,10.36,window,ok\n");
  ASSERT_TRUE(t.errors.empty());
  ASSERT_EQ(t.rows.size(), 1u);
  const PoseRow& p = t.rows[0];
  EXPECT_EQ(p.line, 2u);
  EXPECT_EQ(p.time_s, 1.5);
  EXPECT_EQ(p.ego, 3u);
  EXPECT_EQ(p.neighbour, 4u);
  EXPECT_TRUE(p.has_position);
  EXPECT_EQ(p.x_forward_m, 10.25);
  EXPECT_EQ(p.y_left_m, -1.5);
  EXPECT_EQ(p.relative_heading_deg, 2.5);
  EXPECT_EQ(p.range_m, 10.36);
  EXPECT_EQ(p.method, "window");
  EXPECT_EQ(p.status, "ok");
  EXPECT_FALSE(p.cov_xx || p.crlb_m || p.candidate_correct);
}

TEST(ReadPoses, NamesLineAndFieldOfEachMalformedRowAndKeepsTheOthers) {
  struct Case {
    const char* row;
    const char* where;
  };
  const Case cases[] = {
      {"x,1,2,1,1,0,1,window,ok", "3: field 'time_s'"},
      {"nan,1,2,1,1,0,1,window,ok", "3: field 'time_s'"},
      {"1,-1,2,1,1,0,1,window,ok", "3: field 'ego_station_id'"},
      {"1,1,4294967296,1,1,0,1,window,ok", "3: field 'neighbour_station_id'"},
      {"1,1,2,inf,1,0,1,window,ok", "3: field 'x_forward_m'"},
      {"1,1,2,1,abc,0,1,window,ok", "3: field 'y_left_m'"},
      {"1,1,2,1,,0,1,window,ok", "3: field 'y_left_m'"},
      {"1,1,2,,,0,1,window,ok", "3: field 'x_forward_m'"},  // status ok needs a position
      {"1,1,2,1,1,0,-1,window,ok", "3: field 'range_m'"},
      {"1,1,2,1,1,0,1,,ok", "3: field 'method'"},
      {"1,1,2,1,1,0,1,window", "3: field 'status'"},
      {"1,1,2,1,\"1,0,1,window,ok", "3: unterminated"},
  };
  for (const Case& c : cases) {
    const auto t = poses("0.5,1,2,1,1,0,1.41,window,ok\n" + std::string(c.row) + "\n0.7,1,2,1,1,0,1.41,gnss_diff,ok\n");
    SCOPED_TRACE(c.row);
    expect_one_error(t, c.where);
    ASSERT_EQ(t.rows.size(), 2u);
    EXPECT_EQ(t.rows[0].line, 2u);
    EXPECT_EQ(t.rows[1].line, 4u);
  }
}

TEST(ReadPoses, AcceptsAnOutputWithoutPositionWhenItsStatusIsNotOk) {
  const auto t = poses("1,1,2,,,,,both_rotation,degenerate\n2,1,2,nan,nan,nan,nan,window,ambiguous\n");
  ASSERT_TRUE(t.errors.empty());
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.rows[0].has_position);
  EXPECT_FALSE(t.rows[1].has_position);
  EXPECT_FALSE(t.rows[0].range_m.has_value());
}

TEST(ReadPoses, ReadsTheOptionalCovarianceBoundAndCandidateColumns) {
  const std::string header = std::string(kPoseHeader) + ",cov_xx,cov_xy,cov_yy,crlb_m,candidate_correct";
  const auto t = poses(
      "1,1,2,1,1,0,1.41,window,ok,0.04,0.01,0.09,0.05,1\n"
      "2,1,2,1,1,0,1.41,window,ok,,,,,\n"
      "3,1,2,1,1,0,1.41,window,ok,0.01,0.02,0.01,0.05,1\n"  // |xy| > sqrt(xx yy)
      "4,1,2,1,1,0,1.41,window,ok,0.01,0,0.01,-0.1,0\n"
      "5,1,2,1,1,0,1.41,window,ok,0.01,0,0.01,0.1,yes\n"
      "6,1,2,1,1,0,1.41,window,ok,0.01,,0.01,0.1,0\n"
      "7,1,2,1,1,0,1.41,window,ok,-0.01,0,0.01,0.1,false\n",
      header);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].cov_xx, 0.04);
  EXPECT_EQ(t.rows[0].cov_xy, 0.01);
  EXPECT_EQ(t.rows[0].cov_yy, 0.09);
  EXPECT_EQ(t.rows[0].crlb_m, 0.05);
  EXPECT_EQ(t.rows[0].candidate_correct, true);
  EXPECT_FALSE(t.rows[1].cov_xx || t.rows[1].crlb_m || t.rows[1].candidate_correct);
  ASSERT_EQ(t.errors.size(), 5u);
  EXPECT_NE(t.errors[0].find("poses.csv:4: field 'cov_xy'"), std::string::npos) << t.errors[0];
  EXPECT_NE(t.errors[1].find("poses.csv:5: field 'crlb_m'"), std::string::npos) << t.errors[1];
  EXPECT_NE(t.errors[2].find("poses.csv:6: field 'candidate_correct'"), std::string::npos) << t.errors[2];
  EXPECT_NE(t.errors[3].find("poses.csv:7: field 'cov_xy'"), std::string::npos) << t.errors[3];
  EXPECT_NE(t.errors[4].find("poses.csv:8: field 'cov_xx'"), std::string::npos) << t.errors[4];
}

TEST(ReadPoses, ThrowsInputErrorForAMissingColumnAnEmptyFileOrAMissingFile) {
  EXPECT_THROW(poses("", "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,range_m,method,status"),
               InputError);
  std::istringstream empty("");
  EXPECT_THROW(read_poses(empty, "poses.csv"), InputError);
  const test::ScratchDir dir;
  EXPECT_THROW(read_poses_file(dir.path("absent.csv")), InputError);
  try {
    poses("", "time_s,ego_station_id,neighbour_station_id,x_forward_m,y_left_m,relative_heading_deg,range_m,status");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("poses.csv:1: field 'method'"), std::string::npos) << e.what();
  }
}

TEST(ReadTruth, ConvertsTheHeadingToYawOnceAndRejectsBadRowsByField) {
  std::istringstream in(
      "time_s,station_id,east_m,north_m,heading_deg\n"
      "0,1,1,2,90\n"
      "0,1,1,2,91\n"      // duplicate (station, time)
      "0,2,1,2,360\n"     // outside [0, 360)
      "0,3,1,nan,0\n"     // not finite
      "0,4,1,2,-0.5\n"    // outside [0, 360)
      "0.1,1,1,2,0\n");
  const auto t = read_truth(in, "truth.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_NEAR(t.rows[0].yaw_rad, 0.0, kYawRounding);        // east
  EXPECT_NEAR(t.rows[1].yaw_rad, kPi / 2.0, kYawRounding);  // north
  ASSERT_EQ(t.errors.size(), 4u);
  EXPECT_NE(t.errors[0].find("truth.csv:3: field 'time_s': duplicate of line 2"), std::string::npos) << t.errors[0];
  EXPECT_NE(t.errors[1].find("truth.csv:4: field 'heading_deg'"), std::string::npos) << t.errors[1];
  EXPECT_NE(t.errors[2].find("truth.csv:5: field 'north_m'"), std::string::npos) << t.errors[2];
  EXPECT_NE(t.errors[3].find("truth.csv:6: field 'heading_deg'"), std::string::npos) << t.errors[3];
}

TEST(ReadLinks, KeepsGoodRowsAndNamesTheBadField) {
  std::istringstream in("time_s,ego_station_id,neighbour_station_id\n0,1,2\n0,1,x\n0.1,1,2\n");
  const auto t = read_links(in, "links.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  ASSERT_EQ(t.errors.size(), 1u);
  EXPECT_NE(t.errors[0].find("links.csv:3: field 'neighbour_station_id'"), std::string::npos) << t.errors[0];
}

TEST(ReadGnss, KeepsGoodRowsAndNamesFileLineAndFieldOfEachBadOne) {
  std::istringstream in(
      "time_s,station_id,east_m,north_m\n"
      "0,1,10.5,-2.25\n"
      "0,1,11,-2\n"        // duplicate (station, time)
      "0,2,abc,1\n"        // not a number
      "0,3,1,inf\n"        // not finite
      "x,4,1,1\n"          // bad time
      "0,-5,1,1\n"         // negative station id
      "0,6,1\n"            // too few fields
      "0.05,1,10.75,-2.5\n");
  const auto t = read_gnss(in, "gnss.csv");
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0].line, 2u);
  EXPECT_EQ(t.rows[0].station, 1u);
  EXPECT_EQ(t.rows[0].east_m, 10.5);
  EXPECT_EQ(t.rows[0].north_m, -2.25);
  EXPECT_EQ(t.rows[1].line, 9u);
  EXPECT_EQ(t.rows[1].time_s, 0.05);
  const char* where[] = {"gnss.csv:3: field 'time_s': duplicate of line 2", "gnss.csv:4: field 'east_m'",
                         "gnss.csv:5: field 'north_m'", "gnss.csv:6: field 'time_s'",
                         "gnss.csv:7: field 'station_id'", "gnss.csv:8: field 'north_m'"};
  ASSERT_EQ(t.errors.size(), std::size(where));
  for (std::size_t i = 0; i < std::size(where); ++i)
    EXPECT_NE(t.errors[i].find(where[i]), std::string::npos) << t.errors[i];
}

TEST(ReadGnss, ThrowsInputErrorNamingAMissingColumn) {
  std::istringstream in("time_s,station_id,east_m\n0,1,2\n");
  try {
    read_gnss(in, "gnss.csv");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gnss.csv:1: field 'north_m'"), std::string::npos) << e.what();
  }
  const test::ScratchDir dir;
  EXPECT_THROW(read_gnss_file(dir.path("absent.csv")), InputError);
}

}  // namespace
}  // namespace inputs_test
}  // namespace v2vlp::evaluation
