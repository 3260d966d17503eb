// jointdyn/identify/least_squares.hpp: INTERNAL to identify. The nonlinear least-squares solver a
// fit stage needs, as an interface: parameter blocks (constant, partly constant, bounded), residual
// blocks that evaluate themselves, a trust-region (Levenberg-Marquardt) solve, and the covariance
// of one block. Ceres implements it in a plugin, identify/ceres_plugin/ceres_backend.cpp
// (libjointdyn_ceres.so, the only file that includes Ceres' solver headers), which
// identify/solver_plugin.cpp loads on the first fit: a command that fits nothing (margins, sweep,
// bode, design, arm) no longer pays for loading Ceres' 20 shared libraries at start-up, half of it.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace jointdyn::identify::internal {

//! One residual block: as ceres::CostFunction (sizes, then Evaluate with optional Jacobians,
//! row-major per block).
class ResidualFunction {
 public:
  virtual ~ResidualFunction() = default;
  virtual int num_residuals() const = 0;
  virtual std::vector<int> block_sizes() const = 0;
  virtual bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const = 0;
};

//! The settings of one local solve (dense normal equations, Levenberg-Marquardt).
struct SolverSettings {
  int max_iterations = 100;
  double function_tolerance = 1e-10;
  double parameter_tolerance = 1e-10;
  double gradient_tolerance = 1e-14;
  double initial_trust_region_radius = 1e4;
  int max_consecutive_invalid_steps = 10;
};

//! What a solve reports.
struct SolverReport {
  double initial_cost = 0.0, final_cost = 0.0;
  int iterations = 0;
  bool failure = false;     //!< the solver failed (not merely: did not converge)
  bool converged = false;   //!< it reported convergence
  std::string termination;  //!< e.g. "CONVERGENCE", "NO_CONVERGENCE", "FAILURE"
  std::string timing;       //!< its times, one line for --verbose
};

class LeastSquares {
 public:
  virtual ~LeastSquares() = default;
  virtual void add_block(double* x, int size) = 0;
  virtual void set_constant(double* x) = 0;
  //! Hold these entries of block x constant (the others move).
  virtual void set_constant_entries(double* x, int size, const std::vector<int>& constant) = 0;
  virtual void set_lower_bound(double* x, int i, double value) = 0;
  virtual void set_upper_bound(double* x, int i, double value) = 0;
  //! f is borrowed: it must outlive this object. blocks: its parameter blocks, in order.
  virtual void add_residual(const ResidualFunction* f, const std::vector<double*>& blocks) = 0;
  virtual SolverReport solve(const SolverSettings& s) = 0;
  //! Covariance of block x in its tangent space (free entries, row-major, tangent x tangent) from a
  //! sparse QR of the Jacobian; false if it fails or is rank deficient below min_rcond.
  virtual bool covariance(double* x, int tangent_size, double min_rcond, std::vector<double>* out) = 0;
};

//! A new, empty problem (the Ceres plugin loaded on first use). Throws std::runtime_error naming
//! where it looked when the plugin cannot be loaded.
std::unique_ptr<LeastSquares> make_least_squares();

//! The plugin's entry point: returns a new problem, or null when the interface version or the
//! sizes of the structs passed across differ from the plugin's (a plugin of another build).
constexpr int kLeastSquaresInterfaceVersion = 1;
using LeastSquaresFactory = LeastSquares* (*)(int interface_version, std::size_t settings_size,
                                              std::size_t report_size);
constexpr const char* kLeastSquaresFactorySymbol = "jointdyn_ceres_least_squares";

}  // namespace jointdyn::identify::internal
