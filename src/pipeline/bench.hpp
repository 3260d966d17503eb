// jointdyn/pipeline/bench.hpp: the whole `jointdyn bench` run (issue 6) as two calls: plan_bench
// checks the request and reads every input (suite, shard, baseline) so bad input fails before any
// fit; run_bench fits the planned datasets (or joins --merge shards), summarizes them and compares
// them with the baseline. The command only parses flags, calls these and prints.
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/data/suite.hpp"
#include "io/data/suite_results.hpp"
#include "pipeline/suite.hpp"
#include "pipeline/suite_scoring.hpp"

namespace jointdyn::pipeline {

struct BenchRequest {
  std::string suite;               //!< DIR or MANIFEST.yaml ("" with merge)
  std::vector<std::string> merge;  //!< results CSVs of shards to join instead of fitting
  std::string shard;               //!< "I/N" ("": the whole suite)
  int jobs = 0;                    //!< worker threads (0: all cores)
  std::string baseline;            //!< results CSV of an earlier run to compare with ("": none)
  //! Results CSV to write ("": none). With a suite it is a journal: rows are appended as
  //! datasets finish, and the complete sorted file replaces it at the end (io/writers/results_journal.hpp).
  std::string out;
  //! Results CSV (or journal) of an interrupted run of the same suite and shard: its datasets are
  //! not run again and its rows are kept. out defaults to it.
  std::string resume;
  double drift_sigma = std::numeric_limits<double>::quiet_NaN();  //!< --drift-sigma (NaN: manifest or default)
  double drift_rel = std::numeric_limits<double>::quiet_NaN();    //!< --drift-rel (NaN: manifest or default)
};

struct BenchPlan {
  BenchRequest request;
  Shard shard;                               //!< parsed request.shard
  std::vector<io::SuiteRow> baseline;        //!< read from request.baseline (empty: none)
  BaselineTolerances tolerances;             //!< flags over the manifest's defaults: over the built-in ones
  size_t suite_size = 0;                     //!< datasets in the whole suite (0 when merging)
  std::vector<io::SuiteDataset> selected;    //!< the shard's datasets, sorted by id
  std::vector<io::SuiteRow> resumed;         //!< rows kept from request.resume (sorted by id)
  std::vector<io::SuiteDataset> pending;     //!< selected minus the resumed ones: what the run fits
  bool dropped_partial = false;              //!< request.resume ended in a cut row (dropped: run again)
  std::vector<std::string> changed;          //!< resumed ids whose data files changed since (run again)
  //! Where the rows go: request.out, else request.resume ("": nowhere).
  std::string out_path() const { return request.out.empty() ? request.resume : request.out; }
  int jobs = 0;                              //!< threads the run will use (0 when merging)
  double start_s = 0.0;                      //!< steady-clock time plan_bench was called [s]
  bool merging() const { return !request.merge.empty(); }
  //! "I/N" of the shard.
  std::string shard_text() const { return std::to_string(shard.index) + "/" + std::to_string(shard.count); }
};

//! Check the request (a suite or --merge files, not both; --shard and --resume only with a suite)
//! and read the suite, the baseline and the resumed rows (each must be a dataset of the run, with
//! the same data files: else the file is from another run, an InputError). InputError (exit 2) on
//! bad input; nothing is fitted or written yet.
BenchPlan plan_bench(const BenchRequest& request);

struct BenchOutcome {
  std::vector<io::SuiteRow> rows;                   //!< sorted by id
  io::SuiteSummary summary;
  BaselineTolerances tolerances;                    //!< used for the comparison
  std::optional<io::BaselineComparison> comparison;  //!< when a baseline was given
  bool any_design = false;                          //!< some row ran a design
  double wall_time_s = 0.0;                         //!< since plan_bench
  size_t resumed = 0;                               //!< rows kept from --resume
  //! No failed row and no regression against the baseline (the command exits 0).
  bool ok() const { return summary.failed == 0 && !(comparison && comparison->regressed()); }
};

//! Fit the planned pending datasets over plan.jobs threads (progress as in run_suite) or join the
//! --merge files, then summarize and compare with the baseline (sharded runs: baseline ids outside
//! the shard are not regressions). summary.failed counts every failed dataset: failed rows and
//! datasets with a baseline regression, each once. With plan.out_path(): a suite run journals
//! each row as it finishes and ends with the sorted file; a merge writes the file at the end.
//! InputError when the output cannot be written.
BenchOutcome run_bench(const BenchPlan& plan, const ProgressFn& progress = {});

}  // namespace jointdyn::pipeline
