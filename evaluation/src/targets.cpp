#include "v2vlp/evaluation/targets.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace v2vlp::evaluation {

namespace {

// The two-sample solvers of issue "Foundation", under their method names in poses.csv.
const char* const kTwoSampleMethods[] = {"rx_rotation", "tx_rotation", "both_rotation", "range_change"};

const MethodResult* find_method(const RunResult& run, const std::string& name) {
  for (const MethodResult& m : run.methods)
    if (m.method == name) return &m;
  return nullptr;
}

std::string fmt(const char* format, double v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

Target make(std::string name, std::string description, bool at_least, double threshold) {
  Target t;
  t.name = std::move(name);
  t.description = std::move(description);
  t.at_least = at_least;
  t.threshold = threshold;
  return t;
}

// Sets value and verdict; a missing or NaN value is not measured (with `why`).
void decide(Target& t, std::optional<double> value, const std::string& why) {
  if (!value || std::isnan(*value)) {
    t.value.reset();
    t.verdict = Verdict::not_measured;
    t.detail = why;
    return;
  }
  t.value = value;
  const bool ok = t.at_least ? *value >= t.threshold : *value <= t.threshold;
  t.verdict = ok ? Verdict::pass : Verdict::fail;
}

// How many times lower the window's near median is than `other`'s: other / window. A window
// median of 0 against a positive one is infinitely better (+inf, a pass for any threshold).
void decide_ratio(Target& t, const SubsetStats& window, const MethodResult* other, const std::string& other_label) {
  if (!window.errors.median_m) return decide(t, std::nullopt, "no window poses in the slice");
  if (!other) return decide(t, std::nullopt, "no " + other_label + " with at least " +
                                                 std::to_string(kMinComparisonPoses) + " poses in the slice");
  const double w = *window.errors.median_m, o = *other->near.errors.median_m;
  const double ratio = w > 0.0 ? o / w : (o > 0.0 ? INFINITY : NAN);
  decide(t, ratio, "both medians are 0");
  if (t.verdict != Verdict::not_measured)
    t.detail = other->method + " median " + fmt("%.3f", o) + " m over " + std::to_string(other->near.errors.count) +
               " poses / window " + fmt("%.3f", w) + " m";
}

}  // namespace

const char* to_string(Lighting lighting) { return lighting == Lighting::day ? "day" : "night"; }

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::pass: return "pass";
    case Verdict::fail: return "fail";
    case Verdict::not_measured: break;
  }
  return "not measured";
}

std::size_t TargetsCheck::passed() const {
  return static_cast<std::size_t>(
      std::count_if(targets.begin(), targets.end(), [](const Target& t) { return t.verdict == Verdict::pass; }));
}
std::size_t TargetsCheck::failed() const {
  return static_cast<std::size_t>(
      std::count_if(targets.begin(), targets.end(), [](const Target& t) { return t.verdict == Verdict::fail; }));
}
std::size_t TargetsCheck::not_measured() const { return targets.size() - passed() - failed(); }

TargetsCheck check_targets(const RunResult& run, Lighting lighting, const Options& options) {
  TargetsCheck c;
  c.scenario = run.scenario;
  c.fleet = run.fleet;
  c.lighting = lighting;
  c.near_range_m = options.near_range_m;
  const bool single = run.fleet == "single", multiface = run.fleet == "multiface";
  const bool night = lighting == Lighting::night;
  if (!(multiface || (single && night))) return c;  // the issue sets none

  const MethodResult* window = find_method(run, c.method);
  const SubsetStats none;  // a run without window outputs: every figure is then not measured
  const SubsetStats& w = window ? window->near : none;
  const std::string no_window = "no window poses in the slice";

  if (night) {
    Target t = make("coverage", "share of the slice's link instants with a window pose", true, 0.8);
    // Without any window output the coverage is still known when there are links: zero.
    const std::optional<std::size_t> links = run.near_link_instants;
    const std::size_t covered = window && w.covered_link_instants ? *w.covered_link_instants : 0;
    std::optional<double> value;
    if (links && *links > 0) value = static_cast<double>(covered) / static_cast<double>(*links);
    decide(t, value, links ? "no link instants in the slice" : "no links.csv");
    if (value) t.detail = std::to_string(covered) + " of " + std::to_string(*links) + " link instants";
    c.targets.push_back(std::move(t));
  }
  {
    const double limit = single ? 0.10 : (night ? 0.02 : 0.05);
    Target t = make("median_m", "median error [m]", false, limit);
    decide(t, w.errors.median_m, no_window);
    if (t.verdict != Verdict::not_measured) t.detail = std::to_string(w.errors.count) + " poses";
    c.targets.push_back(std::move(t));
  }
  if (night) {
    Target t = make("p95_m", "95th percentile of the error [m]", false, single ? 0.30 : 0.06);
    decide(t, w.errors.p95_m, no_window);
    if (t.verdict != Verdict::not_measured) t.detail = std::to_string(w.errors.count) + " poses";
    c.targets.push_back(std::move(t));
  }
  if (single) {
    // The best two-sample method: the lowest near median among those with enough poses.
    const MethodResult* best = nullptr;
    for (const char* name : kTwoSampleMethods) {
      const MethodResult* m = find_method(run, name);
      if (!m || m->near.errors.count < kMinComparisonPoses || !m->near.errors.median_m) continue;
      if (!best || *m->near.errors.median_m < *best->near.errors.median_m) best = m;
    }
    Target t = make("median_ratio_two_sample", "best two-sample method's median / window's median", true, 3.0);
    decide_ratio(t, w, best, "two-sample method");
    c.targets.push_back(std::move(t));

    const MethodResult* g = find_method(run, "gnss_diff");
    if (g && (g->near.errors.count < kMinComparisonPoses || !g->near.errors.median_m)) g = nullptr;
    Target r = make("median_ratio_gnss_diff", "gnss_diff's median / window's median", true, 10.0);
    decide_ratio(r, w, g, "gnss_diff");
    c.targets.push_back(std::move(r));
  }
  if (night) {
    Target t = make("candidate_correct_share", "share of outputs whose chosen candidate is the true one", true, 0.99);
    decide(t, w.candidate_correct_share, w.outputs ? "no candidate_correct value (column or field) for the slice's outputs" : no_window);
    if (t.verdict != Verdict::not_measured) t.detail = std::to_string(w.outputs) + " outputs";
    c.targets.push_back(std::move(t));
  }
  return c;
}

}  // namespace v2vlp::evaluation
