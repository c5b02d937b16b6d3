#pragma once
// The simulations of `v2vlp study` (seed 000, Section 5), kept apart from the command line and the
// report so that each scenario is a plain function of (order m, trials, seed).
//
// Every trial draws a geometry, computes the readings with v2vlp::Channel (the forward model),
// solves them with v2vlp::TwoSampleSolver and compares the candidates with the drawn truth.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "v2vlp/localization/channel.hpp"
#include "v2vlp/localization/two_sample.hpp"

namespace v2vlp::study {

// The link every scenario uses: 1 W LED of order m, 1 cm^2 photodiode with unit gain, the
// seed's 90 deg field of view, and a small known offset N so that the solvers' (P - N) is exercised.
Channel study_channel(double lambertian_order);

// Coverage from a maximum path loss (seed §5: 20 dB). The path loss of a link is counted on the
// angular and distance part of the model, relative to the aligned link at the 1 m reference
// distance: L = -10 log10(cos^m(phi) cos(theta) (1 m / d)^2). The sensitivity threshold is then
// P_min = N + 10^(-L_max/10) (P_aligned(1 m) - N), and the coverage distance is the aligned
// distance at which P falls to P_min (10 m for 20 dB, whatever m).
struct Coverage {
  double max_path_loss_db = 20.0;
  double threshold_w = 0.0;  // P_min
  double distance_m = 0.0;   // aligned coverage distance
};
Coverage coverage(const Channel& channel, double max_path_loss_db);

// Angle freedom (seed §5.1, Fig. 6b): at half the coverage distance, starting aligned, the
// largest rotation of the LED (resp. the photodiode) that keeps P at or above P_min.
struct AngleFreedom {
  double lambertian_order = 0.0;
  double distance_m = 0.0;    // half the coverage distance
  double tx_max_rad = 0.0;    // largest |phi| with P >= P_min (theta = 0)
  double rx_max_rad = 0.0;    // largest |theta| with P >= P_min (phi = 0), at most the FoV
};
AngleFreedom angle_freedom(const Channel& channel, const Coverage& coverage);

enum class Scenario {
  rx_rotation,        // noiseless, the photodiode rotates (Fig. 6a)
  tx_rotation,        // noiseless, the LED rotates (Fig. 6a)
  both_rotation,      // noiseless, both rotate: solutions with and without the filters (Fig. 7)
  rx_rotation_noisy,  // compass noise on both nodes, the photodiode rotates (§5.2.1)
  tx_rotation_noisy,  // compass noise, the LED rotates (§5.2.1)
  both_rotation_noisy,// compass noise, both rotate (§5.2.1)
  range_change,       // noiseless, fixed orientations, known range change (§5.3)
};
const char* to_string(Scenario s);

// Root-mean-square, median and maximum of a set of errors [m].
struct ErrorSummary {
  int count = 0;
  double rmse = 0.0;
  double median = 0.0;
  double max = 0.0;
};
ErrorSummary summarize(std::vector<double> errors);

struct ScenarioResult {
  Scenario scenario = Scenario::rx_rotation;
  double lambertian_order = 0.0;
  int trials = 0;
  int solved = 0;               // status ok (at least one candidate after the filters)
  int unique = 0;               // exactly one candidate after the filters
  int truth_found = 0;          // a candidate within kTruthTolerance of the truth (noiseless only)
  int preferred_is_truth = 0;   // candidate 0 is the one nearest the truth
  ErrorSummary preferred;       // position error of candidate 0, over solved trials
  ErrorSummary nearest;         // position error of the candidate nearest the truth
  ErrorSummary range;           // |range of candidate 0 - true range|
  // both_rotation only, from a second solve with Options::physical_filters = false. That solve
  // finds every zero of the equation over the whole circle of bearings; for natural m they come in
  // antipodal pairs (b and b + pi give the same tan(phi1), hence the same root k of the seed's
  // polynomial), so half of them are the polynomial's real roots. Of each pair the seed keeps the
  // principal branch, phi1 = arctan(...) in (-pi/2, pi/2) (its Eq. 17), and a solution is real when
  // that branch gives a real range.
  double mean_real_roots = 0.0;   // roots_before_filters / 2
  int max_real_roots = 0;
  double mean_real_solutions = 0.0;  // unfiltered candidates with |phi1| < pi/2 (real range)
  int max_real_solutions = 0;
  int one_real_root = 0;             // trials with exactly one real root
  int unique_unfiltered = 0;         // trials with exactly one real solution
  int max_candidates = 0;              // most candidates after the filters
  double seconds = 0.0;                // wall time of the scenario (draws, forward model, solves)
};

struct ScenarioSpec {
  Scenario scenario = Scenario::rx_rotation;
  double lambertian_order = 1.0;
  int trials = 0;
  std::uint64_t seed = 0;          // the run's --seed
  std::uint64_t stream = 0;        // distinct per scenario: the generator is seeded from (seed, stream)
  double max_path_loss_db = 20.0;
  double compass_sigma_rad = 0.0;  // noisy scenarios only
};

// A candidate counts as the truth when it is this close, relative to the true range: the
// acceptance criterion of `v2vlp solve` (1e-6 of the range). Noiseless solves land near 1e-12.
inline constexpr double kTruthTolerance = 1e-6;

// Runs one scenario. progress(done) is called every few hundred trials and at the end.
ScenarioResult run_scenario(const ScenarioSpec& spec, const std::function<void(int)>& progress);

}  // namespace v2vlp::study
