// jointdyn/pipeline/design_prep.hpp: the one preparation of a design, for every front end (`jointdyn
// design`, the Python module): the config (a joint, arm or rigid-body arm config, or a fit's FIT.yaml),
// the front end's settings over its design: section (CLI > YAML > defaults, each value's origin in
// the config's sources), the gear split of a fit, the refusal of what a fit did not determine, and
// the run (nominal or robust) with its JSON report.
#pragma once
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/config/design_config.hpp"
#include "io/config/fit_result_info.hpp"
#include "io/config/model_config.hpp"
#include "io/text/values.hpp"
#include "pipeline/config_overrides.hpp"
#include "pipeline/arm_simulation.hpp"
#include "pipeline/design_joints.hpp"
#include "pipeline/drive_design.hpp"
#include "pipeline/robust_design.hpp"

namespace jointdyn::pipeline {

//! A front end's design settings (the CLI's flags; Python's keywords). Empty / negative / NaN:
//! not given, the config's value (or the default) stays.
struct DesignSettingsArgs {
  std::string config;               //!< CONFIG: joint, arm or rigid-body arm config (or "" with model)
  std::string model;                //!< --model FIT.yaml: the joints from a fit
  std::string joint;                //!< --joint NAME: only this joint
  std::vector<std::string> set;     //!< --set KEY=VALUE
  std::string controller;           //!< --controller p|pd|pid: every joint's ("" = the config's); refused on a rigid-body arm
  AnalysisArgs analysis;            //!< --band, --peak, --min-gm, --min-pm ...
  RateArgs rate;                    //!< --rate, --computation-delay
  std::string preset;               //!< paper|classic
  std::vector<std::string> vary;    //!< NAME=LO:HI or NAME=V1,V2,...
  std::string objective;
  double min_peak_dB = std::numeric_limits<double>::quiet_NaN();
  std::string crossover_band;       //!< LO:HI [rad/s]
  std::string global, local;        //!< algorithm names
  long seed = -1;
  int global_evals = -1, local_evals = -1;
  int verify_grid = -1;
  std::vector<std::string> ranges;  //!< --range NAME=LO:HI
  std::string robust;               //!< --robust workspace[,fit:K]
  int check_points = -1;            //!< --check-points N
  //! --move / --trajectory / --voltage-headroom: a rigid-body arm's drive check and task simulation
  //! (issue 22 items 5-6); no task = no drive check.
  DriveDesignRequest drive;
  double tracking_tolerance_pct = 1.0;  //!< --tracking-tolerance [% of the move]
};

//! --vary n on a fit with --set Jm: J split into Jm and Jl = n0 (J - n0 Jm) (and B with Bm).
struct GearFromFit {
  double n0 = 1.0, J = 0.0, Jm = 0.0, Jl = 0.0;
  double B = 0.0;
  double Bm = std::numeric_limits<double>::quiet_NaN(), Bl = std::numeric_limits<double>::quiet_NaN();
  bool B_designed = false;  //!< B is a design variable (its fitted value is only the start)
  std::string text() const;
  io::Json json() const;
};

//! The effective config and design settings, ready to run.
struct DesignInputs {
  io::ModelConfig cfg;
  io::DesignSettings ds;
  std::optional<io::FitResultInfo> fit;  //!< --model's fit: section
  std::optional<GearFromFit> gear;       //!< n varied on a fit: the motor/link split
  std::optional<std::vector<JointWorkspace>> workspaces;  //!< a rigid-body arm config (DH / URDF)
  std::optional<io::ArmConfig> arm;     //!< that arm config (with --set), for the drive check
  DriveDesignRequest drive;             //!< the task of the drive check (none: unchecked)
  double tracking_tolerance_pct = 1.0;  //!< the task run's end error allowed [% of the move]
  std::string joint;   //!< only this joint ("" = all)
  std::string source;  //!< "CONFIG", "FIT.yaml" or "CONFIG + FIT.yaml", as the reports name it
};

//! Load and check everything a design needs; InputError (exit 2) for every bad setting, before any
//! search (the design problem is built once as a probe).
DesignInputs design_inputs(const DesignSettingsArgs& a);

//! The settings of a (CLI > the config's design: section > defaults) applied to in->ds, each origin
//! recorded in in->cfg.sources; for a front end whose joints are already in memory (the report's
//! fitted joint). InputError for an unknown name or a bad value.
void apply_design_args(const DesignSettingsArgs& a, DesignInputs* in);
//! The checks design_inputs ends with: no variable or range that the config's totals shadow, valid
//! options, and the design problem buildable (it is built once as a probe; the constraints it states
//! are recorded in the sources). InputError otherwise. Appends to in->cfg.warnings what the design
//! cannot see: a PID's integrator under a peak objective (Kv = inf at every point: a type-2 loop),
//! and a rigid-body arm under gravity whose joints have no drive data (holding and limits unchecked).
void check_design_inputs(DesignInputs* in);

//! Why a joint's varied n is searched in a box narrower than --vary n (a task with drive data):
//! per end the drive's limit that sets it ("holding_current"), "" where the --vary n box's end stays.
struct GearBoxEnds {
  std::string joint, lower, upper;
};

//! A run: the nominal designs, or the robust ones (each with its certificate).
struct DesignOutcome {
  DesignRun run;                          //!< every joint's problem and (nominal or robust) optimum
  std::vector<RobustJointDesign> robust;  //!< robust designs only
  bool all_ok = false;                    //!< every joint designed (and certified, when robust or with a task)
  std::optional<bool> certified;          //!< with a task: every joint inside its drive and tracking
  std::vector<std::string> drive_errors;  //!< why not certified, one line each
  std::string drive_text;                 //!< the drive check's table lines, one per joint
  //! With drive data, a task and n varied: per joint the n searched (the drive's gear interval for
  //! the task within the --vary n box), the table's first lines.
  std::string search_text;
  std::vector<GearBoxEnds> n_ends;  //!< per joint whose n box the drive narrowed
  //! The table's first lines: what is free (with its box and origin) and what is fixed, at which
  //! value and from where (pipeline/design_prep_variables.hpp); JSON "free" and "fixed".
  std::string variables_text;
  //! The joint's n_ends entry, nullptr when its n box is the --vary box.
  const GearBoxEnds* ends_of(const std::string& joint) const;
  std::optional<ArmSimulateResult> task_run;  //!< with a task: the certificate's run at the design
  io::Json json;                          //!< the report `--format json` prints (with "warnings", "free"
                                          //!< and "fixed")
  //! With a task: a reference outside a joint range (pipeline::task_out_of_range), for stderr; the
  //! JSON's "warnings" holds the config's, these and drive_errors.
  std::vector<std::string> warnings;
};

//! Design every joint (or in.joint) of in; note (may be empty) gets progress and refusals. With a
//! task on a rigid-body arm with drive data and n varied, each joint's n is searched only inside
//! its gear interval (pipeline::drive_gear_intervals over the --vary n box); a joint whose
//! interval misses the box is designed at the box's closest n (the least-violating one), named in
//! drive_errors with the limits that conflict and by how much, and all_ok is false (exit 1).
DesignOutcome run_design(const DesignInputs& in, const DesignNoteFn& note = {});

}  // namespace jointdyn::pipeline
