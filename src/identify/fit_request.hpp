// jointdyn/identify/fit_request.hpp: one entry point for both model families. A voltage-driven
// joint is fitted by output error (fit.hpp: J, B, R, L, Kt, Ke); a current-, torque- or
// force-driven one by IDIM-LS (mechanical.hpp: J, B, Fc, offset; R, L, Ke are not identifiable
// from such a record). A FitRequest holds the records and the options of both paths; run_fit()
// runs the one its family names and returns a FitResult whose common part (outcome, message,
// parameters) reads the same for both.
#pragma once
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "identify/mechanical.hpp"

namespace jointdyn::identify {

enum class ModelFamily {
  VoltageDriven,  //!< output error with the exact ZOH model (identify::fit)
  Mechanical,     //!< current/torque/force-driven: IDIM-LS (identify::fit_idim)
};
//! "voltage-driven (output error)" or "mechanical (IDIM-LS)".
const char* to_string(ModelFamily f);

struct FitRequest {
  ModelFamily family = ModelFamily::VoltageDriven;
  //! VoltageDriven: time-domain and frequency-response records, fitted jointly.
  std::vector<Measurement> records;
  std::vector<FrequencyMeasurement> frequency_records;
  FitOptions options;  //!< VoltageDriven only
  //! Mechanical: the record (exactly one; several are checked with validate, not fitted jointly).
  std::vector<MechanicalRecord> mechanical_records;
  IdimOptions idim;  //!< Mechanical only
  bool prismatic = false;  //!< Mechanical: parameter units m, N, kg (false: rad, N m, kg m^2)
  //! False with *error set when the records do not suit the family (none, or the other family's)
  //! or the family's options are invalid.
  bool IsValid(std::string* error) const;
};

//! How a fit ended, for either family (success >= 0).
enum class FitOutcome {
  NotRun = -1,
  Solved = 0,        //!< converged (voltage) or solved (IDIM-LS); check the parameters' identifiability
  NotConverged = 1,  //!< iteration limit: the best point is reported (voltage path only)
  Failed = 2,        //!< no result: every start failed, a rank-deficient regressor or a bad record
};
const char* to_string(FitOutcome o);

//! One fitted parameter in the vocabulary both families share.
struct FittedParameter {
  std::string name;   //!< J, B, R, L, Kt, Ke or J, B, Fc, offset, B_pos, ...
  std::string unit;   //!< SI
  double value = kNaN;   //!< the estimate (fixed: the given value; undetermined: a representative)
  double stddev = kNaN;  //!< NaN when fixed, tied or undetermined
  bool fixed = false;
  bool identifiable = false;  //!< determined by the data (false when fixed)
};

struct FitResult {
  ModelFamily family = ModelFamily::VoltageDriven;
  FitOutcome outcome = FitOutcome::NotRun;
  std::string message = "run_fit() was not called";
  std::vector<FittedParameter> parameters;  //!< in the family's order
  std::vector<std::string> undetermined;    //!< free parameters the data do not fix
  FitSummary voltage;       //!< VoltageDriven: the whole summary (records, combinations, solver)
  IdimSummary mechanical;   //!< Mechanical: the whole summary (signals, prediction, conditioning)
  std::string BriefReport() const;
};

//! Run the fit the request's family names. Asserts request.IsValid() (the caller checks it and
//! reports bad input); numerical outcomes are in FitResult::outcome.
FitResult run_fit(const FitRequest& request);

}  // namespace jointdyn::identify
