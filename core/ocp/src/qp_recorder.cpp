// QpRecorder: preallocated copies on the tick path, one write after the run.

#include "furrow/ocp/qp_recorder.hpp"

#include <stdexcept>
#include <string>

namespace furrow::ocp {
namespace {

/// Element-wise assignment between equal sizes: Eigen reuses the storage, nothing is allocated.
template <typename T>
void assign(const std::vector<T>& from, std::vector<T>& to) {
  for (std::size_t k = 0; k < from.size(); ++k) to[k] = from[k];
}

void copy_qp(const OcpQp& from, OcpQp& to) {
  assign(from.A, to.A);
  assign(from.B, to.B);
  assign(from.b, to.b);
  assign(from.Q, to.Q);
  assign(from.S, to.S);
  assign(from.R, to.R);
  assign(from.q, to.q);
  assign(from.r, to.r);
  assign(from.x_lower, to.x_lower);
  assign(from.x_upper, to.x_upper);
  assign(from.u_lower, to.u_lower);
  assign(from.u_upper, to.u_upper);
  to.initial_state_fixed = from.initial_state_fixed;
  to.initial_state = from.initial_state;
}

void copy_solution(const OcpQpSolution& from, OcpQpSolution& to) {
  assign(from.x, to.x);
  assign(from.u, to.u);
  assign(from.pi, to.pi);
  assign(from.lam_x_lower, to.lam_x_lower);
  assign(from.lam_x_upper, to.lam_x_upper);
  assign(from.lam_u_lower, to.lam_u_lower);
  assign(from.lam_u_upper, to.lam_u_upper);
  to.lam_initial = from.lam_initial;
}

}  // namespace

void QpRecorder::open(const QpRecorderOptions& options, const OcpQpDimensions& dimensions) {
  if (options.every < 1) {
    throw std::invalid_argument("QpRecorder: every must be >= 1, got " +
                                std::to_string(options.every));
  }
  if (options.capacity < 1) {
    throw std::invalid_argument("QpRecorder: capacity must be >= 1, got " +
                                std::to_string(options.capacity));
  }
  out_.close();
  out_.open(options.path, std::ios::out | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error("cannot open QP record file '" + options.path.string() +
                             "' for writing");
  }
  options_ = options;
  dimensions_ = dimensions;
  const auto capacity = static_cast<std::size_t>(options.capacity);
  qps_.assign(capacity, OcpQp(dimensions));
  solutions_.assign(capacity, OcpQpSolution(dimensions));
  offered_ = 0;
  recorded_ = 0;
  dropped_ = 0;
}

void QpRecorder::offer(const OcpQp& qp, const OcpQpSolution& solution) noexcept {
  if (!is_open()) return;
  const bool due = offered_ % options_.every == 0;
  ++offered_;
  if (!due) return;
  if (recorded_ == options_.capacity || !has_dimensions(qp, dimensions_) ||
      !has_dimensions(solution, dimensions_)) {
    ++dropped_;
    return;
  }
  const auto slot = static_cast<std::size_t>(recorded_++);
  copy_qp(qp, qps_[slot]);
  copy_solution(solution, solutions_[slot]);
}

QpFileStatus QpRecorder::flush() {
  if (!is_open()) return {};
  for (int i = 0; i < recorded_; ++i) {
    const auto slot = static_cast<std::size_t>(i);
    write_qp(out_, qps_[slot], &solutions_[slot]);
  }
  out_.flush();
  const bool written = static_cast<bool>(out_);
  out_.close();
  if (!written) return {false, "writing '" + options_.path.string() + "' failed"};
  return {};
}

}  // namespace furrow::ocp
