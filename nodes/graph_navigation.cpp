#include "nodes/graph_navigation.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace envy::nodes {

Framing frameBoxes(const std::vector<Box>& boxes, glm::dvec2 viewSize, double margin) {
    if (boxes.empty()) return {};
    Box all = boxes.front();
    for (const Box& b : boxes) {
        all.min = glm::min(all.min, b.min);
        all.max = glm::max(all.max, b.max);
    }
    const glm::dvec2 size = glm::max(all.max - all.min, glm::dvec2(1.0));
    const glm::dvec2 room = glm::max(viewSize - 2.0 * margin, glm::dvec2(1.0));
    const double zoom = std::clamp(std::min(room.x / size.x, room.y / size.y), kMinZoom, 1.0);
    return {(all.min + all.max) * 0.5, zoom};
}

double zoomAfterWheel(double zoom, int angleDelta) {
    return std::clamp(zoom * std::pow(1.2, angleDelta / 120.0), kMinZoom, kMaxZoom);
}

glm::dvec2 pointOn(const Cubic& c, double t) {
    const double u = 1 - t;
    return u * u * u * c[0] + 3 * u * u * t * c[1] + 3 * u * t * t * c[2] + t * t * t * c[3];
}

bool wireCrosses(const std::vector<Cubic>& wire, const std::vector<Box>& boxes) {
    for (const Cubic& c : wire)
        for (int i = 0; i <= 64; ++i) {
            const glm::dvec2 p = pointOn(c, i / 64.0);
            for (const Box& b : boxes)
                if (b.contains(p)) return true;
        }
    return false;
}

namespace {

/// The classic node-editor curve: horizontal tangents, pulled out by half the distance.
Cubic sCurve(glm::dvec2 a, glm::dvec2 b) {
    const double dx = std::max(40.0, std::abs(b.x - a.x) * 0.5);
    return {a, a + glm::dvec2(dx, 0), b - glm::dvec2(dx, 0), b};
}

/// Between two points on one horizontal line: a straight cubic.
Cubic straight(glm::dvec2 a, glm::dvec2 b) { return {a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b}; }

}  // namespace

std::vector<Cubic> routeWire(glm::dvec2 from, glm::dvec2 to, const std::vector<Box>& obstacles, double spread) {
    std::vector<Cubic> plain{sCurve(from, to)};
    if (!wireCrosses(plain, obstacles)) return plain;
    // The nodes between the two ends; a lane runs just above or below all of them.
    constexpr double kGap = 14, kBend = 30;
    if (to.x - from.x < 2 * kBend) return plain;  // a backward wire keeps its loop
    double top = std::numeric_limits<double>::max(), bottom = -top;
    for (const Box& b : obstacles)
        if (b.max.x > from.x && b.min.x < to.x) {
            top = std::min(top, b.min.y);
            bottom = std::max(bottom, b.max.y);
        }
    const double mid = (from.y + to.y) / 2;
    std::vector<double> lanes{top - kGap - spread, bottom + kGap + spread};
    std::sort(lanes.begin(), lanes.end(), [&](double a, double b) { return std::abs(a - mid) < std::abs(b - mid); });
    for (double lane : lanes) {
        const glm::dvec2 p1(from.x + kBend, lane), p2(to.x - kBend, lane);
        const double pull = kBend * 0.6;
        std::vector<Cubic> wire{{from, from + glm::dvec2(pull, 0), p1 - glm::dvec2(pull, 0), p1}, straight(p1, p2),
                                {p2, p2 + glm::dvec2(pull, 0), to - glm::dvec2(pull, 0), to}};
        if (!wireCrosses(wire, obstacles)) return wire;
    }
    return plain;
}

}  // namespace envy::nodes
