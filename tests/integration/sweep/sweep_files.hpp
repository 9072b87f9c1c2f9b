#pragma once
// What the sweep tests read and write: sweep files, runs.csv as rows of named fields, and the
// comparison of two sweeps' rows in every column that does not measure wall-clock time.

#include <map>
#include <string>
#include <vector>

namespace furrow::testing {

void write_text_file(const std::string& path, const std::string& text);
/// The whole file; "" when it cannot be read.
std::string read_text_file(const std::string& path);

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
};

/// runs.csv (fields quoted with "" where they hold commas or quotes).
CsvTable read_csv_table(const std::string& path);

/// Whether a column measures wall-clock time (timing_us.*, deadline misses, overruns): the only
/// ones that differ between two executions of the same run.
bool is_timing_column(const std::string& column);

/// "" when both tables have the same header and rows in every column but the timing ones;
/// otherwise the first difference.
std::string first_difference(const CsvTable& a, const CsvTable& b);

}  // namespace furrow::testing
