// jointdyn/io/config/experiment_config.hpp: the `experiment:` section (what drives the joint, which CSV
// columns hold what, in which units, and how IDIM-LS processes the record) and the mechanical
// fit result written by `jointdyn fit --out FIT.yaml`. Keys: configs/README.md ("experiment").
// Every value keeps its file:line, so a check that needs the data (cutoff above Nyquist) still
// points at the line.
#pragma once
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "identify/fit_request.hpp"
#include "identify/mechanical.hpp"
#include "io/config/config_sources.hpp"

namespace jointdyn::io {

//! What the logged input is, after multiplying by drive_gain.
enum class InputKind {
  Current,  //!< motor current [A]; drive_gain = torque (or force) constant
  Torque,   //!< torque [N m] (revolute)
  Force,    //!< force [N] (prismatic)
  Voltage,  //!< armature voltage: the voltage-driven path (`fit` with a joint model), not IDIM-LS
};
const char* to_string(InputKind k);
//! The inverse of to_string ("current", "torque", "force", "voltage"); false when the word is none of them.
bool parse_input_kind(const std::string& word, InputKind* out);

//! A position-feedback loop around the drive, as in EMPS: u = kp kv (q_ref - q) - kv q'
//! saturated at +-saturation (used to simulate the closed loop in `validate`).
struct ClosedLoopController {
  double kp_1_s = 0.0;        //!< position gain [1/s]
  double kv = 0.0;            //!< velocity gain [input unit per (m/s) or per (rad/s)]
  double saturation = 0.0;    //!< |u| limit in the input's unit (0: none)
  //! Optional CSV column added to the controller output before saturation (EMPS: pulses_N on
  //! the validation record); a record without this column gets zero.
  std::string added_input_column;
};

struct ExperimentConfig {
  std::string path;                  //!< the YAML file
  std::string name = "experiment";
  InputKind input = InputKind::Voltage;
  bool prismatic = false;            //!< joint_type: prismatic (m, N, kg) or revolute (rad, N m, kg m^2)
  std::string time_column = "t_s";
  std::string position_column;
  std::string input_column;
  std::string reference_column;      //!< optional: reference position of a closed loop
  std::string position_unit = "rad"; //!< as logged: m, mm, um, rad, deg, rev
  double position_scale = 1.0;       //!< SI per logged unit
  std::string time_unit = "s";       //!< s or ms
  double time_scale = 1.0;
  identify::IdimOptions idim;        //!< drive_gain, filter, decimation, edge_samples, friction terms
  std::optional<ClosedLoopController> controller;
  ConfigSources sources;
  std::map<std::string, std::string> where;  //!< "experiment.filter.cutoff_Hz" -> "file:line:col"

  //! Current, torque or force: the mechanical (IDIM-LS) path.
  bool mechanical() const { return input != InputKind::Voltage; }
  //! Location of a key (its line, or the experiment section's line when defaulted).
  std::string where_key(const std::string& dotted) const;
  //! SI unit of the position ("m" or "rad") and of the generalized force ("N" or "N m").
  std::string position_si() const { return prismatic ? "m" : "rad"; }
  std::string force_si() const { return prismatic ? "N" : "N m"; }
};

//! True when the YAML file has an `experiment:` section whose `input:` is current, torque or
//! force (the mechanical path). Syntax errors still throw InputError.
bool is_mechanical_experiment(const std::string& path);

//! Read a mechanical `experiment:` section; nullopt when there is none or its input is voltage
//! (that section belongs to the voltage-driven fit). Unknown keys, bad words, non-physical values
//! and unknown top-level sections are InputErrors with file:line:col.
std::optional<ExperimentConfig> load_experiment_config(const std::string& path);

//! Parse "NAME=VALUE" of --fix against the mechanical model's parameter names (with a
//! "did you mean" hint); InputError naming the flag and the text.
std::pair<std::string, double> parse_mechanical_assignment(const std::string& text, const std::string& flag,
                                                           const identify::MechanicalTerms& terms);

//! A mechanical record read from a CSV per the config's columns and units (SI after this).
struct MechanicalData {
  std::string path;
  identify::MechanicalRecord record;
  std::vector<double> reference;  //!< reference position (SI), when the config names a column
  std::vector<double> added_input;  //!< controller.added_input_column, when the record has it
};

//! Read and check a record: missing columns (with a hint), non-increasing time and non-uniform
//! sampling are InputErrors at the CSV's file:line; a filter cutoff at or above the record's
//! Nyquist frequency is an InputError at the config's cutoff line.
MechanicalData read_mechanical_data(const ExperimentConfig& cfg, const std::string& csv_path);

//! A mechanical fit as written by `jointdyn fit --out` (the `fit:` section next to `experiment:`).
struct MechanicalFit {
  ExperimentConfig experiment;
  std::string method;                 //!< "IDIM-LS"
  std::vector<std::string> names;     //!< J, B, Fc, offset (or the asymmetric names)
  std::vector<double> values, stddev;
  std::vector<std::string> units;
  std::vector<bool> fixed;            //!< held at its value by --fix (no std)
  std::string loss = "squared";       //!< squared (IDIM-LS) or huber/cauchy (IRLS)
  std::string fitted_on;              //!< data file of the fit
  //! The parameters in the shared vocabulary (identifiable: a finite std and not fixed).
  std::vector<identify::FittedParameter> parameters() const;
};

//! Load FIT.yaml; nullopt when it has no mechanical `fit:` result (a voltage-driven fit, say).
std::optional<MechanicalFit> load_mechanical_fit(const std::string& path);

//! The YAML text of a fit result: the experiment settings as used, then the `fit:` section with
//! `parameters: {NAME: {value, std, fixed, unit}}` (older files' `params:` are still read).
std::string mechanical_fit_yaml(const MechanicalFit& fit, const std::string& source_config, double relative_error_pct,
                                double condition_number);

}  // namespace jointdyn::io
