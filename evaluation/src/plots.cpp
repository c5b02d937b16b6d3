#include "v2vlp/evaluation/plots.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace v2vlp::evaluation {

namespace {

namespace fs = std::filesystem;

// Log axes cannot show 0: errors below this are drawn at it (noted on the axis when it happens).
constexpr double kLogFloorM = 1e-4;
// More points than this per curve add nothing visible to a 1000-pixel plot but slow gnuplot.
constexpr std::size_t kMaxCdfPoints = 4000;
constexpr std::size_t kMaxTopViewPoints = 20000;
// The ego's outline in the top view: the default passenger car of FLEET.json.
constexpr double kEgoLengthM = 4.5;
constexpr double kEgoWidthM = 1.8;

// Runs gnuplot with `args` in `cwd` (empty: unchanged), stdout/stderr into `log` (empty:
// /dev/null). Returns its exit status, or -1 when it could not be started or was killed.
int run_gnuplot(const std::vector<std::string>& args, const std::string& cwd, const std::string& log) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  const std::string sink = log.empty() ? "/dev/null" : log;
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, sink.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
  std::vector<std::string> storage = {"gnuplot"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status)) return -1;
  return WEXITSTATUS(status);
}

// A string literal for a gnuplot script (single quotes; '' is a quote inside).
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

void write_data(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  f << text;
  f.close();
  if (!f) throw std::runtime_error(p.string() + ": cannot write");
}

// A CDF's data file: sorted errors (at most kMaxCdfPoints, the last always kept) against the
// share at or below; `floored` is set when an error was drawn at kLogFloorM.
std::string cdf_data(std::vector<double> e, bool& floored) {
  std::sort(e.begin(), e.end());
  std::ostringstream d;
  d << "# error_m share_of_poses_at_or_below\n";
  const std::size_t n = e.size(), step = std::max<std::size_t>(1, n / kMaxCdfPoints);
  for (std::size_t k = 0; k < n; k += step) {
    floored = floored || e[k] < kLogFloorM;
    d << fmt(std::max(e[k], kLogFloorM)) << ' ' << fmt(static_cast<double>(k + 1) / static_cast<double>(n)) << '\n';
  }
  if (n > 0 && (n - 1) % step != 0) d << fmt(std::max(e.back(), kLogFloorM)) << " 1\n";
  return d.str();
}

}  // namespace

std::string gnuplot_png_terminal() {
  static const std::string terminal = [] {
    if (run_gnuplot({"-e", "set terminal pngcairo"}, "", "") == 0) return std::string("pngcairo");
    if (run_gnuplot({"-e", "set terminal png"}, "", "") == 0) return std::string("png");
    return std::string();
  }();
  return terminal;
}

PlotFiles write_plots(const RunResult& run, const Options& options, const std::string& dir) {
  PlotFiles out;
  const fs::path base(dir.empty() ? "." : dir);
  const fs::path data = base / "plot_data";
  std::error_code ec;
  fs::create_directories(data, ec);
  if (ec) throw std::runtime_error(data.string() + ": cannot create directory: " + ec.message());
  const std::string label = run.scenario + " / " + run.fleet;

  // Per method: positioned, truth-matched relative poses (the fixes have a plot of their own).
  std::map<std::string, std::vector<const MatchedPose*>> by_method, fixes_by_method;
  for (const auto& mp : run.matched)
    if (mp.has_position) (mp.absolute ? fixes_by_method : by_method)[mp.method].push_back(&mp);
  std::vector<std::string> methods;  // report order
  for (const auto& m : run.methods)
    if (by_method.count(m.method)) methods.push_back(m.method);

  std::ostringstream gp;
  const std::string terminal = gnuplot_png_terminal();
  gp << "# Re-plot from the directory above this one: gnuplot plot_data/plots.gp\n"
     << "set terminal " << (terminal.empty() ? "pngcairo" : terminal) << " noenhanced size 1000,700 font ',11'\n"
     << "set grid\nset key outside right top box opaque\n";

  // 1. Error CDF per method.
  bool floored = false;
  std::vector<std::string> cdf_plots;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    std::vector<double> e;
    for (const MatchedPose* p : by_method[methods[i]]) e.push_back(p->error_m);
    const std::size_t n = e.size();
    const std::string file = "cdf_" + std::to_string(i) + ".dat";
    write_data(data / file, cdf_data(std::move(e), floored));
    cdf_plots.push_back(quoted("plot_data/" + file) + " using 1:2 with steps lw 2 title " +
                        quoted(methods[i] + " (n = " + std::to_string(n) + ")"));
  }
  gp << "\nset output 'error_cdf.png'\n"
     << "set title " << quoted(label + ": cumulative distribution of the position error") << "\n"
     << "set logscale x\nset format x '%g'\n"
     << "set xlabel " << quoted(std::string("position error [m] (log scale)") +
                                (floored ? ", errors below 0.1 mm drawn at 0.1 mm" : "")) << "\n"
     << "set ylabel 'share of poses with error <= x'\nset yrange [0:1]\n";
  if (cdf_plots.empty()) gp << "set label 1 'no matched poses' at graph 0.5,0.5 center\nplot [1e-3:1] NaN notitle\n";
  else {
    gp << "plot ";
    for (std::size_t i = 0; i < cdf_plots.size(); ++i) gp << (i ? ", \\\n     " : "") << cdf_plots[i];
    gp << "\n";
  }
  gp << "unset label 1\nunset logscale\nset autoscale\n";

  // 2. Error versus true range: median (solid) and p95 (dashed) per bin.
  std::vector<std::string> range_plots;
  floored = false;
  for (std::size_t i = 0; i < methods.size(); ++i) {
    const MethodResult* m = nullptr;
    for (const auto& r : run.methods)
      if (r.method == methods[i]) m = &r;
    std::ostringstream d;
    d << "# bin_centre_m median_m p95_m count\n";
    for (const RangeBin& b : m->by_range) {
      if (b.errors.count == 0) continue;
      floored = floored || *b.errors.median_m < kLogFloorM;
      d << fmt(0.5 * (b.from_m + b.to_m)) << ' ' << fmt(std::max(*b.errors.median_m, kLogFloorM)) << ' '
        << fmt(std::max(*b.errors.p95_m, kLogFloorM)) << ' ' << b.errors.count << '\n';
    }
    const std::string file = "range_" + std::to_string(i) + ".dat";
    write_data(data / file, d.str());
    const std::string lt = "lc " + std::to_string(i + 1);
    range_plots.push_back(quoted("plot_data/" + file) + " using 1:2 with linespoints lw 2 pt 7 " + lt + " title " +
                          quoted(methods[i] + " median"));
    range_plots.push_back(quoted("plot_data/" + file) + " using 1:3 with linespoints lw 1 dt 2 pt 6 " + lt +
                          " title " + quoted(methods[i] + " p95"));
  }
  gp << "\nset output 'error_vs_range.png'\n"
     << "set title " << quoted(label + ": position error versus true range (bins of " + fmt(options.range_bin_m) + " m)")
     << "\n"
     << "set logscale y\nset format y '%g'\nset format x '%g'\n"
     << "set xlabel 'true range between vehicle centres [m] (bin centre)'\n"
     << "set ylabel " << quoted(std::string("position error [m] (log scale)") +
                                (floored ? ", below 0.1 mm drawn at 0.1 mm" : "")) << "\n"
     << "set xrange [0:*]\n";
  if (range_plots.empty()) gp << "set label 1 'no matched poses' at graph 0.5,0.5 center\nplot [0:1] [1e-3:1] NaN notitle\n";
  else {
    gp << "plot ";
    for (std::size_t i = 0; i < range_plots.size(); ++i) gp << (i ? ", \\\n     " : "") << range_plots[i];
    gp << "\n";
  }
  gp << "unset label 1\nunset logscale\nset autoscale\n";

  // 2b. With fixes.csv: the fixes' error CDF (seed 001's figure), all fixes against those whose
  // true position is in the lights' active zone, per fix method.
  const bool with_fixes = !run.fixes_source.empty();
  if (with_fixes) {
    std::vector<std::string> fix_plots;
    floored = false;
    std::size_t i = 0;
    for (const auto& m : run.methods) {
      if (!m.absolute) continue;
      const auto it = fixes_by_method.find(m.method);
      std::vector<double> all, zone;
      if (it != fixes_by_method.end())
        for (const MatchedPose* p : it->second) {
          all.push_back(p->error_m);
          if (p->in_active_zone) zone.push_back(p->error_m);
        }
      const std::string lc = " lc " + std::to_string(i + 1);
      for (const bool in_zone : {false, true}) {
        std::vector<double>& e = in_zone ? zone : all;
        if (e.empty()) continue;
        const std::size_t n = e.size();
        const std::string file = "fix_cdf_" + std::to_string(i) + (in_zone ? "_zone" : "_all") + ".dat";
        write_data(data / file, cdf_data(std::move(e), floored));
        fix_plots.push_back(quoted("plot_data/" + file) + " using 1:2 with steps lw 2" + (in_zone ? "" : " dt 2") + lc +
                            " title " + quoted(m.method + (in_zone ? " active zone" : " all fixes") + " (n = " +
                                               std::to_string(n) + ")"));
      }
      ++i;
    }
    gp << "\nset output 'fix_error_cdf.png'\n"
       << "set title " << quoted(label + ": cumulative distribution of the fixes' position error") << "\n"
       << "set logscale x\nset format x '%g'\n"
       << "set xlabel " << quoted(std::string("fix to true centre [m] (log scale)") +
                                  (floored ? "; below 0.1 mm drawn at 0.1 mm" : "")) << "\n"
       << "set ylabel 'share of fixes with error <= x'\nset yrange [0:1]\n"
       // Two curves of one method: the key fits inside, where a CDF leaves room (bottom right).
       << "set key inside right bottom box opaque\n";
    if (fix_plots.empty()) gp << "set label 1 'no matched fixes' at graph 0.5,0.5 center\nplot [1e-3:1] NaN notitle\n";
    else {
      gp << "plot ";
      for (std::size_t k = 0; k < fix_plots.size(); ++k) gp << (k ? ", \\\n     " : "") << fix_plots[k];
      gp << "\n";
    }
    gp << "unset label 1\nunset logscale\nset autoscale\nset key outside right top box opaque\n";
  }

  // 3. Top view of one ego: truth and estimates in its body frame, x forward up, y left to the
  // left. Estimates are dots, the least accurate method first so that the best stays visible;
  // the truth goes on top as open circles joined per neighbour (broken where its poses pause),
  // so that a cloud of dots never hides where the neighbour really was.
  std::vector<std::string> top_plots;
  std::string ego_text = "no ego with matched poses";
  if (run.top_view_ego) {
    const std::uint32_t ego = *run.top_view_ego;
    ego_text = "ego station " + std::to_string(ego);
    std::vector<const MatchedPose*> truth_points;
    std::vector<std::pair<double, std::size_t>> order;  // (median error, method index)
    for (std::size_t i = 0; i < methods.size(); ++i) {
      std::vector<const MatchedPose*> mine;
      for (const MatchedPose* p : by_method[methods[i]])
        if (p->ego == ego) mine.push_back(p);
      if (mine.empty()) continue;
      const std::size_t step = std::max<std::size_t>(1, mine.size() / kMaxTopViewPoints);
      std::ostringstream d;
      d << "# y_left_m x_forward_m (estimated neighbour centres)\n";
      std::vector<double> errors;
      for (std::size_t k = 0; k < mine.size(); k += step) {
        d << fmt(mine[k]->estimate.y()) << ' ' << fmt(mine[k]->estimate.x()) << '\n';
        truth_points.push_back(mine[k]);
        errors.push_back(mine[k]->error_m);
      }
      write_data(data / ("top_" + std::to_string(i) + ".dat"), d.str());
      order.emplace_back(median_or_null(errors).value_or(0.0), i);
    }
    std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [median, i] : order) {
      (void)median;
      std::size_t n = 0;
      for (const MatchedPose* p : by_method[methods[i]]) n += p->ego == ego;
      top_plots.push_back(quoted("plot_data/top_" + std::to_string(i) + ".dat") + " using 1:2 with points pt 7 ps 0.5 lc " +
                          std::to_string(i + 1) + " title " + quoted(methods[i] + " estimates (" + std::to_string(n) + ")"));
    }
    std::sort(truth_points.begin(), truth_points.end(), [](const MatchedPose* a, const MatchedPose* b) {
      return a->neighbour != b->neighbour ? a->neighbour < b->neighbour : a->time_s < b->time_s;
    });
    std::ostringstream t;
    t << "# y_left_m x_forward_m (true neighbour centres at the estimates' times; a blank line between tracks)\n";
    for (std::size_t k = 0; k < truth_points.size(); ++k) {
      const MatchedPose* p = truth_points[k];
      if (k > 0 && (truth_points[k - 1]->neighbour != p->neighbour ||
                    p->time_s - truth_points[k - 1]->time_s > options.truth.max_gap_s))
        t << '\n';
      t << fmt(p->truth.y()) << ' ' << fmt(p->truth.x()) << '\n';
    }
    write_data(data / "top_truth.dat", t.str());
    if (!truth_points.empty())
      top_plots.push_back("'plot_data/top_truth.dat' using 1:2 with linespoints lw 1 pt 6 ps 1.2 lc rgb '#000000' "
                          "title 'truth at the estimates'' times'");
  }
  gp << "\nset terminal " << (terminal.empty() ? "pngcairo" : terminal) << " noenhanced size 900,1000 font ',11'\n"
     << "set output 'top_view.png'\n"
     << "set title " << quoted(label + ": " + ego_text + ", neighbour centres in the ego frame (x forward up)") << "\n"
     << "set key outside right top box opaque\n"
     << "set size ratio -1\nset format x '%g'\nset format y '%g'\n"
     << "set xlabel 'y left [m] (left of the ego to the left)'\nset ylabel 'x forward [m]'\n"
     << "set xrange [*:*] reverse\n"
     << "set object 1 rectangle from " << fmt(kEgoWidthM / 2) << "," << fmt(-kEgoLengthM / 2) << " to "
     << fmt(-kEgoWidthM / 2) << "," << fmt(kEgoLengthM / 2) << " fc rgb '#a0c0ff' fs solid 0.5 border lc rgb '#2050a0'\n"
     << "set label 2 'ego' at " << fmt(-kEgoWidthM / 2 - 0.5) << ",0 left front\n";
  if (top_plots.empty()) gp << "plot [-10:10] [-10:10] NaN notitle\n";
  else {
    gp << "plot ";
    for (std::size_t i = 0; i < top_plots.size(); ++i) gp << (i ? ", \\\n     " : "") << top_plots[i];
    gp << "\n";
  }

  const fs::path script = data / "plots.gp";
  write_data(script, gp.str());
  if (terminal.empty()) {
    out.warnings.push_back("gnuplot not found: plots skipped (data and script in " + data.string() + ")");
    return out;
  }
  const fs::path log = data / "gnuplot.log";
  const int rc = run_gnuplot({"plot_data/plots.gp"}, base.string(), fs::absolute(log).string());
  if (rc != 0) {
    out.warnings.push_back("gnuplot failed (exit " + std::to_string(rc) + "), see " + log.string());
    return out;
  }
  std::vector<std::string> pngs = {"error_cdf.png", "error_vs_range.png", "top_view.png"};
  if (with_fixes) pngs.push_back("fix_error_cdf.png");
  for (const std::string& png : pngs) {
    const fs::path p = base / png;
    if (fs::exists(p) && fs::file_size(p) > 0) out.pngs.push_back(p.string());
    else out.warnings.push_back(p.string() + ": gnuplot wrote no image, see " + log.string());
  }
  return out;
}

}  // namespace v2vlp::evaluation
