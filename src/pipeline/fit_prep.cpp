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

// The flags of the voltage-driven path that mean nothing to IDIM-LS: refused, with the reason.
void refuse_inapplicable(const FitSettings& a, const io::ExperimentConfig& cfg) {
  struct Flag {
    const char* name;
    bool given;
    const char* why;
  };
  const Flag flags[] = {
      {"--initial", !a.initial.empty(),
       "IDIM-LS is linear least squares, solved in one step: it has no start value (hold a parameter at a value "
       "with --fix NAME=VALUE)"},
      {"--bound", !a.bound.empty(),
       "IDIM-LS is unconstrained linear least squares (hold a parameter at a value with --fix NAME=VALUE)"},
      {"--untie-ke", a.untie_ke,
       "the record carries no back-EMF: R, L and Ke never enter a current-, torque- or force-driven record"},
      {"--estimate-x0", a.estimate_x0,
       "IDIM-LS differentiates the measured position; it does not simulate from an initial state"},
      {"--estimate-offsets", a.estimate_offsets,
       "a constant force or torque is the model's offset term (experiment.friction.offset); a position offset "
       "does not enter the derivatives"},
      {"--remove-mean", a.remove_mean,
       "the record is used as logged: removing the mean would change the Coulomb friction and offset terms"},
      {"--starts", a.starts > 0, "linear least squares has one solution: there are no restarts"},
      {"--seed", a.seed >= 0, "linear least squares has no random restarts to seed"},
      {"--coulomb", a.coulomb,
       "Coulomb friction is a term of the IDIM-LS model already: experiment.friction.coulomb (true by default)"},
      {"--voltage-offset", a.voltage_offset,
       "the input is a current, torque or force command: its offset is the model's offset term "
       "(experiment.friction.offset)"},
      {"--dead-zone", a.dead_zone, "a dead zone acts on a voltage; the logged input here drives the force directly"},
      {"--input-delay", a.input_delay >= 0,
       "IDIM-LS differentiates the measured position and filters it with zero phase: a whole-sample delay of the "
       "input is not part of its model (the voltage-driven simulation has it)"},
      {"--estimate-delay", a.estimate_delay >= 0,
       "IDIM-LS differentiates the measured position and filters it with zero phase: a whole-sample delay of the "
       "input is not part of its model (the voltage-driven simulation has it)"},
      {"--gear-ratio", a.gear_ratio > 0,
       "the transmission is in experiment.drive_gain (force or torque per unit of the logged input), and J, B, Fc "
       "are those the input sees"},
  };
  for (const auto& f : flags)
    if (f.given)
      throw InputError("", std::string(f.name) + " does not apply to a " + io::to_string(cfg.input) +
                               "-driven (IDIM-LS) fit: " + f.why);
}

// --coulomb, --voltage-offset, --dead-zone, --input-delay, --estimate-delay over the config.
void apply_motor_flags(const FitSettings& a, identify::FitOptions* o, io::ConfigSources* src) {
  const std::pair<bool, int> terms[] = {{a.coulomb, identify::kFc}, {a.voltage_offset, identify::kOffset},
                                        {a.dead_zone, identify::kDeadzone}};
  const char* keys[] = {"coulomb", "voltage_offset", "dead_zone"};
  const char* flags[] = {"--coulomb", "--voltage-offset", "--dead-zone"};
  for (const auto& [on, t] : terms) {
    if (!on) continue;
    if (o->motor_terms_given[static_cast<size_t>(t)] != 0.0 && !o->estimate_motor_terms[static_cast<size_t>(t)])
      throw InputError(std::string(flags[t]), std::string("estimates ") + identify::motor_term_name(t) +
                                                  ", which --fix holds at a value: give one of the two");
    o->estimate_motor_terms[static_cast<size_t>(t)] = true;
    src->set(std::string("identify.") + keys[t], "true", std::string("cli (") + flags[t] + ")");
  }
  if (a.input_delay >= 0 && a.estimate_delay >= 0)
    throw InputError("--input-delay", "gives the delay and --estimate-delay estimates it: give one of the two");
  if (a.input_delay >= 0) {
    o->input_delay_samples = a.input_delay;
    o->max_input_delay_samples = -1;
    src->set("identify.input_delay_samples", std::to_string(a.input_delay), "cli (--input-delay)");
  }
  if (a.estimate_delay >= 0) {
    o->max_input_delay_samples = a.estimate_delay;
    o->input_delay_samples = 0;
    src->set("identify.max_input_delay_samples", std::to_string(a.estimate_delay), "cli (--estimate-delay)");
  }
}

}  // namespace


void apply_fit_settings(const FitSettings& a, io::FitConfig* c) {
  io::FitConfig& cfg = *c;
  auto& o = cfg.options;
  for (const auto& f : a.fix) {
    int t = -1;
    double tv = 0;
    if (io::parse_motor_term_assignment(f, "--fix", &t, &tv)) {
      o.motor_terms_given[static_cast<size_t>(t)] = tv;
      o.estimate_motor_terms[static_cast<size_t>(t)] = false;
      cfg.sources.set(std::string("identify.fix.") + identify::motor_term_name(t), io::format_double(tv), "cli (--fix)");
      continue;
    }
    const auto [i, v] = io::parse_param_assignment(f, "--fix");
    o.fixed[static_cast<size_t>(i)] = v;
    cfg.sources.set(std::string("identify.fix.") + identify::param_name(i), io::format_double(v), "cli (--fix)");
  }
  for (const auto& f : a.initial) {
    const auto [i, v] = io::parse_param_assignment(f, "--initial");
    o.initial[static_cast<size_t>(i)] = v;
    cfg.sources.set(std::string("identify.initial.") + identify::param_name(i), io::format_double(v), "cli (--initial)");
  }
  for (const auto& b : a.bound) {
    io::parse_param_bound(b, "--bound", &o);
    cfg.sources.set("identify.bounds", b, "cli (--bound)");
  }
  // The switches: each given one sets its option and records its origin.
  struct Switch {
    bool given;
    bool* target;
    bool value;
    const char* key;
    const char* flag;
  };
  const Switch switches[] = {{a.untie_ke, &o.tie_ke_to_kt, false, "identify.untie_ke", "--untie-ke"},
                             {a.estimate_x0, &o.estimate_x0, true, "identify.estimate_x0", "--estimate-x0"},
                             {a.estimate_offsets, &o.estimate_offsets, true, "identify.estimate_offsets",
                              "--estimate-offsets"},
                             {a.remove_mean, &cfg.data.remove_mean, true, "data.remove_mean", "--remove-mean"}};
  for (const Switch& sw : switches)
    if (sw.given) *sw.target = sw.value, cfg.sources.set(sw.key, "true", std::string("cli (") + sw.flag + ")");
  if (!a.loss.empty()) o.loss = loss_of(a.loss, "--loss"), cfg.sources.set("identify.loss", a.loss, "cli (--loss)");
  if (a.loss_scale > 0) {
    if (o.loss == identify::LossKind::Squared)
      throw InputError("", "--loss-scale applies to a robust loss: add --loss huber or --loss cauchy (the squared "
                           "loss has no scale)");
    o.loss_scale = a.loss_scale, cfg.sources.set("identify.loss_scale", io::format_double(a.loss_scale), "cli (--loss-scale)");
  }
  apply_motor_flags(a, &o, &cfg.sources);
  if (a.starts > 0) o.max_starts = a.starts, cfg.sources.set("identify.starts", std::to_string(a.starts), "cli (--starts)");
  if (a.seed >= 0) o.seed = static_cast<unsigned>(a.seed), cfg.sources.set("identify.seed", std::to_string(a.seed), "cli (--seed)");
  if (a.gear_ratio > 0) o.gear_ratio = a.gear_ratio, cfg.sources.set("identify.gear_ratio", io::format_double(a.gear_ratio), "cli (--gear-ratio)");
  if (!a.data.empty()) {
    std::string t;
    for (const auto& f : a.data) t += (t.empty() ? "" : ", ") + f;
    cfg.sources.set("data.files", "[" + t + "]", "cli (--data)");
  }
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
    if (cfg.idim.loss == identify::LossKind::Squared)
      throw InputError("", "--loss-scale applies to a robust loss: add --loss huber or --loss cauchy (the squared "
                           "loss has no scale)");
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
  const std::pair<const char*, bool> flags[] = {
      {"--fix", !a.fix.empty()}, {"--initial", !a.initial.empty()}, {"--bound", !a.bound.empty()},
      {"--untie-ke", a.untie_ke}, {"--estimate-x0", a.estimate_x0}, {"--estimate-offsets", a.estimate_offsets},
      {"--remove-mean", a.remove_mean}, {"--coulomb", a.coulomb}, {"--voltage-offset", a.voltage_offset},
      {"--dead-zone", a.dead_zone}, {"--input-delay", a.input_delay >= 0}, {"--estimate-delay", a.estimate_delay >= 0},
      {"--loss", !a.loss.empty()}, {"--loss-scale", a.loss_scale > 0}, {"--starts", a.starts > 0},
      {"--seed", a.seed >= 0}, {"--gear-ratio", a.gear_ratio > 0}};
  std::vector<std::string> given;
  for (const auto& [name, on] : flags)
    if (on) given.push_back(name);
  return given;
}

identify::FitResult run_fit(const PreparedFit& p) { return identify::run_fit(p.request); }

}  // namespace jointdyn::pipeline
