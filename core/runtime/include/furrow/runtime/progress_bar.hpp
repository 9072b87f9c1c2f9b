#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal; redraws at most
// once per percent so it costs nothing measurable on the tick path.

#include <cstdint>

namespace furrow::runtime {

class ProgressBar {
 public:
  ProgressBar(bool wanted, std::uint64_t total_ticks) noexcept;
  void update(std::uint64_t done_ticks, double time_s) noexcept;
  /// Ends the line so later output starts on a fresh one.
  void finish() noexcept;

 private:
  bool enabled_;
  std::uint64_t total_;
  int last_percent_ = -1;
};

}  // namespace furrow::runtime
