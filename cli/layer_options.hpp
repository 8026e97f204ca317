#pragma once
// The Knudsen-layer detector's options, shared by `knudsen layer` and `knudsen compare`:
// --edge-method change-point (the default) or threshold, the threshold method's --threshold and
// --dTdx-threshold, the change-point model's --onset-power and --onset-power-max. Their meaning (a
// threshold given without --edge-method selects the threshold method) is compare::layer_settings'.

#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "knudsen/compare/layer_report.hpp"

namespace knudsen::cli {

struct LayerOptionState {
  std::optional<std::string> method;
  std::optional<double> threshold, dTdx_threshold, onset_power, onset_power_max;
};

inline std::shared_ptr<LayerOptionState> add_layer_options(CLI::App& app) {
  auto state = std::make_shared<LayerOptionState>();
  const compare::LayerSettings defaults;
  app.add_option(
      "--edge-method", state->method,
      "Edge detector: change-point (the default: a fit of plateau plus departure with "
      "the profile's standard errors, a test for a layer at each wall, 95% intervals) or "
      "threshold (the paper's by-eye style: where the departure exceeds --threshold)");
  app.add_option("--onset-power", state->onset_power,
                 fmt::format("Change-point method: the power m of the departure's onset, A ((edge "
                             "- s)/(edge - s0))^m (default {}: the lowest with a smooth onset)",
                             defaults.error_model.min_power));
  app.add_option("--onset-power-max", state->onset_power_max,
                 "Change-point method: m free between --onset-power and this (the edge's interval "
                 "then holds the shape's uncertainty too; slower)");
  app.add_option("--threshold", state->threshold,
                 fmt::format("Threshold method (selects it unless --edge-method says otherwise): "
                             "departure of the heat-flux error from its interior plateau that "
                             "marks the layer, in percentage points (default {})",
                             defaults.error_threshold_percent));
  app.add_option("--dTdx-threshold", state->dTdx_threshold,
                 fmt::format("Threshold method: departure of dT/dx from its interior trend that "
                             "marks the layer, as a fraction of the interior's largest |dT/dx| "
                             "(default {})",
                             defaults.dTdx_threshold_relative));
  return state;
}

// At run time, once the options are parsed.
inline compare::LayerSettings layer_settings(const LayerOptionState& state) {
  return compare::layer_settings(state.method, state.threshold, state.dTdx_threshold,
                                 state.onset_power, state.onset_power_max);
}

}  // namespace knudsen::cli
