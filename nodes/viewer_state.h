#pragma once
/// \file The viewer's colour settings as a graph file keeps them: the optional, versioned
/// `viewer` block (docs/graph-format.md, "Viewer"), so a graph opens looking as it was saved.
///
///     "viewer": {"version": 1, "display": "sRGB", "view": "Standard", "look": "",
///                "exposure": 0, "gamma": 1, "channels": "rgb"}
///
/// Every key but `version` is optional (missing: the default). Whether the display, view and
/// look exist is decided by the OCIO config in use when the graph is opened (configs differ
/// between machines), not here: the GUI says so and falls back to the config's defaults.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/image/ocio_display.h"

namespace envy::nodes {

/// The version of the `viewer` block this program writes, and the newest it reads.
constexpr int kViewerStateVersion = 1;

/// What the viewer shows an image through (empty names: the config's defaults).
struct ViewerState {
    std::string display, view, look;
    double exposure = 0.0;  ///< stops, within ±kViewerExposureLimit
    double gamma = 1.0;     ///< within [kViewerGammaMin, kViewerGammaMax]
    DisplayChannels channels = DisplayChannels::RGB;
    bool operator==(const ViewerState&) const = default;
};

constexpr double kViewerExposureLimit = 20.0;
constexpr double kViewerGammaMin = 0.1, kViewerGammaMax = 10.0;

/// One problem of a `viewer` block: a JSON pointer relative to the block ("/gamma", "" for
/// the block itself) and what is wrong.
struct ViewerStateProblem {
    std::string pointer;
    std::string what;
};

/// Every problem of \p block (unknown keys, wrong types, values out of range, a version newer
/// than this program or below 1); empty if it is valid.
std::vector<ViewerStateProblem> validateViewerJson(const nlohmann::json& block);
/// The state of a block validateViewerJson() accepted (a block of an older version is read
/// through its upgrade; version 1 is the first, so there is none yet).
ViewerState viewerStateFromJson(const nlohmann::json& block);
/// The block, every key written (keys sorted, as saves write them).
nlohmann::json viewerStateToJson(const ViewerState& state);

/// The DisplaySettings that show images as \p state says, with the config \p config.
DisplaySettings displaySettingsOf(const ViewerState& state, const std::string& config = "");
/// The ViewerState of \p settings (the config is not part of it).
ViewerState viewerStateOf(const DisplaySettings& settings);

}  // namespace envy::nodes
