#include "v2vlp/evaluation/evaluate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

namespace v2vlp::evaluation {

namespace {

// The usual reading order of the report: baselines of seed 000, then this project's
// estimators, then the GNSS baseline. Methods not listed follow by name.
const std::vector<std::string> kMethodOrder = {"rx_rotation", "tx_rotation", "both_rotation", "range_change",
                                               "window",      "snapshot",    "fixed_lights",  "gnss_diff"};

std::size_t method_rank(const std::string& m) {
  const auto it = std::find(kMethodOrder.begin(), kMethodOrder.end(), m);
  return static_cast<std::size_t>(it - kMethodOrder.begin());
}

void require_positive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(std::string("evaluation options: ") + field + " must be finite and > 0");
}

std::optional<double> share(std::size_t num, std::size_t den) {
  if (den == 0) return std::nullopt;
  return static_cast<double>(num) / static_cast<double>(den);
}

using PairKey = std::pair<std::uint32_t, std::uint32_t>;  // (ego, neighbour)

struct LinkInstant {
  std::uint32_t ego, neighbour;
  double time_s;
  bool in_zone, near;
};

// Statistics of one subset of one method's matched poses (+ its coverage, computed apart).
SubsetStats subset_stats(const std::vector<const MatchedPose*>& poses) {
  SubsetStats s;
  std::vector<double> errors, crlb, ratio, nees;
  std::size_t ambiguous = 0, with_candidate = 0, candidate_correct = 0;
  for (const MatchedPose* p : poses) {
    ++s.outputs;
    if (p->status == "ambiguous") ++ambiguous;
    if (p->candidate_correct) {
      ++with_candidate;
      if (*p->candidate_correct) ++candidate_correct;
    }
    if (!p->has_position) continue;
    errors.push_back(p->error_m);
    if (p->crlb_m) {
      crlb.push_back(*p->crlb_m);
      if (*p->crlb_m > 0.0) ratio.push_back(p->error_m / *p->crlb_m);
    }
    if (p->nees) nees.push_back(*p->nees);
  }
  s.errors = error_stats(errors);
  s.ambiguous_share = share(ambiguous, s.outputs);
  s.candidate_correct_share = share(candidate_correct, with_candidate);
  s.crlb_m = median_or_null(crlb);
  s.error_over_crlb = median_or_null(ratio);
  if (!nees.empty()) {
    constexpr double kChi2Two95 = 5.991464547107979;  // -2 ln 0.05: chi-square, 2 dof, 95 %
    double sum = 0.0;
    std::size_t outside = 0;
    for (double v : nees) {
      sum += v;
      if (v > kChi2Two95) ++outside;
    }
    s.nees_mean = sum / static_cast<double>(nees.size());
    s.nees_over_95_share = share(outside, nees.size());
  }
  return s;
}

// e^T C^-1 e for a positive-definite covariance; nullopt otherwise (a singular one says "no
// information", not "exact").
std::optional<double> nees_of(const Eigen::Vector2d& e, double xx, double xy, double yy) {
  Eigen::Matrix2d c;
  c << xx, xy, xy, yy;
  const Eigen::LLT<Eigen::Matrix2d> llt(c);
  if (llt.info() != Eigen::Success || !(c.determinant() > 0.0)) return std::nullopt;
  return e.dot(llt.solve(e));
}

// Whether `sorted` holds a time within +-window of t: the first at or after t, or the one before.
bool has_time_within(const std::vector<double>& sorted, double t, double window) {
  const auto after = std::lower_bound(sorted.begin(), sorted.end(), t);
  if (after != sorted.end() && *after - t <= window) return true;
  return after != sorted.begin() && t - *(after - 1) <= window;
}

// Link instants are multiples of the 10 ms sample period read back from six decimals: a
// spacing this close to gnss_diff_period_s counts as the period.
constexpr double kThinningSlackS = 1e-9;

// The gnss_diff outputs of a run (see evaluate.hpp), as pose rows (line 0: computed, not read).
std::vector<PoseRow> gnss_diff_rows(const RunInput& run, const Options& options, const TruthTrajectories& truth,
                                    RunResult& out) {
  // The fixes are interpolated with the truth's rules (linear, not across gaps); a fix has no heading.
  std::vector<TruthRow> fix_rows;
  fix_rows.reserve(run.gnss->rows.size());
  for (const GnssRow& g : run.gnss->rows) fix_rows.push_back({g.line, g.time_s, g.station, g.east_m, g.north_m, 0.0});
  const TruthTrajectories fixes(fix_rows, options.truth);

  std::map<PairKey, std::vector<double>> instants;
  for (const LinkRow& l : run.links->rows)
    if (l.ego != l.neighbour) instants[{l.ego, l.neighbour}].push_back(l.time_s);
  std::vector<PoseRow> rows;
  for (auto& [pair, times] : instants) {
    std::sort(times.begin(), times.end());
    double last = -std::numeric_limits<double>::infinity();
    for (const double t : times) {
      if (t - last < options.gnss_diff_period_s - kThinningSlackS) continue;  // also drops duplicates
      last = t;
      ++out.gnss_diff_instants;
      const auto ego_fix = fixes.at(pair.first, t), nb_fix = fixes.at(pair.second, t);
      if (ego_fix.status != TruthTrajectories::Status::ok || nb_fix.status != TruthTrajectories::Status::ok) {
        ++out.gnss_diff_without_fix;
        continue;
      }
      const auto ego_truth = truth.at(pair.first, t);
      if (ego_truth.status != TruthTrajectories::Status::ok) {
        ++out.gnss_diff_without_heading;
        continue;
      }
      Pose2 frame;  // the ego as GNSS places it, turned by its true heading
      frame.position = ego_fix.pose.position;
      frame.yaw = ego_truth.pose.yaw;
      const Eigen::Vector2d rel = frame.to_body(nb_fix.pose.position);
      PoseRow p;
      p.time_s = t;
      p.ego = pair.first;
      p.neighbour = pair.second;
      p.has_position = true;
      p.x_forward_m = rel.x();
      p.y_left_m = rel.y();
      p.range_m = rel.norm();
      p.method = "gnss_diff";
      p.status = "ok";
      rows.push_back(std::move(p));
    }
  }
  return rows;
}

}  // namespace

void Options::validate() const {
  require_positive(truth.max_gap_s, "truth.max_gap_s");
  if (!(std::isfinite(truth.time_tolerance_s) && truth.time_tolerance_s >= 0.0))
    throw std::invalid_argument("evaluation options: truth.time_tolerance_s must be finite and >= 0");
  require_positive(coverage_window_s, "coverage_window_s");
  require_positive(lane_width_m, "lane_width_m");
  require_positive(active_zone_lanes, "active_zone_lanes");
  require_positive(active_zone_range_m, "active_zone_range_m");
  require_positive(near_range_m, "near_range_m");
  require_positive(range_bin_m, "range_bin_m");
  require_positive(gnss_diff_period_s, "gnss_diff_period_s");
}

LightsZone lights_zone(const io::LightMap& lights) {
  if (lights.lights.empty())
    throw std::invalid_argument("light map " + lights.source + ": lights: empty (the fixes' active zone is their bounding box)");
  LightsZone z;
  z.min_east_m = z.max_east_m = lights.lights.front().position.x();
  z.min_north_m = z.max_north_m = lights.lights.front().position.y();
  for (const FixedLight& l : lights.lights) {
    z.min_east_m = std::min(z.min_east_m, l.position.x());
    z.max_east_m = std::max(z.max_east_m, l.position.x());
    z.min_north_m = std::min(z.min_north_m, l.position.y());
    z.max_north_m = std::max(z.max_north_m, l.position.y());
  }
  return z;
}

RunInput load_run(const RunFiles& files) {
  RunInput in;
  in.scenario = files.scenario;
  in.fleet = files.fleet;
  in.poses = read_poses_file(files.poses_path);
  in.truth = read_truth_file(files.truth_path);
  if (files.links_path) in.links = read_links_file(*files.links_path);
  if (files.gnss_path) in.gnss = read_gnss_file(*files.gnss_path);
  if (files.fixes_path) in.fixes = read_fixes_file(*files.fixes_path);
  if (files.lights_path) {
    try {
      in.lights = io::read_light_map_file(*files.lights_path);
    } catch (const io::LightMapError& e) {
      throw InputError(e.what());  // callers handle one kind of unreadable input
    }
  }
  in.plot_dir = files.plot_dir;
  in.top_view_ego = files.top_view_ego;
  return in;
}

std::size_t Report::rejected_rows() const {
  std::size_t n = 0;
  for (const auto& r : runs) n += r.rejected.size();
  return n;
}

RunResult evaluate_run(const RunInput& run, const Options& options) {
  options.validate();
  RunResult out;
  out.scenario = run.scenario;
  out.fleet = run.fleet;
  out.plot_dir = run.plot_dir;
  out.top_view_ego = run.top_view_ego;
  out.poses_source = run.poses.source;
  out.truth_source = run.truth.source;
  out.pose_rows = run.poses.rows.size();
  out.truth_rows = run.truth.rows.size();
  for (const auto& e : run.poses.errors) out.rejected.push_back(e);
  for (const auto& e : run.truth.errors) out.rejected.push_back(e);
  if (run.links) {
    out.links_source = run.links->source;
    out.link_rows = run.links->rows.size();
    for (const auto& e : run.links->errors) out.rejected.push_back(e);
  }
  const std::string run_name = "run '" + run.scenario + "/" + run.fleet + "'";
  if (run.gnss) {
    if (!run.links)
      throw std::invalid_argument(run_name + ": gnss.csv needs links.csv (gnss_diff is computed at the link instants)");
    out.gnss_source = run.gnss->source;
    out.gnss_rows = run.gnss->rows.size();
    for (const auto& e : run.gnss->errors) out.rejected.push_back(e);
  }

  const TruthTrajectories truth(run.truth.rows, options.truth);
  // The recorded poses, plus the gnss_diff outputs when there is gnss.csv. Those replace any
  // gnss_diff rows of poses.csv (the demo writes its evaluation's into it): the baseline has one
  // source, its inputs.
  std::vector<PoseRow> with_gnss;
  if (run.gnss) {
    with_gnss.reserve(run.poses.rows.size());
    for (const PoseRow& p : run.poses.rows) {
      if (p.method == "gnss_diff") ++out.gnss_diff_recorded_replaced;
      else with_gnss.push_back(p);
    }
    out.gnss_diff_poses = gnss_diff_rows(run, options, truth, out);
    with_gnss.insert(with_gnss.end(), out.gnss_diff_poses.begin(), out.gnss_diff_poses.end());
  }
  const std::vector<PoseRow>& pose_rows = run.gnss ? with_gnss : run.poses.rows;
  if (run.fixes) {
    out.fixes_source = run.fixes->source;
    out.fix_rows = run.fixes->rows.size();
    for (const auto& e : run.fixes->errors) out.rejected.push_back(e);
    std::set<std::string> pose_methods;
    for (const PoseRow& p : pose_rows) pose_methods.insert(p.method);
    if (run.gnss) pose_methods.insert("gnss_diff");
    for (const FixRow& f : run.fixes->rows)
      if (pose_methods.count(f.method))
        throw std::invalid_argument(run_name + ": " + run.fixes->source + ":" + std::to_string(f.line) + ": method '" +
                                    f.method + "' is also a relative-pose method: one source per method");
  }
  if (run.lights) {
    out.lights_source = run.lights->source;
    out.light_count = run.lights->lights.size();
    out.lights_zone = lights_zone(*run.lights);
  }
  const double zone_half_width = options.active_zone_half_width_m();
  const auto in_zone = [&](const Eigen::Vector2d& rel) {
    return rel.norm() <= options.active_zone_range_m && std::abs(rel.y()) <= zone_half_width;
  };
  const auto is_near = [&](const Eigen::Vector2d& rel) { return rel.norm() <= options.near_range_m; };
  // The neighbour's true centre in the ego's body frame at time t, or the reason there is none.
  const auto true_relative = [&](std::uint32_t ego, std::uint32_t nb, double t,
                                 TruthTrajectories::Status& status) -> std::optional<Eigen::Vector2d> {
    const auto e = truth.at(ego, t);
    if (e.status != TruthTrajectories::Status::ok) {
      status = e.status;
      return std::nullopt;
    }
    const auto n = truth.at(nb, t);
    if (n.status != TruthTrajectories::Status::ok) {
      status = n.status;
      return std::nullopt;
    }
    status = TruthTrajectories::Status::ok;
    return e.pose.to_body(n.pose.position);
  };

  // Methods in report order, each with its per-pair sorted pose times (for coverage).
  std::map<std::string, MethodResult> methods;
  std::map<std::string, std::map<PairKey, std::vector<double>>> pose_times;
  for (const PoseRow& p : pose_rows) {
    auto [it, fresh] = methods.try_emplace(p.method);
    if (fresh) it->second.method = p.method;
    MethodResult& m = it->second;
    ++m.rows;
    if (!p.has_position) ++m.without_position;
    else pose_times[p.method][{p.ego, p.neighbour}].push_back(p.time_s);
    if (p.ego == p.neighbour) {
      ++m.unmatched;
      ++out.unmatched_self;
      continue;
    }
    TruthTrajectories::Status status;
    const auto rel = true_relative(p.ego, p.neighbour, p.time_s, status);
    if (!rel) {
      ++m.unmatched;
      if (status == TruthTrajectories::Status::outside_span) ++out.unmatched_outside_span;
      else if (status == TruthTrajectories::Status::in_gap) ++out.unmatched_in_gap;
      else ++out.unmatched_unknown_station;
      continue;
    }
    MatchedPose mp;
    mp.time_s = p.time_s;
    mp.ego = p.ego;
    mp.neighbour = p.neighbour;
    mp.method = p.method;
    mp.status = p.status;
    mp.has_position = p.has_position;
    mp.truth = *rel;
    mp.true_range_m = rel->norm();
    mp.in_active_zone = in_zone(*rel);
    mp.near = is_near(*rel);
    mp.crlb_m = p.crlb_m;
    mp.candidate_correct = p.candidate_correct;
    if (p.has_position) {
      mp.estimate = Eigen::Vector2d(p.x_forward_m, p.y_left_m);
      const Eigen::Vector2d e = mp.estimate - mp.truth;
      mp.error_m = e.norm();
      if (p.cov_xx) mp.nees = nees_of(e, *p.cov_xx, *p.cov_xy, *p.cov_yy);
    }
    out.matched.push_back(std::move(mp));
  }
  // The fixes: each station's own position against its truth (see evaluate.hpp).
  std::map<std::string, std::map<std::uint32_t, std::vector<double>>> fix_times;  // method -> station -> times
  if (run.fixes) {
    for (const FixRow& f : run.fixes->rows) {
      auto [it, fresh] = methods.try_emplace(f.method);
      if (fresh) {
        it->second.method = f.method;
        it->second.absolute = true;
      }
      MethodResult& m = it->second;
      ++m.rows;
      fix_times[f.method][f.station].push_back(f.time_s);
      const auto t = truth.at(f.station, f.time_s);
      if (t.status != TruthTrajectories::Status::ok) {
        ++m.unmatched;
        if (t.status == TruthTrajectories::Status::outside_span) ++out.unmatched_outside_span;
        else if (t.status == TruthTrajectories::Status::in_gap) ++out.unmatched_in_gap;
        else ++out.unmatched_unknown_station;
        continue;
      }
      MatchedPose mp;
      mp.time_s = f.time_s;
      mp.ego = f.station;
      mp.neighbour = 0;
      mp.method = f.method;
      mp.status = f.status;
      mp.absolute = true;
      mp.has_position = true;
      mp.estimate = Eigen::Vector2d(f.east_m, f.north_m);
      mp.truth = t.pose.position;
      const Eigen::Vector2d e = mp.estimate - mp.truth;
      mp.error_m = e.norm();
      mp.in_active_zone = out.lights_zone && out.lights_zone->contains(mp.truth);
      if (f.cov_ee) mp.nees = nees_of(e, *f.cov_ee, *f.cov_en, *f.cov_nn);
      out.matched.push_back(std::move(mp));
    }
    for (auto& method_times : fix_times)
      for (auto& station_times : method_times.second) std::sort(station_times.second.begin(), station_times.second.end());
    out.truth_instants = run.truth.rows.size();
    if (out.lights_zone)
      out.lights_zone_truth_instants = static_cast<std::size_t>(
          std::count_if(run.truth.rows.begin(), run.truth.rows.end(), [&](const TruthRow& r) {
            return out.lights_zone->contains(Eigen::Vector2d(r.east_m, r.north_m));
          }));
  }

  for (auto& [name, per_pair] : pose_times) {
    (void)name;
    for (auto& [pair, times] : per_pair) {
      (void)pair;
      std::sort(times.begin(), times.end());
    }
  }

  // Link instants, deduplicated, with their zone and near membership from the truth.
  std::vector<LinkInstant> links;
  if (run.links) {
    std::set<std::tuple<std::uint32_t, std::uint32_t, double>> seen;
    for (const LinkRow& l : run.links->rows) {
      if (!seen.emplace(l.ego, l.neighbour, l.time_s).second) continue;
      TruthTrajectories::Status status;
      const auto rel = l.ego == l.neighbour ? std::nullopt : true_relative(l.ego, l.neighbour, l.time_s, status);
      if (!rel) ++out.link_instants_without_truth;
      links.push_back({l.ego, l.neighbour, l.time_s, rel && in_zone(*rel), rel && is_near(*rel)});
    }
    out.link_instants = links.size();
    out.active_zone_link_instants =
        static_cast<std::size_t>(std::count_if(links.begin(), links.end(), [](const LinkInstant& l) { return l.in_zone; }));
    out.near_link_instants =
        static_cast<std::size_t>(std::count_if(links.begin(), links.end(), [](const LinkInstant& l) { return l.near; }));
  }

  double max_range = 0.0;
  for (const auto& mp : out.matched)
    if (!mp.absolute) max_range = std::max(max_range, mp.true_range_m);
  const auto n_bins = static_cast<std::size_t>(std::floor(max_range / options.range_bin_m)) + 1;

  for (auto& [name, m] : methods) {
    if (m.absolute) {
      // A fix method: all and the lights' zone; coverage over the truth instants.
      std::vector<const MatchedPose*> all, zone;
      for (const auto& mp : out.matched) {
        if (mp.method != name) continue;
        all.push_back(&mp);
        if (mp.in_active_zone) zone.push_back(&mp);
      }
      m.all = subset_stats(all);
      std::size_t ambiguous = 0;
      for (const FixRow& f : run.fixes->rows)
        if (f.method == name && f.status == "ambiguous") ++ambiguous;
      m.all.outputs = m.rows;
      m.all.ambiguous_share = share(ambiguous, m.rows);
      m.active_zone = subset_stats(zone);
      const auto& per_station = fix_times[name];
      std::size_t covered = 0, covered_zone = 0;
      for (const TruthRow& r : run.truth.rows) {
        const auto it = per_station.find(r.station);
        if (it == per_station.end() || !has_time_within(it->second, r.time_s, options.coverage_window_s)) continue;
        ++covered;
        if (out.lights_zone && out.lights_zone->contains(Eigen::Vector2d(r.east_m, r.north_m))) ++covered_zone;
      }
      m.all.truth_instants = *out.truth_instants;
      m.all.covered_truth_instants = covered;
      m.all.coverage = share(covered, *out.truth_instants);
      if (out.lights_zone_truth_instants) {
        m.active_zone.truth_instants = *out.lights_zone_truth_instants;
        m.active_zone.covered_truth_instants = covered_zone;
        m.active_zone.coverage = share(covered_zone, *out.lights_zone_truth_instants);
      }
      continue;
    }
    std::vector<const MatchedPose*> all, zone, near;
    std::vector<std::vector<double>> bin_errors(n_bins);
    for (const auto& mp : out.matched) {
      if (mp.method != name) continue;
      all.push_back(&mp);
      if (mp.in_active_zone) zone.push_back(&mp);
      if (mp.near) near.push_back(&mp);
      if (mp.has_position) {
        const auto b = std::min(n_bins - 1, static_cast<std::size_t>(std::floor(mp.true_range_m / options.range_bin_m)));
        bin_errors[b].push_back(mp.error_m);
      }
    }
    m.all = subset_stats(all);
    // Every valid row is an output of the method, matched or not.
    std::size_t ambiguous = 0;
    for (const PoseRow& p : pose_rows)
      if (p.method == name && p.status == "ambiguous") ++ambiguous;
    m.all.outputs = m.rows;
    m.all.ambiguous_share = share(ambiguous, m.rows);
    m.active_zone = subset_stats(zone);
    m.near = subset_stats(near);
    for (std::size_t b = 0; b < n_bins; ++b)
      m.by_range.push_back({options.range_bin_m * static_cast<double>(b), options.range_bin_m * static_cast<double>(b + 1),
                            error_stats(bin_errors[b])});

    if (run.links) {
      std::size_t covered = 0, covered_zone = 0, covered_near = 0;
      const auto& per_pair = pose_times[name];
      for (const LinkInstant& l : links) {
        const auto it = per_pair.find({l.ego, l.neighbour});
        if (it == per_pair.end()) continue;
        if (has_time_within(it->second, l.time_s, options.coverage_window_s)) {
          ++covered;
          if (l.in_zone) ++covered_zone;
          if (l.near) ++covered_near;
        }
      }
      m.all.link_instants = *out.link_instants;
      m.all.covered_link_instants = covered;
      m.all.coverage = share(covered, *out.link_instants);
      m.active_zone.link_instants = *out.active_zone_link_instants;
      m.active_zone.covered_link_instants = covered_zone;
      m.active_zone.coverage = share(covered_zone, *out.active_zone_link_instants);
      m.near.link_instants = *out.near_link_instants;
      m.near.covered_link_instants = covered_near;
      m.near.coverage = share(covered_near, *out.near_link_instants);
    }
  }

  for (auto& [name, m] : methods) out.methods.push_back(std::move(m));
  std::stable_sort(out.methods.begin(), out.methods.end(), [](const MethodResult& a, const MethodResult& b) {
    return method_rank(a.method) < method_rank(b.method);  // map order already sorts the rest by name
  });

  if (!out.top_view_ego) {
    // Chosen by the recorded relative poses (a fix is no pose in an ego frame): gnss_diff has an output at nearly every link instant and
    // would pick the ego with the most links instead. It decides only when it is all there is.
    std::map<std::uint32_t, std::size_t> per_ego, per_ego_gnss;
    for (const auto& mp : out.matched)
      if (mp.has_position && !mp.absolute) ++(mp.method == "gnss_diff" ? per_ego_gnss : per_ego)[mp.ego];
    if (per_ego.empty()) per_ego = per_ego_gnss;
    std::size_t best = 0;
    for (const auto& [ego, n] : per_ego)
      if (n > best) {  // strict: the lowest id wins a tie
        best = n;
        out.top_view_ego = ego;
      }
  }
  return out;
}

Report evaluate(const std::vector<RunInput>& runs, const Options& options) {
  options.validate();
  Report report;
  report.options = options;
  std::set<std::pair<std::string, std::string>> seen;
  for (const RunInput& r : runs) {
    if (r.scenario.empty()) throw std::invalid_argument("evaluate: a run has an empty scenario name");
    if (r.fleet.empty()) throw std::invalid_argument("evaluate: run '" + r.scenario + "' has an empty fleet name");
    if (!seen.emplace(r.scenario, r.fleet).second)
      throw std::invalid_argument("evaluate: scenario '" + r.scenario + "' with fleet '" + r.fleet + "' given twice");
  }
  for (const RunInput& r : runs) report.runs.push_back(evaluate_run(r, options));
  return report;
}

}  // namespace v2vlp::evaluation
