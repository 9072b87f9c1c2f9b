#include "sweep_files.hpp"

#include <fstream>
#include <iterator>
#include <sstream>

namespace furrow::testing {

void write_text_file(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::trunc);
  file << text;
}

std::string read_text_file(const std::string& path) {
  std::ifstream file(path);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (quoted && line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (line[i] == '"') {
      quoted = !quoted;
    } else if (line[i] == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += line[i];
    }
  }
  return fields;
}

}  // namespace

CsvTable read_csv_table(const std::string& path) {
  CsvTable table;
  std::ifstream file(path);
  std::string line;
  if (!std::getline(file, line)) return table;
  table.header = split_fields(line);
  while (std::getline(file, line)) {
    const std::vector<std::string> fields = split_fields(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < fields.size() && i < table.header.size(); ++i) {
      row.emplace(table.header[i], fields[i]);
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

bool is_timing_column(const std::string& column) {
  return column.rfind("timing_us.", 0) == 0 || column == "deadline_misses" ||
         column == "overruns" || column == "phase_deadline_misses";
}

std::string first_difference(const CsvTable& a, const CsvTable& b) {
  if (a.header != b.header) return "the headers differ";
  if (a.rows.size() != b.rows.size()) {
    return std::to_string(a.rows.size()) + " rows against " + std::to_string(b.rows.size());
  }
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    for (const std::string& column : a.header) {
      if (is_timing_column(column)) continue;
      if (a.rows[r].at(column) != b.rows[r].at(column)) {
        return "row " + std::to_string(r) + ", " + column + ": " + a.rows[r].at(column) +
               " against " + b.rows[r].at(column);
      }
    }
  }
  return "";
}

}  // namespace furrow::testing
