#pragma once
// Writes small log.csv files for the replay tests.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace furrow::replay::testing {

/// A header with t, segment, the measurement, command, estimate and truth columns.
inline std::string log_header() {
  return "t,segment,meas_xt,meas_yt,meas_xi,meas_yi,meas_v,meas_delta_t,meas_delta_i,meas_hp,"
         "meas_beta,cmd_delta_t,cmd_delta_i,cmd_hp,est_xt,est_yt,est_psit,est_xi,est_yi,"
         "est_psii,est_v,est_mu,est_kappa,est_eta,est_beta\n";
}

/// One row at `t_s`: every measurement `value` (GNSS empty when `gnss` is false), command
/// (0.1, -0.2, 40), estimate all `value` with mu = kappa = eta = 1.
inline std::string log_row(double t_s, double value, bool gnss = true) {
  const std::string v = std::to_string(value);
  const std::string position = gnss ? v : "";
  return std::to_string(t_s) + ",straight," + position + "," + position + "," + position + "," +
         position + "," + v + "," + v + "," + v + "," + v + "," + v + ",0.1,-0.2,40," + v + "," +
         v + "," + v + "," + v + "," + v + "," + v + "," + v + ",1,1,1," + v + "\n";
}

/// Writes `text` to `name` in this process's own folder: ctest runs the test cases as separate
/// processes at once, and two of them writing one file race.
inline std::filesystem::path write_log(const std::string& name, const std::string& text) {
  const std::filesystem::path directory = std::filesystem::path(FURROW_BINARY_DIR) / "test-output" /
                                          ("replay-" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  const std::filesystem::path path = directory / name;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}

}  // namespace furrow::replay::testing
