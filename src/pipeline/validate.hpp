// jointdyn/pipeline/validate.hpp: how well a fitted model explains records it was not fitted to
// (`jointdyn validate`). Mechanical (IDIM-LS) fits: the force the model predicts from each
// record's own motion, processed as in the fit (identify::predict_idim), and, with a
// `controller:` and a reference column, the closed loop simulated from the reference
// (identify::simulate_closed_loop) compared with the measured position, speed and force.
// Voltage-driven joint models: simulated with each record's voltage (exact ZOH, from the first
// measured position and speed, zero current) and every measured channel compared.
// Scores: relative error 100 ||y - yhat|| / ||y|| and fit 100 (1 - ||y - yhat|| / ||y - mean y||)
// (identify/idim.hpp). Reads files through io; no stdout.
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "identify/mechanical.hpp"
#include "io/config/config_sources.hpp"
#include "io/config/experiment_config.hpp"
#include "io/data/measurement.hpp"
#include "io/config/model_config.hpp"

namespace jointdyn::pipeline {

//! The model a FIT.yaml holds: a mechanical fit result, or a voltage-driven joint model (a
//! voltage fit's FIT.yaml or any one-joint config) with the data mapping of its records.
struct ValidationModel {
  std::string path;
  std::optional<io::MechanicalFit> mechanical;  //!< set for an IDIM-LS fit result
  io::ModelConfig voltage;                      //!< otherwise: the joint model
  io::DataMapping mapping;                      //!< voltage: the --config data: block (default columns)
  bool is_mechanical() const { return mechanical.has_value(); }
  //! The settings with their origins (for --print-config).
  const io::ConfigSources& sources() const { return mechanical ? mechanical->experiment.sources : voltage.sources; }
};

//! Load FIT.yaml. data_config (may be empty) is a fit config whose data: block maps the columns
//! of voltage-driven records; a mechanical fit carries its own columns, so it is an InputError there.
//! An arm (several joints) and a file that is neither are InputErrors.
ValidationModel load_validation_model(const std::string& fit_path, const std::string& data_config);

struct ValidateOptions {
  double max_error_pct = -1.0;  //!< pass when every scored relative error is <= this [%]; < 0: no threshold
  bool closed_loop = true;      //!< mechanical: simulate the closed loop when the record allows it
  int closed_loop_substeps = 10;  //!< RK4 steps per sample of the closed-loop simulation
  bool IsValid(std::string* error) const;
};

//! A mechanical record: the predicted force and, when simulated, the closed loop.
struct MechanicalCheck {
  std::string path;
  size_t samples = 0;
  identify::IdimPrediction prediction;  //!< force from the record's motion (decimated), its scores
  bool closed_loop = false;             //!< simulated from the reference through the controller
  bool added_input = false;             //!< the record's added_input_column was fed to the loop
  double position_error_pct = std::numeric_limits<double>::quiet_NaN();
  double position_fit_pct = std::numeric_limits<double>::quiet_NaN();
  double velocity_error_pct = std::numeric_limits<double>::quiet_NaN();  //!< vs the filtered, differentiated position
  double force_error_cl_pct = std::numeric_limits<double>::quiet_NaN();  //!< simulated vs logged controller force
};

//! One measured channel of a voltage-driven record against the simulation.
struct ChannelCheck {
  std::string name, unit;  //!< "position" [rad], "velocity" [rad/s], "current" [A]
  double fit_pct = std::numeric_limits<double>::quiet_NaN();
  double relative_error_pct = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t_s, measured, simulated;
};

struct VoltageCheck {
  std::string source;
  size_t samples = 0;
  std::vector<ChannelCheck> channels;
};

struct ValidateSummary {
  bool mechanical = false;
  std::vector<MechanicalCheck> mechanical_records;  //!< mechanical models
  std::vector<VoltageCheck> voltage_records;        //!< voltage-driven models
  double max_error_pct = -1.0;                      //!< as in the options
  bool pass = true;                                 //!< every relative error within max_error_pct
  //! Non-empty when a record could not be processed by the model ("path: why"); nothing else
  //! is then reported.
  std::string failure;
};

//! Score the model on each record (CSV paths). Missing or unreadable records are InputErrors.
ValidateSummary validate(const ValidationModel& model, const std::vector<std::string>& data,
                         const ValidateOptions& options);

}  // namespace jointdyn::pipeline
