// jointdyn/identify/fit_report.cpp: the fit's vocabulary (parameter names and units, status and
// loss names) and its reports (FitSummary::BriefReport, FullReport).
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "identify/fit.hpp"
#include "core/format.hpp"
#include "model/joint_fields.hpp"

namespace jointdyn::identify {

const char* param_name(int p) {
  static const char* n[] = {"J", "B", "R", "L", "Kt", "Ke"};
  return (p >= 0 && p < kNumParams) ? n[p] : "?";
}
model::JointParams fitted_joint(const FitSummary& s, const std::string& name) {
  model::JointParams joint;
  joint.name = name;
  for (int i = 0; i < kNumParams; ++i)
    model::set_field(&joint, *model::find_joint_field(param_name(i)), s.params[static_cast<size_t>(i)]);
  joint.gear_ratio = s.gear_ratio;
  return joint;
}

const char* param_unit(int p) {
  const model::JointField* f = (p >= 0 && p < kNumParams) ? model::find_joint_field_by_name(param_name(p)) : nullptr;
  return f ? f->unit : "?";
}
int param_index(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  static const char* n[] = {"j", "b", "r", "l", "kt", "ke"};
  for (int i = 0; i < kNumParams; ++i)
    if (s == n[i]) return i;
  return -1;
}
const char* to_string(LossKind k) {
  switch (k) {
    case LossKind::Squared: return "squared";
    case LossKind::Huber: return "huber";
    case LossKind::Cauchy: return "cauchy";
  }
  return "?";
}
bool parse_loss(const std::string& word, LossKind* out) {
  for (LossKind k : {LossKind::Squared, LossKind::Huber, LossKind::Cauchy})
    if (word == to_string(k)) return *out = k, true;
  return false;
}
const std::vector<std::string>& loss_names() {
  static const std::vector<std::string> k{to_string(LossKind::Squared), to_string(LossKind::Huber),
                                          to_string(LossKind::Cauchy)};
  return k;
}
const char* to_string(FitStatus s) {
  switch (s) {
    case FitStatus::NotRun: return "not_run";
    case FitStatus::Converged: return "converged";
    case FitStatus::NoConvergence: return "no_convergence";
    case FitStatus::NumericalFailure: return "numerical_failure";
  }
  return "?";
}
const char* to_string(FrfOutput o) {
  switch (o) {
    case FrfOutput::Position: return "position";
    case FrfOutput::Velocity: return "velocity";
    case FrfOutput::Current: return "current";
  }
  return "?";
}
bool parse_frf_output(const std::string& word, FrfOutput* out) {
  for (FrfOutput o : {FrfOutput::Position, FrfOutput::Velocity, FrfOutput::Current})
    if (word == to_string(o)) return *out = o, true;
  return false;
}
const std::vector<std::string>& frf_output_names() {
  static const std::vector<std::string> k{to_string(FrfOutput::Position), to_string(FrfOutput::Velocity),
                                          to_string(FrfOutput::Current)};
  return k;
}

namespace {
std::string num(double v, int sig = 6) { return std::isnan(v) ? "-" : core::format_g(v, sig); }
}  // namespace

std::string FitSummary::BriefReport() const {
  std::ostringstream o;
  o << "fit: " << to_string(status) << ", " << starts << " start(s), " << iterations << " iterations, "
    << num(total_time_s * 1e3, 3) << " ms, reduced chi2 " << num(reduced_chi2, 4) << "; " << message;
  if (!stages.empty()) {
    o << "; started from a fit of the records' first";
    for (size_t k = stages.size(); k-- > 0;)
      o << " " << stages[k].samples << " samples (" << stages[k].iterations << " iterations"
        << (stages[k].used ? "" : ", not good: not used") << ")" << (k ? ", itself from" : "");
  }
  return o.str();
}

std::string FitSummary::FullReport() const {
  std::ostringstream o;
  o << BriefReport() << "\n";
  o << "parameter        value          std            identifiable\n";
  for (int i = 0; i < kNumParams; ++i) {
    char b[160];
    const std::string state = fixed[i] ? "fixed" : (i == kKe && tied_ke) ? (identifiable[i] ? "tied to Kt" : "no (tied to Kt)")
                                       : identifiable[i] ? "yes" : "NO";
    const std::string v = (fixed[i] || identifiable[i]) ? num(params[i]) : "(" + num(params[i], 3) + ")";
    std::snprintf(b, sizeof b, "%-4s %-10s  %-14s %-14s %s\n", param_name(i), param_unit(i), v.c_str(),
                  num(stddev[i], 3).c_str(), state.c_str());
    o << b;
  }
  o << "combinations:\n";
  for (const auto& c : combinations) {
    char b[200];
    std::snprintf(b, sizeof b, "  %-8s = %-14s std %-12s %-12s %s%s\n", c.name.c_str(), num(c.value).c_str(),
                  num(c.stddev, 3).c_str(), c.unit.c_str(), c.formula.c_str(), c.determined ? "" : "  (undetermined)");
    o << b;
  }
  for (const auto& c : totals) {
    char b[160];
    std::snprintf(b, sizeof b, "  %-18s fit %6.2f %%  rms %-12s noise %s\n", c.channel.c_str(), c.fit_percent,
                  num(c.rms, 4).c_str(), num(c.noise, 3).c_str());
    o << b;
  }
  o << "singular values (normalized Jacobian):";
  for (double v : singular_values) o << " " << num(v, 3);
  o << "\n";
  if (!advice.empty()) o << "advice: " << advice << "\n";
  o << "solver: " << termination << ", initial cost " << num(initial_cost, 4) << ", final cost " << num(final_cost, 6)
    << ", best start " << best_start + 1 << "\n";
  return o.str();
}

}  // namespace jointdyn::identify
