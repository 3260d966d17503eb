// jointdyn/identify/fit_problem.hpp: INTERNAL to identify. The least-squares problem of one fit
// stage: parameter blocks theta = log [J, B, R, L, Kt, Ke] and per record extra = [q0, q'0, i0,
// offsets], one cost per record (identify/record_cost.hpp), and the local solver over them. The
// solver (identify/least_squares.hpp, Ceres in a plugin) stays behind this header (pimpl).
#pragma once
#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "identify/fit.hpp"
#include "identify/record_cost.hpp"

namespace jointdyn::identify::internal {

//! Which physical parameters the fit moves: free ones, and the fixed or tied ones held constant.
struct FreeSet {
  std::vector<int> free;            //!< indices into theta of the free parameters
  std::vector<int> constant_theta;  //!< fixed ones, and Ke when tied to Kt
  bool is_free(int i) const;
};
FreeSet free_parameters(const FitOptions& o);

//! The outcome of one local solve (Levenberg-Marquardt from the current parameter values).
struct LocalSolve {
  double initial_cost = kNaN, final_cost = kNaN;
  int iterations = 0;
  bool ok = false;         //!< not a solver failure and a finite cost
  bool converged = false;  //!< the solver reported convergence
  std::string termination;  //!< the solver's termination type ("CONVERGENCE", ...)
  std::string timing;       //!< the solver's times, one line for --verbose
};

//! A column of the Jacobian: block -1 for theta, kMotorBlock for the motor terms or the record's
//! index for its extra, and index.
using Column = std::pair<int, int>;
constexpr int kMotorBlock = -2;

class FitProblem {
 public:
  //! Builds the problem with theta = log(start). records, frf and noise must outlive it.
  FitProblem(const std::vector<Measurement>& records, const std::vector<FrequencyMeasurement>& frf,
             const std::vector<std::array<double, 3>>& noise, const FitOptions& o, const FreeSet& fs,
             const ParamArray& start);
  ~FitProblem();
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  double* theta() { return theta_.data(); }
  const double* theta() const { return theta_.data(); }
  //! Extra blocks as the solver sees them, and their start values (q0 = first position sample;
  //! q'0 and i0 from the data with estimate_x0; offsets 0).
  std::vector<std::array<double, 6>>& extra() { return extra_; }
  const std::vector<std::array<double, 6>>& extra() const { return extra_; }
  const std::vector<std::array<double, 6>>& extra_start() const { return extra0_; }
  //! The motor terms [Fc, offset, deadzone] (shared by the records; used when motor_on()), their
  //! start (the given values) and which are free.
  MotorTermArray& terms() { return terms_; }
  const MotorTermArray& terms() const { return terms_; }
  const MotorTermArray& terms_start() const { return terms0_; }
  const std::vector<int>& terms_free() const { return terms_free_; }
  bool motor_on() const { return motor_on_; }
  //! Free entries of each record's extra block.
  const std::vector<std::vector<int>>& extra_free() const { return extra_free_; }
  const std::vector<std::unique_ptr<RecordCost>>& record_costs() const { return rcost_; }
  const std::vector<std::unique_ptr<FrfCost>>& frf_costs() const { return fcost_; }
  //! Weighted residual rows (per sample, whatever form the solver sees) and free unknowns
  //! (free parameters, free extras and each profiled q0).
  int num_residuals() const { return num_residuals_; }
  int num_free() const { return num_free_; }

  //! One local solve from the current theta and extra, with this first trust-region radius.
  LocalSolve solve(double initial_trust_region_radius);
  //! The free Jacobian columns: theta's free ones, then each record's free extras, then the free
  //! motor terms.
  std::vector<Column> free_columns() const;
  //! J^T J of those columns at the current values, accumulated block by block (no tall copies).
  Eigen::MatrixXd gram(const std::vector<Column>& cols) const;
  //! The covariance of theta's free entries (tangent space, row-major, free x free) from the
  //! solver's covariance estimator (a sparse QR of the Jacobian); false if it fails.
  bool theta_covariance(std::vector<double>* out);

 private:
  struct Solver;  //!< the Ceres problem and options
  //! Record r's cost, its extra block (start values, which entries are free) into the problem.
  void add_record(size_t r, const Measurement& m, const std::array<double, 3>& noise, const FitOptions& o,
                  const Robust& robust);
  //! The motor terms' block, when FitOptions::motor_terms_on().
  void add_motor_terms(const FitOptions& o);
  std::vector<std::unique_ptr<RecordCost>> rcost_;
  std::vector<std::unique_ptr<FrfCost>> fcost_;
  std::array<double, kNumParams> theta_{};
  std::vector<std::array<double, 6>> extra_, extra0_;
  std::vector<std::vector<int>> extra_free_;
  std::vector<int> free_;  //!< FreeSet::free
  MotorTermArray terms_{}, terms0_{};
  std::vector<int> terms_free_;
  bool motor_on_ = false;
  MotorModel motor_;
  int num_residuals_ = 0, num_free_ = 0;
  std::unique_ptr<Solver> solver_;  //!< declared last: destroyed before the costs it points to
};

}  // namespace jointdyn::identify::internal
