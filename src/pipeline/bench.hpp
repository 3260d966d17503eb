// jointdyn/pipeline/bench.hpp: the whole `jointdyn bench` run (issue 6) as two calls: plan_bench
// checks the request and reads every input (suite, shard, baseline) so bad input fails before any
// fit; run_bench fits the planned datasets (or joins --merge shards), summarizes them and compares
// them with the baseline. The command only parses flags, calls these and prints.
#pragma once
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "io/suite.hpp"
#include "io/suite_results.hpp"
#include "pipeline/suite.hpp"
#include "pipeline/suite_scoring.hpp"

namespace jointdyn::pipeline {

struct BenchRequest {
  std::string suite;               //!< DIR or MANIFEST.yaml ("" with merge)
  std::vector<std::string> merge;  //!< results CSVs of shards to join instead of fitting
  std::string shard;               //!< "I/N" ("": the whole suite)
  int jobs = 0;                    //!< worker threads (0: all cores)
  std::string baseline;            //!< results CSV of an earlier run to compare with ("": none)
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
  int jobs = 0;                              //!< threads the run will use (0 when merging)
  double start_s = 0.0;                      //!< steady-clock time plan_bench was called [s]
  bool merging() const { return !request.merge.empty(); }
  //! "I/N" of the shard.
  std::string shard_text() const { return std::to_string(shard.index) + "/" + std::to_string(shard.count); }
};

//! Check the request (a suite or --merge files, not both; --shard only with a suite) and read the
//! suite and the baseline. InputError (exit 2) on bad input; nothing is fitted yet.
BenchPlan plan_bench(const BenchRequest& request);

struct BenchOutcome {
  std::vector<io::SuiteRow> rows;                   //!< sorted by id
  io::SuiteSummary summary;
  BaselineTolerances tolerances;                    //!< used for the comparison
  std::optional<io::BaselineComparison> comparison;  //!< when a baseline was given
  bool any_design = false;                          //!< some row ran a design
  double wall_time_s = 0.0;                         //!< since plan_bench
  //! No failed row and no regression against the baseline (the command exits 0).
  bool ok() const { return summary.failed == 0 && !(comparison && comparison->regressed()); }
};

//! Fit the planned datasets over plan.jobs threads (progress as in run_suite) or join the --merge
//! files, then summarize and compare with the baseline (sharded runs: baseline ids outside the
//! shard are not regressions).
BenchOutcome run_bench(const BenchPlan& plan, const ProgressFn& progress = {});

}  // namespace jointdyn::pipeline
