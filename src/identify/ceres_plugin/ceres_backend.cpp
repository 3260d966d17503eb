// jointdyn/identify/ceres_plugin/ceres_backend.cpp: identify/least_squares.hpp implemented with
// Ceres (ceres::Problem, ceres::Solve, ceres::Covariance). Built as the plugin libjointdyn_ceres.so,
// loaded by identify/solver_plugin.cpp on the first fit; the only file that links Ceres.
#include <ceres/ceres.h>

#include <cstdio>

#include "identify/least_squares.hpp"

namespace jointdyn::identify::internal {
namespace {

//! Hands a ResidualFunction (owned by the caller) to Ceres, forwarding Evaluate.
class CeresCost final : public ceres::CostFunction {
 public:
  explicit CeresCost(const ResidualFunction* f) : f_(f) {
    set_num_residuals(f->num_residuals());
    for (int size : f->block_sizes()) mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    return f_->Evaluate(parameters, residuals, jacobians);
  }

 private:
  const ResidualFunction* f_;
};

ceres::Problem::Options problem_options() {
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;  // the CeresCost wrappers
  po.manifold_ownership = ceres::TAKE_OWNERSHIP;
  return po;
}

class CeresLeastSquares final : public LeastSquares {
 public:
  CeresLeastSquares() : problem_(problem_options()) {}
  void add_block(double* x, int size) override { problem_.AddParameterBlock(x, size); }
  void set_constant(double* x) override { problem_.SetParameterBlockConstant(x); }
  void set_constant_entries(double* x, int size, const std::vector<int>& constant) override {
    problem_.SetManifold(x, new ceres::SubsetManifold(size, constant));
  }
  void set_lower_bound(double* x, int i, double v) override { problem_.SetParameterLowerBound(x, i, v); }
  void set_upper_bound(double* x, int i, double v) override { problem_.SetParameterUpperBound(x, i, v); }
  void add_residual(const ResidualFunction* f, const std::vector<double*>& blocks) override {
    problem_.AddResidualBlock(new CeresCost(f), nullptr, blocks);
  }

  SolverReport solve(const SolverSettings& s) override {
    ceres::Solver::Options so;
    // Normal equations: J^T J is tiny (free parameters x free parameters), so each LM step costs
    // one pass over the Jacobian instead of a dense QR of a (samples x channels)-row matrix.
    so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
    so.max_num_iterations = s.max_iterations;
    so.function_tolerance = s.function_tolerance;
    so.max_num_consecutive_invalid_steps = s.max_consecutive_invalid_steps;
    so.parameter_tolerance = s.parameter_tolerance;
    so.gradient_tolerance = s.gradient_tolerance;
    so.initial_trust_region_radius = s.initial_trust_region_radius;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem_, &sum);
    SolverReport r;
    r.initial_cost = sum.initial_cost;
    r.final_cost = sum.final_cost;
    r.iterations = static_cast<int>(sum.iterations.size());
    r.failure = sum.termination_type == ceres::FAILURE;
    r.converged = sum.termination_type == ceres::CONVERGENCE;
    r.termination = ceres::TerminationTypeToString(sum.termination_type);
    char b[240];
    std::snprintf(b, sizeof b,
                  "preprocess %.2f, residuals %.2f (%d), jacobians %.2f (%d), linear solver %.2f, total %.2f",
                  1e3 * sum.preprocessor_time_in_seconds, 1e3 * sum.residual_evaluation_time_in_seconds,
                  sum.num_residual_evaluations, 1e3 * sum.jacobian_evaluation_time_in_seconds,
                  sum.num_jacobian_evaluations, 1e3 * sum.linear_solver_time_in_seconds,
                  1e3 * sum.total_time_in_seconds);
    r.timing = b;
    return r;
  }

  bool covariance(double* x, int tangent_size, double min_rcond, std::vector<double>* out) override {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::SPARSE_QR;
    co.min_reciprocal_condition_number = min_rcond;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{x, x}};
    if (!cov.Compute(blocks, &problem_)) return false;
    out->assign(static_cast<size_t>(tangent_size) * static_cast<size_t>(tangent_size), 0.0);
    return cov.GetCovarianceBlockInTangentSpace(x, x, out->data());
  }

 private:
  ceres::Problem problem_;
};

}  // namespace
}  // namespace jointdyn::identify::internal

extern "C" __attribute__((visibility("default"))) jointdyn::identify::internal::LeastSquares*
jointdyn_ceres_least_squares(int interface_version, std::size_t settings_size, std::size_t report_size) {
  using namespace jointdyn::identify::internal;
  if (interface_version != kLeastSquaresInterfaceVersion || settings_size != sizeof(SolverSettings) ||
      report_size != sizeof(SolverReport))
    return nullptr;
  return new CeresLeastSquares();
}
