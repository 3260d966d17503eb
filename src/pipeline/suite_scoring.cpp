// jointdyn/pipeline/suite_scoring.cpp
#include "pipeline/suite_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.hpp"
#include "io/writers/output.hpp"
#include "io/text/text.hpp"
#include "model/combinations.hpp"

namespace jointdyn::pipeline {
namespace {

constexpr double kNaNd = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) { return std::isnan(v) ? std::string() : io::format_double(v); }

}  // namespace

// The true values of the combinations identify::fit reports (model/combinations.hpp, the one
// definition; tau1/tau2 are NaN for complex poles and then not scored).
std::map<std::string, double> true_combinations(const io::SuiteTruth& t) {
  const model::Lumped<double> p{t.value[identify::kJ], t.value[identify::kB], t.value[identify::kR],
                                t.value[identify::kL], t.value[identify::kKt],
                                t.gear_ratio * t.value[identify::kKe]};  // Kb = n Ke
  const auto values = model::combinations(p);
  std::map<std::string, double> c;
  for (size_t k = 0; k < values.size(); ++k) c[model::kCombinationTable[k].name] = values[k];
  return c;
}

void score_against_truth(const identify::FitSummary& f, const io::SuiteTruth& truth, double tolerance_rel,
                         io::SuiteRow* row) {
  row->tolerance_rel = tolerance_rel;
  auto score = [&](const std::string& name, double estimate, double true_value) {
    const double e = std::abs(estimate - true_value) / std::abs(true_value);
    if (std::isnan(row->max_rel_error) || !(e <= row->max_rel_error)) {
      row->max_rel_error = std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
      row->max_rel_error_param = name;
    }
  };
  std::vector<int> check = truth.check;
  if (check.empty())
    for (int p = 0; p < identify::kNumParams; ++p)
      if (f.identifiable[p]) check.push_back(p);
  for (int p : check) score(identify::param_name(p), f.params[p], truth.value[p]);
  // Parameters the data do not fix are not scored; the combinations they do fix are.
  if (truth.check.empty() && !f.all_identifiable) {
    const auto combos = true_combinations(truth);
    for (const auto& c : f.combinations) {
      const auto it = combos.find(c.name);
      if (c.determined && it != combos.end() && std::isfinite(it->second)) score(c.name, c.value, it->second);
    }
  }
  // Nothing determined by the data to compare: the truth check cannot pass.
  row->truth_check = row->max_rel_error <= row->tolerance_rel ? "pass" : "fail";
}

io::SuiteSummary summarize(const std::vector<io::SuiteRow>& rows) {
  io::SuiteSummary s;
  for (const auto& r : rows) {
    ++s.datasets;
    s.samples += r.samples;
    if (r.truth_check != "none" && !r.truth_check.empty()) ++s.with_truth;
    if (r.truth_check == "pass") ++s.truth_pass;
    if (r.truth_check == "fail") ++s.truth_fail;
    if (r.status == "converged") ++s.converged;
    if (r.identifiable == "yes") ++s.identifiable;
    if (!r.design_status.empty()) {
      ++s.designs;
      if (io::design_succeeded(r.design_status)) ++s.designs_ok;
    }
    if (r.failed()) ++s.failed;
    for (double f : {r.fit_position_pct, r.fit_velocity_pct, r.fit_current_pct})
      if (!std::isnan(f) && (std::isnan(s.min_fit_pct) || f < s.min_fit_pct)) {
        s.min_fit_pct = f;
        s.min_fit_id = r.id;
      }
    if (!std::isnan(r.max_rel_error) && (std::isnan(s.worst_rel_error) || r.max_rel_error > s.worst_rel_error)) {
      s.worst_rel_error = r.max_rel_error;
      s.worst_rel_error_id = r.id;
    }
    if (std::isfinite(r.time_s)) s.cpu_time_s += r.time_s;
  }
  return s;
}

void record_estimates(const identify::FitSummary& f, io::SuiteRow* row) {
  row->J_std = f.stddev[identify::kJ];
  row->B_std = f.stddev[identify::kB];
  row->R_std = f.stddev[identify::kR];
  row->L_std = f.stddev[identify::kL];
  row->Kt_std = f.stddev[identify::kKt];
  row->Ke_std = f.stddev[identify::kKe];
  std::string det;
  for (int p = 0; p < identify::kNumParams; ++p)
    if (f.identifiable[p]) det += (det.empty() ? "" : " ") + std::string(identify::param_name(p));
  const std::pair<const char*, std::pair<double*, double*>> slots[] = {
      {"b0", {&row->b0, &row->b0_std}},         {"a1", {&row->a1, &row->a1_std}},
      {"a0", {&row->a0, &row->a0_std}},         {"dc_gain", {&row->dc_gain, &row->dc_gain_std}},
      {"tau1", {&row->tau1, &row->tau1_std}},   {"tau2", {&row->tau2, &row->tau2_std}}};
  for (const auto& c : f.combinations)
    for (const auto& [name, slot] : slots)
      if (c.name == name) {
        *slot.first = c.value;
        *slot.second = c.stddev;
        if (c.determined) det += (det.empty() ? "" : " ") + c.name;
      }
  row->determined = det;
  row->has_estimates = true;
}

bool BaselineTolerances::IsValid(std::string* error) const {
  const std::pair<const char*, double> v[] = {{"drift_sigma", drift_sigma},
                                              {"drift_rel", drift_rel},
                                              {"fit_pct_drop", fit_pct_drop},
                                              {"rel_error_factor", rel_error_factor},
                                              {"rel_error_abs", rel_error_abs},
                                              {"design_objective_rel", design_objective_rel}};
  for (const auto& [name, x] : v)
    if (!(x > 0) || !std::isfinite(x)) {
      if (error) *error = std::string(name) + " = " + io::format_double(x) + " should be a finite number > 0";
      return false;
    }
  return true;
}

BaselineTolerances resolve_tolerances(const io::Suite* suite, double flag_drift_sigma, double flag_drift_rel) {
  BaselineTolerances t;
  if (suite && !std::isnan(suite->drift_sigma)) t.drift_sigma = suite->drift_sigma;
  if (suite && !std::isnan(suite->drift_rel)) t.drift_rel = suite->drift_rel;
  auto flag = [](double v, const char* name, const char* what, double* out) {
    if (std::isnan(v)) return;
    if (!(v > 0) || !std::isfinite(v))
      throw InputError(std::string(name) + " " + io::format_double(v), std::string("should be a finite number > 0 (") +
                                                                          what + ")");
    *out = v;
  };
  flag(flag_drift_sigma, "--drift-sigma", "standard deviations, e.g. 5", &t.drift_sigma);
  flag(flag_drift_rel, "--drift-rel", "a relative change, e.g. 0.02 for 2 %", &t.drift_rel);
  return t;
}

std::vector<io::DriftEntry> drift_between(const io::SuiteRow& b, const io::SuiteRow& r) {
  std::vector<io::DriftEntry> out;
  if (!b.has_estimates || !r.has_estimates) return out;
  const auto be = io::row_estimates(b), ce = io::row_estimates(r);
  for (size_t k = 0; k < be.size(); ++k) {
    if (!be[k].determined || !ce[k].determined) continue;
    if (!std::isfinite(be[k].value) || !std::isfinite(ce[k].value) || be[k].value == 0.0) continue;
    io::DriftEntry d;
    d.id = r.id;
    d.field = be[k].name;
    d.baseline = be[k].value;
    d.current = ce[k].value;
    d.baseline_std = be[k].stddev;
    d.current_std = ce[k].stddev;
    const double change = d.current - d.baseline;
    d.rel = change / std::abs(d.baseline);
    const double sb = std::isfinite(d.baseline_std) ? d.baseline_std : 0.0;
    const double sc = std::isfinite(d.current_std) ? d.current_std : 0.0;
    const double s = std::sqrt(sb * sb + sc * sc);
    d.z = s > 0 ? change / s : (change == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), change));
    out.push_back(d);
  }
  return out;
}

double fit_pct_sigma(double fit_pct, long samples) {
  if (!std::isfinite(fit_pct) || samples <= 0) return kNaNd;
  return std::abs(100.0 - fit_pct) / std::sqrt(2.0 * static_cast<double>(samples));
}

namespace {

//! Collects the findings of one dataset.
struct Findings {
  io::BaselineComparison* c;
  const std::string& id;
  void operator()(bool worse, bool better, const std::string& field, const std::string& bv, const std::string& cv,
                  const std::string& why, double rel = kNaNd, double z = kNaNd) const {
    if (worse) c->regressions.push_back({id, field, bv, cv, why, rel, z});
    else if (better) c->improvements.push_back({id, field, bv, cv, why, rel, z});
  }
};

//! A change or a sigma count for people: 3 significant digits, trailing zeros kept ("15.0", "7.07").
std::string amount(double v) {
  char buf[48];
  if (std::isfinite(v) && std::abs(v) >= 1000 && std::abs(v) < 1e9) {
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  if (!std::isfinite(v) || std::abs(v) >= 1000 || (v != 0 && std::abs(v) < 0.01)) return io::format_sig(v, 3);
  std::snprintf(buf, sizeof buf, "%#.3g", v);
  std::string t = buf;
  if (!t.empty() && t.back() == '.') t.pop_back();
  return t;
}

//! "+15.1 %"
std::string signed_pct(double rel) { return (rel >= 0 ? "+" : "") + amount(rel * 100) + " %"; }

void compare_verdicts(const io::SuiteRow& b, const io::SuiteRow& r, const Findings& flag) {
  flag(b.truth_check == "pass" && r.truth_check != "pass", b.truth_check != "pass" && r.truth_check == "pass",
       "truth_check", b.truth_check, r.truth_check, "truth_check: " + b.truth_check + " -> " + r.truth_check);
  flag(b.status == "converged" && r.status != "converged", b.status != "converged" && r.status == "converged",
       "status", b.status, r.status, "status: " + b.status + " -> " + r.status + " (fit status changed)");
  flag(b.identifiable == "yes" && r.identifiable != "yes", b.identifiable != "yes" && r.identifiable == "yes",
       "identifiable", b.identifiable, r.identifiable,
       "identifiable: " + b.identifiable + " -> " + r.identifiable +
           (r.undetermined.empty() ? "" : " (not determined: " + r.undetermined + ")"));
}

void compare_fit_percent(const io::SuiteRow& b, const io::SuiteRow& r, const BaselineTolerances& tol,
                         const Findings& flag) {
  const std::pair<const char*, std::pair<double, double>> fits[] = {
      {"fit_position_pct", {b.fit_position_pct, r.fit_position_pct}},
      {"fit_velocity_pct", {b.fit_velocity_pct, r.fit_velocity_pct}},
      {"fit_current_pct", {b.fit_current_pct, r.fit_current_pct}}};
  for (const auto& [name, v] : fits) {
    const double bv = v.first, cv = v.second;
    if (std::isnan(bv)) continue;
    if (std::isnan(cv)) {
      flag(true, false, name, num(bv), "",
           std::string(name) + ": " + io::format_sig(bv) + " -> - (channel no longer scored)");
      continue;
    }
    const double sb = fit_pct_sigma(bv, b.samples), sc = fit_pct_sigma(cv, r.samples);
    const double s = std::sqrt((std::isfinite(sb) ? sb * sb : 0.0) + (std::isfinite(sc) ? sc * sc : 0.0));
    const double limit = std::max(tol.fit_pct_drop, tol.drift_sigma * s);
    const double drop = bv - cv;
    const double z = s > 0 ? -drop / s : kNaNd;
    flag(drop > limit, drop < -limit, name, num(bv), num(cv),
         std::string(name) + ": " + io::format_sig(bv) + " -> " + io::format_sig(cv) + " (" + (drop > 0 ? "-" : "+") +
             amount(std::abs(drop)) + " points, " + amount(std::abs(drop) / s) +
             " sigma of the noise; limits " + io::format_number(tol.fit_pct_drop) + " points and " +
             io::format_number(tol.drift_sigma) + " sigma = " + amount(limit) + " points)",
         (cv - bv) / std::abs(bv), z);
  }
}

//! The current estimate named by max_rel_error_param: its sigma relative to its value (NaN: unknown).
double relative_sigma_of(const io::SuiteRow& r, const std::string& name) {
  for (const auto& e : io::row_estimates(r))
    if (e.name == name && std::isfinite(e.stddev) && e.value != 0) return e.stddev / std::abs(e.value);
  return kNaNd;
}

void compare_truth_error(const io::SuiteRow& b, const io::SuiteRow& r, const BaselineTolerances& tol,
                         const Findings& flag) {
  if (std::isnan(b.max_rel_error)) return;
  if (std::isnan(r.max_rel_error)) {
    flag(true, false, "max_rel_error", num(b.max_rel_error), "",
         "max_rel_error: " + io::format_sig(b.max_rel_error) + " -> - (no longer checked against the truth)");
    return;
  }
  const double allowed = std::max(tol.rel_error_factor * b.max_rel_error, b.max_rel_error + tol.rel_error_abs);
  const double better_below = std::min(b.max_rel_error / tol.rel_error_factor, b.max_rel_error - tol.rel_error_abs);
  // How many of its own sigmas the estimate is from the truth (unknown sigma: the size alone decides).
  const double s_rel = relative_sigma_of(r, r.max_rel_error_param);
  const double z = std::isfinite(s_rel) && s_rel > 0 ? r.max_rel_error / s_rel : kNaNd;
  const bool significant = !(z <= tol.drift_sigma);
  std::string why = "max_rel_error: " + io::format_sig(b.max_rel_error) + " -> " + io::format_sig(r.max_rel_error) +
                    " (" + r.max_rel_error_param;
  if (std::isfinite(z)) why += ", " + amount(z) + " sigma from the truth";
  why += "; limits " + io::format_number(allowed, 3) + " = max(" + io::format_number(tol.rel_error_factor, 3) +
         " x, +" + io::format_number(tol.rel_error_abs, 3) + ") and " + io::format_number(tol.drift_sigma) + " sigma)";
  flag(r.max_rel_error > allowed && significant, r.max_rel_error < better_below, "max_rel_error", num(b.max_rel_error),
       num(r.max_rel_error), why, (r.max_rel_error - b.max_rel_error) / std::abs(b.max_rel_error), z);
}

void compare_design(const io::SuiteRow& b, const io::SuiteRow& r, const BaselineTolerances& tol, const Findings& flag) {
  if (b.design_status.empty()) return;
  const bool b_ok = io::design_succeeded(b.design_status), r_ok = io::design_succeeded(r.design_status);
  flag(b_ok && !r_ok, !b_ok && r_ok, "design_status", b.design_status, r.design_status,
       "design_status: " + b.design_status + " -> " + r.design_status);
  if (!(b_ok && r_ok && std::isfinite(b.design_objective))) return;
  const double scale = std::max(std::abs(b.design_objective), 1e-9);
  const double fall = (b.design_objective - r.design_objective) / scale;
  flag(!(fall <= tol.design_objective_rel), fall < -tol.design_objective_rel, "design_objective",
       num(b.design_objective), num(r.design_objective),
       "design_objective: " + io::format_sig(b.design_objective) + " -> " + io::format_sig(r.design_objective) + " (" +
           signed_pct(-fall) + "; limit " + io::format_number(tol.design_objective_rel * 100, 3) + " %)",
       -fall);
}

void compare_drift(const io::SuiteRow& b, const io::SuiteRow& r, const BaselineTolerances& tol, const Findings& flag,
                   io::BaselineComparison* c) {
  if (!b.has_estimates || !r.has_estimates) {
    c->drift_unchecked.push_back(r.id);
    return;
  }
  ++c->drift_compared;
  const auto drifts = drift_between(b, r);
  const io::DriftEntry* largest = nullptr;
  for (const auto& d : drifts) {
    if (!largest || std::abs(d.z) > std::abs(largest->z)) largest = &d;
    const bool beyond = std::abs(d.z) > tol.drift_sigma && std::abs(d.rel) > tol.drift_rel;
    if (!beyond) continue;
    flag(true, false, d.field, num(d.baseline), num(d.current),
         d.field + ": " + io::format_sig(d.baseline) + " -> " + io::format_sig(d.current) + " (" + signed_pct(d.rel) +
             ", " + amount(std::abs(d.z)) + " sigma; limits " + io::format_number(tol.drift_rel * 100, 3) +
             " % and " + io::format_number(tol.drift_sigma, 3) + " sigma)",
         d.rel, d.z);
  }
  if (largest) c->largest_drift.push_back(*largest);
}

}  // namespace

io::BaselineComparison compare_with_baseline(const std::vector<io::SuiteRow>& current,
                                             const std::vector<io::SuiteRow>& baseline, const BaselineTolerances& tol,
                                             bool sharded) {
  std::string err;
  if (!tol.IsValid(&err)) throw InputError("--baseline", err);
  io::BaselineComparison c;
  c.missing_is_regression = !sharded;
  std::map<std::string, const io::SuiteRow*> base;
  for (const auto& b : baseline) base[b.id] = &b;
  std::map<std::string, bool> seen;
  for (const auto& r : current) {
    const auto it = base.find(r.id);
    if (it == base.end()) {
      c.new_ids.push_back(r.id);
      continue;
    }
    seen[r.id] = true;
    ++c.compared;
    const io::SuiteRow& b = *it->second;
    const Findings flag{&c, r.id};
    compare_verdicts(b, r, flag);
    compare_fit_percent(b, r, tol, flag);
    compare_truth_error(b, r, tol, flag);
    compare_design(b, r, tol, flag);
    compare_drift(b, r, tol, flag, &c);
  }
  for (const auto& b : baseline)
    if (!seen.count(b.id)) c.missing_ids.push_back(b.id);
  return c;
}

std::vector<io::SuiteRow> merge_results(const std::vector<std::string>& paths) {
  std::vector<io::SuiteRow> all;
  std::map<std::string, std::string> origin;  // id -> file
  for (const auto& p : paths) {
    for (auto& r : io::read_results_csv(p)) {
      const auto it = origin.find(r.id);
      if (it != origin.end())
        throw InputError(p, "dataset '" + r.id + "' is also in " + it->second +
                                " (overlapping shards, or the same shard given twice)");
      origin[r.id] = p;
      all.push_back(std::move(r));
    }
  }
  io::sort_rows(&all);
  return all;
}

}  // namespace jointdyn::pipeline
