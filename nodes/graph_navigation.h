#pragma once
/// \file Node-editor geometry without Qt: framing nodes in the view (F, and on open), the
/// wheel's zoom steps, and wires routed around the nodes between their ends.
#include <array>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec2.hpp>

namespace envy::nodes {

/// An axis-aligned box in scene units (y down, as the editor draws).
struct Box {
    glm::dvec2 min{0.0}, max{0.0};
    bool contains(glm::dvec2 p) const { return p.x > min.x && p.x < max.x && p.y > min.y && p.y < max.y; }
};

/// The editor's zoom range: far enough out for a few hundred nodes, in to 2×.
constexpr double kMinZoom = 0.1, kMaxZoom = 2.0;

/// Where the view looks and how near, to show \p boxes in a viewport of \p viewSize pixels.
struct Framing {
    glm::dvec2 center{0.0};
    double zoom = 1.0;
};
/// The framing that shows every box with a margin of \p margin pixels, never zoomed in past
/// 1 (a few nodes stay at their natural size) nor out past kMinZoom. No boxes: the origin.
Framing frameBoxes(const std::vector<Box>& boxes, glm::dvec2 viewSize, double margin = 40);

/// The zoom after a wheel turn of \p angleDelta eighths of a degree (120 a notch: ×1.2 per
/// notch in, ÷1.2 out), kept in [kMinZoom, kMaxZoom].
double zoomAfterWheel(double zoom, int angleDelta);

/// A wire as cubic Bézier segments (start, control, control, end), each ending where the
/// next starts. It leaves the output \p from and enters the input \p to horizontally (left
/// to right, as ports face); a wire whose straight curve would cross one of \p obstacles (the
/// other nodes' boxes) runs in a lane above or below them instead (whichever is nearer),
/// so it never passes behind a node or through its ports. \p spread moves the lane that
/// much further out, so wires from different outputs run in lanes of their own instead of
/// on top of each other. Falls back to the single curve when no lane is free.
using Cubic = std::array<glm::dvec2, 4>;
std::vector<Cubic> routeWire(glm::dvec2 from, glm::dvec2 to, const std::vector<Box>& obstacles, double spread = 0);

/// The point of \p c at parameter \p t in [0, 1].
glm::dvec2 pointOn(const Cubic& c, double t);
/// Whether some point of \p wire (sampled finely) lies inside one of \p boxes.
bool wireCrosses(const std::vector<Cubic>& wire, const std::vector<Box>& boxes);

}  // namespace envy::nodes
