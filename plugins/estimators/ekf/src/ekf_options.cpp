#include "furrow/ekf/ekf_options.hpp"

#include <cmath>
#include <string>

#include "furrow/ekf/ekf_parameters.hpp"

namespace furrow::ekf {

namespace {
std::string number(double value) {
  return runtime::to_toml_text(runtime::ParameterValue(value));
}
}  // namespace

std::vector<runtime::ParameterIssue> relation_issues(const EkfOptions& options) {
  std::vector<runtime::ParameterIssue> issues;
  if (!(std::isfinite(options.period_s) && options.period_s > 0.0)) {
    issues.push_back(
        {"", "the control period run.period_s = " + number(options.period_s) + " s must be > 0 s"});
  }
  if (options.traction_min >= options.traction_max) {
    issues.push_back({keys::kTractionMin, number(options.traction_min) + " must be < " +
                                              keys::kTractionMax + " = " +
                                              number(options.traction_max)});
  }
  if (!(options.initial_traction >= options.traction_min &&
        options.initial_traction <= options.traction_max)) {
    issues.push_back({keys::kInitialTraction, number(options.initial_traction) + " must lie in [" +
                                                  keys::kTractionMin + ", " + keys::kTractionMax +
                                                  "] = [" + number(options.traction_min) + ", " +
                                                  number(options.traction_max) + "]"});
  }
  return issues;
}

runtime::Status validate(const EkfOptions& options) {
  std::vector<runtime::ParameterIssue> issues = ekf_binding().issues(options);
  for (runtime::ParameterIssue& issue : relation_issues(options)) issues.push_back(issue);
  return runtime::issues_status("ekf", issues);
}

}  // namespace furrow::ekf
