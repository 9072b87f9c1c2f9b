#include "furrow/nmhe/nmhe_options.hpp"

#include <cmath>
#include <string>

#include "furrow/nmhe/nmhe_parameters.hpp"

namespace furrow::nmhe {

int NmheOptions::intervals() const noexcept {
  if (!(period_s > 0.0) || !(horizon_s > 0.0)) return 0;
  const double ratio = horizon_s / period_s;
  const double whole = std::round(ratio);
  if (std::abs(ratio - whole) > 1e-6 * ratio || whole < 1.0 || whole > kMaxIntervals) return 0;
  return static_cast<int>(whole);
}

namespace {
std::string number(double value) {
  return runtime::to_toml_text(runtime::ParameterValue(value));
}
}  // namespace

std::vector<runtime::ParameterIssue> relation_issues(const NmheOptions& o) {
  if (!(o.period_s > 0.0 && std::isfinite(o.period_s))) {
    return {{"period_s", "must be > 0 (the run's control period)"}};
  }
  if (o.intervals() == 0) {
    return {{keys::kHorizon, number(o.horizon_s) + " s must be a whole number (1.." +
                                 std::to_string(kMaxIntervals) +
                                 ") of control periods run.period_s = " + number(o.period_s) +
                                 " s"}};
  }
  return {};
}

runtime::Status validate(const NmheOptions& options) {
  std::vector<runtime::ParameterIssue> issues = nmhe_binding().issues(options);
  for (runtime::ParameterIssue& issue : relation_issues(options)) issues.push_back(issue);
  return runtime::issues_status("nmhe", issues);
}

}  // namespace furrow::nmhe
