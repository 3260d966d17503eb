// jointdyn/identify/fit.cpp: the fit driver. One stage reads as the method's outline: check the
// request, start from a coarse stage or the data (identify/initial_guess.hpp), build the problem
// (identify/fit_problem.hpp), solve from several starts (identify/fit_stages.hpp), then what the
// data determine (identify/identifiability.hpp) and the per-record figures (fit_figures.hpp).
#include "identify/fit.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/memory.hpp"
#include "identify/fit_figures.hpp"
#include "identify/fit_problem.hpp"
#include "identify/fit_stages.hpp"
#include "identify/identifiability.hpp"
#include "identify/initial_guess.hpp"
#include "identify/motor_terms.hpp"
#include "identify/noise_levels.hpp"
#include "identify/record_checks.hpp"

namespace jointdyn::identify {

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  for (int i = 0; i < kNumParams; ++i) {
    const std::string n = param_name(i);
    if (!std::isnan(initial[i]) && !(std::isfinite(initial[i]) && initial[i] > 0))
      return fail("initial " + n + " should be a finite value > 0");
    if (!std::isnan(fixed[i]) && !(std::isfinite(fixed[i]) && fixed[i] > 0))
      return fail("fixed " + n + " should be a finite value > 0");
    if (!std::isnan(lower[i]) && !(lower[i] > 0)) return fail("lower bound of " + n + " should be > 0");
    if (!std::isnan(upper[i]) && !(upper[i] > 0)) return fail("upper bound of " + n + " should be > 0");
    if (!std::isnan(lower[i]) && !std::isnan(upper[i]) && !(lower[i] < upper[i]))
      return fail("bounds of " + n + ": lower should be < upper");
  }
  if (tie_ke_to_kt && !std::isnan(fixed[kKe]) && std::isnan(fixed[kKt]))
    return fail("Ke is tied to Kt: fix Kt instead (or untie Ke)");
  if (!(gear_ratio > 0 && std::isfinite(gear_ratio))) return fail("gear_ratio should be > 0");
  if (!(loss_scale > 0)) return fail("loss_scale should be > 0");
  if (!(outlier_sigmas >= 0)) return fail("outlier_sigmas should be >= 0 (0: no outlier search)");
  if (!(max_outlier_fraction >= 0 && max_outlier_fraction <= 1)) return fail("max_outlier_fraction should be in [0, 1]");
  if (max_starts < 1) return fail("max_starts should be >= 1");
  if (!(restart_spread >= 1.0)) return fail("restart_spread should be >= 1");
  if (max_iterations < 1) return fail("max_iterations should be >= 1");
  if (!(rank_tolerance > 0 && rank_tolerance < 1)) return fail("rank_tolerance should be in (0, 1)");
  if (!(coarse_fraction > 0 && coarse_fraction < 1)) return fail("coarse_fraction should be in (0, 1)");
  if (!(initial_trust_region_radius > 0) || !(warm_trust_region_radius > 0))
    return fail("trust-region radii should be > 0");
  if (input_delay_samples < 0) return fail("input_delay_samples should be >= 0");
  if (max_input_delay_samples < -1 || max_input_delay_samples > kMaxInputDelaySamples)
    return fail("max_input_delay_samples should be in 0.." + std::to_string(kMaxInputDelaySamples) + " (or -1: given)");
  for (int t = 0; t < kNumMotorTerms; ++t) {
    const double v = motor_terms_given[static_cast<size_t>(t)];
    if (!std::isfinite(v) || (t != kOffset && v < 0))
      return fail(std::string("given ") + motor_term_name(t) + " should be " + (t == kOffset ? "finite" : ">= 0"));
  }
  bool any_free = false;
  for (int i = 0; i < kNumParams; ++i)
    if (std::isnan(fixed[i]) && !(i == kKe && tie_ke_to_kt)) any_free = true;
  for (bool e : estimate_motor_terms) any_free = any_free || e;
  if (!any_free && !estimate_x0 && !estimate_offsets) return fail("every parameter is fixed: nothing to fit");
  return true;
}

namespace {

using namespace internal;

//! Time since the stage began, and the --verbose progress lines that report it.
class Progress {
 public:
  explicit Progress(bool verbose) : verbose_(verbose), t0_(std::chrono::steady_clock::now()) {}
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  void mark(const char* step) const {
    if (verbose_) std::fprintf(stderr, "fit: %-10s at %.1f ms\n", step, 1e3 * seconds());
  }

 private:
  bool verbose_;
  std::chrono::steady_clock::time_point t0_;
};

//! FitOptions::retain_freed_memory (core/memory.hpp).
void retain_freed_memory(const FitOptions& o) {
  if (o.retain_freed_memory) jointdyn::retain_freed_memory();
}

//! Valid options and some data; otherwise s says why (NumericalFailure).
bool check_request(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                   const FitOptions& o, FitSummary* s) {
  std::string err;
  if (!o.IsValid(&err)) {
    s->status = FitStatus::NumericalFailure;
    s->message = "invalid options: " + err;
    return false;
  }
  if (const std::string e = frequency_record_error(o, !frf.empty()); !e.empty()) {
    s->status = FitStatus::NumericalFailure;
    s->message = "invalid options: " + e;
    return false;
  }
  if (records.empty() && frf.empty()) {
    s->status = FitStatus::NumericalFailure;
    s->message = "no data";
    return false;
  }
  for (const auto& m : records) {
    assert(m.t_s.size() == m.voltage_V.size());
    assert(m.has_position() || m.has_velocity() || m.has_current());
    (void)m;
  }
  return true;
}

FitSummary fit_stage(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                     const FitOptions& o, Coarse* stage_out);

//! Coarse to fine (FitOptions::coarse_min_samples): long records start from a fit of their
//! first coarse_fraction, itself staged the same way. Not good: fit the full records directly.
Coarse coarse_stage(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                    const FitOptions& o, const std::vector<std::array<double, 3>>& noise, const Progress& clock) {
  Coarse coarse;
  const size_t total = total_samples(records);
  if (o.coarse_min_samples == 0 || total <= o.coarse_min_samples) return coarse;
  const std::vector<Measurement> head = prefixes(records, noise, o.coarse_fraction);
  const size_t head_samples = total_samples(head);
  if (head_samples >= total) return coarse;
  fit_stage(head, frf, o, &coarse);
  if (!coarse.stages.empty()) coarse.stages.back().used = coarse.good;
  if (o.verbose)
    std::fprintf(stderr, "fit: coarse stage on %zu of %zu samples %s, at %.1f ms\n", head_samples, total,
                 coarse.good ? "good: its result is the start" : "not good: fitting the full records directly",
                 1e3 * clock.seconds());
  return coarse;
}

//! The best solve into the problem and s: parameters, cost, reduced chi^2, status, bounds hit.
void take_solution(const BestSolve& best, const FreeSet& fs, const FitOptions& o, FitProblem* problem,
                   FitSummary* s) {
  double* theta = problem->theta();
  std::copy(best.theta.begin(), best.theta.end(), theta);
  problem->extra() = best.extra;
  s->final_cost = best.cost;
  s->reduced_chi2 = 2.0 * best.cost / std::max(1, problem->num_residuals() - problem->num_free());
  s->termination = best.solve.termination;
  s->status = best.solve.converged ? FitStatus::Converged : FitStatus::NoConvergence;
  for (int i = 0; i < kNumParams; ++i) s->params[i] = std::exp(theta[i]);
  if (o.tie_ke_to_kt) s->params[kKe] = s->params[kKt];
  for (int i : fs.free) {
    s->at_bound[i] = (!std::isnan(o.lower[i]) && theta[i] <= std::log(o.lower[i]) + 1e-6) ||
                     (!std::isnan(o.upper[i]) && theta[i] >= std::log(o.upper[i]) - 1e-6);
  }
}

//! A coarse stage's result for the next: good when converged, chi^2 as for a correct model, on
//! no bound, not run away, and every free direction determined (a prefix without excitation
//! determines nothing: no warm start then).
Coarse hand_over(const FitSummary& s, const BestSolve& best, const Identifiability& id, const FitProblem& problem,
                 const FreeSet& fs, const StartPlan& plan, const FitOptions& o, const Coarse& coarse,
                 size_t samples, int own_iterations) {
  Coarse out;
  out.good = best.solve.converged && s.reduced_chi2 < o.good_reduced_chi2 && !on_bound(problem.theta(), fs, o) &&
             !runaway(problem.theta(), fs, plan.runaway_reference()) && id.null_dirs.empty();
  out.params = s.params;
  out.initial = s.initial;
  out.stages = coarse.stages;
  out.stages.push_back({samples, own_iterations, s.starts, false});
  return out;
}

//! The channels' weights after the first solve (identify/noise_levels.hpp): the levels the
//! problem was built with, the effective options (Cauchy loss after isolated outliers) and the
//! outliers of the last residual scan.
struct Weighting {
  std::vector<RecordLevels> levels;
  FitOptions options;
  std::vector<ChannelOutliers> outliers;
  bool floor_binds = false;
};

ParamArray params_of(const std::array<double, kNumParams>& theta) {
  ParamArray p;
  for (int i = 0; i < kNumParams; ++i) p[static_cast<size_t>(i)] = std::exp(theta[static_cast<size_t>(i)]);
  return p;
}

//! Residual-based levels (and a robust refinement after isolated outliers): scan the residuals
//! at the best solve, rebuild the problem with the new levels, solve from there; again while a
//! level moves by more than 2 % (at most 3 solves). *problem is replaced by the final one.
void weigh_by_residuals(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                        const FreeSet& fs, std::unique_ptr<FitProblem>* problem, BestSolve* best, Weighting* w,
                        FitSummary* s) {
  const FitOptions& o = w->options;
  for (int pass = 0; pass < 3 && std::isfinite(best->cost); ++pass) {
    std::copy(best->theta.begin(), best->theta.end(), (*problem)->theta());
    (*problem)->extra() = best->extra;
    (*problem)->terms() = best->terms;
    ResidualScan scan = scan_residuals(**problem, w->levels, o.outlier_sigmas);
    w->outliers = scan.outliers;
    bool isolated = !scan.outliers.empty();
    for (const auto& f : scan.outliers)
      isolated = isolated && static_cast<double>(f.index.size()) <= o.max_outlier_fraction * static_cast<double>(f.samples);
    const bool robust_now = isolated && o.robust_on_outliers && o.loss == LossKind::Squared;
    if (!o.residual_noise) scan.levels = w->levels, scan.max_change = 0, scan.floor_binds = w->floor_binds;
    if (scan.max_change < 0.02 && !robust_now) break;
    w->levels = scan.levels;
    w->floor_binds = scan.floor_binds;
    if (robust_now) w->options.loss = LossKind::Cauchy, s->robust_refit = true;
    if (robust_now || !frf.empty()) {
      problem->reset();
      *problem = std::make_unique<FitProblem>(records, frf, level_values(w->levels), w->options, fs, params_of(best->theta));
      // The rebuilt frequency records start unweighted: give them their residual levels again, as
      // reweight_frequency_records did on the first problem.
      if (o.estimate_frf_noise)
        for (const auto& fc : (*problem)->frf_costs())
          if (!fc->has_weights()) fc->set_noise_from_residuals(best->theta.data());
    } else {
      // Only the levels change: the same problem, reweighted. Each record keeps its last
      // evaluation, so the refit's first Jacobian (at best->theta, where the solve ended) is a
      // rescaling of it instead of a simulation.
      const auto values = level_values(w->levels);
      for (size_t r = 0; r < (*problem)->record_costs().size(); ++r)
        for (int st = 0; st < 3; ++st)
          if (!std::isnan(values[r][static_cast<size_t>(st)]))
            (*problem)->record_costs()[r]->set_sigma(st, values[r][static_cast<size_t>(st)]);
    }
    std::copy(best->theta.begin(), best->theta.end(), (*problem)->theta());
    (*problem)->extra() = best->extra;
    (*problem)->terms() = best->terms;
    const LocalSolve sum = (*problem)->solve(o.warm_trust_region_radius);
    s->iterations += sum.iterations;
    ++s->noise_refits;
    if (o.verbose)
      std::fprintf(stderr, "fit: refit with residual noise levels%s: cost %.6g -> %.6g, %d iterations\n",
                   robust_now ? " and a Cauchy loss (outliers)" : "", sum.initial_cost, sum.final_cost, sum.iterations);
    if (!sum.ok) {
      best->cost = sum.initial_cost;  // the previous solution in the new weighting
      break;
    }
    best->cost = sum.final_cost;
    std::copy((*problem)->theta(), (*problem)->theta() + kNumParams, best->theta.begin());
    best->extra = (*problem)->extra();
    best->terms = (*problem)->terms();
    best->solve = sum;
  }
}

//! One stage of the fit; with stage_out (a coarse stage) it stops after the local solves and
//! the rank test, handing its result up.
FitSummary fit_stage(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                     const FitOptions& o, Coarse* stage_out) {
  const Progress clock(o.verbose);
  retain_freed_memory(o);
  FitSummary s;
  s.tied_ke = o.tie_ke_to_kt;
  s.gear_ratio = o.gear_ratio;
  if (!check_request(records, frf, o, &s)) return s;
  for (int i = 0; i < kNumParams; ++i) s.fixed[i] = !std::isnan(o.fixed[i]);
  const FreeSet fs = free_parameters(o);
  clock.mark("setup");

  // ---- start values and the problem
  Weighting w;
  w.levels = start_levels(records);
  w.options = o;
  const Coarse coarse = coarse_stage(records, frf, o, level_values(w.levels), clock);
  StartPlan plan(records, frf, o, coarse);
  s.initial = plan.reported_initial();
  auto problem = std::make_unique<FitProblem>(records, frf, level_values(w.levels), o, fs, plan.first());
  s.iterations = 0;
  clock.mark("guess");

  // ---- local solves, then the weights from the residuals (not in a coarse stage: its levels are given)
  BestSolve best = solve_with_restarts(*problem, plan, fs, o, &s);
  reweight_frequency_records(*problem, o, &best, &s);
  const int own_iterations = s.iterations;
  if (!stage_out) weigh_by_residuals(records, frf, fs, &problem, &best, &w, &s);
  const FitOptions& eff = w.options;
  s.num_residuals = problem->num_residuals();
  s.num_free = problem->num_free();
  s.stages = coarse.stages;
  for (const auto& st : s.stages) s.iterations += st.iterations;
  if (!std::isfinite(best.cost)) {
    s.status = FitStatus::NumericalFailure;
    s.message = "every start failed (the simulated record is not finite); try --fix for known values";
    s.total_time_s = clock.seconds();
    return s;
  }
  take_solution(best, fs, eff, problem.get(), &s);
  problem->terms() = best.terms;
  motor_terms_into(*problem, o, &s);
  given_delay_into(records, o, &s);
  clock.mark("solved");

  // ---- what the data determine
  Identifiability id = analyze_jacobian(*problem, eff);
  for (long k = 0; k < id.sv.size(); ++k) s.singular_values.push_back(id.sv(k));
  if (stage_out) {  // a coarse stage: hand the result up, no statistics
    *stage_out = hand_over(s, best, id, *problem, fs, plan, o, coarse, total_samples(records), own_iterations);
    return s;
  }
  // (One simulation per record serves the profiled q0 and the per-record figures.)
  std::vector<std::vector<std::vector<double>>> sims = simulate_at_solution(*problem);
  // A level raised to its quantization floor is a lower bound of the noise: chi^2 below 1 then
  // does not shrink the standard deviations.
  const double cov_scale = w.floor_binds ? std::max(1.0, s.reduced_chi2) : s.reduced_chi2;
  Eigen::MatrixXd C = parameter_covariance(*problem, id, fs, eff, cov_scale, &s.covariance_source);
  s.covariance_estimator = "classical";
  C = run_robust_covariance(*problem, w.levels, id.cols, C, cov_scale, eff, &s.covariance_estimator);
  undetermined_directions(&id);
  clock.mark("svd+cov");
  parameter_statistics(id, C, fs, eff, &s);
  combination_statistics(problem->theta(), id, C, fs, eff, &s);
  first_order_combinations(records, &s);
  s.advice = advice(id, records, eff, s.undetermined);
  clock.mark("combos");

  // ---- per record figures and the message
  record_figures(frf, *problem, std::move(sims), eff, &s);
  report_levels(w.levels, &s);
  report_outliers(records, w.outliers, o.outlier_sigmas, s.robust_refit, &s);
  for (auto& t : plausibility_warnings(records, s)) s.warnings.push_back(std::move(t));
  s.message = fit_message(s, eff);
  clock.mark("records");
  s.total_time_s = clock.seconds();
  return s;
}

}  // namespace

std::string frequency_record_error(const FitOptions& o, bool has_frequency_records) {
  if (!has_frequency_records || !(o.motor_terms_on() || o.input_delay_samples != 0 || o.max_input_delay_samples >= 0))
    return "";
  return "the motor terms (Fc, offset, deadzone: --coulomb, --voltage-offset, --dead-zone) and the input delay "
         "(--input-delay, --estimate-delay) apply to time records only, not to frequency-response records";
}

FitSummary fit(const std::vector<Measurement>& records, const FitOptions& options) {
  return fit(records, {}, options);
}

FitSummary fit(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
               const FitOptions& o) {
  if (o.max_input_delay_samples >= 0 && frf.empty()) {
    FitSummary bad;
    if (!check_request(records, frf, o, &bad)) return bad;
    return fit_with_delay_scan(records, o, [&](const FitOptions& od) { return fit_stage(records, frf, od, nullptr); });
  }
  return fit_stage(records, frf, o, nullptr);
}

}  // namespace jointdyn::identify
