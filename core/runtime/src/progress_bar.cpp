#include "furrow/runtime/progress_bar.hpp"

#include <unistd.h>

#include <cstdio>

namespace furrow::runtime {

ProgressBar::ProgressBar(bool wanted, std::uint64_t total_ticks) noexcept
    : enabled_(wanted && total_ticks > 0 && ::isatty(STDERR_FILENO) == 1), total_(total_ticks) {}

void ProgressBar::update(std::uint64_t done_ticks, double time_s) noexcept {
  if (!enabled_) return;
  const int percent = static_cast<int>(100 * done_ticks / total_);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  constexpr int kWidth = 40;
  char bar[kWidth + 1];
  const int filled = percent * kWidth / 100;
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  std::fprintf(stderr, "\r[%s] %3d%%  t = %.1f s", bar, percent, time_s);
  std::fflush(stderr);
}

void ProgressBar::finish() noexcept {
  if (enabled_ && last_percent_ >= 0) std::fputc('\n', stderr);
}

}  // namespace furrow::runtime
