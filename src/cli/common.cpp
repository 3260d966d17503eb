// jointdyn/cli/common.cpp
#include "cli/common.hpp"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <iostream>
#include <map>

#include "core/error.hpp"
#include "io/data/input_file.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::cli {

namespace {
CLI::Validator number_check(bool allow_zero) {
  return CLI::Validator(
      [allow_zero](std::string& s) -> std::string {
        double v = 0.0;
        const std::string expected = allow_zero ? "a number >= 0" : "a number > 0";
        if (!CLI::detail::lexical_cast(s, v) || !std::isfinite(v)) return "expected " + expected + ", got '" + s + "'";
        if (allow_zero ? v < 0.0 : v <= 0.0) return "expected " + expected + ", got " + s;
        return std::string();
      },
      allow_zero ? "NUMBER >= 0" : "NUMBER > 0");
}
}  // namespace

const CLI::Validator kPositive = number_check(false);
const CLI::Validator kNonNegative = number_check(true);
const CLI::Validator kExistingFile = CLI::Validator(
    [](std::string& s) -> std::string {
      struct stat st {};
      if (::stat(s.c_str(), &st) != 0) return "no such file: " + s;
      if (S_ISDIR(st.st_mode)) return s + " is a folder, not a file";
      return std::string();
    },
    "FILE");

void add_common_options(CLI::App* sub, CommonArgs* a, const std::string& out_help) {
  sub->add_option("config,--config", a->config, "Joint or arm config (YAML), or a fit result from `jointdyn fit --out`")
      ->check(kExistingFile);
  const std::map<std::string, Format> fmts{{"table", Format::Table}, {"json", Format::Json}, {"csv", Format::Csv}};
  sub->add_option("--format", a->format, "Output format: table (default), json or csv")
      ->transform(choice_of(fmts));
  sub->add_option("--out", a->out, out_help);
  sub->add_flag("--print-config", a->print_config,
                "Print the effective settings with where each came from (default, file:line, cli) and exit");
  sub->add_option("--set", a->set,
                  "Override a joint parameter, KEY=VALUE (repeatable): " + model::joint_field_names_text() +
                      " or a YAML key such as resistance_ohm");
}

void add_controller_option(CLI::App* sub, CommonArgs* a) {
  sub->add_option("--controller", a->controller,
                  "Every joint's position controller (the joint key controller): p (Kp, the default), pd "
                  "(Kp + Kd s/(Tf s + 1)) or pid (Kp + Ki/s + Kd s/(Tf s + 1)); the gains are the keys "
                  "loop_gain_V_per_rad, derivative_gain_V_s_per_rad, integral_gain_V_per_rad_s, derivative_filter_s "
                  "(--set Kp=, Kd=, Ki=, Tf=). Where the loop is simulated with its amplifier (a design's task check), the "
                  "PID's integral has anti-windup: conditional integration, held while the amplifier limits and the "
                  "error pushes further into the limit. E.g. --controller pd --set Kd=0.05 --set Tf=1e-3")
      ->check(CLI::IsMember(model::controller_names()));
}

void emit(const CommonArgs& a, const std::string& text) {
  if (!a.out.empty()) io::write_file_atomic(a.out, text);
  std::cout << text;
  std::cout.flush();
}

void add_rate_options(CLI::App* sub, RateArgs* r) {
  sub->add_option("--rate", r->rate_hz,
                  "Analyse the loop as a digital one sampled at HZ (analysis.sample_rate_hz; 0 = continuous): "
                  "the plant through a zero-order hold (exact ZOH discretisation), margins exact on the unit "
                  "circle up to the Nyquist frequency pi/dt, dt = 1/HZ. E.g. --rate 1000")
      ->check(kNonNegative);
  sub->add_flag("--computation-delay", r->computation_delay,
                "With --rate: one sample of computation delay, an extra z^-1 (the output computed from a "
                "measurement is applied at the next sample; analysis.computation_delay_samples: 1)");
}

void add_coefficient_options(CLI::App* sub, CoefficientArgs* c) {
  sub->add_option("--num", c->num,
                  "Numerator coefficients, descending powers of s (or of z with --dt), e.g. \"0.1\"");
  sub->add_option("--den", c->den,
                  "Denominator coefficients, descending powers of s (or of z with --dt), e.g. \"4e-6 0.002504 0.0125 0\"");
  sub->add_option("--delay", c->delay_s, "Dead time T in seconds: G(s) e^(-sT)")->check(kNonNegative);
  sub->add_option("--dt", c->dt_s,
                  "Sample time [s]: --num/--den are a discrete G(z) in descending powers of z (python-control's "
                  "TransferFunction(num, den, dt)); margins on |z| = 1, frequencies in rad/s up to pi/dt. "
                  "E.g. --num \"0.0484 0.0468\" --den \"1 -1.905 0.905\" --dt 0.1")
      ->check(kPositive);
  add_rate_options(sub, &c->rate);
}

io::ModelConfig load_with_overrides(const CommonArgs& a) {
  io::ModelConfig cfg = pipeline::load_with_overrides(a.config, a.set, a.controller);
  for (const auto& w : cfg.warnings) std::cerr << "warning: " << w << "\n";  // implausible drive keys (issue 22)
  return cfg;
}

std::vector<System> systems_from(const CommonArgs& a, const CoefficientArgs& c, const std::string& joint,
                                 io::ModelConfig* cfg_out) {
  if (c.given() && !a.config.empty()) throw InputError("", "give either CONFIG or --num/--den, not both");
  std::vector<System> out;
  if (c.given()) {
    if (c.num.empty() || c.den.empty()) throw InputError("", "--num and --den go together (descending powers of s)");
    System s;
    s.name = "G";
    s.tf.num = io::parse_coefficients(c.num, "--num");
    s.tf.den = io::parse_coefficients(c.den, "--den");
    s.tf.delay_s = c.delay_s;
    if (degree(s.tf.den) < 0) throw InputError("--den", "the denominator is zero");
    if (c.dt_s > 0.0 && c.delay_s > 0.0)
      throw InputError("--delay", "--delay is a continuous dead time; with --dt write a delay of k samples as "
                                  "z^-k (append k zeros to --den)");
    if (c.dt_s > 0.0 && c.rate.rate_hz >= 0.0)
      throw InputError("--rate", "--dt already gives a discrete G(z); --rate samples a continuous G(s): give one");
    if (c.dt_s > 0.0 && c.rate.computation_delay)
      throw InputError("--computation-delay", "with --dt write the delay as z^-1 (append a 0 to --den)");
    s.tf.dt_s = c.dt_s;
    if (degree(s.tf.num) < 0) throw InputError("--num", "the numerator is zero");
    if (degree(s.tf.num) > degree(s.tf.den))
      throw InputError("--num", "improper transfer function: numerator degree " + std::to_string(degree(s.tf.num)) +
                                    " > denominator degree " + std::to_string(degree(s.tf.den)));
    if (c.rate.rate_hz > 0.0) {
      // A continuous G(s) sampled at --rate (ZOH), its delay a whole number of samples.
      io::ModelConfig tmp;
      tmp.analysis.delay_s = c.delay_s;
      apply_rate_args(c.rate, &tmp);
      s.tf.delay_s = 0.0;
      s.tf = analysis::sampled_loop(s.tf, tmp.analysis);
    } else if (c.rate.computation_delay) {
      throw InputError("--computation-delay", "a computation delay needs a digital loop: give --rate HZ");
    }
    out.push_back(s);
    if (cfg_out) {
      if (c.rate.rate_hz > 0.0) apply_rate_args(c.rate, cfg_out);
      if (c.dt_s > 0.0) cfg_out->sources.set("dt_s", io::format_double(c.dt_s), "cli (--dt)");
      cfg_out->sources.set("num", c.num, "cli (--num)");
      cfg_out->sources.set("den", c.den, "cli (--den)");
      cfg_out->sources.set("delay_s", io::format_double(c.delay_s), c.delay_s ? "cli (--delay)" : "default");
    }
    return out;
  }
  if (a.config.empty())
    throw InputError("", "no system given: pass a CONFIG file (e.g. configs/paper_joint1.yaml) or --num/--den");
  io::ModelConfig cfg = load_with_overrides(a);
  if (c.dt_s > 0.0)
    throw InputError("--dt", "--dt goes with --num/--den (z-domain coefficients); a joint config is sampled with "
                             "--rate HZ");
  if (c.delay_s > 0.0) {
    cfg.analysis.delay_s = c.delay_s;
    cfg.sources.set("analysis.delay_s", io::format_double(c.delay_s), "cli (--delay)");
  }
  apply_rate_args(c.rate, &cfg);
  std::vector<size_t> idx;
  if (!joint.empty()) idx.push_back(cfg.joint_index(joint));
  else
    for (size_t j = 0; j < cfg.joints.size(); ++j) idx.push_back(j);
  for (size_t j : idx) {
    System s;
    s.name = cfg.joints[j].name;
    s.joint = cfg.joints[j];
    s.tf = analysis::open_loop({cfg.joints[j], cfg.analysis});
    out.push_back(s);
  }
  if (cfg_out) *cfg_out = std::move(cfg);
  return out;
}

namespace {
std::string poly_text(const Poly& p, const char* var) {
  const Poly q = trim(p);
  const int n = static_cast<int>(q.size()) - 1;
  std::string s;
  for (int i = 0; i <= n; ++i) {
    const double c = q[static_cast<size_t>(i)];
    if (c == 0.0 && n > 0) continue;
    const int pw = n - i;
    std::string term = io::format_number(std::abs(c), 6);
    if (pw >= 1) term += std::string(" ") + var + (pw == 1 ? std::string() : "^" + std::to_string(pw));
    if (s.empty()) s = (c < 0 ? "-" : "") + term;
    else s += (c < 0 ? " - " : " + ") + term;
  }
  return s.empty() ? "0" : s;
}
}  // namespace

std::string format_tf(const model::TransferFunction& g) {
  const char* var = g.discrete() ? "z" : "s";
  std::string s = "(" + poly_text(g.num, var) + ") / (" + poly_text(g.den, var) + ")";
  if (g.delay_s != 0.0) s += " e^(-" + io::format_number(g.delay_s, 6) + " s)";
  if (g.discrete()) s += ", dt = " + io::format_number(g.dt_s, 6) + " s";
  return s;
}

io::Json poly_json(const Poly& p) {
  io::Json a = io::Json::array();
  for (double c : p) a.push_back(c);
  return a;
}

std::string plot_option_help(const std::string& what) {
  return "Draw " + what + " to this SVG (gnuplot, or the program in $JOINTDYN_GNUPLOT; *.txt: a text plot for a "
         "terminal or a CI log). When it cannot be drawn (gnuplot missing or failing) the run fails with exit 1 and "
         "writes none of its output files";
}

}  // namespace jointdyn::cli

namespace jointdyn::cli {
void add_analysis_options(CLI::App* sub, AnalysisArgs* a) {
  sub->add_option("--band", a->band,
                  "Report only crossings with LO <= w <= HI rad/s, e.g. 1e-2:1e5 (what a Bode plot from 0.01 "
                  "rad/s shows; gives the paper's '-' for B = 10)");
  sub->add_option("--peak", a->peak,
                  "Peak-gain definition: paper (|G| at w_lo = 1e-20 rad/s, the paper's number), kv (velocity "
                  "constant lim s G), band (max |G| over [w_lo, w_hi])")
      ->check(CLI::IsMember({"paper", "kv", "band"}));
  sub->add_option("--peak-w-lo", a->peak_w_lo, "w_lo for --peak paper/band [rad/s]")->check(kPositive);
  sub->add_option("--peak-w-hi", a->peak_w_hi, "w_hi for --peak band [rad/s]")->check(kPositive);
  sub->add_option("--min-gm", a->min_gm_dB, "Engineering verdict: required gain margin [dB] (default 6)");
  sub->add_option("--min-pm", a->min_pm_deg, "Engineering verdict: required phase margin [deg] (default 45)");
}

//! A CSV file where the config stands (`jointdyn fit RECORD.csv`): a record, as --data takes it.
//! Told by its name (.csv, .tsv, .txt) or, for any other name, by a first line with a comma or
//! tab and no YAML "key:".
bool looks_like_record(const std::string& path) {
  auto ends = [&](const char* ext) {
    const std::string e(ext);
    if (path.size() < e.size()) return false;
    std::string tail = path.substr(path.size() - e.size());
    for (char& ch : tail) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return tail == e;
  };
  if (ends(".csv") || ends(".tsv") || ends(".txt")) return true;
  if (ends(".yaml") || ends(".yml")) return false;
  // Not a regular file (/dev/zero, a FIFO): not a record; the config reader then says what it is.
  if (!io::regular_file_problem(path).empty()) return false;
  std::ifstream f(path);
  std::string line;
  while (std::getline(f, line) && line.find_first_not_of(" \t\r") == std::string::npos) {}
  return (line.find(',') != std::string::npos || line.find('\t') != std::string::npos) &&
         line.find(':') == std::string::npos && line.rfind('#', 0) != 0;
}

}  // namespace jointdyn::cli
