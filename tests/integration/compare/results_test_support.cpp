#include "results_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace furrow::testing {

void record_run(const std::string& config, double duration_s, const std::string& directory,
                const std::vector<std::string>& overrides) {
  std::vector<std::string> arguments = {"run",    "configs/" + config + ".toml",
                                        "--out",  directory,
                                        "--set",  "run.duration_s=" + std::to_string(duration_s),
                                        "--quiet"};
  for (const auto& item : overrides) arguments.insert(arguments.end(), {"--set", item});
  const ProcessResult result = run_furrow(arguments);
  ASSERT_EQ(result.exit_code, 0) << result.err;
}

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}
}  // namespace

std::map<std::string, std::vector<std::string>> read_log_columns(const std::string& path) {
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  const std::vector<std::string> header = split(line);
  std::map<std::string, std::vector<std::string>> columns;
  while (std::getline(file, line)) {
    const std::vector<std::string> fields = split(line);
    EXPECT_EQ(fields.size(), header.size()) << path << ": " << line;
    for (std::size_t i = 0; i < header.size() && i < fields.size(); ++i) {
      columns[header[i]].push_back(fields[i]);
    }
  }
  return columns;
}

std::vector<double> numbers(const std::vector<std::string>& fields) {
  std::vector<double> values;
  for (const auto& field : fields)
    values.push_back(field.empty() ? std::nan("") : std::stod(field));
  return values;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace furrow::testing
