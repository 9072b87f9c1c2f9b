// Exports furrow::replay::ReplayEstimates as estimator plugin "replay_estimates".
#include "furrow/replay/replay_estimates.hpp"
#include "furrow/runtime/abi.hpp"

FURROW_PLUGIN(furrow::replay::ReplayEstimates, furrow::runtime::PluginKind::estimator,
              "replay_estimates", "1.0.0", "Publishes the estimates a log.csv recorded")
