#include "nodes/viewer_transform.h"

#include <algorithm>
#include <cmath>

namespace envy::nodes {

ViewTransform ViewTransform::fit(glm::dvec2 image, glm::dvec2 widget) {
    if (image.x <= 0 || image.y <= 0 || widget.x <= 0 || widget.y <= 0) return {};
    const double s = std::clamp(std::min(widget.x / image.x, widget.y / image.y), kMinScale, kMaxScale);
    return {s, (widget - s * image) / 2.0};
}

ViewTransform ViewTransform::oneToOne(glm::dvec2 image, glm::dvec2 widget) {
    const glm::dvec2 o = (widget - image) / 2.0;
    return {1.0, {std::round(o.x), std::round(o.y)}};
}

ViewTransform ViewTransform::zoomedAbout(glm::dvec2 anchor, double factor) const {
    const double s = std::clamp(scale_ * factor, kMinScale, kMaxScale);
    const glm::dvec2 under = toImage(anchor);
    return {s, anchor - s * under};  // toWidget(under) == anchor
}

double wheelZoomFactor(int angleDelta) { return std::pow(2.0, angleDelta / 120.0 / 4.0); }

}  // namespace envy::nodes
