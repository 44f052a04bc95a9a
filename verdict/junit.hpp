// A verdict as JUnit XML, as Jenkins (junit plugin), GitLab (artifacts:reports:junit) and GitHub
// test reporters read it: <testsuites> holding one <testsuite> per run, one <testcase> per
// criterion ("run completed" first), a failed criterion as <failure message="value and
// threshold" type="threshold">, a criterion that does not apply as <skipped message=...>, a run
// that could not be judged at all as one <error>. classname is "<scenario>.<offline|bus>", so a
// CI report groups the offline and the bus run of one scenario. Not RT-safe.
#pragma once

#include <string>
#include <vector>

#include "verdict/evaluate.hpp"

namespace adrc::verdict {

struct SuiteInfo {
  std::string name;       // the testsuite: "hil-sim paper", "hil-campaign paper-robustness #12"
  std::string scenario;   // scenario name (classname's first part)
  RunKind kind = RunKind::offline;
  double time_s = 0.0;    // the run's wall time (the only value that differs between two runs)
  std::vector<std::pair<std::string, std::string>> properties;  // seed, source, overrides ...
};

std::string junit_xml(const Verdict& v, const SuiteInfo& suite);

// A run that ended in an error before it could be judged: one testcase "run completed" with
// <error message=...>, so that CI shows an error, never a missing or stale report.
std::string junit_error_xml(const SuiteInfo& suite, const std::string& message);

// Text escaped for an XML attribute or element (& < > " ', control characters dropped).
std::string xml_escape(const std::string& text);

}  // namespace adrc::verdict
