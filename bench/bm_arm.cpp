// bench/bm_arm.cpp: the rigid-body arm per state and the workspace table per robot: the PUMA 560's
// first three links (configs/puma560.yaml) and, when ../shared/data/arms/ is beside the checkout,
// the published UR5 (6 joints) and Panda (7 joints; configs/ur5.yaml, configs/panda.yaml).
//   BM_ArmMcg/ROBOT:            M + (C q' + g) through Model/Data in one pass (mass_matrix_and_bias:
//                               the kinematics once, then the CRBA and the RNE at q'' = 0)
//   BM_ArmMcgTwoCalls/ROBOT:    the same as mass_matrix (KDL's CRBA) + bias_forces (KDL's RNE)
//   BM_ArmMcgThreePasses/ROBOT: M, C q' and g as three calls of the ArmDynamics wrapper (CRBA, RNE
//                               without gravity, RNE for g: the path before the Model/Data split)
//   BM_ArmMass/ROBOT, BM_ArmBias/ROBOT: the two parts of BM_ArmMcg alone (where the time goes)
//   BM_ArmInverse/ROBOT:        inverse dynamics (RNE) with the armature
//   BM_MujocoMcg/ROBOT, BM_MujocoInverse/ROBOT: the same in MuJoCo (mj_kinematics, mj_comPos,
//                               mj_crb + mj_fullM, mj_comVel, mj_rne), when Debian's libmujoco-dev
//                               was found at configure time (an optional bench peer, never linked
//                               by jointdyn). Its model is the same URDF cut to the same chain.
//   BM_MujocoLogIdentified/ROBOT: a log with MuJoCo's torques identified by jointdyn (the truth's
//                               base parameters within 2 sigma; see the function), with MuJoCo
//   BM_ArmWorkspace/ROBOT:      `jointdyn arm --workspace` with its defaults (counter: evaluations)
// States: 64 seeded random poses and speeds, cycled.
#include <benchmark/benchmark.h>

#include <chrono>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "analysis/arm_workspace.hpp"
#include "arm_log_util.hpp"
#include "identify/arm_fit.hpp"
#include "io/config/arm_config.hpp"
#include "model/arm_dynamics.hpp"

#ifdef JOINTDYN_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace {
using namespace jointdyn;

struct Robot {
  std::string name, config;
  model::ArmModel arm;
  std::vector<Eigen::VectorXd> q, qd, qdd;
};

std::vector<Robot>& robots() {
  static std::vector<Robot> all = [] {
    std::vector<Robot> out;
    for (const auto& [name, cfg] : std::vector<std::pair<std::string, std::string>>{
             {"puma560", "configs/puma560.yaml"}, {"ur5", "configs/ur5.yaml"}, {"panda", "configs/panda.yaml"}}) {
      Robot r{name, JOINTDYN_SOURCE_DIR "/" + cfg, {}, {}, {}, {}};
      try {
        r.arm = io::load_arm_config(r.config).arm;
      } catch (const std::exception&) {
        continue;  // ../shared/data/arms/ absent: that robot is not benchmarked
      }
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-2.5, 2.5);
      const int n = r.arm.dof();
      for (int s = 0; s < 64; ++s) {
        Eigen::VectorXd a(n), b(n), c(n);
        for (int k = 0; k < n; ++k) a[k] = u(rng), b[k] = u(rng), c[k] = u(rng);
        r.q.push_back(a), r.qd.push_back(b), r.qdd.push_back(c);
      }
      out.push_back(std::move(r));
    }
    return out;
  }();
  return all;
}

void BM_ArmMcg(benchmark::State& state, const Robot* r) {
  const model::ArmDynamicsModel m(r->arm);
  model::ArmDynamicsData d(m);
  Eigen::MatrixXd M(m.dof(), m.dof());
  Eigen::VectorXd b(m.dof());
  size_t i = 0;
  for (auto _ : state) {
    model::mass_matrix_and_bias(m, d, r->q[i], r->qd[i], M, b);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(b.data());
    i = (i + 1) % r->q.size();
  }
}

void BM_ArmMcgTwoCalls(benchmark::State& state, const Robot* r) {
  const model::ArmDynamicsModel m(r->arm);
  model::ArmDynamicsData d(m);
  Eigen::MatrixXd M(m.dof(), m.dof());
  Eigen::VectorXd b(m.dof());
  size_t i = 0;
  for (auto _ : state) {
    model::mass_matrix(m, d, r->q[i], M);
    model::bias_forces(m, d, r->q[i], r->qd[i], b);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(b.data());
    i = (i + 1) % r->q.size();
  }
}

// Where the time goes: M alone (KDL's CRBA) and C q' + g alone (one RNE pass).
void BM_ArmMass(benchmark::State& state, const Robot* r) {
  const model::ArmDynamicsModel m(r->arm);
  model::ArmDynamicsData d(m);
  Eigen::MatrixXd M(m.dof(), m.dof());
  size_t i = 0;
  for (auto _ : state) {
    model::mass_matrix(m, d, r->q[i], M);
    benchmark::DoNotOptimize(M.data());
    i = (i + 1) % r->q.size();
  }
}

void BM_ArmBias(benchmark::State& state, const Robot* r) {
  const model::ArmDynamicsModel m(r->arm);
  model::ArmDynamicsData d(m);
  Eigen::VectorXd b(m.dof());
  size_t i = 0;
  for (auto _ : state) {
    model::bias_forces(m, d, r->q[i], r->qd[i], b);
    benchmark::DoNotOptimize(b.data());
    i = (i + 1) % r->q.size();
  }
}

void BM_ArmMcgThreePasses(benchmark::State& state, const Robot* r) {
  const model::ArmDynamics dyn(r->arm);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  size_t i = 0;
  for (auto _ : state) {
    dyn.mass_matrix(r->q[i], M);
    dyn.coriolis(r->q[i], r->qd[i], c);
    dyn.gravity(r->q[i], g);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(c.data());
    benchmark::DoNotOptimize(g.data());
    i = (i + 1) % r->q.size();
  }
}

void BM_ArmInverse(benchmark::State& state, const Robot* r) {
  const model::ArmDynamicsModel m(r->arm);
  model::ArmDynamicsData d(m);
  Eigen::VectorXd tau(m.dof());
  size_t i = 0;
  for (auto _ : state) {
    model::inverse_dynamics(m, d, r->q[i], r->qd[i], r->qdd[i], tau);
    benchmark::DoNotOptimize(tau.data());
    i = (i + 1) % r->q.size();
  }
}

void BM_ArmWorkspace(benchmark::State& state, const Robot* r) {
  long evaluations = 0;
  for (auto _ : state) evaluations = analysis::arm_workspace(r->arm).evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);
}

#ifdef JOINTDYN_HAVE_MUJOCO
// The config's URDF cut to the chain (links and joints off it, visuals, collisions, transmissions
// and gazebo blocks removed), written beside the system's temp files for mj_loadXML.
std::string chain_urdf(const Robot& r) {
  const std::string cfg_text = [&] {
    std::ifstream f(r.config);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }();
  std::smatch m;
  std::regex_search(cfg_text, m, std::regex("urdf:\\s*(\\S+)"));
  const std::string urdf = r.config.substr(0, r.config.rfind('/') + 1) + m[1].str();
  std::ifstream f(urdf);
  std::stringstream s;
  s << f.rdbuf();
  std::string x = s.str();
  for (const char* tag : {"visual", "collision", "transmission", "gazebo", "safety_controller"})
    x = std::regex_replace(x, std::regex(std::string("<") + tag + "[\\s\\S]*?</" + tag + ">"), "");
  std::set<std::string> links{r.arm.base_link}, joints;
  for (const auto& seg : r.arm.segments) links.insert(seg.link_name), joints.insert(seg.joint_name);
  auto keep = [&](const std::string& text, const char* tag, const std::set<std::string>& names) {
    const std::regex block(std::string("<") + tag + "\\s+name=\"([^\"]+)\"[^>]*?(/>|>[\\s\\S]*?</" + tag + ">)");
    std::string out;
    auto begin = std::sregex_iterator(text.begin(), text.end(), block);
    size_t last = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
      out += text.substr(last, static_cast<size_t>(it->position()) - last);
      if (names.count((*it)[1].str())) out += it->str();
      last = static_cast<size_t>(it->position() + it->length());
    }
    return out + text.substr(last);
  };
  x = keep(x, "joint", joints);
  x = keep(x, "link", links);
  x = std::regex_replace(x, std::regex("(<robot[^>]*>)"),
                         "$1<mujoco><compiler discardvisual=\"true\" balanceinertia=\"true\"/></mujoco>");
  const std::string path = "/tmp/jointdyn_bm_arm_" + r.name + ".urdf";
  std::ofstream(path) << x;
  return path;
}

struct Mujoco {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit Mujoco(const Robot& r) {
    char error[1000] = "";
    m = mj_loadXML(chain_urdf(r).c_str(), nullptr, error, sizeof error);
    if (m) d = mj_makeData(m);
  }
  ~Mujoco() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  void set(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    for (int k = 0; k < m->nv; ++k) d->qpos[k] = q[k], d->qvel[k] = qd[k];
  }
};

// Our C q' + g against MuJoCo's qfrc_bias at the first state (relative): the two models agree.
double bias_difference(const Robot& r, Mujoco& mj) {
  const model::ArmDynamicsModel m(r.arm);
  model::ArmDynamicsData d(m);
  Eigen::VectorXd b;
  model::bias_forces(m, d, r.q[0], r.qd[0], b);
  mj.set(r.q[0], r.qd[0]);
  mj_kinematics(mj.m, mj.d), mj_comPos(mj.m, mj.d), mj_comVel(mj.m, mj.d);
  mj_rne(mj.m, mj.d, 0, mj.d->qfrc_bias);
  double diff = 0.0;
  for (int k = 0; k < m.dof(); ++k) diff = std::max(diff, std::abs(b[k] - mj.d->qfrc_bias[k]));
  return diff / (1.0 + b.cwiseAbs().maxCoeff());
}

void BM_MujocoMcg(benchmark::State& state, const Robot* r) {
  Mujoco mj(*r);
  if (!mj.d || mj.m->nv != r->arm.dof()) {
    state.SkipWithError("MuJoCo did not load the chain with the same joints");
    return;
  }
  std::vector<mjtNum> M(static_cast<size_t>(mj.m->nv * mj.m->nv));
  state.counters["bias_rel_diff"] = bias_difference(*r, mj);
  size_t i = 0;
  for (auto _ : state) {
    mj.set(r->q[i], r->qd[i]);
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_crb(mj.m, mj.d);
    mj_fullM(mj.m, M.data(), mj.d->qM);  // the dense M ours gives
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 0, mj.d->qfrc_bias);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(mj.d->qfrc_bias);
    i = (i + 1) % r->q.size();
  }
}

void BM_MujocoInverse(benchmark::State& state, const Robot* r) {
  Mujoco mj(*r);
  if (!mj.d || mj.m->nv != r->arm.dof()) {
    state.SkipWithError("MuJoCo did not load the chain with the same joints");
    return;
  }
  std::vector<mjtNum> tau(static_cast<size_t>(mj.m->nv));
  size_t i = 0;
  for (auto _ : state) {
    mj.set(r->q[i], r->qd[i]);
    for (int k = 0; k < mj.m->nv; ++k) mj.d->qacc[k] = r->qdd[i][k];
    mj_kinematics(mj.m, mj.d);
    mj_comPos(mj.m, mj.d);
    mj_comVel(mj.m, mj.d);
    mj_rne(mj.m, mj.d, 1, tau.data());
    benchmark::DoNotOptimize(tau.data());
    i = (i + 1) % r->q.size();
  }
}

// An independent check of the identification (issue 25): a 20 s log whose rigid-body torques are
// MuJoCo's (mj_rne with q'' set: M q'' + C q' + g of the same URDF chain, no armature), plus
// viscous, Coulomb and offset friction, 0.2 N m noise and a logger's faults (tests/arm_log_util.hpp),
// identified by jointdyn (KDL-free regressor, IDIM-WLS). Counters: base_parameters,
// within_2sigma_pct (the truth's base combinations, the URDF's links with Ia = 0, within 2 sigma),
// tau_rel_diff_kdl (MuJoCo's torque against KDL's at the log's first state), fit_ms. Fails (an error,
// not a number) when fewer than 85 % lie within 2 sigma.
void BM_MujocoLogIdentified(benchmark::State& state, const Robot* r) {
  Mujoco mj(*r);
  if (!mj.d || mj.m->nv != r->arm.dof()) {
    state.SkipWithError("MuJoCo did not load the chain with the same joints");
    return;
  }
  const int n = r->arm.dof();
  model::ArmModel arm = r->arm;  // MuJoCo's model has no rotors: the truth's armature is 0
  for (auto& m : arm.motors) m.motor_inertia_kg_m2 = 0.0;
  test::ArmFriction fr;
  fr.fv = Eigen::VectorXd::Constant(n, 0.5), fr.fc = Eigen::VectorXd::Constant(n, 0.3), fr.offset = Eigen::VectorXd::Constant(n, 0.1);
  test::ArmLogOptions lo;
  lo.duration_s = 20.0;
  lo.amplitude_rad = 0.6;
  lo.inverse = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd, Eigen::VectorXd& tau) {
    mj.set(q, qd);
    for (int k = 0; k < n; ++k) mj.d->qacc[k] = qdd[k];
    mj_kinematics(mj.m, mj.d), mj_comPos(mj.m, mj.d), mj_comVel(mj.m, mj.d);
    tau.resize(n);
    mj_rne(mj.m, mj.d, 1, tau.data());
  };
  const model::ArmDynamics kdl(arm);
  const identify::ArmRecord rec = test::synthetic_arm_log(kdl, fr, lo);
  {  // the two engines on one state
    Eigen::VectorXd q = rec.q_rad.row(0).transpose(), qd = Eigen::VectorXd::Constant(n, 0.4), qdd = Eigen::VectorXd::Constant(n, -0.7);
    Eigen::VectorXd a, b;
    lo.inverse(q, qd, qdd, a);
    kdl.inverse_dynamics(q, qd, qdd, b, true);
    state.counters["tau_rel_diff_kdl"] = (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
  }
  const model::ArmRegressor reg(arm);
  const model::BaseParameters base = model::base_parameters(reg, arm);
  Eigen::VectorXd pi = reg.parameters(arm);
  const int nt = reg.terms().count();
  for (int k = 0; k < n; ++k) {
    const int c = reg.joint_terms_begin() + nt * k;
    pi[c + 1] = fr.fv[k], pi[c + 2] = fr.fc[k], pi[c + 3] = fr.offset[k];
  }
  const Eigen::VectorXd truth = base.base_of(pi);
  identify::ArmFitSummary f;
  double ms = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    f = identify::fit_arm(reg, base, rec, {});
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  if (f.theta.size() != base.count()) {
    state.SkipWithError(("not fitted: " + f.message).c_str());
    return;
  }
  int inside = 0;
  for (int i = 0; i < base.count(); ++i) inside += std::abs(f.theta[i] - truth[i]) <= 2.0 * f.stddev[i];
  const double pct = 100.0 * inside / base.count();
  state.counters["base_parameters"] = base.count();
  state.counters["within_2sigma_pct"] = pct;
  state.counters["fit_ms"] = ms;
  if (pct < 85.0) state.SkipWithError(("only " + std::to_string(pct) + " % of the base parameters within 2 sigma").c_str());
}
#endif

const int kRegistered = [] {
  for (const Robot& r : robots()) {
    benchmark::RegisterBenchmark(("BM_ArmMcg/" + r.name).c_str(), BM_ArmMcg, &r)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_ArmMcgTwoCalls/" + r.name).c_str(), BM_ArmMcgTwoCalls, &r)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_ArmMass/" + r.name).c_str(), BM_ArmMass, &r)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_ArmBias/" + r.name).c_str(), BM_ArmBias, &r)->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_ArmMcgThreePasses/" + r.name).c_str(), BM_ArmMcgThreePasses, &r)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("BM_ArmInverse/" + r.name).c_str(), BM_ArmInverse, &r)->Unit(benchmark::kMicrosecond);
#ifdef JOINTDYN_HAVE_MUJOCO
    if (r.name != "puma560") {  // the PUMA's published inertias are not physical: MuJoCo refuses them
      benchmark::RegisterBenchmark(("BM_MujocoMcg/" + r.name).c_str(), BM_MujocoMcg, &r)->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_MujocoInverse/" + r.name).c_str(), BM_MujocoInverse, &r)
          ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("BM_MujocoLogIdentified/" + r.name).c_str(), BM_MujocoLogIdentified, &r)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
    }
#endif
    benchmark::RegisterBenchmark(("BM_ArmWorkspace/" + r.name).c_str(), BM_ArmWorkspace, &r)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
