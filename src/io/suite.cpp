// jointdyn/io/suite.cpp
#include "io/suite.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <dirent.h>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "core/error.hpp"
#include "design/optimize.hpp"
#include "identify/fit.hpp"
#include "io/design_config.hpp"
#include "io/model_config.hpp"
#include "io/suite_measurement.hpp"
#include "io/text.hpp"
#include "io/yaml_reader.hpp"

namespace jointdyn::io {
namespace {

bool is_dir(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool is_file(const std::string& p) {
  struct stat st;
  return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}
std::string dirname_of(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? std::string(".") : (s == 0 ? std::string("/") : p.substr(0, s));
}
std::string basename_of(const std::string& p) {
  const auto s = p.find_last_of('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}
std::string join(const std::string& dir, const std::string& rel) {
  if (rel.empty() || rel[0] == '/' || dir.empty() || dir == ".") return rel;
  return dir.back() == '/' ? dir + rel : dir + "/" + rel;
}
bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
std::string stem_csv(const std::string& p) {
  std::string b = basename_of(p);
  return ends_with(b, ".csv") ? b.substr(0, b.size() - 4) : b;
}

//! A path from a manifest: a non-empty string naming an existing file.
std::string manifest_file(const YAML::Node& n, const std::string& manifest, const std::string& key) {
  if (!n.IsScalar() || n.Scalar().empty())
    throw InputError(where_of(manifest, n), "'" + key + "' should be a file name");
  const std::string p = join(dirname_of(manifest), n.Scalar());
  if (!is_file(p)) throw InputError(where_of(manifest, n), "'" + key + "': no such file '" + p + "'");
  return p;
}

double tolerance_value(MapReader& r, const std::string& key) {
  const double t = r.number_or(key, std::numeric_limits<double>::quiet_NaN());
  if (r.has(key) && !(t > 0 && std::isfinite(t)))
    throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(t) +
                                       " should be a finite number > 0 (a relative error, e.g. 0.05 for 5 %)");
  return t;
}

Suite load_manifest(const std::string& path) {
  Suite s;
  s.source = path;
  const YAML::Node root = load_yaml_file(path);
  MapReader top(root, path, "", nullptr);
  std::string default_config;
  double default_tol = std::numeric_limits<double>::quiet_NaN();
  if (top.has("defaults")) {
    MapReader d(top.map("defaults"), path, "defaults", nullptr);
    if (d.has("config")) default_config = manifest_file(d.node("config"), path, "defaults.config");
    default_tol = tolerance_value(d, "tolerance_rel");
    d.finish();
  } else {
    top.accept("defaults");
  }
  const YAML::Node list = top.node("datasets");
  if (!list.IsDefined() || list.IsNull())
    throw InputError(top.where(), "missing key 'datasets' (a list of {data: FILE.csv, truth: ..., config: ...})");
  if (!list.IsSequence())
    throw InputError(where_of(path, list), "'datasets' should be a list of entries (- data: FILE.csv ...)");
  top.finish();
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string prefix = "datasets[" + std::to_string(i) + "]";
    MapReader r(e, path, prefix, nullptr);
    SuiteDataset d;
    d.where = r.where();
    bool own_config = false;
    if (r.has("config")) {
      d.config = manifest_file(r.node("config"), path, prefix + ".config");
      own_config = true;
    } else {
      r.accept("config");
      d.config = default_config;
    }
    const YAML::Node data = r.node("data");
    if (data.IsDefined() && data.IsSequence()) {
      if (data.size() == 0) throw InputError(where_of(path, data), "'" + prefix + ".data' is an empty list");
      for (size_t k = 0; k < data.size(); ++k)
        d.data.push_back(manifest_file(data[k], path, prefix + ".data[" + std::to_string(k) + "]"));
    } else if (data.IsDefined() && !data.IsNull()) {
      d.data.push_back(manifest_file(data, path, prefix + ".data"));
    } else if (own_config) {
      // The dataset is a fit config with its own data.files (as `jointdyn fit CONFIG` reads it).
      d.data = suite_config_files(d.config);
      if (d.data.empty())
        throw InputError(r.where(), "'" + prefix + "' has no 'data' and its config " + d.config +
                                        " has no data.files");
    } else {
      throw InputError(r.where(), "missing key '" + prefix +
                                      ".data' (the measurement CSV, or a list of them; or a config with data.files)");
    }
    d.id = r.string_or("id", stem_csv(d.data.front()));
    if (d.id.empty() || d.id.find_first_of(",\"\n") != std::string::npos)
      throw InputError(r.where("id"), "'" + prefix + ".id' should be a non-empty name without commas or quotes");
    if (r.has("truth")) d.truth = manifest_file(r.node("truth"), path, prefix + ".truth");
    else r.accept("truth");
    d.tolerance_rel = tolerance_value(r, "tolerance_rel");
    if (std::isnan(d.tolerance_rel)) d.tolerance_rel = default_tol;
    r.finish();
    s.datasets.push_back(std::move(d));
  }
  return s;
}

Suite load_folder(const std::string& dir) {
  Suite s;
  s.source = dir;
  DIR* dp = opendir(dir.c_str());
  if (!dp) throw InputError(dir, "cannot read the folder");
  std::vector<std::string> names;
  while (const dirent* e = readdir(dp)) {
    const std::string n = e->d_name;
    if (n.empty() || n[0] == '.' || !ends_with(n, ".csv")) continue;
    if (is_file(join(dir, n))) names.push_back(n);
  }
  closedir(dp);
  std::sort(names.begin(), names.end());
  const std::string common = join(dir, "bench.yaml");
  for (const auto& n : names) {
    SuiteDataset d;
    d.id = stem_csv(n);
    d.data.push_back(join(dir, n));
    d.where = d.data.front();
    const std::string truth = join(dir, d.id + ".truth.yaml");
    if (is_file(truth)) d.truth = truth;
    const std::string cfg = join(dir, d.id + ".yaml");
    if (is_file(cfg)) d.config = cfg;
    else if (is_file(common)) d.config = common;
    s.datasets.push_back(std::move(d));
  }
  if (s.datasets.empty())
    throw InputError(dir, "no datasets: the folder has no *.csv files and no MANIFEST.yaml");
  return s;
}

//! The fitted joint as JointParams (link-side totals, the fit's gear ratio).
model::JointParams fitted_joint(const identify::FitSummary& f, const std::string& name) {
  model::JointParams p;
  p.name = name;
  p.total_inertia_kg_m2 = f.params[identify::kJ];
  p.total_damping_Nms_per_rad = f.params[identify::kB];
  p.resistance_ohm = f.params[identify::kR];
  p.inductance_H = f.params[identify::kL];
  p.torque_constant_Nm_per_A = f.params[identify::kKt];
  p.back_emf_V_s_per_rad = f.params[identify::kKe];
  p.gear_ratio = f.gear_ratio;
  return p;
}

//! The truth: the six lumped parameters in fit order, the tolerance and which to check.
struct Truth {
  identify::ParamArray value = identify::nan_params();
  double gear_ratio = 1.0;
  double tolerance_rel = std::numeric_limits<double>::quiet_NaN();
  std::vector<int> check;  //!< empty: every identifiable parameter
};

Truth load_truth(const std::string& path) {
  Truth t;
  const ModelConfig cfg = load_model_config(path);
  if (cfg.joints.size() != 1)
    throw InputError(path, "a truth file holds one joint (a 'joint:' section), not an arm");
  const model::JointParams& p = cfg.joints[0];
  const model::Lumped<double> m = model::lump(p);
  t.value = {m.J, m.B, m.R, m.L, m.Kt, p.back_emf_V_s_per_rad};
  t.gear_ratio = m.Kb / p.back_emf_V_s_per_rad;
  const YAML::Node root = load_yaml_file(path);
  const YAML::Node b = root["bench"];
  if (b.IsDefined() && !b.IsNull()) {
    MapReader r(b, path, "bench", nullptr);
    t.tolerance_rel = tolerance_value(r, "tolerance_rel");
    if (r.has("check")) {
      const YAML::Node c = r.node("check");
      if (!c.IsSequence() || c.size() == 0)
        throw InputError(r.where("check"), "'bench.check' should be a list of parameter names, e.g. [J, B, Kt]");
      for (const auto& n : c) {
        const int k = n.IsScalar() ? identify::param_index(n.Scalar()) : -1;
        if (k < 0)
          throw InputError(where_of(path, n), "'bench.check': unknown parameter '" + (n.IsScalar() ? n.Scalar() : "?") +
                                                  "'; use J, B, R, L, Kt, Ke");
        t.check.push_back(k);
      }
    } else {
      r.accept("check");
    }
    r.finish();
  }
  return t;
}

//! The true values of the combinations identify::fit reports (b0, a1, a0, dc_gain, tau1, tau2;
//! formulas as in FitSummary::combinations), for records that determine them but not the parameters.
std::map<std::string, double> true_combinations(const Truth& t) {
  const double J = t.value[identify::kJ], B = t.value[identify::kB], R = t.value[identify::kR];
  const double L = t.value[identify::kL], Kt = t.value[identify::kKt];
  const double Kb = t.gear_ratio * t.value[identify::kKe];  // n Ke
  std::map<std::string, double> c;
  c["b0"] = Kt / (J * L);
  c["a1"] = R / L + B / J;
  c["a0"] = (B * R + Kb * Kt) / (J * L);
  c["dc_gain"] = Kt / (B * R + Kb * Kt);
  const double disc = c["a1"] * c["a1"] - 4.0 * c["a0"];
  if (disc >= 0) {
    const double slow = (-c["a1"] + std::sqrt(disc)) / 2.0, fast = (-c["a1"] - std::sqrt(disc)) / 2.0;
    c["tau1"] = -1.0 / slow;
    c["tau2"] = -1.0 / fast;
  }
  return c;
}

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Suite load_suite(const std::string& path) {
  Suite s;
  if (is_dir(path)) {
    const std::string m = join(path, "MANIFEST.yaml");
    s = is_file(m) ? load_manifest(m) : load_folder(path);
    s.source = path;
  } else if (is_file(path)) {
    if (!ends_with(path, ".yaml") && !ends_with(path, ".yml"))
      throw InputError(path, "expected a folder of datasets or a MANIFEST.yaml");
    s = load_manifest(path);
  } else {
    throw InputError(path, "no such folder or manifest");
  }
  if (s.datasets.empty()) throw InputError(path, "the suite lists no datasets");
  std::stable_sort(s.datasets.begin(), s.datasets.end(),
                   [](const SuiteDataset& a, const SuiteDataset& b) { return a.id < b.id; });
  for (size_t i = 1; i < s.datasets.size(); ++i)
    if (s.datasets[i].id == s.datasets[i - 1].id)
      throw InputError(s.datasets[i].where, "dataset id '" + s.datasets[i].id + "' is already used at " +
                                                s.datasets[i - 1].where + " (give each entry a distinct 'id:')");
  return s;
}

Shard parse_shard(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  double i = 0, n = 0;
  if (slash == std::string::npos || !parse_double(text.substr(0, slash), &i) ||
      !parse_double(text.substr(slash + 1), &n) || i != std::floor(i) || n != std::floor(n) || n < 1 || i < 1 ||
      i > n || n > 1e6)
    throw InputError(flag + " " + text, "expected I/N with 1 <= I <= N (e.g. --shard 2/3: the second of three parts)");
  return Shard{static_cast<int>(i), static_cast<int>(n)};
}

std::vector<SuiteDataset> select_shard(const std::vector<SuiteDataset>& datasets, const Shard& shard) {
  std::vector<SuiteDataset> sorted = datasets;
  std::stable_sort(sorted.begin(), sorted.end(), [](const SuiteDataset& a, const SuiteDataset& b) { return a.id < b.id; });
  std::vector<SuiteDataset> out;
  for (size_t p = 0; p < sorted.size(); ++p)
    if (static_cast<int>(p % static_cast<size_t>(shard.count)) == shard.index - 1) out.push_back(sorted[p]);
  return out;
}

bool SuiteOptions::IsValid(std::string* error) const {
  if (jobs < 0 || jobs > 4096) {
    if (error) *error = "jobs = " + std::to_string(jobs) + " should be between 0 (all cores) and 4096";
    return false;
  }
  if (!(default_tolerance_rel > 0) || !std::isfinite(default_tolerance_rel)) {
    if (error) *error = "default_tolerance_rel should be a finite number > 0";
    return false;
  }
  return true;
}

int SuiteOptions::effective_jobs(size_t datasets) const {
  int j = jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min<int>(j, static_cast<int>(std::max<size_t>(datasets, 1))));
}

SuiteRow run_dataset(const SuiteDataset& d, const SuiteOptions& options) {
  const double t0 = now_s();
  SuiteRow row;
  row.id = d.id;
  for (size_t i = 0; i < d.data.size(); ++i) row.data += (i ? " " : "") + d.data[i];

  // Inputs first (all of them), so a bad file fails before any time is spent fitting.
  SuiteInputs in = load_suite_inputs(d.data, d.config);
  Truth truth;
  if (!d.truth.empty()) truth = load_truth(d.truth);
  std::optional<DesignSettings> design_settings;
  ModelConfig design_cfg;
  if (!d.config.empty() && in.wants_design) {
    design_cfg = in.analysis_config;
    design_cfg.path = d.config;
    design_cfg.joints = {model::JointParams{}};
    design_settings = load_design_settings(d.config, &design_cfg);
  }

  for (const auto& m : in.records) row.samples += static_cast<long>(m.size());
  for (const auto& m : in.frf) row.samples += static_cast<long>(m.size());
  const identify::FitSummary f = identify::fit(in.records, in.frf, in.fit);
  row.status = identify::to_string(f.status);
  for (const auto& c : f.totals) {
    if (c.channel == "position") row.fit_position_pct = c.fit_percent;
    if (c.channel == "velocity") row.fit_velocity_pct = c.fit_percent;
    if (c.channel == "current") row.fit_current_pct = c.fit_percent;
  }
  row.identifiable = f.all_identifiable ? "yes" : "no";
  for (size_t i = 0; i < f.undetermined.size(); ++i) row.undetermined += (i ? " " : "") + f.undetermined[i];
  row.iterations = f.iterations;
  row.starts = f.starts;
  row.reduced_chi2 = f.reduced_chi2;
  row.termination = f.termination;
  row.J = f.params[identify::kJ];
  row.B = f.params[identify::kB];
  row.R = f.params[identify::kR];
  row.L = f.params[identify::kL];
  row.Kt = f.params[identify::kKt];
  row.Ke = f.params[identify::kKe];

  if (d.truth.empty()) {
    row.truth_check = "none";
  } else {
    row.tolerance_rel = !std::isnan(d.tolerance_rel)       ? d.tolerance_rel
                        : !std::isnan(truth.tolerance_rel) ? truth.tolerance_rel
                                                           : options.default_tolerance_rel;
    auto score = [&](const std::string& name, double estimate, double true_value) {
      const double e = std::abs(estimate - true_value) / std::abs(true_value);
      if (std::isnan(row.max_rel_error) || !(e <= row.max_rel_error)) {
        row.max_rel_error = std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
        row.max_rel_error_param = name;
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
    row.truth_check = row.max_rel_error <= row.tolerance_rel ? "pass" : "fail";
  }

  if (design_settings) {
    design_cfg.joints = {fitted_joint(f, d.id)};
    if (f.status == identify::FitStatus::NumericalFailure) {
      row.design_status = "not_run";
    } else {
      const design::DesignSummary s = design::optimize(make_design_problem(*design_settings, design_cfg, 0),
                                                       design_settings->options);
      row.design_status = design::to_string(s.status);
      row.design_objective = s.objective;
      row.design_objective_name = s.objective_name;
      for (size_t i = 0; i < s.x.size() && i < s.variable_names.size(); ++i)
        row.design_x += (i ? " " : "") + s.variable_names[i] + "=" + format_double(s.x[i]);
    }
  }
  row.time_s = now_s() - t0;
  return row;
}

std::vector<SuiteRow> run_suite(const std::vector<SuiteDataset>& datasets, const SuiteOptions& options,
                                const ProgressFn& progress) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError("--jobs", err);
  const size_t n = datasets.size();
  std::vector<SuiteRow> rows(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  size_t done = 0;
  const double t0 = now_s();
  auto worker = [&]() {
    for (;;) {
      if (stop.load()) return;
      const size_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        rows[i] = run_dataset(datasets[i], options);
      } catch (...) {
        errors[i] = std::current_exception();
        stop.store(true);
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) {
        SuiteProgress p;
        p.done = done;
        p.total = n;
        p.elapsed_s = now_s() - t0;
        p.eta_s = p.elapsed_s / static_cast<double>(done) * static_cast<double>(n - done);
        p.row = &rows[i];
        progress(p);
      }
    }
  };
  const int jobs = options.effective_jobs(n);
  std::vector<std::thread> pool;
  for (int k = 1; k < jobs; ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (size_t i = 0; i < n; ++i)
    if (errors[i]) std::rethrow_exception(errors[i]);
  sort_rows(&rows);
  return rows;
}

}  // namespace jointdyn::io
