// jointdyn/identify/fit_problem.cpp: the least-squares problem of a fit stage: parameter blocks,
// bounds, fixed entries, one residual block per record, the local solver, the Gram matrix and the
// covariance, through identify/least_squares.hpp (Ceres, in its plugin).
#include "identify/fit_problem.hpp"
#include "identify/least_squares.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace jointdyn::identify::internal {

namespace {

//! A cost (RecordCost or FrfCost, owned by FitProblem) as the solver's residual block.
template <typename Cost>
class CostBlock final : public ResidualFunction {
 public:
  explicit CostBlock(const Cost* cost) : cost_(cost) {}
  int num_residuals() const override { return cost_->num_residuals(); }
  std::vector<int> block_sizes() const override { return cost_->block_sizes(); }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return cost_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  const Cost* cost_;
};

//! The measured phase aligned to the model's branch at theta (multiples of 360 deg), in rad.
std::vector<double> aligned_phase(const FrequencyMeasurement& f, const double* theta, const FitOptions& o) {
  std::vector<double> ph(f.size());
  double shift_sum = 0;
  const FrfCost probe(f, std::vector<double>(f.size(), 0.0), o.tie_ke_to_kt, o.gear_ratio);
  for (size_t k = 0; k < f.size(); ++k) {
    double lm, mp;
    probe.response(theta, k, &lm, &mp);
    shift_sum += mp - f.phase_deg[k] * M_PI / 180.0;
  }
  const double turns = std::round(shift_sum / static_cast<double>(f.size()) / (2 * M_PI));
  for (size_t k = 0; k < f.size(); ++k) ph[k] = f.phase_deg[k] * M_PI / 180.0 + turns * 2 * M_PI;
  return ph;
}

SolverSettings solver_settings(const FitOptions& o) {
  SolverSettings so;
  so.max_iterations = o.max_iterations;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  return so;
}

}  // namespace

bool FreeSet::is_free(int i) const { return std::find(free.begin(), free.end(), i) != free.end(); }

FreeSet free_parameters(const FitOptions& o) {
  FreeSet fs;
  for (int i = 0; i < kNumParams; ++i) {
    const bool tied = (i == kKe && o.tie_ke_to_kt);
    if (!std::isnan(o.fixed[i]) || tied) fs.constant_theta.push_back(i);
    else fs.free.push_back(i);
  }
  return fs;
}

struct FitProblem::Solver {
  std::vector<std::unique_ptr<ResidualFunction>> blocks;  //!< the residual blocks handed to problem
  std::unique_ptr<LeastSquares> problem = make_least_squares();  //!< destroyed before blocks
  SolverSettings settings;
  void add(std::unique_ptr<ResidualFunction> f, const std::vector<double*>& params) {
    problem->add_residual(f.get(), params);
    blocks.push_back(std::move(f));
  }
};

FitProblem::FitProblem(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
                       const std::vector<std::array<double, 3>>& noise, const FitOptions& o, const FreeSet& fs,
                       const ParamArray& start)
    : extra_(records.size()), extra0_(records.size()), extra_free_(records.size()),
      free_(fs.free), solver_(std::make_unique<Solver>()) {
  LeastSquares& problem = *solver_->problem;
  for (int i = 0; i < kNumParams; ++i) theta_[static_cast<size_t>(i)] = std::log(start[static_cast<size_t>(i)]);
  double* theta = theta_.data();
  problem.add_block(theta, kNumParams);
  if (fs.free.empty()) problem.set_constant(theta);
  else if (!fs.constant_theta.empty())
    problem.set_constant_entries(theta, kNumParams, fs.constant_theta);
  for (int i : fs.free) {
    if (!std::isnan(o.lower[i])) problem.set_lower_bound(theta, i, std::log(o.lower[i]));
    if (!std::isnan(o.upper[i])) problem.set_upper_bound(theta, i, std::log(o.upper[i]));
  }
  add_motor_terms(o);
  const Robust robust{o.loss, o.loss_scale};
  for (size_t r = 0; r < records.size(); ++r) add_record(r, records[r], noise[r], o, robust);
  for (const auto& f : frf) {
    fcost_.push_back(std::make_unique<FrfCost>(f, aligned_phase(f, theta, o), o.tie_ke_to_kt, o.gear_ratio));
    solver_->add(std::make_unique<CostBlock<FrfCost>>(fcost_.back().get()), {theta});
  }

  solver_->settings = solver_settings(o);
  for (const auto& c : rcost_) num_residuals_ += static_cast<int>(c->rows());
  for (const auto& c : fcost_) num_residuals_ += c->num_residuals();
  num_free_ = static_cast<int>(fs.free.size());
  for (const auto& f : extra_free_) num_free_ += static_cast<int>(f.size());
  num_free_ += static_cast<int>(terms_free_.size());
  for (const auto& m : records) num_free_ += (m.has_position() && !o.estimate_x0) ? 1 : 0;  // profiled q0
}

FitProblem::~FitProblem() = default;

void FitProblem::add_motor_terms(const FitOptions& o) {
  motor_on_ = o.motor_terms_on();
  motor_.delay_samples = o.input_delay_samples;
  if (!motor_on_) return;
  auto used = [&](int t) { return o.estimate_motor_terms[static_cast<size_t>(t)] || o.motor_terms_given[static_cast<size_t>(t)] != 0.0; };
  motor_.on = true;
  motor_.coulomb = used(kFc);
  motor_.deadzone = used(kDeadzone);
  terms_ = o.motor_terms_given;
  terms0_ = terms_;
  LeastSquares& problem = *solver_->problem;
  problem.add_block(terms_.data(), kNumMotorTerms);
  std::vector<int> constant;
  for (int t = 0; t < kNumMotorTerms; ++t) {
    if (o.estimate_motor_terms[static_cast<size_t>(t)]) terms_free_.push_back(t);
    else constant.push_back(t);
  }
  if (terms_free_.empty()) problem.set_constant(terms_.data());
  else if (!constant.empty()) problem.set_constant_entries(terms_.data(), kNumMotorTerms, constant);
  // Fc and the dead zone's half width are >= 0 (a negative one would push the joint along).
  for (int t : terms_free_)
    if (t != kOffset) problem.set_lower_bound(terms_.data(), t, 0.0);
}

void FitProblem::add_record(size_t r, const Measurement& m, const std::array<double, 3>& noise, const FitOptions& o,
                            const Robust& robust) {
  LeastSquares& problem = *solver_->problem;
  double* theta = theta_.data();
  std::vector<ChannelData> ch;
  auto add = [&](int state, const std::vector<double>& y) {
    if (!y.empty()) ch.push_back({state, &y, noise[static_cast<size_t>(state)]});
  };
  add(0, m.position_rad);
  add(1, m.velocity_rad_s);
  add(2, m.current_A);
  auto& e = extra_[r];
  e = {m.has_position() ? m.position_rad[0] : 0.0, 0, 0, 0, 0, 0};
  if (o.estimate_x0) {
    if (m.has_velocity()) e[1] = m.velocity_rad_s[0];
    if (m.has_current()) e[2] = m.current_A[0];
  }
  extra0_[r] = e;
  // Without --estimate-x0 the initial position is profiled out of the problem (variable
  // projection); with it, q0 is an ordinary parameter of the extra block.
  const bool profile = m.has_position() && !o.estimate_x0;
  const auto form = (o.compress_residuals && o.loss == LossKind::Squared) ? Residuals::Compressed
                                                                          : Residuals::PerSample;
  rcost_.push_back(std::make_unique<RecordCost>(m, ch, o.tie_ke_to_kt, o.gear_ratio, robust, profile, form, motor_));
  if (motor_on_)
    solver_->add(std::make_unique<CostBlock<RecordCost>>(rcost_.back().get()), {theta, e.data(), terms_.data()});
  else
    solver_->add(std::make_unique<CostBlock<RecordCost>>(rcost_.back().get()), {theta, e.data()});
  std::vector<int> constant;
  // q0 is always estimated when position is measured (it enters as a constant, and taking the
  // first noisy sample instead biases the fit); q'0 and i0 on request.
  for (int i = 0; i < 3; ++i) {
    // q0 matters only when position is measured (speed and current do not see it).
    const bool observable = i != 0 || m.has_position();
    if (observable && o.estimate_x0) extra_free_[r].push_back(i);
    else constant.push_back(i);
  }
  const bool measured[3] = {m.has_position(), m.has_velocity(), m.has_current()};
  for (int i = 0; i < 3; ++i) {
    // A position offset is the same as q0, so it is estimated only without x0.
    const bool est = o.estimate_offsets && measured[i] && i != 0;
    if (est) extra_free_[r].push_back(3 + i);
    else constant.push_back(3 + i);
  }
  if (extra_free_[r].empty()) problem.set_constant(e.data());
  else if (!constant.empty()) problem.set_constant_entries(e.data(), 6, constant);
}

LocalSolve FitProblem::solve(double initial_trust_region_radius) {
  SolverSettings so = solver_->settings;
  so.initial_trust_region_radius = initial_trust_region_radius;
  const SolverReport sum = solver_->problem->solve(so);
  LocalSolve out;
  out.initial_cost = sum.initial_cost;
  out.final_cost = sum.final_cost;
  out.iterations = sum.iterations;
  out.ok = !sum.failure && std::isfinite(sum.final_cost);
  out.converged = sum.converged;
  out.termination = sum.termination;
  out.timing = sum.timing;
  return out;
}

std::vector<Column> FitProblem::free_columns() const {
  std::vector<Column> cols;
  for (int i : free_) cols.push_back({-1, i});
  for (size_t r = 0; r < extra_free_.size(); ++r)
    for (int i : extra_free_[r]) cols.push_back({static_cast<int>(r), i});
  for (int t : terms_free_) cols.push_back({kMotorBlock, t});
  return cols;
}

Eigen::MatrixXd FitProblem::gram(const std::vector<Column>& cols) const {
  const long nf = static_cast<long>(cols.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(nf, nf);
  Eigen::VectorXd row(nf);
  for (size_t r = 0; r < rcost_.size(); ++r) {
    const int nr = rcost_[r]->num_residuals();
    std::vector<double> res(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * kNumParams),
        j1(static_cast<size_t>(nr) * 6), j2(static_cast<size_t>(nr) * kNumMotorTerms);
    const double* pars[3] = {theta_.data(), extra_[r].data(), terms_.data()};
    double* jacs[3] = {j0.data(), j1.data(), j2.data()};
    rcost_[r]->Evaluate(pars, res.data(), jacs);
    for (int k = 0; k < nr; ++k) {
      const size_t uk = static_cast<size_t>(k);
      for (long c = 0; c < nf; ++c) {
        const auto [blk, idx] = cols[static_cast<size_t>(c)];
        const size_t ui = static_cast<size_t>(idx);
        row(c) = blk == -1 ? j0[uk * kNumParams + ui]
                 : blk == kMotorBlock ? j2[uk * kNumMotorTerms + ui]
                 : blk == static_cast<int>(r) ? j1[uk * 6 + ui] : 0.0;
      }
      G.selfadjointView<Eigen::Lower>().rankUpdate(row);
    }
  }
  for (const auto& fc : fcost_) {
    const int nr = fc->num_residuals();
    std::vector<double> res(static_cast<size_t>(nr)), j0(static_cast<size_t>(nr) * kNumParams);
    const double* pars[1] = {theta_.data()};
    double* jacs[1] = {j0.data()};
    fc->Evaluate(pars, res.data(), jacs);
    for (int k = 0; k < nr; ++k) {
      for (long c = 0; c < nf; ++c) {
        const auto [blk, idx] = cols[static_cast<size_t>(c)];
        row(c) = blk == -1 ? j0[static_cast<size_t>(k) * kNumParams + static_cast<size_t>(idx)] : 0.0;
      }
      G.selfadjointView<Eigen::Lower>().rankUpdate(row);
    }
  }
  G = G.selfadjointView<Eigen::Lower>();
  return G;
}

bool FitProblem::theta_covariance(std::vector<double>* out) {
  return solver_->problem->covariance(theta_.data(), static_cast<int>(free_.size()), 1e-14, out);
}

}  // namespace jointdyn::identify::internal
