#include "verdict/junit.hpp"

#include <cstdio>

namespace adrc::verdict {

namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::string attr(const char* name, const std::string& value) {
  return std::string(" ") + name + "=\"" + xml_escape(value) + "\"";
}

struct Counts {
  std::size_t tests = 0, failures = 0, errors = 0, skipped = 0;
};

std::string counts_attrs(const Counts& c, double time_s) {
  return attr("tests", std::to_string(c.tests)) + attr("failures", std::to_string(c.failures)) +
         attr("errors", std::to_string(c.errors)) + attr("skipped", std::to_string(c.skipped)) +
         attr("time", seconds(time_s));
}

std::string document(const SuiteInfo& s, const Counts& counts, const std::string& cases) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<testsuites" + attr("name", "adrc-hil") + counts_attrs(counts, s.time_s) + ">\n";
  out += "  <testsuite" + attr("name", s.name) + counts_attrs(counts, s.time_s) + ">\n";
  out += "    <properties>\n";
  out += "      <property" + attr("name", "scenario") + attr("value", s.scenario) + "/>\n";
  out += "      <property" + attr("name", "run_kind") + attr("value", to_string(s.kind)) + "/>\n";
  for (const auto& [k, v] : s.properties) {
    out += "      <property" + attr("name", k) + attr("value", v) + "/>\n";
  }
  out += "    </properties>\n";
  out += cases;
  out += "  </testsuite>\n</testsuites>\n";
  return out;
}

std::string classname(const SuiteInfo& s) {
  return s.scenario + "." + to_string(s.kind);
}

}  // namespace

std::string xml_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      case '\n':
        out += "&#10;";
        break;
      case '\t':
        out += "&#9;";
        break;
      default:
        if (u >= 0x20) out += ch;  // other control characters are not allowed in XML 1.0
    }
  }
  return out;
}

std::string junit_xml(const Verdict& v, const SuiteInfo& suite) {
  Counts counts;
  std::string cases;
  const std::string cls = classname(suite);
  for (const CriterionResult& r : v.results) {
    ++counts.tests;
    cases += "    <testcase" + attr("name", r.name) + attr("classname", cls) + attr("time", "0");
    if (r.outcome == Outcome::pass) {
      cases += "/>\n";
      continue;
    }
    cases += ">\n";
    if (r.outcome == Outcome::not_applicable) {
      ++counts.skipped;
      cases += "      <skipped" + attr("message", r.message) + "/>\n";
    } else {
      ++counts.failures;
      const std::string message = r.metric + " = " + r.message;
      cases += "      <failure" + attr("message", message) + attr("type", "threshold") + ">" +
               xml_escape(r.statement + (r.claim.empty() ? "" : "; claim: " + r.claim)) +
               "</failure>\n";
    }
    cases += "    </testcase>\n";
  }
  return document(suite, counts, cases);
}

std::string junit_error_xml(const SuiteInfo& suite, const std::string& message) {
  Counts counts;
  counts.tests = 1;
  counts.errors = 1;
  const std::string cases = "    <testcase" + attr("name", "run completed") +
                            attr("classname", classname(suite)) + attr("time", "0") +
                            ">\n      <error" + attr("message", message) +
                            attr("type", "error") + "/>\n    </testcase>\n";
  return document(suite, counts, cases);
}

}  // namespace adrc::verdict
