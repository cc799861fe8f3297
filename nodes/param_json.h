#pragma once
/// \file Parameter values in graph files (docs/graph-format.md, "Parameter values").
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "nodes/param.h"

namespace envy::nodes {

/// The JSON a graph file stores for \p v of a parameter declared by \p spec:
/// float/int → number, bool → true/false, enum/path/string → string, color/direction →
/// [x, y, z], rotation → {"euler_deg": [x, y, z]} or {"quat": [w, x, y, z]}, strokes → the
/// object itself.
nlohmann::json paramToJson(const ParamSpec& spec, const ParamValue& v);

/// The value \p j stores for \p spec, or std::nullopt with the reason in \p why (type and
/// shape only; ranges are checkParamValue's).
std::optional<ParamValue> paramFromJson(const ParamSpec& spec, const nlohmann::json& j, std::string* why);

}  // namespace envy::nodes
