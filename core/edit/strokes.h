#pragma once
/// \file Strokes sketched on the rendered image (§3.1, §3.2 translation), as data.
///
/// A stroke is a polyline in image pixel coordinates with a brush radius: pixel (x, y)
/// spans [x, x+1]×[y, y+1] (so its centre is (x+½, y+½), as envy::Camera) and is covered
/// when its centre lies within \p radius of the polyline. Stroke files are JSON:
///
///     {"in":  [{"points": [[x, y], …], "radius": 6}, …],
///      "out": [{"points": [[x, y], …]}],                      // radius defaults to 6
///      "reference": […], "target": […]}                        // translation only
///
/// Every group is a list of strokes; unknown keys are errors.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "core/util/math.h"

namespace envy {

/// One brush stroke: a polyline (one point is a dab) and a radius in pixels.
struct Stroke {
    std::vector<Vec2> points;
    float radius = 6.0f;
};

/// The strokes of a selection (in, out) and of a translation (reference, target).
struct StrokeSet {
    std::vector<Stroke> in, out, reference, target;
    std::string source;  ///< where they came from ("strokes.json"), for error messages
};

/// Brush radius used when a stroke file gives none.
constexpr float kDefaultStrokeRadius = 6.0f;

/// Parses a stroke file's text. \p where names the source in errors ("strokes.json"):
/// syntax errors say "where:line:col", structural ones "where: /in/0/points/3: …".
StrokeSet parseStrokes(const std::string& text, const std::string& where = "strokes");
/// Builds a StrokeSet from parsed JSON (errors name JSON paths under \p where).
StrokeSet strokesFromJson(const nlohmann::json& j, const std::string& where = "strokes");
/// Reads and parses a stroke file.
StrokeSet loadStrokes(const std::string& path);
/// The JSON form parseStrokes() reads (groups that are empty are left out).
nlohmann::json strokesToJson(const StrokeSet& strokes);

/// Pixels (p = y·width + x, ascending, unique) covered by \p strokes on a
/// width×height image. Throws envy::Error at "\p where/i" (e.g. "strokes.json: /in/0")
/// when the group is empty, a stroke has no points or a non-positive radius, a point
/// lies outside the image (likely drawn for another resolution), or the strokes cover
/// no pixel.
std::vector<uint32_t> rasterizeStrokes(const std::vector<Stroke>& strokes, int width, int height,
                                       const std::string& where);
/// Where errors about group \p group of \p set point: "SOURCE: /GROUP" ("strokes.json: /in").
std::string groupWhere(const StrokeSet& set, const char* group);
/// rasterizeStrokes() of one group of \p set, named "in", "out", "reference" or "target".
std::vector<uint32_t> rasterizeGroup(const StrokeSet& set, const char* group, int width, int height);

/// Distance in pixels from \p p to the centre line of \p stroke (for a dab, to its point);
/// infinite for a stroke without points.
float distanceToStroke(const Stroke& stroke, Vec2 p);
/// The index of the stroke of \p strokes under \p p — within its radius plus \p tolerance
/// pixels of its centre line — the last drawn (the one on top) if several; -1 if none. For
/// erasing a stroke by clicking on it.
int strokeAt(const std::vector<Stroke>& strokes, Vec2 p, float tolerance = 0.0f);

/// Stable 64-bit hash of a stroke set (cache keys).
uint64_t hashStrokes(const StrokeSet& strokes);

}  // namespace envy
