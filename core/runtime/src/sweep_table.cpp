#include "sweep_table.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "furrow/text/text_format.hpp"

namespace furrow::runtime {

namespace {

constexpr std::size_t kLeadingColumns = 4;   // run, cell, strategy, scenario
constexpr std::size_t kTrailingColumns = 3;  // seed, exit_status, reachable

std::string csv_field(const std::string& value) {
  return furrow::text::quoted(value, furrow::text::QuoteStyle::csv_field);
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<std::string> leaf_columns(const SweepTable& table) {
  std::vector<std::string> columns;
  for (const SweepRow& row : table.rows) {
    for (const JsonLeaf& leaf : row.leaves) {
      if (std::find(columns.begin(), columns.end(), leaf.path) == columns.end()) {
        columns.push_back(leaf.path);
      }
    }
  }
  return columns;
}

std::string row_text(const SweepRow& row, const std::vector<std::string>& leaves) {
  std::string line;
  auto field = [&line](const std::string& text) {
    if (!line.empty()) line += ',';
    line += csv_field(text);
  };
  field(std::to_string(row.run));
  field(std::to_string(row.cell));
  field(row.strategy);
  field(row.scenario);
  for (const std::string& value : row.key_values) field(value);
  field(std::to_string(row.seed));
  field(std::to_string(row.exit_status));
  field(row.reachable ? "1" : "0");
  for (const std::string& path : leaves) {
    const std::string* text = row.leaf(path);
    line += ',';
    if (text) line += *text;
  }
  return line;
}

/// Parses one data row against the header's layout; false when a field does not parse.
bool parse_row(const std::vector<std::string>& fields, const std::vector<std::string>& header,
               std::size_t key_count, SweepRow& row) {
  try {
    row.run = std::stoul(fields[0]);
    row.cell = std::stoul(fields[1]);
    row.strategy = fields[2];
    row.scenario = fields[3];
    row.key_values.assign(fields.begin() + kLeadingColumns,
                          fields.begin() + static_cast<long>(kLeadingColumns + key_count));
    const std::size_t after_keys = kLeadingColumns + key_count;
    row.seed = std::stoull(fields[after_keys]);
    row.exit_status = std::stoi(fields[after_keys + 1]);
    row.reachable = fields[after_keys + 2] == "1";
    // Empty fields stay (as nulls do in summary.json), so the columns keep their order.
    for (std::size_t i = after_keys + kTrailingColumns; i < fields.size(); ++i) {
      row.leaves.push_back({header[i], fields[i]});
    }
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace

const std::string* SweepRow::leaf(const std::string& path) const {
  for (const JsonLeaf& entry : leaves) {
    if (entry.path == path) return entry.text.empty() ? nullptr : &entry.text;
  }
  return nullptr;
}

Status write_runs_csv(const std::filesystem::path& path, const SweepTable& table) {
  const std::vector<std::string> leaves = leaf_columns(table);
  std::ofstream file(path, std::ios::trunc);
  file << "run,cell,strategy,scenario";
  for (const std::string& key : table.key_columns) file << "," << csv_field(key);
  file << ",seed,exit_status,reachable";
  for (const std::string& leaf : leaves) file << "," << csv_field(leaf);
  file << "\n";
  for (const SweepRow& row : table.rows) file << row_text(row, leaves) << "\n";
  file.close();
  if (!file) return Status::error(path.string() + ": cannot write");
  return Status::ok();
}

std::optional<SweepTable> read_runs_csv(const std::filesystem::path& path, std::string& error) {
  std::ifstream file(path);
  std::string line;
  if (!file || !std::getline(file, line)) {
    error = path.string() + ": cannot read runs.csv";
    return std::nullopt;
  }
  const std::vector<std::string> header = split_csv_line(line);
  const auto seed = std::find(header.begin(), header.end(), "seed");
  if (header.size() < kLeadingColumns + kTrailingColumns || header[0] != "run" ||
      seed == header.end() || seed + 2 >= header.end() || *(seed + 2) != "reachable") {
    error = path.string() + ":1: not a furrow sweep runs.csv header";
    return std::nullopt;
  }
  SweepTable table;
  table.key_columns.assign(header.begin() + kLeadingColumns, seed);
  for (int line_number = 2; std::getline(file, line); ++line_number) {
    if (line.empty()) continue;
    const std::vector<std::string> fields = split_csv_line(line);
    SweepRow row;
    if (fields.size() != header.size() ||
        !parse_row(fields, header, table.key_columns.size(), row)) {
      error = path.string() + ":" + std::to_string(line_number) + ": malformed row";
      return std::nullopt;
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

}  // namespace furrow::runtime
