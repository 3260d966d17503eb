// jointdyn/pipeline/suite.hpp: running a benchmark suite (`jointdyn bench`, issue 6): selects a
// shard, fits each dataset (and runs its design when its config asks) over a pool of threads, and
// scores the fit against the dataset's truth (pipeline/suite_scoring.hpp). The suite's files - the
// folder or MANIFEST.yaml, the truth files, the results CSV - are read and written by io/data/suite.hpp
// and io/data/suite_results.hpp.
//
// Results do not depend on --jobs or on the order datasets finish in: each fit is single-threaded
// and seeded, and rows are sorted by id.
#pragma once
#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"

namespace jointdyn::pipeline {

//! Tolerance on max_rel_error when neither the manifest nor the truth file states one.
constexpr double kDefaultToleranceRel = 0.05;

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
std::vector<io::SuiteDataset> select_shard(const std::vector<io::SuiteDataset>& datasets, const Shard& shard);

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
  const io::SuiteRow* row = nullptr;                         //!< the dataset just finished
};
//! Called from worker threads, one call at a time (serialized by the runner).
using ProgressFn = std::function<void(const SuiteProgress&)>;

//! Fit one dataset (and run its design if asked) and score it. Never throws for the dataset's own
//! files: a file that cannot be read (bad cell, NaN, missing column, truncated, empty) or a
//! record with nothing to fit gives a row with status "error" and the InputError's text
//! ("file:line: ...") in message. Uninformative channels are dropped before the fit and outliers
//! found after it (identify/record_checks.hpp), both named in warnings. Numerical outcomes (no
//! convergence, infeasible design) are in the row.
io::SuiteRow run_dataset(const io::SuiteDataset& d, const SuiteOptions& options);

//! Run every dataset over options.jobs threads; rows sorted by id. A dataset that fails is a row
//! (run_dataset): the others still run.
std::vector<io::SuiteRow> run_suite(const std::vector<io::SuiteDataset>& datasets, const SuiteOptions& options,
                                    const ProgressFn& progress = {});

}  // namespace jointdyn::pipeline
