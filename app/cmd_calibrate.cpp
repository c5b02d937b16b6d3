// v2vlp calibrate: fits the Lambertian order m and the detector's A*g from calibration readings.
#include <boost/program_options.hpp>

#include "options.hpp"
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "command.hpp"
#include "v2vlp/io/csv.hpp"
#include "v2vlp/localization/angles.hpp"
#include "v2vlp/localization/characterization.hpp"

namespace po = boost::program_options;

namespace {

constexpr const char* kHelp = R"(usage: v2vlp calibrate [options] FILE|-

Fits the LED's Lambertian order m and the photodiode's A*g (area times filter/concentrator
gain) from calibration readings (seed 000, Section 7.1), by least squares on the readings in
watts with the model  P - N = P_t A g (m + 1) / (2 pi) cos^m(phi) cos(theta) / d^2.

Input: CSV with a header row; columns found by name (any order; unknown columns ignored).
One reading per row; the kind column says which fit it feeds:
  kind            'order': an angular sweep reading, for m. The LED is turned to a known
                  irradiance angle; distance and power stay fixed within a series and need not
                  be known. At least two different |irradiance| angles per series (+a and -a
                  have the same cosine and count as one).
                  'gain': a reading at a known distance and known angles (usually both 0,
                  aligned) with a known LED power, for A*g.
  rss_w           reading [W]                                                    (required)
  irradiance_deg  angle at the LED off its boresight [deg], |.| < 90     (order: required; gain: default 0)
  incidence_deg   angle at the photodiode off its boresight [deg], |.| < 90           (default 0)
  distance_m      LED-photodiode distance [m], > 0                      (gain: required; order: optional)
  tx_power_w      LED optical power P_t [W], > 0                  (gain: required, or --tx-power)
  noise_w         the detector's offset N (dark reading) [W]                (default --noise, 0)
  series          groups order readings taken at one distance and power (optional; without it,
                  order readings are grouped by distance_m, and all in one series when that is
                  absent too)
  id              row label for messages (optional)

Output (stdout), CSV:
  quantity,status,estimate,std_error,rms_residual_w,rms_relative_residual,samples,groups,message
with one row for lambertian_order and one for rx_area_gain_m2.
  status     ok | not_enough_samples | degenerate_geometry | nonphysical | invalid, and for the
             A*g row also 'skipped' (no order known: the order fit failed and no --order), for
             the order row 'given' (no order rows, --order given)
  std_error  one standard deviation of the estimate from the residual scatter (empty without
             spare samples)
  rms_residual_w         RMS of reading minus fitted reading [W]
  rms_relative_residual  RMS of (reading - fitted) / (fitted - N)
  samples, groups        readings used, and series (order) or 1 (gain)
The A*g fit uses --order when given, else the fitted m. For `v2vlp solve`, put the A*g
estimate in rx_area_m2 and set rx_gain = 1.

A malformed row (missing or non-numeric field, NaN/inf, unknown kind, an angle outside
(-90, 90), non-positive distance or power) is skipped with one line on stderr naming its line,
id and field. Exit status: 0 all rows valid, 1 some row rejected, 2 the input cannot be read
(missing file, no header, a required column missing, bad option). A fit that fails on valid
rows is a status in the output, not an exit status.
)";

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos && (s.empty() || (s.front() != ' ' && s.back() != ' ')))
    return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string number_or_empty(double v) { return std::isfinite(v) ? v2vlp::io::format_double(v) : std::string(); }

struct RowError {
  std::string field, reason;
};

enum class Kind { order, gain };

struct Row {
  std::size_t line;
  std::string id;
  Kind kind;
  double rss_w;
  std::size_t index;  // into the order or the gain samples
};

void print_fit(std::ostream& out, const char* quantity, const std::string& status, const v2vlp::FitResult& r) {
  out << quantity << "," << status << "," << number_or_empty(r.estimate) << "," << number_or_empty(r.std_error) << ","
      << number_or_empty(r.rms_residual_w) << "," << number_or_empty(r.rms_relative_residual) << "," << r.samples
      << "," << r.groups << "," << csv_field(r.message) << "\n";
}

}  // namespace

static int run_calibrate(int argc, char** argv) {
  std::string input, residuals_path;
  double default_noise = 0.0;
  std::optional<double> default_power, given_order;
  po::options_description opts("Options");
  opts.add_options()
      ("help,h", "show this help")
      ("order", po::value<double>(), "use this Lambertian order for the A*g fit instead of the fitted one")
      ("tx-power", po::value<double>(), "LED optical power [W] for gain rows without tx_power_w")
      ("noise", po::value(&default_noise)->default_value(0.0), "offset N [W] for rows without noise_w")
      ("residuals", po::value(&residuals_path),
       "write each valid row's fitted reading and residual to this CSV file "
       "(line,id,kind,rss_w,fitted_w,residual_w)")
      ("input", po::value(&input), "calibration CSV, '-' for stdin");
  po::positional_options_description pos;
  pos.add("input", 1);
  po::variables_map vm;
  if (const auto done = v2vlp::app::parse_options(argc, argv, opts, vm, kHelp, &pos)) return *done;
  if (input.empty()) {
    std::cerr << "v2vlp calibrate: no input file (see v2vlp calibrate --help)\n";
    return 2;
  }
  if (vm.count("order")) {
    given_order = vm["order"].as<double>();
    if (!(std::isfinite(*given_order) && *given_order > 0.0)) {
      std::cerr << "v2vlp calibrate: --order must be finite and > 0\n";
      return 2;
    }
  }
  if (vm.count("tx-power")) {
    default_power = vm["tx-power"].as<double>();
    if (!(std::isfinite(*default_power) && *default_power > 0.0)) {
      std::cerr << "v2vlp calibrate: --tx-power must be finite and > 0\n";
      return 2;
    }
  }
  if (!std::isfinite(default_noise)) {
    std::cerr << "v2vlp calibrate: --noise must be finite\n";
    return 2;
  }

  v2vlp::app::InputSource opened;
  if (!v2vlp::app::open_input(input, "calibrate", opened)) return 2;
  std::istream* in = opened.stream;
  const std::string& source = opened.source;

  std::optional<v2vlp::io::CsvReader> reader;
  std::size_t c_kind = 0, c_rss = 0;
  std::optional<std::size_t> c_id, c_irr, c_inc, c_dist, c_power, c_noise, c_series;
  try {
    reader.emplace(*in, source);
    std::string missing;
    for (const char* name : {"kind", "rss_w"})
      if (!reader->column(name)) missing += missing.empty() ? name : std::string(", ") + name;
    if (!missing.empty()) {
      std::cerr << "v2vlp calibrate: " << source << ":1: required column(s) missing from the header: " << missing << "\n";
      return 2;
    }
    c_kind = *reader->column("kind");
    c_rss = *reader->column("rss_w");
    c_id = reader->column("id");
    c_irr = reader->column("irradiance_deg");
    c_inc = reader->column("incidence_deg");
    c_dist = reader->column("distance_m");
    c_power = reader->column("tx_power_w");
    c_noise = reader->column("noise_w");
    c_series = reader->column("series");
  } catch (const v2vlp::io::CsvError& e) {
    std::cerr << "v2vlp calibrate: " << e.what() << "\n";
    return 2;
  }

  std::vector<v2vlp::OrderSample> order_samples;
  std::vector<v2vlp::GainSample> gain_samples;
  std::vector<Row> rows;
  std::size_t rejected = 0;
  const auto reject = [&](std::size_t line, const std::string& id, const std::string& field, const std::string& reason) {
    ++rejected;
    std::cerr << "v2vlp calibrate: " << source << ":" << line << ": ";
    if (!id.empty()) std::cerr << "row '" << id << "': ";
    if (!field.empty()) std::cerr << "field '" << field << "': ";
    std::cerr << reason << "\n";
  };

  v2vlp::io::CsvRow row;
  for (;;) {
    try {
      if (!reader->next(row)) break;
    } catch (const v2vlp::io::CsvError& e) {
      reject(e.line(), "", e.field(), e.reason());
      continue;
    }
    const std::string id = c_id ? std::string(reader->text(row, *c_id)) : std::string();
    try {
      // A field that this row's kind requires; an absent column reads as an empty field.
      const auto required = [&](std::optional<std::size_t> c, const char* name, const char* kind) {
        if (!c) throw RowError{name, std::string("required for kind ") + kind + " (column absent)"};
        return reader->finite(row, *c);
      };
      const auto angle = [&](std::optional<std::size_t> c, double deg) {
        if (!(std::abs(deg) < 90.0)) reader->fail(row, *c, "must be inside (-90, 90) deg (got " + v2vlp::io::format_double(deg) + ")");
        return v2vlp::deg_to_rad(deg);
      };
      const auto positive = [&](std::optional<std::size_t> c, double v) {
        if (!(v > 0.0)) reader->fail(row, *c, "must be > 0 (got " + v2vlp::io::format_double(v) + ")");
        return v;
      };
      const std::string kind(reader->text(row, c_kind));
      const double rss = reader->finite(row, c_rss);
      const double noise = reader->optional_finite(row, c_noise).value_or(default_noise);
      const double incidence = angle(c_inc, reader->optional_finite(row, c_inc).value_or(0.0));
      if (kind == "order") {
        v2vlp::OrderSample s;
        s.irradiance_rad = angle(c_irr, required(c_irr, "irradiance_deg", "order"));
        s.incidence_rad = incidence;
        s.rss_w = rss;
        s.noise_w = noise;
        const auto distance = reader->optional_finite(row, c_dist);
        if (distance) positive(c_dist, *distance);
        if (c_series && !reader->empty(row, *c_series)) {
          s.series = "series " + std::string(reader->text(row, *c_series));
        } else if (distance) {
          s.series = "distance " + v2vlp::io::format_double(*distance);
        }
        rows.push_back({row.line, id, Kind::order, rss, order_samples.size()});
        order_samples.push_back(s);
      } else if (kind == "gain") {
        v2vlp::GainSample s;
        s.distance_m = positive(c_dist, required(c_dist, "distance_m", "gain"));
        s.irradiance_rad = angle(c_irr, reader->optional_finite(row, c_irr).value_or(0.0));
        s.incidence_rad = incidence;
        s.rss_w = rss;
        s.noise_w = noise;
        const auto power = reader->optional_finite(row, c_power);
        if (!power && !default_power)
          throw RowError{"tx_power_w", "required for kind gain (empty or absent, and no --tx-power)"};
        s.tx_power_w = power ? positive(c_power, *power) : *default_power;
        rows.push_back({row.line, id, Kind::gain, rss, gain_samples.size()});
        gain_samples.push_back(s);
      } else {
        reader->fail(row, c_kind, "must be 'order' or 'gain' (got '" + kind + "')");
      }
    } catch (const v2vlp::io::CsvError& e) {
      reject(row.line, id, e.field(), e.reason());
    } catch (const RowError& e) {
      reject(row.line, id, e.field, e.reason);
    }
  }
  if (in->bad()) {
    std::cerr << "v2vlp calibrate: " << source << ": read error\n";
    return 2;
  }

  std::ostream& out = std::cout;
  out << "quantity,status,estimate,std_error,rms_residual_w,rms_relative_residual,samples,groups,message\n";
  v2vlp::FitResult order_fit;
  if (order_samples.empty() && given_order) {
    order_fit.estimate = *given_order;
    order_fit.message = "from --order";
    print_fit(out, "lambertian_order", "given", order_fit);
  } else {
    order_fit = v2vlp::fit_lambertian_order(order_samples);
    if (order_samples.empty()) order_fit.message = "no order rows";
    print_fit(out, "lambertian_order", v2vlp::to_string(order_fit.status), order_fit);
  }

  std::optional<double> m = given_order;
  if (!m && order_fit.status == v2vlp::FitStatus::ok) m = order_fit.estimate;
  v2vlp::FitResult gain_fit;
  if (!m) {
    gain_fit.message = "needs the Lambertian order: the order fit failed and no --order was given";
    gain_fit.fitted_w.assign(gain_samples.size(), std::numeric_limits<double>::quiet_NaN());
    print_fit(out, "rx_area_gain_m2", "skipped", gain_fit);
  } else {
    gain_fit = v2vlp::fit_area_gain(gain_samples, *m);
    if (gain_samples.empty()) gain_fit.message = "no gain rows";
    else if (gain_fit.status == v2vlp::FitStatus::ok)
      gain_fit.message = std::string("with m = ") + v2vlp::io::format_double(*m) + (given_order ? " (--order)" : " (fitted)");
    print_fit(out, "rx_area_gain_m2", v2vlp::to_string(gain_fit.status), gain_fit);
  }
  out.flush();

  if (!residuals_path.empty()) {
    std::ofstream res(residuals_path);
    if (!res) {
      std::cerr << "v2vlp calibrate: cannot write '" << residuals_path << "'\n";
      return 2;
    }
    res << "line,id,kind,rss_w,fitted_w,residual_w\n";
    for (const auto& r : rows) {
      const double fitted = r.kind == Kind::order ? order_fit.fitted_w.at(r.index) : gain_fit.fitted_w.at(r.index);
      res << r.line << "," << csv_field(r.id) << "," << (r.kind == Kind::order ? "order" : "gain") << ","
          << v2vlp::io::format_double(r.rss_w) << "," << number_or_empty(fitted) << ","
          << number_or_empty(r.rss_w - fitted) << "\n";
    }
  }
  return rejected > 0 ? 1 : 0;
}

V2VLP_COMMAND("calibrate", "fit the Lambertian order m and A*g from calibration readings (CSV)", run_calibrate);
