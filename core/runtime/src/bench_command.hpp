#pragma once
// `furrow bench`: runs configurations and prints the paper's Table I for their plugins.

#include <string>
#include <vector>

namespace furrow::runtime {

int bench_command(const std::vector<std::string>& configs,
                  const std::vector<std::string>& overrides);

}  // namespace furrow::runtime
