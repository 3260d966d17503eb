// jointdyn/analysis/arm_workspace_search.hpp (internal to analysis/arm_workspace.cpp): the
// objectives of the workspace table and the two searches over them (Halton sample plus local
// refinement; full grid plus compass refinement), as arm_workspace.hpp describes them.
#pragma once
#include <Eigen/Core>

#include <vector>

#include "analysis/arm_workspace.hpp"
#include "model/rigid_body.hpp"

namespace jointdyn::analysis::workspace {

//! The box searched: per joint its start and span (one period for a periodic one), and whether
//! it wraps. Joints outside `dims` stay at `rest`.
struct Box {
  std::vector<int> dims;          //!< the joints searched (0-based)
  std::vector<double> lo, span;   //!< per joint [rad]
  std::vector<bool> wraps;        //!< per joint: periodic, searched over one period
  Eigen::VectorXd rest;           //!< every joint [rad]
  //! q[d] moved into the box: wrapped into [lo, lo + span) or clamped to [lo, lo + span].
  double fold(int d, double q) const;
};

//! 4 objectives per joint, all minimised: M_ii, -M_ii, -|g_i|, -coupling_i. Every evaluation also
//! updates each objective's best value and pose (so no evaluation is wasted).
class Objectives {
 public:
  Objectives(const model::RigidBodyDynamics& dyn, const std::vector<JointDrive>& drives);
  int count() const { return 4 * n_; }
  //! The objectives at q; record: update the bests (false for a pose outside the box).
  const Eigen::VectorXd& eval(const Eigen::VectorXd& q, bool record = true);
  //! M(q) and g(q) of the last evaluation; the armature of joint i.
  const Eigen::MatrixXd& M() const { return M_; }
  const Eigen::VectorXd& g() const { return g_; }
  double rotor(int i) const { return rotor_[i]; }
  long evaluations = 0;
  std::vector<double> best;
  std::vector<Eigen::VectorXd> best_q;

 private:
  const model::RigidBodyDynamics& dyn_;
  int n_;
  Eigen::VectorXd rotor_, values_, g_, zero_;
  Eigen::MatrixXd M_;
};

//! The joints objective k depends on: for M_ii (k = 4i, 4i + 1) the searched joints after i (an
//! open chain's M_ii depends on nothing else), for the others every searched joint.
std::vector<int> objective_dims(const Box& box, int k);

//! Halton sample of `samples` points over box.dims, then (options.refine) each objective refined
//! from options.starts distinct best points within `refine_budget` evaluations in all. Returns
//! one ExtremeCheck per objective.
std::vector<ExtremeCheck> halton_search(Objectives& obj, const Box& box, long samples, long refine_budget,
                                        const WorkspaceOptions& options);

//! The full grid (options.grid points per joint) then compass refinement of each objective.
void grid_search(Objectives& obj, const Box& box, const WorkspaceOptions& options);

}  // namespace jointdyn::analysis::workspace
