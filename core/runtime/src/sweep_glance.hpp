#pragma once
// summary.md's first table: one row per scenario cell, one column per strategy, so that a
// reader sees at a glance where each strategy holds the track and where it does not.

#include <string>
#include <vector>

#include "sweep_summary.hpp"

namespace furrow::runtime {

/// The "At a glance" section of summary.md (docs/sweep.md).
std::string glance_markdown(const std::vector<CellSummary>& cells, const SweepTable& table);

}  // namespace furrow::runtime
