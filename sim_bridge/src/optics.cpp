#include "v2vlp/sim_bridge/optics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

#include "v2vlp/localization/channel.hpp"
#include "v2vlp/sim_bridge/geometry.hpp"

namespace v2vlp::sim_bridge {

const char* to_string(Lighting lighting) { return lighting == Lighting::day ? "day" : "night"; }

Lighting parse_lighting(const std::string& name) {
  if (name == "night") return Lighting::night;
  if (name == "day") return Lighting::day;
  throw std::invalid_argument("lighting: expected 'night' or 'day', got '" + name + "'");
}

void OpticsConfig::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("optics.") + field + " must be finite and > 0, got " + std::to_string(v));
  };
  positive(max_range_m, "max_range_m");
  positive(responsivity_a_per_w, "responsivity_a_per_w");
  positive(bandwidth_hz, "bandwidth_hz");
  if (!(attenuation_db_per_m >= 0.0) || !std::isfinite(attenuation_db_per_m))
    throw std::invalid_argument("optics.attenuation_db_per_m must be finite and >= 0, got " +
                                std::to_string(attenuation_db_per_m));
  if (averaged_symbols < 1)
    throw std::invalid_argument("optics.averaged_symbols must be >= 1, got " + std::to_string(averaged_symbols));
  if (!(min_reading_snr >= 0.0) || !std::isfinite(min_reading_snr))
    throw std::invalid_argument("optics.min_reading_snr must be finite and >= 0, got " + std::to_string(min_reading_snr));
}

Optics::Optics(const OpticsConfig& config) : config_(config) {
  config_.validate();
  noise_params_ = config_.lighting == Lighting::day ? ShotThermalParams::day() : ShotThermalParams::night();
  noise_params_.responsivity_a_per_w = config_.responsivity_a_per_w;
  noise_params_.bandwidth_hz = config_.bandwidth_hz;
  noise_params_.averaged_symbols = config_.averaged_symbols;
  noise_params_.validate();
}

const ShotThermalNoise& Optics::noise_for(double detector_area_m2) {
  auto it = noise_by_area_.find(detector_area_m2);
  if (it == noise_by_area_.end())
    it = noise_by_area_.emplace(detector_area_m2, ShotThermalNoise(noise_params_, detector_area_m2)).first;
  return it->second;
}

double Optics::reading_w(double power_w, double detector_area_m2, Rng& rng) {
  if (!config_.noise) return power_w;
  return noise_for(detector_area_m2).sample(power_w, rng);
}

double Optics::reading_sigma_w(double power_w, double detector_area_m2) {
  return config_.noise ? noise_for(detector_area_m2).sigma_w(power_w) : 0.0;
}

namespace {
double half_diagonal(const VehicleConfig& c) { return 0.5 * std::hypot(c.length_m, c.width_m); }
}  // namespace

std::vector<VisibleLink> Optics::visible_links(const std::vector<PlacedVehicle>& vehicles) {
  std::vector<VisibleLink> links;
  if (vehicles.empty()) return links;
  double max_half_diag = 0.0;
  for (const auto& v : vehicles) {
    if (v.config == nullptr) throw std::invalid_argument("Optics::visible_links: a vehicle has no config");
    max_half_diag = std::max(max_half_diag, half_diagonal(*v.config));
  }
  // Every mount lies within its vehicle's half-diagonal of the centre, so two vehicles can
  // have a link only when their centres are closer than the range plus both half-diagonals.
  const double pair_range = config_.max_range_m + 2.0 * max_half_diag;
  UniformGrid grid(pair_range);
  for (std::uint32_t i = 0; i < vehicles.size(); ++i) grid.insert(vehicles[i].pose.position, i);

  std::vector<Footprint> footprints;
  footprints.reserve(vehicles.size());
  for (const auto& v : vehicles) footprints.push_back({v.pose, v.config->length_m, v.config->width_m});

  const double loss_db_per_m = config_.attenuation_db_per_m;
  auto blocked = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::uint32_t tx, std::uint32_t rx) {
    const Eigen::Vector2d margin(max_half_diag, max_half_diag);
    bool hit = false;
    grid.for_each_in_box(a.cwiseMin(b) - margin, a.cwiseMax(b) + margin, [&](std::uint32_t k) {
      if (hit || k == tx || k == rx) return;
      hit = segment_intersects(a, b, footprints[k]);
    });
    return hit;
  };

  const Eigen::Vector2d box(pair_range, pair_range);
  for (std::uint32_t rx = 0; rx < vehicles.size(); ++rx) {
    const PlacedVehicle& r = vehicles[rx];
    grid.for_each_in_box(r.pose.position - box, r.pose.position + box, [&](std::uint32_t tx) {
      if (tx == rx) return;
      const PlacedVehicle& t = vehicles[tx];
      if ((t.pose.position - r.pose.position).norm() >
          config_.max_range_m + half_diagonal(*r.config) + half_diagonal(*t.config))
        return;
      for (const MountedDetector& det : r.config->detectors) {
        const Eigen::Vector2d pd = r.pose.to_world(det.mount);
        const double pd_yaw = r.pose.yaw + det.boresight_rad;
        for (const MountedEmitter& em : t.config->emitters) {
          ++counters_.candidate_links;
          const Eigen::Vector2d led = t.pose.to_world(em.mount);
          const double d = (led - pd).norm();
          if (d > config_.max_range_m) { ++counters_.out_of_range; continue; }
          const Channel channel(em.emitter, det.detector);
          const std::optional<double> p = channel.received_power(led, t.pose.yaw + em.boresight_rad, pd, pd_yaw);
          if (!p) { ++counters_.outside_angles; continue; }
          if (blocked(led, pd, tx, rx)) { ++counters_.occluded; continue; }
          // Extinction (rain, fog) scales the light, not the detector's residual offset N.
          const double n = channel.noise_w();
          const double power = n + (*p - n) * std::pow(10.0, -0.1 * loss_db_per_m * d);
          if (config_.noise && config_.min_reading_snr > 0.0 &&
              power - n < config_.min_reading_snr * noise_for(det.detector.area_m2).sigma_w(power - n)) {
            ++counters_.below_decode_snr;
            continue;
          }
          ++counters_.visible;
          links.push_back({r.config->station_id, det.detector_id, t.config->station_id, em.led_id, d, power});
        }
      }
    });
  }
  std::sort(links.begin(), links.end(), [](const VisibleLink& a, const VisibleLink& b) {
    return std::tie(a.rx_station_id, a.detector_id, a.tx_station_id, a.led_id) <
           std::tie(b.rx_station_id, b.detector_id, b.tx_station_id, b.led_id);
  });
  return links;
}

std::vector<VisibleLink> Optics::fixed_light_links(const std::vector<PlacedVehicle>& vehicles,
                                                   const std::vector<FixedLight>& lights) {
  std::vector<VisibleLink> links;
  if (lights.empty()) return links;
  // A roof photodiode sees a light only within its field of view about the vertical, so only
  // lights within this horizontal reach of it; lights are few (a tunnel's hundreds), vehicles
  // are looked up in a grid of that size.
  double highest = lights.front().position.z();
  for (const auto& l : lights) highest = std::max(highest, l.position.z());
  double reach = 0.0;
  for (const auto& v : vehicles) {
    if (v.config == nullptr) throw std::invalid_argument("Optics::fixed_light_links: a vehicle has no config");
    if (!v.config->roof) continue;
    reach = std::max(reach, (highest - v.config->roof->height_m) * std::tan(v.config->roof->detector.fov_rad));
  }
  reach = std::min(reach, config_.max_range_m);
  if (!(reach > 0.0)) return links;
  UniformGrid grid(reach);
  for (std::uint32_t i = 0; i < vehicles.size(); ++i)
    if (vehicles[i].config->roof) grid.insert(vehicles[i].pose.position, i);
  const Eigen::Vector2d box(reach, reach);
  for (const FixedLight& light : lights) {
    const Eigen::Vector2d at = light.position.head<2>();
    grid.for_each_in_box(at - box, at + box, [&](std::uint32_t i) {
      const PlacedVehicle& v = vehicles[i];
      const RoofDetector& roof = *v.config->roof;
      ++counters_.candidate_links;
      const double vertical = light.position.z() - roof.height_m;
      const double d = std::hypot((at - v.pose.position).norm(), vertical);
      if (d > config_.max_range_m) { ++counters_.out_of_range; return; }
      const std::optional<double> p = fixed_light_power(light, roof.detector, roof.height_m, v.pose.position);
      if (!p) { ++counters_.outside_angles; return; }
      const double n = roof.detector.noise_w;
      const double power = n + (*p - n) * std::pow(10.0, -0.1 * config_.attenuation_db_per_m * d);
      if (config_.noise && config_.min_reading_snr > 0.0 &&
          power - n < config_.min_reading_snr * noise_for(roof.detector.area_m2).sigma_w(power - n)) {
        ++counters_.below_decode_snr;
        return;
      }
      ++counters_.visible;
      ++counters_.fixed_light_links;
      links.push_back({v.config->station_id, roof.detector_id, light.light_id, 0u, d, power});
    });
  }
  std::sort(links.begin(), links.end(), [](const VisibleLink& a, const VisibleLink& b) {
    return std::tie(a.rx_station_id, a.tx_station_id) < std::tie(b.rx_station_id, b.tx_station_id);
  });
  return links;
}

}  // namespace v2vlp::sim_bridge
