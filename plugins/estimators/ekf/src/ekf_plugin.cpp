// Exports the "ekf" estimator's descriptor (libfurrow_ekf.so).
#include "furrow/ekf/ekf_estimator.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::ekf::EkfEstimator, furrow::runtime::PluginKind::estimator, "ekf", "1.0.0",
              "Extended Kalman filter of the paper's ISL-LMPC (gated GNSS and speed updates; "
              "traction estimated as bounded random walks, or fixed at 1)")
