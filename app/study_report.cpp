#include "study_report.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "v2vlp/io/csv.hpp"

namespace v2vlp::study {

namespace {

std::string format_cell(double v, Fmt fmt) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  switch (fmt) {
    case Fmt::sci: std::snprintf(buf, sizeof buf, "%.2e", v); break;
    case Fmt::fixed1: std::snprintf(buf, sizeof buf, "%.1f", v); break;
    case Fmt::fixed2: std::snprintf(buf, sizeof buf, "%.2f", v); break;
    case Fmt::fixed3: std::snprintf(buf, sizeof buf, "%.3f", v); break;
    case Fmt::integer: std::snprintf(buf, sizeof buf, "%.0f", v); break;
    case Fmt::percent: std::snprintf(buf, sizeof buf, "%.1f %%", v); break;
  }
  return buf;
}

// A gnuplot single-quoted string: the only escape is '' for a quote.
std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out + "'";
}

int column_index(const Table& t, const std::string& name) {
  for (std::size_t i = 0; i < t.columns.size(); ++i)
    if (t.columns[i].csv_name == name) return static_cast<int>(i) + 1;  // gnuplot counts from 1
  throw std::logic_error("study: table " + t.name + " has no column " + name);
}

// A POSIX shell single-quoted word.
std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::filesystem::path write_csv(const Table& table, const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / (table.name + ".csv");
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  for (std::size_t i = 0; i < table.columns.size(); ++i) out << (i ? "," : "") << table.columns[i].csv_name;
  out << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) out << ",";
      if (std::isfinite(row[i])) out << io::format_double(row[i]);
    }
    out << "\n";
  }
  if (!out) throw std::runtime_error("cannot write " + path.string());
  return path;
}

std::string markdown_section(const Table& table, const std::string& image_ref) {
  std::ostringstream md;
  md << "## " << table.title << "\n\n";
  md << "> " << table.seed_says << "\n\n";
  if (!table.notes.empty()) md << table.notes << "\n\n";
  md << "|";
  for (const auto& c : table.columns)
    if (!c.csv_only) md << " " << c.heading << " |";
  md << "\n|";
  for (const auto& c : table.columns)
    if (!c.csv_only) md << "---:|";
  md << "\n";
  for (const auto& row : table.rows) {
    md << "|";
    for (std::size_t i = 0; i < row.size(); ++i)
      if (!table.columns[i].csv_only) md << " " << format_cell(row[i], table.columns[i].fmt) << " |";
    md << "\n";
  }
  md << "\n";
  if (!image_ref.empty()) md << "![" << table.title << "](" << image_ref << ")\n\n";
  return md.str();
}

std::string gnuplot_script(const std::vector<Table>& tables, const std::string& terminal) {
  std::ostringstream gp;
  gp << "# Plots of `v2vlp study`; run `gnuplot plots.gp` in this directory to redraw them.\n";
  for (const auto& t : tables) {
    if (t.plot.series.empty()) continue;
    gp << "\n# " << t.title << "\n";
    gp << "reset session\nset datafile separator ','\nset grid\nset key below box width 1 spacing 1.2\n"
       << "set xlabel offset 0,0.3\nset bmargin 8\n";
    gp << "set terminal " << terminal << " size 1000,640" << (terminal == "pngcairo" ? " font 'Sans,12'" : "")
       << "\n";
    gp << "set output " << gp_quote(t.name + ".png") << "\n";
    gp << "set title " << gp_quote(t.title) << " noenhanced\n";
    gp << "set xlabel " << gp_quote(t.plot.xlabel) << " noenhanced\n";
    gp << "set ylabel " << gp_quote(t.plot.ylabel) << " noenhanced\n";
    if (t.plot.log_y) gp << "set logscale y\nset format y '10^{%L}'\n";
    gp << "set xtics 1\n";
    gp << t.plot.extra;
    gp << "plot ";
    for (std::size_t i = 0; i < t.plot.series.size(); ++i) {
      const auto& s = t.plot.series[i];
      gp << (i ? ", \\\n     " : "") << gp_quote(t.name + ".csv") << " using 1:" << column_index(t, s.column)
         << " with " << s.style << " title " << gp_quote(s.title) << " noenhanced";
    }
    if (!t.plot.extra_plot.empty()) gp << ", \\\n     " << t.plot.extra_plot;
    gp << "\nunset output\n";
  }
  return gp.str();
}

std::string detect_png_terminal() {
  FILE* p = popen("gnuplot -e 'set terminal' 2>&1", "r");
  if (!p) return "";
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  const int status = pclose(p);
  if (status != 0) return "";
  if (text.find("pngcairo") != std::string::npos) return "pngcairo";
  if (text.find(" png ") != std::string::npos) return "png";
  return "";
}

bool run_gnuplot(const std::string& script, const std::filesystem::path& dir) {
  const std::string command = "cd " + sh_quote(dir.string()) + " && gnuplot";
  FILE* p = popen(command.c_str(), "w");
  if (!p) {
    std::cerr << "v2vlp study: cannot start gnuplot; no plots\n";
    return false;
  }
  std::fwrite(script.data(), 1, script.size(), p);
  const int status = pclose(p);
  if (status != 0) {
    std::cerr << "v2vlp study: gnuplot failed (status " << status << "); plots may be missing\n";
    return false;
  }
  return true;
}

}  // namespace v2vlp::study
