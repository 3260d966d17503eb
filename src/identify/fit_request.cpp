// jointdyn/identify/fit_request.cpp: run_fit() dispatches to the output-error or the IDIM-LS fit
// and fills the common part of the result.
#include "identify/fit_request.hpp"

#include <cassert>
#include <cmath>

namespace jointdyn::identify {
namespace {

FitOutcome outcome_of(FitStatus s) {
  switch (s) {
    case FitStatus::Converged: return FitOutcome::Solved;
    case FitStatus::NoConvergence: return FitOutcome::NotConverged;
    case FitStatus::NumericalFailure: return FitOutcome::Failed;
    case FitStatus::NotRun: return FitOutcome::NotRun;
  }
  return FitOutcome::Failed;
}

void fill_voltage(const FitSummary& s, FitResult* r) {
  r->outcome = outcome_of(s.status);
  r->message = s.message;
  r->undetermined = s.undetermined;
  for (int i = 0; i < kNumParams; ++i) {
    const size_t u = static_cast<size_t>(i);
    r->parameters.push_back({param_name(i), param_unit(i), s.params[u], s.stddev[u], s.fixed[u], s.identifiable[u]});
  }
}

void fill_mechanical(const IdimSummary& s, bool prismatic_units, FitResult* r) {
  r->outcome = s.status == IdimStatus::Solved ? FitOutcome::Solved : FitOutcome::Failed;
  r->message = s.message;
  r->undetermined = s.weak;
  if (s.status != IdimStatus::Solved) return;
  for (size_t i = 0; i < s.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const bool fixed = i < s.is_fixed.size() && s.is_fixed[i];
    r->parameters.push_back({s.names[i], mechanical_param_unit(s.names[i], prismatic_units), s.theta(k), s.stddev(k),
                             fixed, !fixed && std::isfinite(s.stddev(k))});
  }
}

}  // namespace

const char* to_string(ModelFamily f) {
  switch (f) {
    case ModelFamily::VoltageDriven: return "voltage-driven (output error)";
    case ModelFamily::Mechanical: return "mechanical (IDIM-LS)";
  }
  return "?";
}

const char* to_string(FitOutcome o) {
  switch (o) {
    case FitOutcome::NotRun: return "not_run";
    case FitOutcome::Solved: return "solved";
    case FitOutcome::NotConverged: return "not_converged";
    case FitOutcome::Failed: return "failed";
  }
  return "?";
}

bool FitRequest::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (family == ModelFamily::VoltageDriven) {
    if (!mechanical_records.empty()) return fail("a voltage-driven fit takes Measurement records, not mechanical ones");
    if (records.empty() && frequency_records.empty()) return fail("no record to fit");
    if (const std::string e = frequency_record_error(options, !frequency_records.empty()); !e.empty()) return fail(e);
    return options.IsValid(error);
  }
  if (!records.empty() || !frequency_records.empty())
    return fail("a mechanical (IDIM-LS) fit takes a MechanicalRecord, not voltage-driven records");
  if (mechanical_records.size() != 1)
    return fail("a mechanical (IDIM-LS) fit takes exactly one record (" + std::to_string(mechanical_records.size()) +
                " given)");
  return idim.IsValid(error);
}

std::string FitResult::BriefReport() const {
  return family == ModelFamily::VoltageDriven ? voltage.BriefReport() : mechanical.BriefReport();
}

FitResult run_fit(const FitRequest& request) {
  std::string err;
  (void)err;
  assert(request.IsValid(&err));
  FitResult r;
  r.family = request.family;
  if (request.family == ModelFamily::VoltageDriven) {
    r.voltage = fit(request.records, request.frequency_records, request.options);
    fill_voltage(r.voltage, &r);
  } else {
    r.mechanical = fit_idim(request.mechanical_records.front(), request.idim);
    fill_mechanical(r.mechanical, request.prismatic, &r);
  }
  return r;
}

}  // namespace jointdyn::identify
