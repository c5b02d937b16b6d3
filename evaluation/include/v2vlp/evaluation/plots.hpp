#pragma once
// PNG plots of one run through gnuplot (pngcairo when available, else png): the error CDF
// per method, the error versus the true range, and a top view of one ego's estimates against
// the truth in its body frame (x forward up, y left to the left), all of relative poses; with
// fixes.csv also the error CDF of the fixes, all fixes against the lights' active zone (seed
// 001's figure). The data and the gnuplot
// script stay beside the PNGs (plot_data/) so that a reader can re-plot them.

#include <string>
#include <vector>

#include "v2vlp/evaluation/evaluate.hpp"

namespace v2vlp::evaluation {

struct PlotFiles {
  std::vector<std::string> pngs;
  std::vector<std::string> warnings;
};

// Writes into `dir` (created if needed): error_cdf.png, error_vs_range.png, top_view.png, and
// fix_error_cdf.png when the run has fixes.csv.
// gnuplot missing or failing yields warnings, not exceptions; an unwritable directory throws
// std::runtime_error.
PlotFiles write_plots(const RunResult& run, const Options& options, const std::string& dir);

// "pngcairo" when this gnuplot has it, "png" otherwise, "" when gnuplot cannot be run.
std::string gnuplot_png_terminal();

}  // namespace v2vlp::evaluation
