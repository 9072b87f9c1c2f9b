#pragma once
// The JSON text furrow writes (summary.json, the sweep's summaries) and reads back (a sweep
// flattens each run's summary.json): numbers with 9 significant digits, escaped strings, and a
// reader of the numeric leaves of a document by dotted path.

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace furrow::runtime {

/// `%.9g`, or `null` when not finite.
std::string json_number(double value);
/// Quoted, with `"`, `\` and control characters escaped.
std::string json_string(const std::string& text);

/// One numeric leaf: its dotted path ("tracking.tractor.mean_m") and its text as written
/// (booleans as 0 / 1, null as the empty text).
struct JsonLeaf {
  std::string path;
  std::string text;
};

/// The numeric, boolean and null leaves of a JSON object in document order (strings and
/// arrays are skipped). nullopt when `text` is not a JSON object.
std::optional<std::vector<JsonLeaf>> json_numeric_leaves(std::string_view text);

}  // namespace furrow::runtime
