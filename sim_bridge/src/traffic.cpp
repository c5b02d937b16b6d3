#include "v2vlp/sim_bridge/traffic.hpp"

#include <regex>

namespace v2vlp::sim_bridge {

SumoVersion parse_sumo_version(int api, const std::string& text) {
  SumoVersion v;
  v.api = api;
  v.text = text;
  // "SUMO 1.15.0" (releases) or "SUMO v1_15_0+0123-abcdef" (builds from git).
  static const std::regex re(R"((\d+)[._](\d+)[._](\d+))");
  std::smatch m;
  if (std::regex_search(text, m, re)) {
    v.major = std::stoi(m[1]);
    v.minor = std::stoi(m[2]);
    v.patch = std::stoi(m[3]);
  }
  return v;
}

}  // namespace v2vlp::sim_bridge
