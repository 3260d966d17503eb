// jointdyn/pipeline/arm_identify.hpp: `jointdyn fit ARM_CONFIG --data LOG.csv` and `jointdyn
// validate IDENTIFIED.json --data OTHER.csv` for a rigid-body arm config (issue 25): the log read
// and mapped to the arm's joints, the base parameters (model/arm_base_parameters.hpp), IDIM-WLS
// (identify/arm_fit.hpp), the result as JSON (also the file validate reads) or a table.
//
// Log columns (SI): time_s; per joint <joint>_position_rad, optionally <joint>_velocity_rad_s,
// and <joint>_torque_Nm (link side) or <joint>_current_A (torque = n Kt i with the config's gear
// ratio and torque constant of that joint).
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "design/arm_excitation.hpp"
#include "identify/arm_consistent.hpp"
#include "identify/arm_fit.hpp"
#include "io/config/arm_config.hpp"
#include "io/config/arm_identify_options.hpp"
#include "io/writers/output.hpp"
#include "model/arm_base_parameters.hpp"
#include "model/arm_regressor.hpp"

namespace jointdyn::pipeline {

struct ArmFitRequest {
  std::string config;               //!< the arm config (io::is_rigid_body_arm_config)
  std::vector<std::string> data;    //!< --data: one log or more (fitted together)
  double cutoff_Hz = std::numeric_limits<double>::quiet_NaN();  //!< --cutoff-hz; NaN: from the data
  model::ArmJointTerms terms;       //!< all on
};

//! A log mapped to an arm's joints. input: "torque", "current" or "mixed".
struct ArmLog {
  identify::ArmRecord record;
  std::string input = "torque";
  std::vector<std::string> warnings;  //!< a time column spanning more than 1e4 s (ms?)
};

//! Read LOG.csv for this arm. InputError (file:line: column ...) for a missing column, and for a
//! time column whose median step is 0.5 s or more (after data.units: a log in ms labelled s).
ArmLog read_arm_log(const std::string& path, const io::ArmConfig& cfg);

struct ArmFitRun {
  io::ArmConfig cfg;
  std::string config_path;  //!< absolute
  ArmFitRequest request;
  std::string input;
  model::ArmRegressor regressor;
  model::BaseParameters base;
  Eigen::VectorXd prior;    //!< the config's base parameters (K pi of its links and motors)
  identify::ArmFitSummary fit;
  std::vector<std::string> warnings;  //!< "LOG.csv: ..." from read_arm_log, in JSON "warnings" and the text's first lines
  //! arm.identify of the config (the centre-of-mass boxes of the consistent set).
  io::ArmIdentifyOptions identify_options;
  //! The physically consistent full set nearest to the fit (prior: the config's set), when it has one.
  identify::ArmConsistentResult consistent;
};

//! Load, read, fit. InputError for bad input (no --data, a bad log).
ArmFitRun fit_arm_config(const ArmFitRequest& request);
//! 0 solved, 1 otherwise (not identifiable, bad record).
int exit_code(const ArmFitRun& run);
//! The report; also the file `validate` reads (key "arm_identification"). Per base parameter
//! "identifiable" (collinearity, identify/arm_fit.hpp), "relative_std_pct", "poorly_determined"
//! (identifiable with relative_std_pct above "poorly_determined_pct", 10; null when not identifiable)
//! and "verdict" ("identifiable", "poorly determined", "not identifiable"). "consistent_parameters":
//! {"converged", "message", "torque_difference_pct", "links": [{"link", "mass_kg", "com_m", "inertia_kg_m2" (about the CoM,
//! [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]), "physical", "com_box_m": {"min", "max"} when arm.identify gives one}], "joints": [{"name", "armature_kg_m2",
//! "viscous_Nms_per_rad", "coulomb_Nm", "offset_Nm"}]}, CoM and inertia in the link (segment) frame
//! of model/arm_model.hpp (for a URDF: the child link frame; for standard DH: frame i-1 turned by q).
io::Json arm_fit_json(const ArmFitRun& run);
std::string arm_fit_text(const ArmFitRun& run);

//! The consistent set as an arm config (YAML, its urdf: the URDF beside it, yaml stem + ".urdf") that
//! `arm`, `--simulate` and `fit` read: each moving link's mass, CoM and inertia; per joint the motor
//! data of the config with Jm = Ia / n^2 and Bm = Fv / n^2 (Bl 0), coulomb_friction_Nm = Fc, its drive ratings and data:; the
//! offsets in a comment (an arm config has none). Precondition: run.consistent.ok.
struct ArmConfigFiles {
  std::string yaml, urdf;
  std::string urdf_path;  //!< where the YAML expects the URDF
};
ArmConfigFiles consistent_arm_config(const ArmFitRun& run, const std::string& yaml_path);

//! True when the file is JSON with an "arm_identification" key (written by arm_fit_json).
bool is_arm_identification(const std::string& path);

struct ArmValidateRun {
  std::string identified;
  std::vector<std::string> joint_names;
  std::vector<std::string> data;
  std::vector<identify::ArmPrediction> predictions;  //!< one per --data
};
//! InputError when the file is not an identification or its arm config changed under it.
ArmValidateRun validate_arm_identification(const std::string& identified, const std::vector<std::string>& data);
//! {"identified", "records": [{"data", "joints": [{"name", "fit_pct", "rms_error_Nm", "max_error_Nm"}]}]}
io::Json arm_validate_json(const ArmValidateRun& run);
std::string arm_validate_text(const ArmValidateRun& run);

//! `jointdyn excite ARM_CONFIG`: an exciting trajectory (design/arm_excitation.hpp) over duration_s,
//! a whole number of periods 1 / base_frequency_Hz.
struct ArmExciteRequest {
  std::string config;
  double duration_s = 10.0;       //!< --duration [s], > 0
  double base_frequency_Hz = std::numeric_limits<double>::quiet_NaN();  //!< --base-frequency; NaN: 1 / duration
  double rate_Hz = 1000.0;        //!< --rate: CSV rows per second
  design::ExcitationOptions options;  //!< harmonics, limits, evaluations, seed (base_frequency_Hz set from above)
};
struct ArmExciteRun {
  io::ArmConfig cfg;
  ArmExciteRequest request;
  design::ExcitationResult result;
};
//! InputError for a duration that is not a whole number of periods or invalid options.
ArmExciteRun excite_arm(const ArmExciteRequest& request);
//! "solved"; "max_evaluations" (NLopt stopped at --evals, NLOPT_MAXEVAL_REACHED: the best trajectory
//! found, as design's status of that name); "failed".
const char* excite_status(const design::ExcitationResult& r);
//! {"arm", "status" (excite_status), "message", "condition_number", "initial_condition_number", "evaluations", "duration_s",
//! "base_frequency_Hz", "harmonics", "joints": [{"name", "center_rad", "a", "b"}]}
io::Json arm_excite_json(const ArmExciteRun& run);
//! time_s, then per joint <joint>_position_rad, <joint>_velocity_rad_s, <joint>_acceleration_rad_s2.
std::string arm_excite_csv(const ArmExciteRun& run);

}  // namespace jointdyn::pipeline
