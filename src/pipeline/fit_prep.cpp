// jointdyn/pipeline/fit_prep.cpp: config + records + screening + settings -> the fit request.
#include "pipeline/fit_prep.hpp"

#include <optional>

#include "core/error.hpp"
#include "identify/fit.hpp"
#include "identify/record_checks.hpp"
#include "io/config/experiment_config.hpp"
#include "io/writers/fit_units.hpp"
#include "io/data/measurement.hpp"
#include "io/text/text.hpp"

namespace jointdyn::pipeline {
namespace {

identify::LossKind loss_of(const std::string& name, const std::string& flag) {
  identify::LossKind k = identify::LossKind::Squared;
  if (!identify::parse_loss(name, &k)) {
    const std::string hint = io::closest_match(name, identify::loss_names());
    throw InputError(flag, "unknown loss '" + name + "'" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                               "; use squared, huber or cauchy");
  }
  return k;
}

constexpr const char* kLossScaleNeedsRobustLoss =
    "--loss-scale applies to a robust loss: add --loss huber or --loss cauchy (the squared loss has no scale)";

// What a given setting records in the config's sources, in order: (key, value text), each with the
// origin "cli (FLAG)".
using Recorded = std::vector<std::pair<std::string, std::string>>;

// One row per command-line fit setting: its flag, whether it was given, what it does to the config
// (sets its options, returns what to record), whether it is a joint-model setting (an arm fit
// refuses it), and why a current-, torque- or force-driven (IDIM-LS) fit refuses it (nullptr: that
// path takes it, in prepare_mechanical). The rows run in order (a later row may check an earlier
// one: --loss-scale the loss, --coulomb the --fix of Fc); adding a fit setting is one row.
struct SettingRow {
  const char* flag;
  bool (*given)(const FitSettings&);
  Recorded (*apply)(const FitSettings&, io::FitConfig*);
  bool joint_setting;
  const char* idim_refusal;
};

constexpr const char* kNoDelay =
    "IDIM-LS differentiates the measured position and filters it with zero phase: a whole-sample delay of the "
    "input is not part of its model (the voltage-driven simulation has it)";

// --coulomb, --voltage-offset, --dead-zone: estimate the motor term t (refused when --fix holds it).
Recorded estimate_motor_term(int t, const char* key, const char* flag, identify::FitOptions* o) {
  const size_t i = static_cast<size_t>(t);
  if (o->motor_terms_given[i] != 0.0 && !o->estimate_motor_terms[i])
    throw InputError(flag, std::string("estimates ") + identify::motor_term_name(t) +
                               ", which --fix holds at a value: give one of the two");
  o->estimate_motor_terms[i] = true;
  return {{key, "true"}};
}

const SettingRow kSettings[] = {
    {"--fix", [](const FitSettings& a) { return !a.fix.empty(); },
     [](const FitSettings& a, io::FitConfig* c) {
       Recorded r;
       for (const auto& f : a.fix) {
         int t = -1;
         double tv = 0;
         if (io::parse_motor_term_assignment(f, "--fix", &t, &tv)) {
           c->options.motor_terms_given[static_cast<size_t>(t)] = tv;
           c->options.estimate_motor_terms[static_cast<size_t>(t)] = false;
           r.emplace_back(std::string("identify.fix.") + identify::motor_term_name(t), io::format_double(tv));
           continue;
         }
         const auto [i, v] = io::parse_param_assignment(f, "--fix");
         c->options.fixed[static_cast<size_t>(i)] = v;
         r.emplace_back(std::string("identify.fix.") + identify::param_name(i), io::format_double(v));
       }
       return r;
     },
     true, nullptr},
    {"--initial", [](const FitSettings& a) { return !a.initial.empty(); },
     [](const FitSettings& a, io::FitConfig* c) {
       Recorded r;
       for (const auto& f : a.initial) {
         const auto [i, v] = io::parse_param_assignment(f, "--initial");
         c->options.initial[static_cast<size_t>(i)] = v;
         r.emplace_back(std::string("identify.initial.") + identify::param_name(i), io::format_double(v));
       }
       return r;
     },
     true,
     "IDIM-LS is linear least squares, solved in one step: it has no start value (hold a parameter at a value "
     "with --fix NAME=VALUE)"},
    {"--bound", [](const FitSettings& a) { return !a.bound.empty(); },
     [](const FitSettings& a, io::FitConfig* c) {
       Recorded r;
       for (const auto& b : a.bound) io::parse_param_bound(b, "--bound", &c->options), r.emplace_back("identify.bounds", b);
       return r;
     },
     true, "IDIM-LS is unconstrained linear least squares (hold a parameter at a value with --fix NAME=VALUE)"},
    {"--untie-ke", [](const FitSettings& a) { return a.untie_ke; },
     [](const FitSettings&, io::FitConfig* c) { return c->options.tie_ke_to_kt = false, Recorded{{"identify.untie_ke", "true"}}; },
     true, "the record carries no back-EMF: R, L and Ke never enter a current-, torque- or force-driven record"},
    {"--estimate-x0", [](const FitSettings& a) { return a.estimate_x0; },
     [](const FitSettings&, io::FitConfig* c) { return c->options.estimate_x0 = true, Recorded{{"identify.estimate_x0", "true"}}; },
     true, "IDIM-LS differentiates the measured position; it does not simulate from an initial state"},
    {"--estimate-offsets", [](const FitSettings& a) { return a.estimate_offsets; },
     [](const FitSettings&, io::FitConfig* c) {
       return c->options.estimate_offsets = true, Recorded{{"identify.estimate_offsets", "true"}};
     },
     true,
     "a constant force or torque is the model's offset term (experiment.friction.offset); a position offset "
     "does not enter the derivatives"},
    {"--remove-mean", [](const FitSettings& a) { return a.remove_mean; },
     [](const FitSettings&, io::FitConfig* c) { return c->data.remove_mean = true, Recorded{{"data.remove_mean", "true"}}; },
     true, "the record is used as logged: removing the mean would change the Coulomb friction and offset terms"},
    {"--loss", [](const FitSettings& a) { return !a.loss.empty(); },
     [](const FitSettings& a, io::FitConfig* c) {
       return c->options.loss = loss_of(a.loss, "--loss"), Recorded{{"identify.loss", a.loss}};
     },
     true, nullptr},
    {"--loss-scale", [](const FitSettings& a) { return a.loss_scale > 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       if (c->options.loss == identify::LossKind::Squared) throw InputError("", kLossScaleNeedsRobustLoss);
       return c->options.loss_scale = a.loss_scale, Recorded{{"identify.loss_scale", io::format_double(a.loss_scale)}};
     },
     true, nullptr},
    {"--coulomb", [](const FitSettings& a) { return a.coulomb; },
     [](const FitSettings&, io::FitConfig* c) {
       return estimate_motor_term(identify::kFc, "identify.coulomb", "--coulomb", &c->options);
     },
     true, "Coulomb friction is a term of the IDIM-LS model already: experiment.friction.coulomb (true by default)"},
    {"--voltage-offset", [](const FitSettings& a) { return a.voltage_offset; },
     [](const FitSettings&, io::FitConfig* c) {
       return estimate_motor_term(identify::kOffset, "identify.voltage_offset", "--voltage-offset", &c->options);
     },
     true,
     "the input is a current, torque or force command: its offset is the model's offset term "
     "(experiment.friction.offset)"},
    {"--dead-zone", [](const FitSettings& a) { return a.dead_zone; },
     [](const FitSettings&, io::FitConfig* c) {
       return estimate_motor_term(identify::kDeadzone, "identify.dead_zone", "--dead-zone", &c->options);
     },
     true, "a dead zone acts on a voltage; the logged input here drives the force directly"},
    {"--input-delay", [](const FitSettings& a) { return a.input_delay >= 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       if (a.estimate_delay >= 0)
         throw InputError("--input-delay", "gives the delay and --estimate-delay estimates it: give one of the two");
       c->options.input_delay_samples = a.input_delay;
       c->options.max_input_delay_samples = -1;
       return Recorded{{"identify.input_delay_samples", std::to_string(a.input_delay)}};
     },
     true, kNoDelay},
    {"--estimate-delay", [](const FitSettings& a) { return a.estimate_delay >= 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       c->options.max_input_delay_samples = a.estimate_delay;
       c->options.input_delay_samples = 0;
       return Recorded{{"identify.max_input_delay_samples", std::to_string(a.estimate_delay)}};
     },
     true, kNoDelay},
    {"--starts", [](const FitSettings& a) { return a.starts > 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       return c->options.max_starts = a.starts, Recorded{{"identify.starts", std::to_string(a.starts)}};
     },
     true, "linear least squares has one solution: there are no restarts"},
    {"--seed", [](const FitSettings& a) { return a.seed >= 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       return c->options.seed = static_cast<unsigned>(a.seed), Recorded{{"identify.seed", std::to_string(a.seed)}};
     },
     true, "linear least squares has no random restarts to seed"},
    {"--gear-ratio", [](const FitSettings& a) { return a.gear_ratio > 0; },
     [](const FitSettings& a, io::FitConfig* c) {
       return c->options.gear_ratio = a.gear_ratio, Recorded{{"identify.gear_ratio", io::format_double(a.gear_ratio)}};
     },
     true,
     "the transmission is in experiment.drive_gain (force or torque per unit of the logged input), and J, B, Fc "
     "are those the input sees"},
    {"--data", [](const FitSettings& a) { return !a.data.empty(); },
     [](const FitSettings& a, io::FitConfig*) {
       std::string t;
       for (const auto& f : a.data) t += (t.empty() ? "" : ", ") + f;
       return Recorded{{"data.files", "[" + t + "]"}};
     },
     false, nullptr},
};

// The settings of the voltage-driven path that mean nothing to IDIM-LS: refused, with the reason.
void refuse_inapplicable(const FitSettings& a, const io::ExperimentConfig& cfg) {
  for (const SettingRow& row : kSettings)
    if (row.idim_refusal && row.given(a))
      throw InputError("", std::string(row.flag) + " does not apply to a " + io::to_string(cfg.input) +
                               "-driven (IDIM-LS) fit: " + row.idim_refusal);
}

}  // namespace

void apply_fit_settings(const FitSettings& a, io::FitConfig* c) {
  for (const SettingRow& row : kSettings)
    if (row.given(a))
      for (const auto& [key, value] : row.apply(a, c)) c->sources.set(key, value, std::string("cli (") + row.flag + ")");
}

PreparedFit prepare_fit_records(const io::FitConfig& cfg, std::vector<identify::Measurement> records,
                                io::FitContext context) {
  PreparedFit p;
  p.where = context.config.empty() ? "command line" : context.config;
  p.sources = cfg.sources;
  p.context = std::move(context);
  p.request.family = identify::ModelFamily::VoltageDriven;
  p.request.options = cfg.options;
  for (auto& m : records) {
    m.position_noise_rad = cfg.position_noise_rad;
    m.velocity_noise_rad_s = cfg.velocity_noise_rad_s;
    m.current_noise_A = cfg.current_noise_A;
  }
  // Channels that hold one value carry no information: dropped with a warning, or an error when
  // one was a record's only output (the same check and words as `jointdyn bench`).
  const identify::RecordScreen screen = identify::screen_records(records);
  if (!screen.ok()) throw InputError("", screen.error);
  const auto w = screen.warnings();
  p.context.warnings.insert(p.context.warnings.end(), w.begin(), w.end());
  p.request.records = identify::apply_screen(std::move(records), screen);
  return p;
}

namespace {

// Voltage-driven: the config's data:/identify: sections, the settings over them, the records.
PreparedFit prepare_voltage(const FitSettings& a, bool settings_only, const FitNoteFn& note) {
  io::FitConfig cfg = io::load_fit_config(a.config);
  apply_fit_settings(a, &cfg);
  const std::string where = a.config.empty() ? "command line" : a.config;
  std::string err;
  if (!cfg.options.IsValid(&err)) throw InputError(where, err);
  cfg.options.verbose = a.verbose;
  io::FitContext ctx;
  ctx.joint_name = cfg.joint_name;
  ctx.data_files = a.data.empty() ? cfg.files : a.data;
  ctx.config = a.config;
  if (settings_only) return prepare_fit_records(cfg, {}, std::move(ctx));
  if (ctx.data_files.empty())
    throw InputError(where, "no data: give --data FILE.csv (repeatable) or data.files in the config");
  io::LoadedData d = io::read_measurements(ctx.data_files, cfg.data);
  PreparedFit p = prepare_fit_records(cfg, std::move(d.time), std::move(ctx));
  p.request.frequency_records = std::move(d.frequency);
  size_t n = 0;
  for (const auto& m : p.request.records) n += m.size();
  if (note)
    note("fit: " + std::to_string(p.request.records.size()) + " time record(s) (" + std::to_string(n) +
         " samples), " + std::to_string(p.request.frequency_records.size()) + " frequency record(s)");
  return p;
}

// Current-, torque- or force-driven (an experiment: section): IDIM-LS of one record.
PreparedFit prepare_mechanical(const FitSettings& a, bool settings_only, const FitNoteFn& note) {
  std::optional<io::ExperimentConfig> loaded = io::load_experiment_config(a.config);
  if (!loaded) throw InputError(a.config, "no current-, torque- or force-driven experiment: section");
  io::ExperimentConfig& cfg = *loaded;
  refuse_inapplicable(a, cfg);
  for (const auto& f : a.fix) {
    const auto [name, v] = io::parse_mechanical_assignment(f, "--fix", cfg.idim.terms);
    cfg.idim.fixed.push_back({name, v});
    cfg.sources.set("fix." + name, io::format_double(v), "cli (--fix)");
  }
  if (!a.loss.empty()) cfg.idim.loss = loss_of(a.loss, "--loss"), cfg.sources.set("loss", a.loss, "cli (--loss)");
  if (a.loss_scale > 0) {
    if (cfg.idim.loss == identify::LossKind::Squared) throw InputError("", kLossScaleNeedsRobustLoss);
    cfg.idim.loss_scale = a.loss_scale;
    cfg.sources.set("loss_scale", io::format_double(a.loss_scale), "cli (--loss-scale)");
  }
  PreparedFit p;
  p.where = a.config;
  p.sources = cfg.sources;
  p.context.config = a.config;
  p.context.data_files = a.data;
  p.context.method = "IDIM-LS";
  p.context.experiment = cfg;
  p.request.family = identify::ModelFamily::Mechanical;
  p.request.idim = cfg.idim;
  p.request.prismatic = cfg.prismatic;
  if (settings_only) return p;
  if (a.data.empty())
    throw InputError(a.config, "no record given: pass --data REC.csv (e.g. --data "
                               "../shared/data/real/emps/emps_train.csv)");
  if (a.data.size() > 1)
    throw InputError("--data " + a.data[1], "the mechanical (IDIM-LS) fit takes one record; check the model on "
                                            "others with `jointdyn validate FIT.yaml --data OTHER.csv`");
  io::MechanicalData d = io::read_mechanical_data(cfg, a.data[0]);
  if (note)
    note(std::string("fit: 1 ") + io::to_string(cfg.input) + "-driven record (" + std::to_string(d.record.t_s.size()) +
         " samples), IDIM-LS, " + identify::to_string(cfg.idim.loss) + " loss");
  p.request.mechanical_records.push_back(std::move(d.record));
  return p;
}

}  // namespace

PreparedFit prepare_fit(const FitSettings& s, bool settings_only, const FitNoteFn& note) {
  const bool mechanical = !s.config.empty() && io::is_mechanical_experiment(s.config);
  PreparedFit p = mechanical ? prepare_mechanical(s, settings_only, note) : prepare_voltage(s, settings_only, note);
  std::string err;
  if (!settings_only && !p.request.IsValid(&err)) throw InputError(p.where, err);
  return p;
}

std::vector<std::string> given_joint_settings(const FitSettings& a) {
  std::vector<std::string> given;
  for (const SettingRow& row : kSettings)
    if (row.joint_setting && row.given(a)) given.push_back(row.flag);
  return given;
}

identify::FitResult run_fit(const PreparedFit& p) { return identify::run_fit(p.request); }

}  // namespace jointdyn::pipeline
