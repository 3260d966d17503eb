// jointdyn/pipeline/suite_scoring.cpp
#include "pipeline/suite_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "io/output.hpp"
#include "io/text.hpp"
#include "model/combinations.hpp"

namespace jointdyn::pipeline {
namespace {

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

io::BaselineComparison compare_with_baseline(const std::vector<io::SuiteRow>& current, const std::vector<io::SuiteRow>& baseline,
                                         const BaselineTolerances& tol, bool sharded) {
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
    auto flag = [&](bool worse, bool better, const std::string& field, const std::string& bv, const std::string& cv,
                    const std::string& why) {
      if (worse) c.regressions.push_back({r.id, field, bv, cv, why});
      else if (better) c.improvements.push_back({r.id, field, bv, cv, why});
    };
    flag(b.truth_check == "pass" && r.truth_check != "pass", b.truth_check != "pass" && r.truth_check == "pass",
         "truth_check", b.truth_check, r.truth_check, "truth check changed");
    flag(b.status == "converged" && r.status != "converged", b.status != "converged" && r.status == "converged",
         "status", b.status, r.status, "fit status changed");
    flag(b.identifiable == "yes" && r.identifiable != "yes", b.identifiable != "yes" && r.identifiable == "yes",
         "identifiable", b.identifiable, r.identifiable, "identifiability verdict changed");
    const std::pair<const char*, std::pair<double, double>> fits[] = {
        {"fit_position_pct", {b.fit_position_pct, r.fit_position_pct}},
        {"fit_velocity_pct", {b.fit_velocity_pct, r.fit_velocity_pct}},
        {"fit_current_pct", {b.fit_current_pct, r.fit_current_pct}}};
    for (const auto& [name, v] : fits) {
      const double bv = v.first, cv = v.second;
      if (std::isnan(bv)) continue;
      if (std::isnan(cv)) {
        flag(true, false, name, num(bv), "", "channel no longer scored");
        continue;
      }
      const double drop = bv - cv;
      flag(drop > tol.fit_pct_drop, drop < -tol.fit_pct_drop, name, num(bv), num(cv),
           "fit percent " + std::string(drop > 0 ? "dropped" : "rose") + " by " + io::format_number(std::abs(drop), 3) +
               " points (tolerance " + io::format_number(tol.fit_pct_drop, 3) + ")");
    }
    if (!std::isnan(b.max_rel_error)) {
      const double allowed = std::max(tol.rel_error_factor * b.max_rel_error, b.max_rel_error + tol.rel_error_abs);
      if (std::isnan(r.max_rel_error)) {
        flag(true, false, "max_rel_error", num(b.max_rel_error), "", "no longer checked against the truth");
      } else {
        const double better_below = std::min(b.max_rel_error / tol.rel_error_factor, b.max_rel_error - tol.rel_error_abs);
        flag(r.max_rel_error > allowed, r.max_rel_error < better_below, "max_rel_error", num(b.max_rel_error),
             num(r.max_rel_error),
             "largest relative parameter error " + io::format_number(r.max_rel_error, 3) + " vs " +
                 io::format_number(b.max_rel_error, 3) + " (allowed up to " + io::format_number(allowed, 3) + ")");
      }
    }
    if (!b.design_status.empty()) {
      const bool b_ok = io::design_succeeded(b.design_status), r_ok = io::design_succeeded(r.design_status);
      flag(b_ok && !r_ok, !b_ok && r_ok, "design_status", b.design_status, r.design_status, "design status changed");
      if (b_ok && r_ok && std::isfinite(b.design_objective)) {
        const double scale = std::max(std::abs(b.design_objective), 1e-9);
        const double fall = (b.design_objective - r.design_objective) / scale;
        flag(!(fall <= tol.design_objective_rel), fall < -tol.design_objective_rel, "design_objective",
             num(b.design_objective), num(r.design_objective),
             "design objective changed by " + io::format_number(-fall * 100, 3) + " % (tolerance " +
                 io::format_number(tol.design_objective_rel * 100, 3) + " %)");
      }
    }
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
