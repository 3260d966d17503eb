// jointdyn/io/writers/junit_writer.cpp
#include "io/writers/junit_writer.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "io/writers/output.hpp"

namespace jointdyn::io {
namespace {

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", std::isfinite(s) && s > 0 ? s : 0.0);
  return b;
}

//! Why a row failed by itself (not the baseline): one reason per entry.
std::vector<std::string> row_failures(const SuiteRow& r) {
  std::vector<std::string> why;
  if (r.truth_check == "fail")
    why.push_back("truth check failed: max_rel_error " + format_number(r.max_rel_error, 4) +
                  (r.max_rel_error_param.empty() ? "" : " (" + r.max_rel_error_param + ")") + " > tolerance " +
                  format_number(r.tolerance_rel, 4));
  if (r.status == "no_convergence")
    why.push_back("fit did not converge" + (r.termination.empty() ? std::string() : " (" + r.termination + ")"));
  if (!r.design_status.empty() && !design_succeeded(r.design_status)) why.push_back("design " + r.design_status);
  return why;
}

std::string row_error(const SuiteRow& r) {
  if (r.status == "error") return r.message.empty() ? "the dataset could not be read or fitted" : r.message;
  if (r.status == "numerical_failure")
    return "fit failed: numerical_failure" + (r.termination.empty() ? std::string() : " (" + r.termination + ")");
  if (r.status != "converged" && r.status != "no_convergence") return "fit status " + r.status;
  return "";
}

std::string element(const std::string& tag, const std::string& type, const std::vector<std::string>& why) {
  std::string body;
  for (const auto& w : why) body += xml_escape(w) + "\n";
  std::string message;
  for (const auto& w : why) message += (message.empty() ? "" : "; ") + w;
  return "      <" + tag + " message=\"" + xml_escape(message) + "\" type=\"" + type + "\">" + body + "</" + tag + ">\n";
}

}  // namespace


std::string junit_xml(const std::vector<SuiteRow>& rows, const BaselineComparison* cmp, const std::string& suite_name,
                      double wall_time_s, JunitCounts* counts_out) {
  std::map<std::string, std::vector<std::string>> regressions;
  if (cmp)
    for (const auto& f : cmp->regressions)
      regressions[f.id].push_back("baseline regression: " + f.field + ": " + f.baseline + " -> " + f.current + ": " +
                                  f.why);
  JunitCounts n;
  std::string cases;
  const std::string cls = xml_escape(suite_name);
  for (const auto& r : rows) {
    ++n.tests;
    cases += "    <testcase name=\"" + xml_escape(r.id) + "\" classname=\"" + cls + "\" time=\"" + seconds(r.time_s) +
             "\">\n";
    const std::string err = row_error(r);
    std::vector<std::string> why = row_failures(r);
    const auto it = regressions.find(r.id);
    if (it != regressions.end()) why.insert(why.end(), it->second.begin(), it->second.end());
    if (!err.empty()) {
      ++n.errors;
      std::vector<std::string> all{err};
      all.insert(all.end(), why.begin(), why.end());
      cases += element("error", r.status == "error" ? "input" : "fit", all);
    } else if (!why.empty()) {
      ++n.failures;
      cases += element("failure", it != regressions.end() && why.size() == it->second.size() ? "regression" : "check",
                       why);
    }
    const auto warnings = r.warning_list();
    if (!warnings.empty()) {
      std::string out;
      for (const auto& w : warnings) out += "warning: " + xml_escape(w) + "\n";
      cases += "      <system-out>" + out + "</system-out>\n";
    }
    cases += "    </testcase>\n";
  }
  if (cmp && cmp->missing_is_regression)
    for (const auto& id : cmp->missing_ids) {
      ++n.tests;
      ++n.failures;
      cases += "    <testcase name=\"" + xml_escape(id) + "\" classname=\"" + cls + "\" time=\"0.000\">\n" +
               element("failure", "regression", {"in the baseline, not in this run"}) + "    </testcase>\n";
    }
  auto attrs = [&](const std::string& name) {
    return "name=\"" + xml_escape(name) + "\" tests=\"" + std::to_string(n.tests) + "\" failures=\"" +
           std::to_string(n.failures) + "\" errors=\"" + std::to_string(n.errors) + "\" skipped=\"" +
           std::to_string(n.skipped) + "\" time=\"" + seconds(wall_time_s) + "\"";
  };
  if (counts_out) *counts_out = n;
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites " + attrs("jointdyn bench") + ">\n  <testsuite " +
         attrs(suite_name) + ">\n" + cases + "  </testsuite>\n</testsuites>\n";
}

}  // namespace jointdyn::io
