// jointdyn/python/jointdyn_module.cpp: the Python module (pybind11, included only under src/python/;
// arm() in arm_module.cpp). Each function calls the library functions the matching CLI command calls and returns the
// CLI's JSON (--format json) as a dict: the same keys and values ("inf"/"-inf" strings and None
// for NaN, as the CLI writes them); simulate returns the CSV's columns as numpy arrays.
// Bad input raises ValueError with the CLI's message (jointdyn::InputError); an unknown keyword
// raises TypeError naming it, with a did-you-mean.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "analysis/frequency_response.hpp"
#include "analysis/loop_report.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "design/optimize.hpp"
#include "identify/excitation.hpp"
#include "identify/fit_request.hpp"
#include "io/config/design_config.hpp"
#include "io/config/fit_config.hpp"
#include "io/writers/fit_writer.hpp"
#include "io/writers/loop_json.hpp"
#include "io/config/model_config.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "io/config/arm_config.hpp"
#include "pipeline/arm_margins.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/design_prep.hpp"
#include "pipeline/fit_prep.hpp"
#include "pipeline/report.hpp"
#include "pipeline/design_json.hpp"
#include "python/module_common.hpp"

namespace jointdyn::python {
namespace {

//! A 1-D array of finite numbers; ValueError naming the field (and the sample) otherwise.
std::vector<double> samples(const std::string& field, const py::object& obj, long expected = -1) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  } catch (const py::error_already_set&) {
  }
  if (!a) throw InputError(field, "expected a 1-D array of numbers");
  if (a.ndim() != 1) throw InputError(field, "expected a 1-D array, got " + std::to_string(a.ndim()) + " dimensions");
  const long n = static_cast<long>(a.shape(0));
  if (expected >= 0 && n != expected)
    throw InputError(field, "has " + std::to_string(n) + " samples, t has " + std::to_string(expected) +
                                "; every channel needs one value per time");
  std::vector<double> v(a.data(), a.data() + n);
  for (size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw InputError(field + "[" + std::to_string(k) + "]", "value " + num_text(v[k]) + " is not a finite number");
  return v;
}

Poly coefficients(const std::string& field, const py::object& obj) {
  if (py::isinstance<py::str>(obj)) return io::parse_coefficients(py::cast<std::string>(obj), field);
  return samples(field, obj);
}

// --- margins ------------------------------------------------------------------------------------

void apply_analysis(const Options& o, io::AnalysisSettings* an) {
  std::pair<double, double> band;
  if (o.get("band", &band)) {
    if (!(band.first >= 0.0) || !(band.second > band.first))
      throw InputError("band", "expected (LO, HI) in rad/s with 0 <= LO < HI, e.g. (1e-2, 1e5)");
    an->margins.band_lo_rad_s = band.first;
    an->margins.band_hi_rad_s = band.second;
  }
  std::string peak;
  if (o.get("peak", &peak) && !analysis::parse_peak_definition(peak, &an->peak.definition))
    throw InputError("peak", "unknown peak definition '" + peak + "'; use paper, kv or band");
  o.get("peak_w_lo", &an->peak.w_lo_rad_s);
  o.get("peak_w_hi", &an->peak.w_hi_rad_s);
  o.get("min_gm", &an->min_gm_dB);
  o.get("min_pm", &an->min_pm_deg);
  std::string err;
  if (!an->peak.IsValid(&err)) throw InputError("peak_w_lo/peak_w_hi", err);
}

// A rigid-body arm config: `jointdyn margins ARM_CONFIG` (pipeline/arm_margins.hpp), the keywords as its flags.
py::object arm_margins(const std::string& config, double delay_s, double dt_s, const Options& o) {
  pipeline::ArmMarginsRequest q;
  q.config = config;
  q.delay_s = delay_s;
  double rate_hz = 0.0;
  if (o.get("rate", &rate_hz)) q.rate.rate_hz = rate_hz;  // as --rate, to the last digit
  else if (dt_s > 0.0) q.rate.rate_hz = 1.0 / dt_s;       // as `--rate 1/dt`
  o.get("computation_delay", &q.rate.computation_delay);
  o.get("joint", &q.joint);
  if (o.has("set")) q.set = set_texts(o.raw("set"));
  o.get("controller", &q.controller);
  std::pair<double, double> band;
  if (o.get("band", &band)) q.analysis.band = num_text(band.first) + ":" + num_text(band.second);
  o.get("peak", &q.analysis.peak);
  o.get("peak_w_lo", &q.analysis.peak_w_lo);
  o.get("peak_w_hi", &q.analysis.peak_w_hi);
  o.get("min_gm", &q.analysis.min_gm_dB);
  o.get("min_pm", &q.analysis.min_pm_deg);
  pipeline::ArmMarginsRun run;
  {
    py::gil_scoped_release unlocked;
    run = pipeline::run_arm_margins(q);
  }
  return to_python(pipeline::arm_margins_json(run));
}

py::object margins(const py::object& num, const py::object& den, double delay_s, const py::object& dt,
                   const py::kwargs& kw) {
  const Options o("margins", kw,
                  {"joint", "band", "peak", "peak_w_lo", "peak_w_hi", "min_gm", "min_pm", "computation_delay", "set",
                   "controller", "rate"});
  if (!(delay_s >= 0.0) || !std::isfinite(delay_s)) throw InputError("delay", "the dead time should be >= 0 s");
  double dt_s = 0.0;  // dt=None: continuous
  if (!dt.is_none()) {
    dt_s = py::cast<double>(dt);
    if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw InputError("dt", "the sample time should be > 0 s (or None)");
  }
  double rate_hz = 0.0;  // rate= [Hz], as design's and the CLI's --rate: the same loop as dt = 1 / rate
  if (o.get("rate", &rate_hz)) {
    if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) throw InputError("--rate", "the loop rate should be > 0 Hz");
    if (dt_s > 0.0) throw InputError("--rate", "give rate= or dt=, not both");
    dt_s = 1.0 / rate_hz;
  }
  bool computation_delay = false;
  o.get("computation_delay", &computation_delay);
  if (computation_delay && dt_s == 0.0) throw InputError("computation_delay", "needs a digital loop: give dt");
  io::ModelConfig cfg;
  std::vector<std::pair<std::string, model::TransferFunction>> systems;
  bool from_joint = false;
  std::string source = "--num/--den";
  if (py::isinstance<py::str>(num) && den.is_none()) {  // a config, as `jointdyn margins CONFIG`
    source = py::cast<std::string>(num);
    if (io::is_rigid_body_arm_config(source)) return arm_margins(source, delay_s, dt_s, o);
    std::string controller;
    o.get("controller", &controller);
    cfg = pipeline::load_with_overrides(source, o.has("set") ? set_texts(o.raw("set")) : std::vector<std::string>{},
                                        controller);
    if (delay_s > 0.0) cfg.analysis.delay_s = delay_s;
    if (dt_s > 0.0) cfg.analysis.sample_rate_hz = rate_hz > 0.0 ? rate_hz : 1.0 / dt_s;  // as `--rate 1/dt`
    if (computation_delay) cfg.analysis.computation_delay_samples = 1;
    analysis::check_sampling(cfg.analysis, "delay");
    from_joint = true;
    std::string joint;
    const bool one = o.get("joint", &joint);
    for (size_t j = 0; j < cfg.joints.size(); ++j)
      if (!one || j == cfg.joint_index(joint)) systems.emplace_back(cfg.joints[j].name, analysis::open_loop({cfg.joints[j], cfg.analysis}));
  } else {
    if (den.is_none()) throw InputError("den", "num and den go together (descending powers of s)");
    for (const char* k : {"joint", "set", "controller"})
      if (o.has(k)) throw InputError(k, "applies to a config, not to num/den");
    model::TransferFunction g;
    g.num = coefficients("num", num);
    g.den = coefficients("den", den);
    g.delay_s = delay_s;
    g.dt_s = dt_s;  // dt given: num/den in descending powers of z, as TransferFunction(num, den, dt)
    if (dt_s > 0.0 && delay_s > 0.0)
      throw InputError("delay", "a discrete G(z) takes its delay as powers of z (append zeros to den)");
    if (computation_delay) g.den.push_back(0.0);  // z^-1
    if (degree(g.den) < 0) throw InputError("den", "the denominator is zero");
    if (degree(g.num) < 0) throw InputError("num", "the numerator is zero");
    if (degree(g.num) > degree(g.den))
      throw InputError("num", "improper transfer function: numerator degree " + std::to_string(degree(g.num)) +
                                  " > denominator degree " + std::to_string(degree(g.den)));
    cfg.analysis.delay_s = delay_s;
    systems.emplace_back("G", g);
  }
  apply_analysis(o, &cfg.analysis);
  Json arr = Json::array();
  for (const auto& [name, g] : systems)
    arr.push_back(io::loop_json(name, g, from_joint,
                                analysis::analyze(g, cfg.analysis.margins, cfg.analysis.peak), cfg.analysis));
  Json j = arr.size() == 1 ? arr[0] : Json{{"joints", arr}};
  j["source"] = source;
  j["units"] = "SI";  // as `jointdyn margins --format json` says: JSON is SI whatever --units is
  j["warnings"] = cfg.warnings;  // as the CLI's: the config's notes
  return to_python(j);
}

// --- fit ----------------------------------------------------------------------------------------

//! fix={"R": 2.5} / initial={...} as the CLI's NAME=VALUE texts (the same parser, checks and messages).
std::vector<std::string> assignments(const Options& o, const std::string& key) {
  std::vector<std::string> out;
  std::map<std::string, double> m;
  if (o.get(key, &m))
    for (const auto& [name, v] : m) out.push_back(name + "=" + num_text(v));
  return out;
}

//! The keywords as the CLI's flags (pipeline::FitSettings), applied to a default fit config by the
//! function `jointdyn fit` uses; what only Python has (max_iterations, noise levels) on top.
io::FitConfig fit_config(const Options& o) {
  pipeline::FitSettings f;
  f.fix = assignments(o, "fix");
  f.initial = assignments(o, "initial");
  std::map<std::string, std::pair<std::optional<double>, std::optional<double>>> bounds;
  if (o.get("bounds", &bounds))
    for (const auto& [name, b] : bounds)
      f.bound.push_back(name + "=" + (b.first ? num_text(*b.first) : "") + ":" + (b.second ? num_text(*b.second) : ""));
  o.get("untie_ke", &f.untie_ke);
  o.get("estimate_x0", &f.estimate_x0);
  o.get("estimate_offsets", &f.estimate_offsets);
  o.get("remove_mean", &f.remove_mean);
  o.get("loss", &f.loss);
  if (o.get("loss_scale", &f.loss_scale) && !(f.loss_scale > 0.0))
    throw InputError("loss_scale", "expected a number > 0, got " + num_text(f.loss_scale));
  int starts = -1;
  if (o.get("starts", &starts) && starts < 1) throw InputError("starts", "expected a whole number >= 1");
  f.starts = starts;
  unsigned seed = 0;
  if (o.get("seed", &seed)) f.seed = seed;
  if (o.get("gear_ratio", &f.gear_ratio) && !(f.gear_ratio > 0.0))
    throw InputError("gear_ratio", "expected a number > 0, got " + num_text(f.gear_ratio));
  io::FitConfig cfg = io::load_fit_config("");
  pipeline::apply_fit_settings(f, &cfg);
  o.get("max_iterations", &cfg.options.max_iterations);
  o.get("position_noise", &cfg.position_noise_rad);
  o.get("velocity_noise", &cfg.velocity_noise_rad_s);
  o.get("current_noise", &cfg.current_noise_A);
  cfg.options.verbose = false;
  std::string err;
  if (!cfg.options.IsValid(&err)) throw InputError("fit options", err);
  return cfg;
}

// The checks io::to_measurement makes on a CSV, with the array's name and index as the place.
void check_record(const identify::Measurement& m) {
  if (m.size() < 3)
    throw InputError("t", "only " + std::to_string(m.size()) + " sample(s); a fit needs a record of at least 3 samples");
  if (!m.has_position() && !m.has_velocity() && !m.has_current())
    throw InputError("", "no output: give at least one of position, velocity, current");
  for (size_t k = 1; k < m.size(); ++k)
    if (!(m.t_s[k] > m.t_s[k - 1]))
      throw InputError("t[" + std::to_string(k) + "]", std::string(m.t_s[k] == m.t_s[k - 1] ? "duplicate time" : "time goes backwards") +
                                                           ": " + io::format_double(m.t_s[k]) + " after " +
                                                           io::format_double(m.t_s[k - 1]) + "; time must be strictly increasing");
  bool all_zero = true;
  for (double v : m.voltage_V) all_zero = all_zero && v == 0.0;
  if (all_zero)
    throw InputError("voltage", "is 0 in every sample: a constant zero input does not excite the joint; use a step, "
                                "PRBS or chirp record");
}

void remove_mean(std::vector<double>* v) {  // as io::to_measurement's data.remove_mean
  if (v->empty()) return;
  double mean = 0;
  for (double x : *v) mean += x;
  mean /= static_cast<double>(v->size());
  for (double& x : *v) x -= mean;
}

py::object fit(const py::object& t, const py::object& voltage, const py::object& position, const py::object& velocity,
               const py::object& current, const py::kwargs& kw) {
  const Options o("fit", kw, {"fix", "initial", "bounds", "untie_ke", "estimate_x0", "estimate_offsets", "remove_mean",
                              "loss", "loss_scale", "starts", "seed", "gear_ratio", "max_iterations", "position_noise",
                              "velocity_noise", "current_noise", "name", "source"});
  identify::Measurement m;
  m.source = "arrays";
  o.get("source", &m.source);
  m.t_s = samples("t", t);
  const long n = static_cast<long>(m.t_s.size());
  m.voltage_V = samples("voltage", voltage, n);
  if (!position.is_none()) m.position_rad = samples("position", position, n);
  if (!velocity.is_none()) m.velocity_rad_s = samples("velocity", velocity, n);
  if (!current.is_none()) m.current_A = samples("current", current, n);
  check_record(m);
  bool demean = false;
  if (o.get("remove_mean", &demean) && demean) {
    remove_mean(&m.voltage_V);
    remove_mean(&m.velocity_rad_s);
    remove_mean(&m.current_A);
  }
  const io::FitConfig cfg = fit_config(o);
  io::FitContext ctx;
  o.get("name", &ctx.joint_name);
  ctx.data_files = {m.source};
  std::vector<identify::Measurement> records;
  records.push_back(std::move(m));
  const pipeline::PreparedFit p = pipeline::prepare_fit_records(cfg, std::move(records), ctx);
  std::string err;
  if (!p.request.IsValid(&err)) throw InputError("fit", err);
  identify::FitResult r;
  {
    py::gil_scoped_release unlocked;
    r = pipeline::run_fit(p);
  }
  return to_python(Json::parse(io::fit_report(r, p.context, io::ReportFormat::Json)));
}

// --- design -------------------------------------------------------------------------------------

std::vector<std::string> vary_texts(const py::object& vary) {
  std::vector<std::string> out;
  if (py::isinstance<py::str>(vary)) return {py::cast<std::string>(vary)};
  if (py::isinstance<py::dict>(vary)) {  // {"B": (1e-5, 10)} a log box, {"n": [5, 10, 20]} the values
    for (auto item : py::cast<py::dict>(vary)) {
      const std::string name = py::cast<std::string>(item.first);
      if (py::isinstance<py::tuple>(item.second) && py::len(item.second) == 2) {
        const auto b = py::cast<std::pair<double, double>>(item.second);
        out.push_back(name + "=" + num_text(b.first) + ":" + num_text(b.second));
      } else {
        std::string v;
        for (double x : py::cast<std::vector<double>>(item.second)) v += (v.empty() ? "" : ",") + num_text(x);
        out.push_back(name + "=" + v);
      }
    }
    return out;
  }
  return py::cast<std::vector<std::string>>(vary);  // ["B=1e-5:10", "n=1:100"], as --vary
}

py::object design(const std::string& config, const py::kwargs& kw) {
  const Options o("design", kw, {"model", "joint", "preset", "vary", "objective", "min_gm", "min_pm", "min_peak",
                                 "global_algorithm", "local_algorithm", "seed", "global_evals", "local_evals",
                                 "verify_grid", "robust", "range", "rate", "computation_delay", "set",
                                 "check_points", "move", "profile", "trajectory", "q", "voltage_headroom",
                                 "tracking_tolerance", "feedforward"});
  // The keywords as `jointdyn design`'s flags, through the same preparation and run.
  pipeline::DesignSettingsArgs d;
  d.config = config;
  o.get("model", &d.model);
  o.get("joint", &d.joint);
  o.get("preset", &d.preset);
  if (o.has("vary")) d.vary = vary_texts(o.raw("vary"));
  if (o.has("range")) d.ranges = vary_texts(o.raw("range"));
  if (o.has("set")) d.set = set_texts(o.raw("set"));
  o.get("objective", &d.objective);
  o.get("min_gm", &d.analysis.min_gm_dB);
  o.get("min_pm", &d.analysis.min_pm_deg);
  o.get("min_peak", &d.min_peak_dB);
  o.get("global_algorithm", &d.global);
  o.get("local_algorithm", &d.local);
  unsigned seed = 0;
  if (o.get("seed", &seed)) d.seed = seed;
  o.get("global_evals", &d.global_evals);
  o.get("local_evals", &d.local_evals);
  o.get("verify_grid", &d.verify_grid);
  o.get("robust", &d.robust);
  o.get("check_points", &d.check_points);
  if (o.get("rate", &d.rate.rate_hz) && !(d.rate.rate_hz >= 0.0))
    throw InputError("rate", "expected a number >= 0 [Hz], got " + num_text(d.rate.rate_hz));
  o.get("computation_delay", &d.rate.computation_delay);
  for (const auto& [name, v] : {std::pair<const char*, int>{"global_evals", d.global_evals},
                                {"local_evals", d.local_evals}, {"verify_grid", d.verify_grid},
                                {"check_points", d.check_points}})
    if (o.has(name) && v < 0) throw InputError(name, "expected a whole number >= 0");
  // The task of the drive check (`--move`, `--trajectory`, `--voltage-headroom`, `--tracking-tolerance`).
  if (o.has("move")) d.drive.task.moves = texts(o.raw("move"));
  o.get("profile", &d.drive.task.profile);
  o.get("trajectory", &d.drive.task.trajectory);
  o.get("q", &d.drive.task.q0_rad);
  o.get("voltage_headroom", &d.drive.search.voltage_headroom);
  o.get("tracking_tolerance", &d.tracking_tolerance_pct);
  o.get("feedforward", &d.drive.feedforward);
  const pipeline::DesignInputs in = pipeline::design_inputs(d);
  pipeline::DesignOutcome out;
  {
    py::gil_scoped_release unlocked;
    out = pipeline::run_design(in);
  }
  return to_python(out.json);
}

// --- report -------------------------------------------------------------------------------------

py::object report(const std::string& config, const py::kwargs& kw) {
  const Options o("report", kw, {"data", "out", "preset", "vary", "set"});
  pipeline::ReportRequest q;
  q.config = config;
  if (o.has("data")) {
    const py::object d = o.raw("data");
    q.data = py::isinstance<py::str>(d) ? std::vector<std::string>{py::cast<std::string>(d)}
                                        : py::cast<std::vector<std::string>>(d);
  }
  o.get("preset", &q.preset);
  if (o.has("vary")) q.vary = vary_texts(o.raw("vary"));
  if (o.has("set")) q.set = set_texts(o.raw("set"));
  std::string out;
  o.get("out", &out);
  q.command_line = "jointdyn.report(" + config + ")";
  q.version = "jointdyn (Python)";
  pipeline::ReportRun run;
  {
    py::gil_scoped_release unlocked;
    run = pipeline::run_report(q);
  }
  if (!out.empty()) io::write_file_atomic(out, run.html);
  return to_python(pipeline::report_json(run, out));
}

// --- simulate -----------------------------------------------------------------------------------

py::array_t<double> to_array(const std::vector<double>& v) { return py::array_t<double>(v.size(), v.data()); }

py::dict simulate_frf(const model::JointParams& p, const Options& o, unsigned seed) {
  double f0 = 0.1, f1 = 50.0, noise_db = 0, noise_phase = 0;
  int points = 60;
  std::string output = "position";
  o.get("f0", &f0), o.get("f1", &f1), o.get("points", &points), o.get("frf_output", &output);
  o.get("noise_db", &noise_db), o.get("noise_phase", &noise_phase);
  if (!(f0 > 0 && f1 > f0)) throw InputError("f0/f1", "need 0 < f0 < f1 (Hz)");
  if (points < 3) throw InputError("points", "need at least 3 frequencies");
  if (output != "position" && output != "velocity" && output != "current")
    throw InputError("frf_output", "unknown output '" + output + "'; use position, velocity or current");
  const model::Lumped<double> m = model::lump(p);
  const model::TransferFunction g = output == "velocity" ? model::voltage_to_velocity(m)
                                    : output == "current" ? model::voltage_to_current(m)
                                                          : model::voltage_to_position(m);
  const auto fr = analysis::frequency_response(
      g, analysis::log_grid(f0 * units::kRadPerSecPerHz, f1 * units::kRadPerSecPerHz, points));
  std::mt19937_64 rng(seed);  // the CLI's noise: magnitude then phase, point by point
  std::normal_distribution<double> gn(0.0, 1.0);
  std::vector<double> f, mag, ph;
  for (const auto& pt : fr) {
    f.push_back(pt.w_rad_s / units::kRadPerSecPerHz);
    mag.push_back(pt.magnitude_dB + noise_db * gn(rng));
    ph.push_back(pt.phase_deg + noise_phase * gn(rng));
  }
  py::dict d;
  d["frequency_hz"] = to_array(f), d["magnitude_db"] = to_array(mag), d["phase_deg"] = to_array(ph);
  return d;
}

py::dict simulate(const std::string& config, const std::string& input, const py::kwargs& kw) {
  const Options o("simulate", kw, {"joint", "duration", "dt", "amplitude", "offset", "step_time", "bit", "order", "f0",
                                   "f1", "points", "frf_output", "noise_position", "noise_velocity", "noise_current",
                                   "noise_db", "noise_phase", "quantize", "seed", "channels"});
  const io::ModelConfig cfg = io::load_model_config(config);
  std::string joint;
  if (!o.get("joint", &joint) && cfg.joints.size() > 1)
    throw InputError(config, "an arm has several joints; pick one with joint= (" + cfg.joints[0].name + ", ...)");
  const model::JointParams p = cfg.joints[joint.empty() ? 0 : cfg.joint_index(joint)];
  long seed = 1;
  o.get("seed", &seed);
  if (input == "frf") return simulate_frf(p, o, static_cast<unsigned>(seed));
  identify::ExcitationOptions e;
  if (!identify::parse_input_kind(input, &e.kind)) throw InputError("input", "unknown input '" + input + "'; use step, prbs, chirp or frf");
  e.duration_s = 1.0, e.dt_s = 1e-4, e.amplitude_V = 1.0, e.offset_V = 0.0, e.step_time_s = 0.0;  // the CLI's defaults
  e.prbs_bit_s = 0.01, e.prbs_order = 10, e.chirp_f0_hz = 0.1, e.chirp_f1_hz = 50.0;
  o.get("duration", &e.duration_s), o.get("dt", &e.dt_s), o.get("amplitude", &e.amplitude_V);
  o.get("offset", &e.offset_V), o.get("step_time", &e.step_time_s), o.get("bit", &e.prbs_bit_s);
  o.get("order", &e.prbs_order), o.get("f0", &e.chirp_f0_hz), o.get("f1", &e.chirp_f1_hz);
  std::string err;
  if (!e.IsValid(&err)) throw InputError("input " + input, err);
  identify::SensorOptions s;
  o.get("noise_position", &s.position_noise_rad), o.get("noise_velocity", &s.velocity_noise_rad_s);
  o.get("noise_current", &s.current_noise_A), o.get("quantize", &s.counts_per_rev);
  s.seed = static_cast<unsigned>(seed);
  std::vector<std::string> channels{"position", "current"};
  if (o.has("channels"))
    channels = py::isinstance<py::str>(o.raw("channels")) ? io::split(py::cast<std::string>(o.raw("channels")), ',')
                                                          : py::cast<std::vector<std::string>>(o.raw("channels"));
  s.position = s.velocity = s.current = false;
  for (const auto& ch : channels) {
    if (ch == "position") s.position = true;
    else if (ch == "velocity") s.velocity = true;
    else if (ch == "current") s.current = true;
    else throw InputError("channels", "unknown channel '" + ch + "'; use position, velocity, current");
  }
  if (!s.position && !s.velocity && !s.current) throw InputError("channels", "give at least one channel");
  const std::vector<double> t = identify::time_grid(e.duration_s, e.dt_s);
  const std::vector<double> V = identify::excitation(t, e);
  const identify::Measurement m = identify::synthesize(p, t, V, s);
  py::dict d;
  d["time_s"] = to_array(t), d["voltage_V"] = to_array(V);
  if (s.position) d["position_rad"] = to_array(m.position_rad);
  if (s.velocity) d["velocity_rad_s"] = to_array(m.velocity_rad_s);
  if (s.current) d["current_A"] = to_array(m.current_A);
  return d;
}

}  // namespace
}  // namespace jointdyn::python

PYBIND11_MODULE(_jointdyn, m) {
  using namespace jointdyn::python;
  m.doc() = "jointdyn: margins, fit, design and simulate of DC-motor robot joints (the CLI's JSON as dicts)";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const jointdyn::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("margins", &margins, py::arg("num"), py::arg("den") = py::none(), py::arg("delay") = 0.0,
        py::arg("dt") = py::none(),
        "margins(num, den, delay=0.0, dt=None, **options) -> dict: `jointdyn margins --num --den --delay "
        "--format json`; with dt, num/den are z-domain coefficients (descending powers of z) of a loop sampled "
        "every dt s, as `--dt` and python-control's TransferFunction(num, den, dt). margins(CONFIG, joint=..., "
        "dt=...) as `jointdyn margins CONFIG --rate 1/dt` (the joint's loop Kp G through a ZOH); on a rigid-body arm "
        "config (arm.dh / arm.urdf) per joint the worst GM and PM over the workspace with their poses, as `jointdyn "
        "margins ARM_CONFIG`. Options: joint, band=(lo, hi), peak, peak_w_lo, peak_w_hi, min_gm, min_pm, "
        "computation_delay (bool, needs dt), set ({\"Kp\": 250} or [\"joint2.gear_ratio=80\"]), controller (p|pd|pid).");
  m.def("fit", &fit, py::arg("t"), py::arg("voltage"), py::arg("position") = py::none(),
        py::arg("velocity") = py::none(), py::arg("current") = py::none(),
        "fit(t, voltage, position=None, velocity=None, current=None, **options) -> dict: `jointdyn fit --format "
        "json` of one record. Options: fix, initial ({name: value}), bounds ({name: (lo, hi)}), untie_ke, "
        "estimate_x0, estimate_offsets, remove_mean, loss, loss_scale, starts, seed, gear_ratio, max_iterations, "
        "position_noise, velocity_noise, current_noise, name, source.");
  m.def("design", &design, py::arg("config"),
        "design(config, **options) -> dict: `jointdyn design CONFIG --format json`. Options: model, joint, preset, "
        "vary (\"B=1e-5:10\", a list of those, or {\"B\": (lo, hi), \"n\": [5, 10]}), objective, min_gm, min_pm, "
        "min_peak, global_algorithm, local_algorithm, seed, global_evals, local_evals, verify_grid, robust "
        "(\"workspace\", \"fit:2\"), range (as vary), rate [Hz], computation_delay, set ({\"Jm\": 2e-4} or "
        "[\"Jm=2e-4\"]), check_points; on a rigid-body arm with drive data the task: move ([\"joint2=1:1\"]), profile, "
        "trajectory (a CSV), q (the start), voltage_headroom, tracking_tolerance [% of the move]. The same preparation "
        "and refusals as the CLI (pipeline::design_inputs).");
  m.def("arm", &arm, py::arg("config"),
        "arm(config, **options) -> dict: `jointdyn arm CONFIG --format json`. Options: q, qd, qdd (the dynamics at a "
        "state); workspace=True (grid, evaluations, budget); simulate=True (step, move, profile, trajectory, duration, "
        "gravity, sample_rate, dt, loop_gain); gear_range=True (move, profile, trajectory, holding, voltage_headroom); "
        "set ([\"joint2.gear_ratio=80\"] or {\"joint2.gear_ratio\": 80}) in every mode, as --set.");
  m.def("fit_arm", &fit_arm, py::arg("config"), py::arg("data"),
        "fit_arm(config, data, cutoff_hz=None, out=None) -> dict: `jointdyn fit ARM_CONFIG --data LOG.csv --format "
        "json` (a rigid-body arm config; data: one log or a list, fitted together): the base parameters with sigma "
        "and verdicts, the consistent set, per joint the residuals; out= writes the JSON validate_arm reads.");
  m.def("validate_arm", &validate_arm, py::arg("identified"), py::arg("data"),
        "validate_arm(identified, data) -> dict: `jointdyn validate IDENTIFIED.json --data OTHER.csv --format json`: "
        "per record and joint fit_pct, rms_error_Nm, max_error_Nm on logs not used to fit.");
  m.def("excite", &excite, py::arg("config"),
        "excite(config, **options) -> dict: `jointdyn excite ARM_CONFIG --format json`, the exciting Fourier-series "
        "trajectory of least condition number. Options: duration [s], harmonics, base_frequency [Hz], max_velocity "
        "[rad/s], max_acceleration [rad/s^2], rate [rows/s], evals, seed, out (the CSV a controller plays).");
  m.def("report", &report, py::arg("config") = "",
        "report(config='', **options) -> dict: `jointdyn report CONFIG --format json` (verdicts, warnings, per joint "
        "margins and design), the HTML page written to out= when given. Options: data (a CSV or a list), out, preset, "
        "vary, set (as design's; a joint or arm config only). The same fit preparation, screen and design settings as `jointdyn fit` and `jointdyn design`.");
  m.def("simulate", &simulate, py::arg("config"), py::arg("input") = "step",
        "simulate(config, input='step', **options) -> dict of numpy arrays: the columns of `jointdyn simulate` "
        "(time_s, voltage_V, position_rad, current_A, ...; frf: frequency_hz, magnitude_db, phase_deg) at full "
        "precision. Options: joint, duration, dt, amplitude, offset, step_time, bit, order, f0, f1, points, "
        "frf_output, noise_position, noise_velocity, noise_current, noise_db, noise_phase, quantize, seed, channels.");
}
