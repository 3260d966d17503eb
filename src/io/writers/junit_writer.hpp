// jointdyn/io/writers/junit_writer.hpp: a benchmark run as JUnit XML (`jointdyn bench --junit FILE`,
// issue 16), the report CI systems (Jenkins, GitLab, GitHub test reporters) read:
//   <testsuites name="jointdyn bench" tests= failures= errors= skipped= time=>
//     <testsuite name=SUITE tests= failures= errors= skipped= time=>
//       <testcase name=ID classname=SUITE time=>          one per dataset
//         <failure message=WHY type=...>WHY, one per line</failure>   truth check failed, fit did
//                     not converge, design failed, or a baseline regression
//         <error message=WHY type=...>...</error>          the dataset could not be read or fitted
//         <system-out>warnings, one per line</system-out>
// A dataset of the baseline missing from an unsharded run is a testcase with a failure too.
#pragma once
#include <string>
#include <vector>

#include "io/text/xml_text.hpp"
#include "io/data/suite_results.hpp"

namespace jointdyn::io {

struct JunitCounts {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
};

//! The XML document. suite_name names the testsuite and is every testcase's classname;
//! comparison may be null (no --baseline). *counts (optional) gets the totals written.
std::string junit_xml(const std::vector<SuiteRow>& rows, const BaselineComparison* comparison,
                      const std::string& suite_name, double wall_time_s, JunitCounts* counts = nullptr);


}  // namespace jointdyn::io
