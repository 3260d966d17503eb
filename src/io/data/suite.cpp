// jointdyn/io/data/suite.cpp: reading a suite: the folder or MANIFEST.yaml, and the truth files.
#include "io/data/suite.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <dirent.h>
#include <limits>

#include "core/error.hpp"
#include "identify/fit.hpp"
#include "io/data/input_file.hpp"
#include "io/config/model_config.hpp"
#include "io/config/suite_measurement.hpp"
#include "io/text/text.hpp"
#include "io/config/yaml_reader.hpp"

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
  if (const std::string problem = regular_file_problem(p); !problem.empty())
    throw InputError(where_of(manifest, n), "'" + key + "': '" + p + "' " + problem);
  return p;
}

double tolerance_value(MapReader& r, const std::string& key) {
  const double t = r.number_or(key, std::numeric_limits<double>::quiet_NaN());
  if (r.has(key) && !(t > 0 && std::isfinite(t)))
    throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(t) +
                                       " should be a finite number > 0 (a relative error, e.g. 0.05 for 5 %)");
  return t;
}

//! A drift threshold of defaults: (drift_sigma, drift_rel): a finite number > 0, or NaN when absent.
double drift_value(MapReader& r, const std::string& key, const std::string& what) {
  const double v = r.number_or(key, std::numeric_limits<double>::quiet_NaN());
  if (r.has(key) && !(v > 0 && std::isfinite(v)))
    throw InputError(r.where(key), "'" + r.prefix() + "." + key + "' = " + format_double(v) +
                                       " should be a finite number > 0 (" + what + ")");
  return v;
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
    s.drift_sigma = drift_value(d, "drift_sigma", "standard deviations, e.g. 5");
    s.drift_rel = drift_value(d, "drift_rel", "a relative change, e.g. 0.02 for 2 %");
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
    // Every *.csv is a dataset, a folder or a dangling link too: reading it fails and makes an
    // error row, where skipping it would report a suite without it and exit 0.
    if (n.empty() || n[0] == '.' || !ends_with(n, ".csv")) continue;
    names.push_back(n);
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

SuiteTruth load_truth(const std::string& path) {
  SuiteTruth t;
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

}  // namespace jointdyn::io
