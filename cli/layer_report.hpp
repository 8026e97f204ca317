#pragma once
// Reports of the Knudsen-layer analysis, shared by `knudsen layer` and `knudsen compare`.

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "knudsen/compare/knudsen_layer.hpp"

namespace knudsen::cli {

// {"convention", "theory", "walls": {"cold": {...}, "hot": {...}}, "layer_share", ...}
nlohmann::json layer_report_json(const compare::LayerReport& report);

// One row per wall and method: distance from the wall, uncertainty, in units of lambda_wall, note.
void print_layer_table(std::ostream& out, const compare::LayerReport& report, double e,
                       double L_over_d, const std::string& g0, double threshold);

}  // namespace knudsen::cli
