#include "nodes/viewer_state.h"

#include <algorithm>
#include <cmath>

#include "core/scene/json_check.h"
#include "nodes/registry.h"

namespace envy::nodes {

using nlohmann::json;

namespace {

const std::vector<std::string> kKeys = {"version", "display", "view", "look", "exposure", "gamma", "channels"};

std::string quoted(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "\"" : ", \"") + n + "\"";
    return s;
}

}  // namespace

std::vector<ViewerStateProblem> validateViewerJson(const json& b) {
    std::vector<ViewerStateProblem> out;
    auto report = [&](const std::string& ptr, const std::string& what) { out.push_back({ptr, what}); };
    if (!b.is_object()) {
        report("", "expected the viewer's settings as an object, found " + describeJson(b));
        return out;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
        if (std::find(kKeys.begin(), kKeys.end(), it.key()) == kKeys.end())
            report("/" + escapePointer(it.key()), "unknown key '" + it.key() + "' of the viewer block" + didYouMean(it.key(), kKeys));
    if (!b.contains("version")) {
        report("", "missing key 'version' (the viewer block's format version, " + std::to_string(kViewerStateVersion) + ")");
    } else if (const json& v = b["version"]; !v.is_number_integer()) {
        report("/version", "expected an integer, found " + describeJson(v));
    } else if (v.get<long long>() > kViewerStateVersion) {
        report("/version", "viewer block version " + std::to_string(v.get<long long>()) +
                               " was written by a newer envyLight; this one reads versions up to " +
                               std::to_string(kViewerStateVersion) + " (please upgrade envyLight)");
    } else if (v.get<long long>() < 1) {
        report("/version", "viewer block version " + std::to_string(v.get<long long>()) + " does not exist (the first is 1)");
    }
    for (const char* key : {"display", "view", "look"})
        if (b.contains(key) && !b[key].is_string())
            report(std::string("/") + key, std::string("expected the ") + key + "'s name as a string, found " + describeJson(b[key]));
    auto number = [&](const char* key, double lo, double hi, const char* unit) {
        if (!b.contains(key)) return;
        const json& v = b[key];
        if (!v.is_number() || !std::isfinite(v.get<double>()))
            report(std::string("/") + key, "expected a number, found " + describeJson(v));
        else if (v.get<double>() < lo || v.get<double>() > hi)
            report(std::string("/") + key, std::string(key) + " " + v.dump() + " is outside [" + json(lo).dump() + ", " +
                                               json(hi).dump() + "]" + unit);
    };
    number("exposure", -kViewerExposureLimit, kViewerExposureLimit, " stops");
    number("gamma", kViewerGammaMin, kViewerGammaMax, "");
    if (b.contains("channels")) {
        DisplayChannels c;
        const json& v = b["channels"];
        if (!v.is_string() || !parseDisplayChannels(v.get<std::string>(), c))
            report("/channels", "expected one of " + quoted(displayChannelsNames()) + ", found " + describeJson(v));
    }
    return out;
}

ViewerState viewerStateFromJson(const json& b) {
    // Version 1 is the first; a later version appends its upgrade of older blocks here.
    ViewerState s;
    s.display = b.value("display", std::string());
    s.view = b.value("view", std::string());
    s.look = b.value("look", std::string());
    s.exposure = b.value("exposure", 0.0);
    s.gamma = b.value("gamma", 1.0);
    if (b.contains("channels")) parseDisplayChannels(b["channels"].get<std::string>(), s.channels);
    return s;
}

json viewerStateToJson(const ViewerState& s) {
    return {{"version", kViewerStateVersion}, {"display", s.display},   {"view", s.view},
            {"look", s.look},                 {"exposure", s.exposure}, {"gamma", s.gamma},
            {"channels", displayChannelsName(s.channels)}};
}

DisplaySettings displaySettingsOf(const ViewerState& s, const std::string& config) {
    DisplaySettings d;
    d.config = config;
    d.display = s.display;
    d.view = s.view;
    d.look = s.look;
    d.exposure = float(s.exposure);
    d.gamma = float(s.gamma);
    d.channels = s.channels;
    return d;
}

ViewerState viewerStateOf(const DisplaySettings& d) {
    ViewerState s;
    s.display = d.display;
    s.view = d.view;
    s.look = d.look;
    s.exposure = d.exposure;
    s.gamma = d.gamma;
    s.channels = d.channels;
    return s;
}

}  // namespace envy::nodes
