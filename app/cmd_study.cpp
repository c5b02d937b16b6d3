// `v2vlp study`: reproduces the simulation section of seed 000 ("Follow that Light", §5) with the
// project's forward model and solvers, and writes tables, CSVs and plots.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "command.hpp"
#include "study_report.hpp"
#include "study_sim.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"

namespace po = boost::program_options;

namespace v2vlp::study {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Progress on stderr at most this often: rewritten in place on a terminal, fewer lines in a log.
constexpr auto kProgressIntervalTty = std::chrono::milliseconds(500);
constexpr auto kProgressIntervalLog = std::chrono::milliseconds(2000);
// Lambertian orders above this are beams of a fraction of a degree, not LEDs (and keep the
// per-scenario generator stream, derived from m, exact).
constexpr double kMaxOrder = 1000.0;

constexpr Scenario kScenarios[] = {Scenario::both_rotation,     Scenario::both_rotation_noisy, Scenario::range_change,
                                   Scenario::rx_rotation,       Scenario::tx_rotation,         Scenario::rx_rotation_noisy,
                                   Scenario::tx_rotation_noisy};
constexpr std::size_t kScenarioCount = sizeof kScenarios / sizeof kScenarios[0];

std::string order_label(double m) {
  std::ostringstream s;
  s << m;
  return s.str();
}

// Rate-limited progress on stderr: overall percentage and the percentage of the scenario that
// reported last. On a terminal the line is rewritten in place.
class Progress {
 public:
  Progress(std::vector<std::string> labels, std::vector<int> totals)
      : labels_(std::move(labels)), totals_(std::move(totals)), done_(totals_.size(), 0), tty_(isatty(2) != 0) {
    for (int t : totals_) grand_total_ += t;
  }

  void update(std::size_t job, int done) {
    std::lock_guard<std::mutex> lock(mutex_);
    grand_done_ += done - done_[job];
    done_[job] = done;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < (tty_ ? kProgressIntervalTty : kProgressIntervalLog) && grand_done_ < grand_total_) return;
    last_ = now;
    const int overall = static_cast<int>(100.0 * static_cast<double>(grand_done_) / static_cast<double>(grand_total_));
    const int own = static_cast<int>(100.0 * done / totals_[job]);
    std::cerr << (tty_ ? "\r\033[K" : "") << "v2vlp study: " << overall << "% overall; " << labels_[job] << ": "
              << own << "%" << (tty_ ? "" : "\n") << std::flush;
  }

  void finish(double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::cerr << (tty_ ? "\r\033[K" : "") << "v2vlp study: " << grand_total_ << " trials in " << labels_.size()
              << " scenarios, " << seconds << " s\n";
  }

 private:
  std::mutex mutex_;
  std::vector<std::string> labels_;
  std::vector<int> totals_, done_;
  long long grand_total_ = 0, grand_done_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
};

std::vector<double> parse_orders(const std::string& text) {
  std::vector<double> orders;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto v = io::parse_double(item);
    if (!v || !std::isfinite(*v) || *v <= 0.0 || *v > kMaxOrder)
      throw po::error("--orders: '" + item + "' is not a Lambertian order in (0, 1000]");
    orders.push_back(*v);
  }
  if (orders.empty()) throw po::error("--orders: give at least one Lambertian order");
  return orders;
}

bool is_natural(double m) { return m == std::floor(m) && m >= 1.0; }

double pct(int part, int whole) { return whole > 0 ? 100.0 * part / whole : kNaN; }

struct Results {
  std::vector<double> orders;
  // [scenario index in kScenarios][order index]
  std::vector<std::vector<ScenarioResult>> by_scenario;
  const ScenarioResult& at(Scenario s, std::size_t order) const {
    for (std::size_t i = 0; i < kScenarioCount; ++i)
      if (kScenarios[i] == s) return by_scenario[i][order];
    throw std::logic_error("study: unknown scenario");
  }
};

std::vector<Table> build_tables(const Results& res, const std::vector<AngleFreedom>& freedom,
                                const std::vector<Coverage>& coverages, double compass_sigma_deg) {
  const std::string xlabel = "Lambertian order m";
  std::vector<Table> tables;

  {  // Fig. 6a
    Table t;
    t.name = "fig6a_noiseless_rmse";
    t.title = "Fig. 6a: noiseless position RMSE, one node rotates";
    t.seed_says = "seed: RMSE < 1e-11 m for every m (computational limits), and always one unique solution.";
    t.notes = "RX-only: the photodiode turns, the LED does not (closed form for tan(theta1)); TX-only: the LED turns "
              "(tan(phi1) = (r^(-1/m) - cos e) / sin e, any real m; the seed's Eq. 28 is its m = 2 case). Error of "
              "candidate 0 against the drawn position.";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"rx_rmse_m", "RX-only RMSE [m]", Fmt::sci},
                 {"rx_max_error_m", "RX-only max [m]", Fmt::sci},
                 {"rx_unique_pct", "RX-only unique", Fmt::percent},
                 {"tx_rmse_m", "TX-only RMSE [m]", Fmt::sci},
                 {"tx_max_error_m", "TX-only max [m]", Fmt::sci},
                 {"tx_unique_pct", "TX-only unique", Fmt::percent}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& rx = res.at(Scenario::rx_rotation, i);
      const auto& tx = res.at(Scenario::tx_rotation, i);
      t.rows.push_back({res.orders[i], rx.preferred.rmse, rx.preferred.max, pct(rx.unique, rx.trials), tx.preferred.rmse,
                        tx.preferred.max, pct(tx.unique, tx.trials)});
    }
    t.plot = {xlabel, "position RMSE [m]", true,
              {{"rx_rmse_m", "RX rotates", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"}, {"tx_rmse_m", "TX rotates", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"}},
              "set yrange [1e-17:1e-9]\n",
              "1e-11 with lines dt 2 lw 2 lc rgb 'gray40' title 'seed: below 1e-11 m'"};
    tables.push_back(std::move(t));
  }
  {  // Fig. 6b
    Table t;
    t.name = "fig6b_angle_freedom";
    t.title = "Fig. 6b: angle freedom at half the coverage distance";
    t.seed_says = "seed: the RX's angle freedom stays constant over m, the TX's decreases as m grows (values only in "
                  "the figure).";
    t.notes = "Coverage: the aligned distance where the path loss reaches 20 dB, counted on cos^m(phi) cos(theta) "
              "(1 m / d)^2 (the seed's maximum path loss; 10 m whatever m). At half that distance the link has 6 dB "
              "to spare; the LED (resp. photodiode) is turned from alignment until P falls to the threshold (TOMS 748 on "
              "the channel model). Angle freedom = the whole range of rotations, 2 x the largest deviation; expected "
              "2 acos(4^(-1/m)) for the TX and 2 acos(1/4) = 151.0 deg for the RX.";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"coverage_m", "coverage [m]", Fmt::fixed2},
                 {"distance_m", "distance [m]", Fmt::fixed2},
                 {"tx_freedom_deg", "TX freedom [deg]", Fmt::fixed1},
                 {"rx_freedom_deg", "RX freedom [deg]", Fmt::fixed1},
                 {"tx_max_deviation_deg", "TX max |phi| [deg]", Fmt::fixed2},
                 {"rx_max_deviation_deg", "RX max |theta| [deg]", Fmt::fixed2}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& f = freedom[i];
      t.rows.push_back({res.orders[i], coverages[i].distance_m, f.distance_m, 2.0 * rad_to_deg(f.tx_max_rad),
                        2.0 * rad_to_deg(f.rx_max_rad), rad_to_deg(f.tx_max_rad), rad_to_deg(f.rx_max_rad)});
    }
    t.plot = {xlabel, "angle freedom [deg]", false,
              {{"tx_freedom_deg", "TX (irradiance angle phi)", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"},
               {"rx_freedom_deg", "RX (incidence angle theta)", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"}},
              "set yrange [0:180]\nset ytics 20\n",
              ""};
    tables.push_back(std::move(t));
  }
  {  // Fig. 7a
    Table t;
    t.name = "fig7a_solutions";
    t.title = "Fig. 7a: mathematically possible vs real solutions, both rotate";
    t.seed_says = "seed: the possible solutions grow with m (polynomial of degree m + 1), but at most three or four are "
                  "real, depending on m.";
    t.notes = "Possible: the degree m + 1 of the polynomial in k = cos e - tan(phi1) sin e (natural m only; derived from "
              "the model, not from the seed's Eq. 15). Real roots: the zeros the solver finds over the whole circle of "
              "bearings with Options::physical_filters = false, halved (b and b + pi give the same k). Real solutions: "
              "those whose principal branch phi1 in (-pi/2, pi/2) (the seed's arctan, Eq. 17) gives a real range. Last "
              "column: most candidates left after the physical filters (all four angles admissible, range >= 1 cm).";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"possible", "possible (m+1)", Fmt::integer},
                 {"real_roots_mean", "real roots, mean", Fmt::fixed2},
                 {"real_roots_max", "real roots, max", Fmt::integer},
                 {"real_solutions_mean", "real solutions, mean", Fmt::fixed2},
                 {"real_solutions_max", "real solutions, max", Fmt::integer},
                 {"filtered_max", "after filters, max", Fmt::integer}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& b = res.at(Scenario::both_rotation, i);
      const double m = res.orders[i];
      t.rows.push_back({m, is_natural(m) ? m + 1.0 : kNaN, b.mean_real_roots, static_cast<double>(b.max_real_roots),
                        b.mean_real_solutions, static_cast<double>(b.max_real_solutions),
                        static_cast<double>(b.max_candidates)});
    }
    t.plot = {xlabel, "number of solutions", false,
              {{"possible", "mathematically possible (m+1)", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"},
               {"real_roots_max", "real roots, max", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"},
               {"real_roots_mean", "real roots, mean", "linespoints pt 4 ps 1.0 lw 1 dt 2 lc rgb '#e66101'"},
               {"real_solutions_max", "real solutions (real range), max", "linespoints pt 9 ps 1.8 lw 2 lc rgb '#1b9e77'"},
               {"filtered_max", "after physical filters, max", "linespoints pt 13 ps 1.0 lw 2 dt 3 lc rgb '#d62728'"}},
              "set yrange [0:*]\n",
              ""};
    tables.push_back(std::move(t));
  }
  {  // Fig. 7b
    Table t;
    t.name = "fig7b_unique";
    t.title = "Fig. 7b: share of unique solutions, both rotate";
    t.seed_says = "seed: with its constraints the share of unique solutions goes from around 30 % (none) to close to "
                  "70 %.";
    t.notes = "Without constraints: exactly one real solution (see Fig. 7a: one real root whose principal branch gives "
              "a real range); the column before it counts one real root alone. With constraints: the default solver "
              "(all four angles admissible, range >= 1 cm). Truth found: a candidate within 1e-6 of the range from the "
              "drawn position (the physical filters must never drop the truth).";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"one_real_root_pct", "one real root", Fmt::percent},
                 {"unique_without_pct", "unique without constraints", Fmt::percent},
                 {"unique_with_pct", "unique with constraints", Fmt::percent},
                 {"truth_found_pct", "truth among candidates", Fmt::percent},
                 {"preferred_is_truth_pct", "candidate 0 is the truth", Fmt::percent},
                 {"nearest_rmse_m", "RMSE, nearest candidate [m]", Fmt::sci}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& b = res.at(Scenario::both_rotation, i);
      t.rows.push_back({res.orders[i], pct(b.one_real_root, b.trials), pct(b.unique_unfiltered, b.trials),
                        pct(b.unique, b.trials), pct(b.truth_found, b.trials), pct(b.preferred_is_truth, b.trials),
                        b.nearest.rmse});
    }
    t.plot = {xlabel, "unique solutions [% of trials]", false,
              {{"unique_without_pct", "without physical constraints", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"},
               {"unique_with_pct", "with physical constraints", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"},
               {"preferred_is_truth_pct", "solver's first candidate is the truth", "linespoints pt 9 ps 1.3 lw 1 dt 2 lc rgb '#1b9e77'"}},
              "set yrange [0:100]\nset ytics 10\n",
              ""};
    tables.push_back(std::move(t));
  }
  {  // §5.2.1
    Table t;
    t.name = "sec521_compass_noise";
    t.title = "Section 5.2.1: compass noise sigma = " + order_label(compass_sigma_deg) + " deg";
    t.seed_says = "seed: distance RMSE of the order of 1e-1 m; fixing the TX (RX-only rotation) gives about 50 % less "
                  "error than fixing the RX (TX-only); both rotating is comparable to the worse one.";
    t.notes = "Gaussian white noise of this sigma on every compass reading of both nodes (the four boresight yaws); "
              "the method is the scenario's (a real node knows which of them turned). Range and position errors of "
              "candidate 0 over the solved trials; both rotating also with the candidate nearest the truth. The errors grow "
              "as sigma over the rotation, so the few small rotations dominate the RMSE; the CSV also has the medians.";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"rx_range_rmse_m", "RX-only range RMSE [m]", Fmt::fixed3},
                 {"tx_range_rmse_m", "TX-only range RMSE [m]", Fmt::fixed3},
                 {"both_range_rmse_m", "both range RMSE [m]", Fmt::fixed3},
                 {"rx_position_rmse_m", "RX-only pos. RMSE [m]", Fmt::fixed3},
                 {"tx_position_rmse_m", "TX-only pos. RMSE [m]", Fmt::fixed3},
                 {"both_position_rmse_m", "both pos. RMSE [m]", Fmt::fixed3},
                 {"both_nearest_position_rmse_m", "both, nearest cand. [m]", Fmt::fixed3},
                 {"rx_solved_pct", "RX solved", Fmt::percent},
                 {"tx_solved_pct", "TX solved", Fmt::percent},
                 {"both_solved_pct", "both solved", Fmt::percent},
                 {"rx_position_median_m", "RX-only pos. median [m]", Fmt::fixed3, true},
                 {"tx_position_median_m", "TX-only pos. median [m]", Fmt::fixed3, true},
                 {"both_position_median_m", "both pos. median [m]", Fmt::fixed3, true}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& rx = res.at(Scenario::rx_rotation_noisy, i);
      const auto& tx = res.at(Scenario::tx_rotation_noisy, i);
      const auto& b = res.at(Scenario::both_rotation_noisy, i);
      t.rows.push_back({res.orders[i], rx.range.rmse, tx.range.rmse, b.range.rmse, rx.preferred.rmse, tx.preferred.rmse,
                        b.preferred.rmse, b.nearest.rmse, pct(rx.solved, rx.trials), pct(tx.solved, tx.trials),
                        pct(b.solved, b.trials), rx.preferred.median, tx.preferred.median, b.preferred.median});
    }
    t.plot = {xlabel, "RMSE [m]", true,
              {{"rx_range_rmse_m", "range, RX rotates", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"},
               {"tx_range_rmse_m", "range, TX rotates", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"},
               {"both_range_rmse_m", "range, both rotate", "linespoints pt 9 ps 1.5 lw 2 lc rgb '#1b9e77'"},
               {"rx_position_rmse_m", "position, RX rotates", "linespoints pt 6 ps 1.3 lw 1 dt 2 lc rgb '#0072b2'"},
               {"tx_position_rmse_m", "position, TX rotates", "linespoints pt 4 ps 1.3 lw 1 dt 2 lc rgb '#e66101'"},
               {"both_position_rmse_m", "position, both rotate", "linespoints pt 8 ps 1.5 lw 1 dt 2 lc rgb '#1b9e77'"}},
              "",
              ""};
    tables.push_back(std::move(t));
  }
  {  // §5.3
    Table t;
    t.name = "sec53_range_change";
    t.title = "Section 5.3: range change with fixed orientations, noiseless";
    t.seed_says = "seed: distance RMSE below 1e-12 m in 100 % of the trials.";
    t.notes = "d2 = eps / (1 - sqrt((P2 - N) / (P1 - N))) (the seed's Eq. 20 prints P_t where P_r1 belongs), then the "
              "two mirror bearings. Range error of candidate 0; position error of the mirror candidate nearest the "
              "truth; how often the solver's preferred mirror is the true one.";
    t.columns = {{"m", "m", Fmt::fixed1},
                 {"range_rmse_m", "range RMSE [m]", Fmt::sci},
                 {"range_max_error_m", "range max [m]", Fmt::sci},
                 {"position_rmse_m", "position RMSE, nearest [m]", Fmt::sci},
                 {"truth_found_pct", "truth among candidates", Fmt::percent},
                 {"preferred_is_truth_pct", "candidate 0 is the truth", Fmt::percent},
                 {"two_candidates_pct", "two candidates", Fmt::percent}};
    for (std::size_t i = 0; i < res.orders.size(); ++i) {
      const auto& r = res.at(Scenario::range_change, i);
      t.rows.push_back({res.orders[i], r.range.rmse, r.range.max, r.nearest.rmse, pct(r.truth_found, r.trials),
                        pct(r.preferred_is_truth, r.trials), pct(r.solved - r.unique, r.trials)});
    }
    t.plot = {xlabel, "RMSE [m]", true,
              {{"range_rmse_m", "range", "linespoints pt 7 ps 1.3 lw 2 lc rgb '#0072b2'"},
               {"position_rmse_m", "position (nearest mirror)", "linespoints pt 5 ps 1.3 lw 2 lc rgb '#e66101'"}},
              "set yrange [1e-17:1e-10]\n",
              "1e-12 with lines dt 2 lw 2 lc rgb 'gray40' title 'seed: below 1e-12 m'"};
    tables.push_back(std::move(t));
  }
  return tables;
}

int run_study(int argc, char** argv) {
  int trials = 10000;
  std::uint64_t seed = 1;
  std::string out_dir = "study-out";
  std::string orders_text = "1,2,3,4,5,6,7,8,9,10";
  double compass_sigma_deg = 5.0;
  double max_path_loss_db = 20.0;
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());

  po::options_description desc(
      "usage: v2vlp study [options]\n\n"
      "Reproduces the simulation study of seed 000 (Section 5) with the v2vlp channel model and two-sample\n"
      "solvers: Fig. 6a, 6b, 7a, 7b, Section 5.2.1 and 5.3. Writes study.md, one CSV per figure, plots.gp and\n"
      "PNG plots (gnuplot) into --out; prints the tables to stdout and progress to stderr.\n\noptions");
  desc.add_options()("help,h", "show this help")
      ("trials", po::value<int>(&trials)->default_value(trials), "random trials per scenario (seed: 10,000)")
      ("seed", po::value<std::uint64_t>(&seed)->default_value(seed), "seed of the random generators")
      ("out", po::value<std::string>(&out_dir)->default_value(out_dir), "output directory (created if missing)")
      ("no-plots", "write tables and CSVs only, skip gnuplot")
      ("orders", po::value<std::string>(&orders_text)->default_value(orders_text),
       "comma-separated Lambertian orders m (any real in (0, 1000])")
      ("compass-sigma-deg", po::value<double>(&compass_sigma_deg)->default_value(compass_sigma_deg),
       "compass noise sigma of Section 5.2.1 [deg]")
      ("max-path-loss-db", po::value<double>(&max_path_loss_db)->default_value(max_path_loss_db),
       "maximum path loss that sets the coverage [dB]")
      ("threads", po::value<unsigned>(&threads)->default_value(threads), "worker threads (scenarios run in parallel)");

  po::variables_map vm;
  std::vector<double> orders;
  try {
    po::store(po::command_line_parser(argc, argv).options(desc).run(), vm);
    if (vm.count("help")) {
      std::cout << desc << "\n";
      return 0;
    }
    po::notify(vm);
    if (trials <= 0) throw po::error("--trials must be > 0 (got " + std::to_string(trials) + ")");
    if (threads == 0) throw po::error("--threads must be > 0");
    if (!(std::isfinite(compass_sigma_deg) && compass_sigma_deg > 0.0))
      throw po::error("--compass-sigma-deg must be finite and > 0");
    if (!(std::isfinite(max_path_loss_db) && max_path_loss_db > 0.0))
      throw po::error("--max-path-loss-db must be finite and > 0");
    orders = parse_orders(orders_text);
  } catch (const po::error& e) {
    std::cerr << "v2vlp study: " << e.what() << "\n(see v2vlp study --help)\n";
    return 2;
  }

  const std::filesystem::path out(out_dir);
  std::filesystem::create_directories(out);

  // Deterministic whatever the thread count: each scenario draws from its own generator, seeded
  // from (--seed, scenario, m).
  std::vector<ScenarioSpec> specs;
  std::vector<std::string> labels;
  std::vector<int> totals;
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    for (std::size_t i = 0; i < orders.size(); ++i) {
      ScenarioSpec spec;
      spec.scenario = kScenarios[s];
      spec.lambertian_order = orders[i];
      spec.trials = trials;
      spec.seed = seed;
      spec.stream = (static_cast<std::uint64_t>(s) << 48) | static_cast<std::uint64_t>(std::llround(orders[i] * 1e6));
      spec.max_path_loss_db = max_path_loss_db;
      spec.compass_sigma_rad = deg_to_rad(compass_sigma_deg);
      specs.push_back(spec);
      labels.push_back(std::string(to_string(spec.scenario)) + " m=" + order_label(orders[i]));
      totals.push_back(trials);
    }
  }

  const auto t0 = std::chrono::steady_clock::now();
  Progress progress(labels, totals);
  std::vector<ScenarioResult> flat(specs.size());
  std::vector<std::exception_ptr> errors(specs.size());
  std::atomic<std::size_t> next{0};
  // Jobs are listed heaviest first (both rotations), so the last ones to start are the short ones.
  auto worker = [&] {
    for (std::size_t j = next++; j < specs.size(); j = next++) {
      try {
        flat[j] = run_scenario(specs[j], [&, j](int done) { progress.update(j, done); });
      } catch (...) {
        errors[j] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const unsigned n_threads = std::min<unsigned>(threads, static_cast<unsigned>(specs.size()));
  for (unsigned t = 0; t < n_threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress.finish(seconds);

  Results res;
  res.orders = orders;
  res.by_scenario.assign(kScenarioCount, {});
  for (std::size_t s = 0; s < kScenarioCount; ++s)
    res.by_scenario[s].assign(flat.begin() + static_cast<std::ptrdiff_t>(s * orders.size()),
                              flat.begin() + static_cast<std::ptrdiff_t>((s + 1) * orders.size()));
  std::vector<AngleFreedom> freedom;
  std::vector<Coverage> coverages;
  for (double m : orders) {
    const Channel channel = study_channel(m);
    coverages.push_back(coverage(channel, max_path_loss_db));
    freedom.push_back(angle_freedom(channel, coverages.back()));
  }

  const std::vector<Table> tables = build_tables(res, freedom, coverages, compass_sigma_deg);
  for (const auto& t : tables) write_csv(t, out);

  bool plotted = false;
  if (!vm.count("no-plots")) {
    const std::string terminal = detect_png_terminal();
    if (terminal.empty()) {
      std::cerr << "v2vlp study: gnuplot with a PNG terminal not found; tables and CSVs only\n";
    } else {
      const std::string script = gnuplot_script(tables, terminal);
      std::ofstream(out / "plots.gp") << script;
      plotted = run_gnuplot(script, out);
    }
  }

  std::ostringstream head;
  head << "# v2vlp study: seed 000, Section 5\n\n"
       << "Reproduction of the simulation study of \"Follow that Light\" with the v2vlp channel model and "
          "two-sample solvers. Each `>` line states what the seed reports, for comparison.\n\n"
       << "- trials per scenario: " << trials << "; --seed " << seed << "; Lambertian orders: " << orders_text << "\n"
       << "- link: 1 W LED, 1 cm^2 photodiode, gain 1, field of view 90 deg, known offset N = 1 nW\n"
       << "- draws (seed §5): irradiance and incidence angles uniform over their admissible ranges (those that do not "
          "change in a scenario drawn once), bearing uniform over the circle, distance uniform from 2 cm to the "
          "coverage of both samples (path loss <= " << max_path_loss_db << " dB: P >= P_min at both); rotations "
          "smaller than the solver's 1 mrad threshold and range changes under 1 cm are drawn again\n"
       << "- readings from v2vlp::Channel (forward model), solved by v2vlp::TwoSampleSolver with the method of the "
          "scenario; errors against the drawn position (LED minus photodiode, at sample 2)\n"
       << "- run time: " << seconds << " s on " << n_threads << " threads; wall time per trial (draw, forward model, "
          "solve; both_rotation solves twice, with and without the filters):";
  for (std::size_t s = 0; s < kScenarioCount; ++s) {
    double scenario_seconds = 0.0;
    for (const auto& r : res.by_scenario[s]) scenario_seconds += r.seconds;
    char buf[96];
    std::snprintf(buf, sizeof buf, " %s %.1f us%s", to_string(kScenarios[s]),
                  1e6 * scenario_seconds / (static_cast<double>(trials) * static_cast<double>(orders.size())),
                  s + 1 < kScenarioCount ? ";" : "");
    head << buf;
  }
  head << "\n\n";

  std::ostringstream file_md, stdout_md;
  file_md << head.str();
  stdout_md << head.str();
  std::vector<std::string> plot_paths;
  for (const auto& t : tables) {
    const std::string png = t.name + ".png";
    const bool has_plot = plotted && std::filesystem::exists(out / png);
    file_md << markdown_section(t, has_plot ? png : "");
    stdout_md << markdown_section(t, "");
    if (has_plot) plot_paths.push_back((out / png).string());
  }
  {
    std::ofstream md(out / "study.md");
    md << file_md.str();
    if (!md) throw std::runtime_error("cannot write " + (out / "study.md").string());
  }

  std::cout << stdout_md.str();
  std::cout << "Written: " << (out / "study.md").string() << " and one CSV per table in " << out.string() << "\n";
  if (!plot_paths.empty()) {
    std::cout << "Plots:\n";
    for (const auto& p : plot_paths) std::cout << "  " << p << "\n";
  }
  return 0;
}

}  // namespace
}  // namespace v2vlp::study

using v2vlp::study::run_study;
V2VLP_COMMAND("study", "reproduce seed 000's simulation study (Section 5): tables, CSVs, plots", run_study);
