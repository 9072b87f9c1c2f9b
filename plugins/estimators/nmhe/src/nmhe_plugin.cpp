// Exports the "nmhe" estimator's descriptor (libfurrow_nmhe.so).
#include "furrow/nmhe/nmhe_estimator.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::nmhe::NmheEstimator, furrow::runtime::PluginKind::estimator, "nmhe", "1.0.0",
              "Nonlinear moving horizon estimator of the paper's NMHE-NMPC (states and traction "
              "mu, kappa, eta over a 3 s window, one real-time iteration per sample)")
