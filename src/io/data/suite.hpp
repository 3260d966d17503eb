// jointdyn/io/data/suite.hpp: the files of a benchmark suite (`jointdyn bench`, issue 6): finds the
// datasets of a folder or a MANIFEST.yaml and reads a dataset's truth file.
//
// A dataset is one or more measurement CSVs, an optional truth file and an optional config:
//   folder DIR (no MANIFEST.yaml in it): every DIR/<id>.csv is a dataset; DIR/<id>.truth.yaml is
//     its truth and DIR/<id>.yaml its config when they exist (else DIR/bench.yaml, when present).
//   MANIFEST.yaml (or DIR/MANIFEST.yaml):
//     defaults: {config: common.yaml, tolerance_rel: 0.05}   # optional; also drift_sigma: 5,
//                                                            # drift_rel: 0.02 (bench --baseline)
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
// 0.05, pipeline::kDefaultToleranceRel). Checked by default: every parameter the fit reports identifiable and,
// when some are not, the combinations it reports determined (b0 = Kt/(J L), a1 = R/L + B/J,
// a0 = (B R + n Ke Kt)/(J L), dc_gain, tau1, tau2): what the data can tell, against the truth.
// The datasets/ truth files (`jointdyn simulate`'s <id>.truth.yaml, with a meta: block) qualify.
//
// Running the datasets, scoring them against their truth and comparing with a baseline is
// pipeline/suite.hpp; this header only finds and reads the files.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "identify/fit.hpp"
#include "io/data/suite_results.hpp"

namespace jointdyn::io {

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
  //! defaults: drift_sigma / drift_rel of a manifest (NaN: not stated): the drift thresholds of
  //! `bench --baseline` (pipeline::BaselineTolerances) unless --drift-sigma / --drift-rel are given.
  double drift_sigma = std::numeric_limits<double>::quiet_NaN();
  double drift_rel = std::numeric_limits<double>::quiet_NaN();
};

//! Find the datasets of a folder or a manifest. Checks that every file named exists (InputError
//! at the manifest line otherwise), that ids are unique, and that the suite is not empty.
Suite load_suite(const std::string& dir_or_manifest);

//! A dataset's truth file: the six lumped parameters in fit order, the tolerance and which to check.
struct SuiteTruth {
  identify::ParamArray value = identify::nan_params();  //!< J, B, R, L, Kt, Ke (SI, link side)
  double gear_ratio = 1.0;                               //!< n (so n Ke is the link-side back-EMF)
  double tolerance_rel = std::numeric_limits<double>::quiet_NaN();  //!< bench.tolerance_rel (NaN: not stated)
  std::vector<int> check;  //!< bench.check as identify::Param indices; empty: every identifiable parameter
};

//! Read a truth file (a joint: section and an optional bench: section); InputError with file:line.
SuiteTruth load_truth(const std::string& path);

}  // namespace jointdyn::io
