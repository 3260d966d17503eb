// jointdyn/io/suite.hpp: benchmark suites over datasets (`jointdyn bench`, issue 6). Finds the
// datasets of a folder or a MANIFEST.yaml, selects a shard, fits each dataset (and runs its design
// when its config asks) over a pool of threads, and scores the fit against the dataset's truth.
//
// A dataset is one or more measurement CSVs, an optional truth file and an optional config:
//   folder DIR (no MANIFEST.yaml in it): every DIR/<id>.csv is a dataset; DIR/<id>.truth.yaml is
//     its truth and DIR/<id>.yaml its config when they exist (else DIR/bench.yaml, when present).
//   MANIFEST.yaml (or DIR/MANIFEST.yaml):
//     defaults: {config: common.yaml, tolerance_rel: 0.05}   # optional
//     datasets:
//       - id: step_a                 # optional; default: the first data file's name without .csv
//         data: step_a.csv           # or a list [a.csv, b.csv] fitted jointly
//         truth: step_a.truth.yaml   # optional
//         config: step_a.yaml        # optional: fit: and design: sections
//         tolerance_rel: 0.02        # optional; overrides the truth file's
//   Paths are relative to the manifest's folder.
// A truth file is a joint config (joint: section with the true values, as configs/README.md) with
// an optional bench: {tolerance_rel: 0.05, check: [J, B, Kt]} section: the dataset passes when the
// largest relative error of the checked parameters is within tolerance_rel (default
// kDefaultToleranceRel). Checked by default: every parameter the fit reports identifiable and,
// when some are not, the combinations it reports determined (b0 = Kt/(J L), a1 = R/L + B/J,
// a0 = (B R + n Ke Kt)/(J L), dc_gain, tau1, tau2): what the data can tell, against the truth.
// The datasets/ truth files (`jointdyn simulate`'s <id>.truth.yaml, with a meta: block) qualify.
//
// Results do not depend on --jobs or on the order datasets finish in: each fit is single-threaded
// and seeded, and rows are sorted by id.
#pragma once
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/suite_results.hpp"

namespace jointdyn::io {

constexpr double kDefaultToleranceRel = 0.05;

struct SuiteDataset {
  std::string id;
  std::vector<std::string> data;  //!< measurement CSVs (fitted jointly)
  std::string truth;              //!< truth file, or ""
  std::string config;             //!< per-dataset config, or ""
  double tolerance_rel = std::numeric_limits<double>::quiet_NaN();  //!< from the manifest (NaN: the truth file's)
  std::string where;              //!< manifest file:line of the entry, or the data file
};

struct Suite {
  std::string source;                 //!< the folder or manifest given
  std::vector<SuiteDataset> datasets; //!< sorted by id, ids unique
};

//! Find the datasets of a folder or a manifest. Checks that every file named exists (InputError
//! at the manifest line otherwise), that ids are unique, and that the suite is not empty.
Suite load_suite(const std::string& dir_or_manifest);

//! --shard I/N: the I-th of N parts (1 <= I <= N).
struct Shard {
  int index = 1;
  int count = 1;
  bool whole() const { return count == 1; }
};
//! Parse "I/N"; InputError naming the flag on anything else.
Shard parse_shard(const std::string& text, const std::string& flag = "--shard");
//! Deterministic selection: sort by id, keep positions p with p % N == I - 1 (so the N shards
//! are disjoint, cover the suite and differ in size by at most one).
std::vector<SuiteDataset> select_shard(const std::vector<SuiteDataset>& datasets, const Shard& shard);

struct SuiteOptions {
  int jobs = 0;  //!< worker threads; 0: std::thread::hardware_concurrency()
  double default_tolerance_rel = kDefaultToleranceRel;  //!< when neither the manifest nor the truth states one
  bool IsValid(std::string* error) const;
  int effective_jobs(size_t datasets) const;
};

struct SuiteProgress {
  size_t done = 0, total = 0;
  double elapsed_s = 0.0;
  double eta_s = std::numeric_limits<double>::quiet_NaN();  //!< NaN until one dataset is done
  const SuiteRow* row = nullptr;                             //!< the dataset just finished
};
//! Called from worker threads, one call at a time (serialized by the runner).
using ProgressFn = std::function<void(const SuiteProgress&)>;

//! Fit one dataset (and run its design if asked) and score it. Reads its files: InputError on bad
//! input. Numerical outcomes (no convergence, infeasible design) are in the row.
SuiteRow run_dataset(const SuiteDataset& d, const SuiteOptions& options);

//! Run every dataset over options.jobs threads; rows sorted by id. An InputError in any dataset
//! stops the run (no new datasets start) and is rethrown here (the lowest-id one when several).
std::vector<SuiteRow> run_suite(const std::vector<SuiteDataset>& datasets, const SuiteOptions& options,
                                const ProgressFn& progress = {});

}  // namespace jointdyn::io
