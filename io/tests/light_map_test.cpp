#include "v2vlp/io/light_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "v2vlp/localization/angles.hpp"

namespace light_map_test {  // the file's own names: test files share unity batches
namespace {

using v2vlp::io::LightMapError;
using v2vlp::io::read_light_map;

v2vlp::io::LightMap parse(const std::string& text) {
  std::istringstream in(text);
  return read_light_map(in, "tunnel.lights.json");
}

// The error of parsing text; a failure when it parses.
LightMapError error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const LightMapError& e) {
    return e;
  }
  ADD_FAILURE() << "no error for " << text;
  return LightMapError("", "", "");
}

std::string one_light(const std::string& fields) { return R"({"lights":[{)" + fields + "}]}"; }
const std::string kGood = R"("light_id":2147483649,"x_m":12.0,"y_m":-0.5,"z_m":5.0,"power_w":5.0)";

TEST(LightMap, ReadsPositionPowerAndTheOrderFromTheHalfPowerAngle) {
  const auto map = parse(one_light(kGood + R"(,"half_power_angle_deg":60.0)"));
  ASSERT_EQ(map.lights.size(), 1u);
  const auto* l = map.find(2147483649u);
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->position, Eigen::Vector3d(12.0, -0.5, 5.0));
  EXPECT_EQ(l->emitter.power_w, 5.0);
  // cos^m(60 deg) = 1/2 gives m = 1 (seed 001's luminaires); a few ulp through acos/log.
  EXPECT_NEAR(l->emitter.lambertian_order, 1.0, 1e-12);
  EXPECT_EQ(map.find(2147483648u), nullptr);
  EXPECT_EQ(map.source, "tunnel.lights.json");
}

TEST(LightMap, TakesTheLambertianOrderDirectlyToo) {
  const auto map = parse(one_light(kGood + R"(,"lambertian_order":2.5)"));
  EXPECT_EQ(map.lights.at(0).emitter.lambertian_order, 2.5);
}

TEST(LightMap, ErrorsNameTheSourceAndTheFieldsPath) {
  const auto e = error_of(one_light(R"("light_id":2147483649,"x_m":1,"y_m":2,"power_w":5,"lambertian_order":1)"));
  EXPECT_EQ(e.source(), "tunnel.lights.json");
  EXPECT_EQ(e.path(), "lights[0].z_m");
  EXPECT_EQ(e.reason(), "missing");
  EXPECT_STREQ(e.what(), "tunnel.lights.json: lights[0].z_m: missing");
}

TEST(LightMap, RefusesEveryInvalidField) {
  struct Case {
    std::string text, path;
  };
  const std::string order = R"(,"lambertian_order":1)";
  const std::vector<Case> cases = {
      {"{", ""},
      {"[]", ""},
      {R"({"lamps":[]})", "lights"},
      {R"({"lights":{}})", "lights"},
      {R"({"lights":[3]})", "lights[0]"},
      {one_light(R"("light_id":5,"x_m":1,"y_m":2,"z_m":5,"power_w":5)" + order), "lights[0].light_id"},  // a vehicle's id
      {one_light(R"("light_id":-1,"x_m":1,"y_m":2,"z_m":5,"power_w":5)" + order), "lights[0].light_id"},
      {one_light(R"("light_id":2147483649,"x_m":"a","y_m":2,"z_m":5,"power_w":5)" + order), "lights[0].x_m"},
      {one_light(R"("light_id":2147483649,"x_m":1,"y_m":2,"z_m":0,"power_w":5)" + order), "lights[0].z_m"},
      {one_light(R"("light_id":2147483649,"x_m":1,"y_m":2,"z_m":5,"power_w":0)" + order), "lights[0].power_w"},
      {one_light(R"("light_id":2147483649,"x_m":1,"y_m":2,"z_m":5,"power_w":1e400)" + order), ""},  // beyond double
      {one_light(kGood), "lights[0]"},  // neither angle nor order
      {one_light(kGood + R"(,"half_power_angle_deg":60,"lambertian_order":1)"), "lights[0]"},
      {one_light(kGood + R"(,"half_power_angle_deg":90)"), "lights[0].half_power_angle_deg"},
      {one_light(kGood + R"(,"lambertian_order":-1)"), "lights[0].lambertian_order"},
      {R"({"lights":[{)" + kGood + order + "},{" + kGood + order + "}]}", "lights[1].light_id"},  // duplicate
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.text);
    EXPECT_EQ(error_of(c.text).path(), c.path);
  }
}

TEST(LightMap, AMissingFileIsAnErrorNamingIt) {
  try {
    v2vlp::io::read_light_map_file("no-such-dir/none.lights.json");
    FAIL() << "no error";
  } catch (const LightMapError& e) {
    EXPECT_EQ(e.source(), "no-such-dir/none.lights.json");
    EXPECT_EQ(e.reason(), "cannot open the file");
  }
}

}  // namespace
}  // namespace light_map_test
