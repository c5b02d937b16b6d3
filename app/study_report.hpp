#pragma once
// Output of `v2vlp study`: one table per figure of seed 000 §5, written as CSV (full precision),
// as a markdown section (with the seed's own statement beside it), and plotted with gnuplot.

#include <filesystem>
#include <string>
#include <vector>

namespace v2vlp::study {

// How a column is printed in markdown (the CSV always has full precision).
enum class Fmt { sci, fixed1, fixed2, fixed3, integer, percent };

struct Column {
  std::string csv_name;  // CSV header and gnuplot column reference
  std::string heading;   // markdown heading, with the unit
  Fmt fmt = Fmt::fixed2;
  bool csv_only = false;  // detail kept out of the markdown table
};

struct Series {
  std::string column;  // csv_name of the y column (x is always the first column)
  std::string title;   // legend
  std::string style;   // gnuplot style, e.g. "linespoints pt 7"
};

struct Plot {
  std::string xlabel;
  std::string ylabel;
  bool log_y = false;
  std::vector<Series> series;
  std::string extra;       // further gnuplot commands before `plot` (ranges, tics)
  std::string extra_plot;  // a further plot element, e.g. a reference line "1e-11 with lines ..."
};

struct Table {
  std::string name;       // file stem: <name>.csv, <name>.png
  std::string title;      // markdown section title
  std::string seed_says;  // "seed: ..." (what the seed reports, for comparison)
  std::string notes;      // how the numbers were obtained
  std::vector<Column> columns;
  std::vector<std::vector<double>> rows;  // NaN prints as an empty field / "n/a"
  Plot plot;
};

// Writes <dir>/<table.name>.csv. Throws std::runtime_error naming the file when it cannot be written.
std::filesystem::path write_csv(const Table& table, const std::filesystem::path& dir);

// The markdown section of a table; image_ref, when not empty, is linked as the figure.
std::string markdown_section(const Table& table, const std::string& image_ref);

// The gnuplot commands that draw every table into <name>.png, relative to the output directory.
std::string gnuplot_script(const std::vector<Table>& tables, const std::string& terminal);

// The best PNG terminal of the installed gnuplot ("pngcairo" or "png"), or "" when gnuplot is
// missing or has no PNG terminal.
std::string detect_png_terminal();

// Runs gnuplot on the script with dir as working directory. Returns false (after a message on
// stderr) when gnuplot fails.
bool run_gnuplot(const std::string& script, const std::filesystem::path& dir);

}  // namespace v2vlp::study
