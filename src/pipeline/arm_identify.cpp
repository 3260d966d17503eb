// jointdyn/pipeline/arm_identify.cpp: the arm identification workflow (pipeline/arm_identify.hpp).
#include "pipeline/arm_identify.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/data/measurement.hpp"
#include "io/text/text.hpp"
#include "io/config/arm_log_mapping.hpp"
#include "io/data/csv_table.hpp"

namespace jointdyn::pipeline {
namespace {

constexpr int kFormatVersion = 1;
const char* kConvention =
    "per link: m [kg], m c [kg m] (c the centre of mass), inertia about the link frame origin [kg m^2] in link-frame "
    "axes (the URDF child frame, on the joint axis; fixed links lumped into the moving one before them); per "
    "joint: Ia armature [kg m^2] (tau += Ia q''), Fv viscous [N m s/rad], Fc Coulomb [N m] (Fc sign(q')), offset [N m]";

identify::ArmFitOptions fit_options(const ArmFitRequest& r) {
  identify::ArmFitOptions o;
  o.signals.cutoff_Hz = r.cutoff_Hz;
  return o;
}

io::Json terms_json(const model::ArmJointTerms& t) {
  return io::Json{{"armature", t.armature}, {"viscous", t.viscous}, {"coulomb", t.coulomb}, {"offset", t.offset}};
}

io::Json joints_json(const std::vector<std::string>& names, const std::vector<identify::ArmJointResidual>& js,
                     bool with_sigma) {
  io::Json a = io::Json::array();
  for (size_t j = 0; j < js.size() && j < names.size(); ++j) {
    io::Json o{{"name", names[j]}};
    if (with_sigma) o["sigma_Nm"] = io::json_number(js[j].sigma_Nm);
    o["fit_pct"] = io::json_number(js[j].fit_pct);
    o["rms_error_Nm"] = io::json_number(js[j].rms_error_Nm);
    o["max_error_Nm"] = io::json_number(js[j].max_error_Nm);
    a.push_back(o);
  }
  return a;
}

std::vector<std::string> joint_names(const model::ArmModel& arm) {
  std::vector<std::string> n;
  for (const auto* s : arm.moving()) n.push_back(s->joint_name);
  return n;
}

io::Json consistent_json(const ArmFitRun& run) {
  const identify::ArmConsistentResult& c = run.consistent;
  io::Json links = io::Json::array(), joints = io::Json::array();
  const auto moving = run.cfg.arm.moving();
  const model::ArmJointTerms& t = run.request.terms;
  const int nt = t.count();
  for (int l = 0; l < run.regressor.dof(); ++l) {
    double m;
    Eigen::Vector3d com;
    Eigen::Matrix3d I;
    model::link_inertials(c.pi.segment<10>(10 * l), &m, &com, &I);
    const model::InertiaCheck chk = model::check_inertia(m, com, I);
    links.push_back(io::Json{{"link", moving[static_cast<size_t>(l)]->link_name},
                             {"mass_kg", m},
                             {"com_m", {com.x(), com.y(), com.z()}},
                             {"inertia_kg_m2", {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}},
                             {"physical", !chk.error && chk.message.empty() && m > 0.0}});
    const auto& boxes = run.identify_options.com_boxes;
    if (static_cast<size_t>(l) < boxes.size() && boxes[static_cast<size_t>(l)].given) {
      const identify::CenterOfMassBox& b = boxes[static_cast<size_t>(l)];
      links.back()["com_box_m"] = io::Json{{"min", {b.lo.x(), b.lo.y(), b.lo.z()}}, {"max", {b.hi.x(), b.hi.y(), b.hi.z()}}};
    }
    io::Json jt{{"name", moving[static_cast<size_t>(l)]->joint_name}};
    int k = run.regressor.joint_terms_begin() + nt * l;
    if (t.armature) jt["armature_kg_m2"] = c.pi[k++];
    if (t.viscous) jt["viscous_Nms_per_rad"] = c.pi[k++];
    if (t.coulomb) jt["coulomb_Nm"] = c.pi[k++];
    if (t.offset) jt["offset_Nm"] = c.pi[k++];
    joints.push_back(jt);
  }
  return io::Json{{"method", "log-Cholesky pseudo-inertia, nearest to the base solution in weighted torque"},
                  {"converged", c.converged},
                  {"message", c.message},
                  {"torque_difference_pct", io::json_number(c.torque_difference_pct)},
                  {"links", links},
                  {"joints", joints}};
}

// The time column's plausibility (after data.units): a median spacing of 0.5 s or more (2 Hz: no
// arm's accelerations resolved, and what a log in ms labelled s looks like, 1 ms read as 1 s) is
// refused; a log spanning more than 1e4 s (2.8 h) gets a warning (ms at a high rate).
void check_time_column(const std::vector<double>& t, const std::string& where, const std::string& column, bool scaled,
                       std::vector<std::string>* warnings) {
  std::vector<double> dt;
  for (size_t k = 1; k < t.size(); ++k)
    if (t[k] > t[k - 1]) dt.push_back(t[k] - t[k - 1]);
  if (dt.empty()) return;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double median = dt[dt.size() / 2], span = t.back() - t.front();
  const std::string hint = scaled ? " (after the config's data.units for time)"
                                  : "; if the column is in ms, say so in the arm config: `data: {units: {time: ms}}`";
  const std::string figures = io::format_number(median, 4) + " s between rows over " + std::to_string(t.size()) +
                              " rows (" + io::format_number(span, 6) + " s in all)";
  if (median >= 0.5)
    throw InputError(where, "column '" + column + "': the median time step is " + figures +
                                ": an arm log sampled at 2 Hz or slower cannot resolve its accelerations" + hint);
  if (span > 1e4)
    warnings->push_back("column '" + column + "' spans " + io::format_number(span, 6) + " s (" + figures +
                        "), more than 1e4 s: is the time in ms?" + hint);
}

}  // namespace

ArmLog read_arm_log(const std::string& path, const io::ArmConfig& cfg) {
  const io::CsvTable t = io::read_csv(path);
  const std::string where = location(path, t.header_line);
  const std::vector<std::string> names = joint_names(cfg.arm);
  const io::ArmLogMapping map = io::load_arm_log_mapping(cfg.path, names);
  const int n = static_cast<int>(names.size());
  auto joints_text = [&] {
    std::string s;
    for (const auto& x : names) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  auto has = [&](const std::string& joint, const std::string& ch) { return t.find(map.column(joint, ch)) >= 0; };
  // The column of a joint's channel, in SI; a missing one is an error at the log's header, and at
  // the config's line when data.columns named it.
  auto need = [&](const std::string& joint, const std::string& ch) {
    const std::string col = map.column(joint, ch);
    const int c = t.find(col);
    if (c >= 0) return c;
    if (map.mapped(joint, ch))
      throw InputError(map.where_of(joint, ch), "column '" + col + "' (data.columns." + (joint.empty() ? ch : joint + "." + ch) +
                                                    ") is not in " + where + "'s header");
    throw InputError(where, "column '" + col + "' missing: an arm log has time_s and per joint <joint>_position_rad, "
                            "optionally <joint>_velocity_rad_s, and <joint>_torque_Nm or <joint>_current_A, or the "
                            "names and units the config's data: section gives (joints: " + joints_text() + ")");
  };
  auto column = [&](int c, double k) {
    Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(t.columns[static_cast<size_t>(c)].data(), static_cast<Eigen::Index>(t.rows()));
    return Eigen::VectorXd(k * v);
  };
  ArmLog log;
  const Eigen::Index N = static_cast<Eigen::Index>(t.rows());
  const double kt = map.factor("", "time");
  log.record.t_s = t.columns[static_cast<size_t>(need("", "time"))];
  for (double& x : log.record.t_s) x *= kt;
  // As the joint fit's reader (io/data/measurement.cpp): a time going backwards is a broken log, refused
  // at its line. Equal times stay the cleaning's (a logger repeating its last row).
  for (size_t k = 1; k < log.record.t_s.size(); ++k)
    if (log.record.t_s[k] < log.record.t_s[k - 1])
      throw InputError(t.where(k), "column '" + map.column("", "time") + "': time goes backwards: " +
                                       io::format_double(t.columns[static_cast<size_t>(need("", "time"))][k]) + " after " +
                                       io::format_double(t.columns[static_cast<size_t>(need("", "time"))][k - 1]) + " (line " +
                                       std::to_string(t.line_of_row[k - 1]) + "); time must increase");
  log.record.q_rad.resize(N, n);
  log.record.tau_Nm.resize(N, n);
  bool any_velocity = false, all_velocity = true, currents = false, torques = false;
  for (const auto& nm : names) any_velocity |= has(nm, "velocity");
  if (any_velocity) log.record.qd_rad_s.resize(N, n);
  for (int j = 0; j < n; ++j) {
    const std::string& nm = names[static_cast<size_t>(j)];
    log.record.q_rad.col(j) = column(need(nm, "position"), map.factor(nm, "position"));
    if (any_velocity) {
      all_velocity &= has(nm, "velocity");
      if (has(nm, "velocity")) log.record.qd_rad_s.col(j) = column(need(nm, "velocity"), map.factor(nm, "velocity"));
    }
    if (has(nm, "torque")) {
      torques = true;
      log.record.tau_Nm.col(j) = column(need(nm, "torque"), map.factor(nm, "torque"));
      continue;
    }
    if (!has(nm, "current")) {
      if (map.mapped(nm, "torque")) need(nm, "torque");  // throws at the mapping's line
      if (map.mapped(nm, "current")) need(nm, "current");
      throw InputError(where, "column '" + map.column(nm, "torque") + "' or '" + map.column(nm, "current") +
                                  "' missing: an arm log has per joint its torque (link side) or its motor current "
                                  "(joints: " + joints_text() + ")");
    }
    currents = true;
    const model::JointParams& m = cfg.arm.motors[static_cast<size_t>(j)];
    log.record.tau_Nm.col(j) = column(need(nm, "current"), map.factor(nm, "current") * m.gear_ratio * m.torque_constant_Nm_per_A);
  }
  if (any_velocity && !all_velocity)
    throw InputError(where, "velocity columns for some joints only: give <joint>_velocity_rad_s for every joint or none");
  log.input = currents && torques ? "mixed" : currents ? "current" : "torque";
  check_time_column(log.record.t_s, where, map.column("", "time"), kt != 1.0, &log.warnings);
  return log;
}

ArmFitRun fit_arm_config(const ArmFitRequest& request) {
  if (request.data.empty()) throw InputError("--data", "give the arm's log: --data LOG.csv (repeatable)");
  io::refuse_repeated_files(request.data);
  ArmFitRun run;
  run.request = request;
  run.cfg = io::load_arm_config(request.config);
  run.config_path = std::filesystem::absolute(request.config).lexically_normal().string();
  std::vector<std::string> links;
  for (const auto* s : run.cfg.arm.moving()) links.push_back(s->link_name);
  run.identify_options = io::load_arm_identify_options(request.config, links);
  std::vector<identify::ArmRecord> records;
  for (const auto& d : request.data) {
    const ArmLog log = read_arm_log(d, run.cfg);
    run.input = records.empty() || run.input == log.input ? log.input : "mixed";
    for (const auto& w : log.warnings) run.warnings.push_back(d + ": " + w);
    records.push_back(log.record);
  }
  const identify::ArmFitOptions o = fit_options(request);
  std::string err;
  if (!o.IsValid(&err)) throw InputError("--cutoff-hz", err);
  run.regressor = model::ArmRegressor(run.cfg.arm, request.terms);
  run.base = model::base_parameters(run.regressor, run.cfg.arm);
  run.prior = run.base.base_of(run.regressor.parameters(run.cfg.arm));
  run.fit = identify::fit_arm(run.regressor, run.base, records, o);
  identify::ArmConsistentOptions co;
  co.com_boxes = run.identify_options.com_boxes;
  if (run.fit.theta.size() == run.base.count())
    run.consistent = identify::consistent_parameters(run.regressor, run.base, run.fit, run.regressor.parameters(run.cfg.arm), co);
  return run;
}

int exit_code(const ArmFitRun& run) { return run.fit.status == identify::ArmFitStatus::Solved ? 0 : 1; }

io::Json arm_fit_json(const ArmFitRun& run) {
  const identify::ArmFitSummary& f = run.fit;
  const identify::ArmSignals& s = f.signals;
  io::Json j{{"arm_identification", kFormatVersion},
             {"method", "IDIM-WLS"},
             {"arm", run.cfg.arm.name},
             {"arm_config", run.config_path},
             {"data", run.request.data},
             {"input", run.input},
             {"status", identify::to_string(f.status)},
             {"message", f.message},
             {"warnings", run.warnings},
             {"units", "SI"},
             {"parameter_convention", kConvention},
             {"terms", terms_json(run.request.terms)},
             {"full_parameter_count", run.regressor.num_parameters()},
             {"base_parameter_count", run.base.count()},
             {"condition_number", io::json_number(f.condition_number)},
             {"scaled_condition_number", io::json_number(f.scaled_condition_number)},
             {"weighted_sigma", io::json_number(f.sigma)},
             {"poorly_determined_pct", f.poorly_determined_pct},
             {"poorly_determined_count", std::count(f.poorly_determined.begin(), f.poorly_determined.end(), true)}};
  io::Json bp = io::Json::array();
  for (int i = 0; i < run.base.count(); ++i) {
    const bool fitted = f.theta.size() == run.base.count();
    const bool id = fitted && f.identifiable[static_cast<size_t>(i)];
    bp.push_back(io::Json{{"name", run.base.names[static_cast<size_t>(i)]},
                          {"combination", run.base.combinations[static_cast<size_t>(i)]},
                          {"unit", run.base.units[static_cast<size_t>(i)]},
                          {"value", id ? io::json_number(f.theta[i]) : io::Json(nullptr)},
                          {"std", id ? io::json_number(f.stddev[i]) : io::Json(nullptr)},
                          {"relative_std_pct", id ? io::json_number(f.relative_std_pct[i]) : io::Json(nullptr)},
                          {"identifiable", id},
                          {"poorly_determined", id ? io::Json(bool(f.poorly_determined[static_cast<size_t>(i)])) : io::Json(nullptr)},
                          {"verdict", fitted ? f.verdict(i) : "not identifiable"},
                          {"estimate", fitted ? io::json_number(f.theta[i]) : io::Json(nullptr)},
                          {"config_value", io::json_number(run.prior[i])}});
  }
  j["base_parameters"] = bp;
  io::Json combos = io::Json::array();
  for (const auto& c : f.combinations)
    combos.push_back(io::Json{{"combination", c.full_text}, {"base_combination", c.base_text},
                              {"value", io::json_number(c.value)}, {"std", io::json_number(c.stddev)}});
  j["identifiable_combinations"] = combos;
  j["signal_processing"] = io::Json{{"sample_rate_Hz", io::json_number(s.sample_rate_Hz)},
                                    {"cutoff_Hz", io::json_number(s.cutoff_Hz)},
                                    {"cutoff_from_data", s.cutoff_from_data},
                                    {"motion_bandwidth_Hz", io::json_number(s.motion_bandwidth_Hz)},
                                    {"decimation", s.decimation},
                                    {"edge_samples", s.edge_samples},
                                    {"rows_per_joint", f.rows_used},
                                    {"raw_rows", s.raw_rows},
                                    {"repeated_rows", s.repeated_rows},
                                    {"out_of_order_rows", s.out_of_order_rows},
                                    {"gaps", s.gaps},
                                    {"max_gap_s", s.max_gap_s}};
  j["joints"] = joints_json(joint_names(run.cfg.arm), f.joints, true);
  if (run.consistent.ok) j["consistent_parameters"] = consistent_json(run);
  return j;
}

std::string arm_fit_text(const ArmFitRun& run) {
  const identify::ArmFitSummary& f = run.fit;
  std::ostringstream o;
  for (const auto& w : run.warnings) o << "warning: " << w << "\n";
  o << "arm " << run.cfg.arm.name << ": " << f.BriefReport() << "\n";
  if (f.theta.size() != run.base.count())  // nothing estimated
    return f.status == identify::ArmFitStatus::BadRecord ? o.str() : o.str() + f.message + "\n";
  o << run.base.count() << " base parameters of " << run.regressor.num_parameters() << " (" << run.base.inertial_count
    << " inertial, " << run.base.joint_term_count << " joint terms); cut-off " << io::format_number(f.signals.cutoff_Hz)
    << " Hz" << (f.signals.cutoff_from_data ? " (from the data)" : "") << ", decimation " << f.signals.decimation << "\n";
  std::vector<std::vector<std::string>> rows{{"base parameter", "value", "std", "rel std %", "verdict", "config"}};
  for (int i = 0; i < run.base.count(); ++i) {
    const bool id = f.identifiable[static_cast<size_t>(i)];
    rows.push_back({run.base.combinations[static_cast<size_t>(i)], id ? io::format_number(f.theta[i]) : "-",
                    id ? io::format_number(f.stddev[i]) : "-", id ? io::format_number(f.relative_std_pct[i], 3) : "-",
                    f.verdict(i), io::format_number(run.prior[i])});
  }
  o << io::format_table(rows);
  if (std::count(f.poorly_determined.begin(), f.poorly_determined.end(), true) > 0)
    o << "poorly determined: identifiable, but its std is above " << io::format_number(f.poorly_determined_pct)
      << " % of |value| (not told from 0 by this log; a parameter whose truth is 0 is always so)\n";
  if (!f.combinations.empty()) {
    o << "identifiable combinations:\n";
    for (const auto& c : f.combinations)
      o << "  " << c.base_text << " = " << io::format_number(c.value) << " +- " << io::format_number(c.stddev) << "\n";
  }
  std::vector<std::vector<std::string>> jr{{"joint", "sigma [N m]", "fit %", "rms [N m]", "max [N m]"}};
  const auto names = joint_names(run.cfg.arm);
  for (size_t j = 0; j < f.joints.size(); ++j)
    jr.push_back({names[j], io::format_number(f.joints[j].sigma_Nm), io::format_number(f.joints[j].fit_pct),
                  io::format_number(f.joints[j].rms_error_Nm), io::format_number(f.joints[j].max_error_Nm)});
  o << io::format_table(jr);
  if (run.consistent.ok)
    o << "physically consistent full set (JSON consistent_parameters): its torques within "
      << io::format_number(run.consistent.torque_difference_pct) << " % of the base solution's"
      << (run.consistent.converged ? "" : " (" + run.consistent.message + ")") << "\n";
  return o.str();
}

bool is_arm_identification(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  char c = 0;
  while (in.get(c) && std::isspace(static_cast<unsigned char>(c))) {
  }
  if (c != '{') return false;
  in.unget();
  const io::Json j = io::Json::parse(in, nullptr, false);
  return !j.is_discarded() && j.is_object() && j.contains("arm_identification");
}

ArmValidateRun validate_arm_identification(const std::string& identified, const std::vector<std::string>& data) {
  if (data.empty()) throw InputError("--data", "give the log(s) to validate on: --data OTHER.csv");
  std::ifstream in(identified);
  const io::Json j = io::Json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("base_parameters") || !j.contains("arm_config") || !j.contains("signal_processing"))
    throw InputError(identified, "not an arm identification written by `jointdyn fit ARM_CONFIG --out FILE`");
  const io::ArmConfig cfg = io::load_arm_config(j["arm_config"].get<std::string>());
  model::ArmJointTerms terms;
  const auto& t = j["terms"];
  terms.armature = t.value("armature", true), terms.viscous = t.value("viscous", true);
  terms.coulomb = t.value("coulomb", true), terms.offset = t.value("offset", true);
  const model::ArmRegressor reg(cfg.arm, terms);
  const model::BaseParameters base = model::base_parameters(reg, cfg.arm);
  const auto& bp = j["base_parameters"];
  if (static_cast<int>(bp.size()) != base.count())
    throw InputError(identified, "its " + std::to_string(bp.size()) + " base parameters do not match the " +
                                     std::to_string(base.count()) + " of " + j["arm_config"].get<std::string>() +
                                     " (the arm config changed since the fit?)");
  Eigen::VectorXd theta(base.count());
  for (int i = 0; i < base.count(); ++i) {
    const auto& e = bp[static_cast<size_t>(i)];
    if (e.value("name", std::string()) != base.names[static_cast<size_t>(i)] || !e["estimate"].is_number())
      throw InputError(identified, "base parameter " + std::to_string(i + 1) + " ('" + e.value("name", std::string()) +
                                       "') does not match the arm config's '" + base.names[static_cast<size_t>(i)] +
                                       "' or has no estimate");
    theta[i] = e["estimate"].get<double>();
  }
  identify::ArmSignalOptions so;
  const auto& sp = j["signal_processing"];
  so.cutoff_Hz = sp["cutoff_Hz"].get<double>();
  so.decimation = sp["decimation"].get<int>();
  so.edge_samples = sp["edge_samples"].get<int>();
  ArmValidateRun run;
  run.identified = identified;
  run.joint_names = joint_names(cfg.arm);
  run.data = data;
  for (const auto& d : data) {
    const ArmLog log = read_arm_log(d, cfg);
    run.predictions.push_back(identify::predict_arm(reg, base, theta, log.record, so));
  }
  return run;
}

io::Json arm_validate_json(const ArmValidateRun& run) {
  io::Json recs = io::Json::array();
  for (size_t i = 0; i < run.predictions.size(); ++i) {
    const auto& p = run.predictions[i];
    io::Json r{{"data", run.data[i]}, {"ok", p.ok}};
    if (!p.ok) r["message"] = p.message;
    r["joints"] = joints_json(run.joint_names, p.joints, false);
    recs.push_back(r);
  }
  io::Json j{{"identified", run.identified}, {"units", "SI"}, {"records", recs}};
  if (run.predictions.size() == 1) j["joints"] = recs[0]["joints"];
  return j;
}

std::string arm_validate_text(const ArmValidateRun& run) {
  std::ostringstream o;
  for (size_t i = 0; i < run.predictions.size(); ++i) {
    const auto& p = run.predictions[i];
    o << "validate " << run.identified << " on " << run.data[i] << (p.ok ? "" : ": " + p.message) << "\n";
    if (!p.ok) continue;
    std::vector<std::vector<std::string>> rows{{"joint", "fit %", "rms [N m]", "max [N m]"}};
    for (size_t j = 0; j < p.joints.size(); ++j)
      rows.push_back({run.joint_names[j], io::format_number(p.joints[j].fit_pct), io::format_number(p.joints[j].rms_error_Nm),
                      io::format_number(p.joints[j].max_error_Nm)});
    o << io::format_table(rows);
  }
  return o.str();
}

ArmExciteRun excite_arm(const ArmExciteRequest& request) {
  ArmExciteRun run;
  run.request = request;
  if (!(request.duration_s > 0.0)) throw InputError("--duration", "should be > 0 s");
  const double f = std::isnan(request.base_frequency_Hz) ? 1.0 / request.duration_s : request.base_frequency_Hz;
  const double periods = request.duration_s * f;
  if (!(f > 0.0) || std::abs(periods - std::round(periods)) > 1e-9 * std::max(1.0, periods) || std::round(periods) < 1.0)
    throw InputError("--duration", std::to_string(request.duration_s) + " s is not a whole number of periods of " +
                                       std::to_string(f) + " Hz (the trajectory starts and ends at rest only then)");
  if (!(request.rate_Hz > 0.0)) throw InputError("--rate", "should be > 0 Hz");
  // The CSV it writes has duration * rate rows: at most the 5e7 a record may have (as simulate's).
  if (!(request.duration_s * request.rate_Hz <= 5e7))
    throw InputError("--duration", io::format_number(request.duration_s, 6) + " s at " + io::format_number(request.rate_Hz, 6) +
                                       " Hz gives " + io::format_number(request.duration_s * request.rate_Hz, 3) +
                                       " rows: at most 5e7 (the rows a record may have); shorten it or lower --rate");
  run.request.options.base_frequency_Hz = f;
  std::string err;
  if (!run.request.options.IsValid(&err)) throw InputError("excite", err);
  run.cfg = io::load_arm_config(request.config);
  const model::ArmRegressor reg(run.cfg.arm);
  const model::BaseParameters base = model::base_parameters(reg, run.cfg.arm);
  std::vector<std::pair<double, double>> lim;
  for (const auto* s : run.cfg.arm.moving()) lim.emplace_back(s->min_rad, s->max_rad);
  run.result = design::optimize_excitation(reg, base, lim, run.request.options);
  return run;
}

const char* excite_status(const design::ExcitationResult& r) {
  return !r.ok ? "failed" : r.evaluation_limit ? "max_evaluations" : "solved";
}

io::Json arm_excite_json(const ArmExciteRun& run) {
  const design::ExcitationResult& r = run.result;
  io::Json joints = io::Json::array();
  const auto names = joint_names(run.cfg.arm);
  for (size_t j = 0; j < names.size(); ++j) {
    std::vector<double> a(r.a.cols()), b(r.b.cols());
    for (Eigen::Index l = 0; l < r.a.cols(); ++l) a[l] = r.a(j, l), b[l] = r.b(j, l);
    joints.push_back(io::Json{{"name", names[j]}, {"center_rad", r.c[static_cast<Eigen::Index>(j)]}, {"a", a}, {"b", b}});
  }
  return io::Json{{"arm", run.cfg.arm.name},
                  {"status", excite_status(r)},
                  {"message", r.message},
                  {"condition_number", io::json_number(r.condition_number)},
                  {"initial_condition_number", io::json_number(r.initial_condition_number)},
                  {"evaluations", r.evaluations},
                  {"duration_s", run.request.duration_s},
                  {"base_frequency_Hz", r.base_frequency_Hz},
                  {"harmonics", run.request.options.harmonics},
                  {"max_velocity_rad_s", run.request.options.max_velocity_rad_s},
                  {"max_acceleration_rad_s2", run.request.options.max_acceleration_rad_s2},
                  {"trajectory", "q_j(t) = center_j + sum_l a_jl/(l w) sin(l w t) - b_jl/(l w) cos(l w t), w = 2 pi f"},
                  {"joints", joints}};
}

std::string arm_excite_csv(const ArmExciteRun& run) {
  const auto names = joint_names(run.cfg.arm);
  std::string out = "time_s";
  for (const auto& n : names) out += "," + n + "_position_rad," + n + "_velocity_rad_s," + n + "_acceleration_rad_s2";
  out += "\n";
  const long rows = std::lround(run.request.duration_s * run.request.rate_Hz);
  Eigen::VectorXd q, qd, qdd;
  char buf[64];
  for (long k = 0; k <= rows; ++k) {
    const double t = static_cast<double>(k) / run.request.rate_Hz;
    run.result.state(t, &q, &qd, &qdd);
    std::snprintf(buf, sizeof buf, "%.9g", t);
    out += buf;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.12g,%.12g,%.12g", q[j], qd[j], qdd[j]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace jointdyn::pipeline
