#pragma once
/// \file How a viewer places an image in its widget — zoom and pan as a compositor's viewer
/// has them — as plain math, so the GUI's mapping of strokes, the wipe line and the cursor
/// is tested without Qt.
///
/// widget point = offset + scale · image point, with image pixel (x, y) spanning
/// [x, x+1]×[y, y+1] (the convention of core/edit/strokes.h).
#include <glm/vec2.hpp>

namespace envy::nodes {

class ViewTransform {
public:
    /// The zoom range: 1/64 (a 16k image in 256 widget pixels) to 64 (a pixel 64 wide).
    static constexpr double kMinScale = 1.0 / 64, kMaxScale = 64;

    ViewTransform() = default;
    ViewTransform(double scale, glm::dvec2 offset) : scale_(scale), offset_(offset) {}

    /// The whole \p image centred in \p widget, as large as fits (empty sizes: identity).
    static ViewTransform fit(glm::dvec2 image, glm::dvec2 widget);
    /// One image pixel per widget pixel, centred, the offset rounded to whole pixels so
    /// pixels stay sharp.
    static ViewTransform oneToOne(glm::dvec2 image, glm::dvec2 widget);

    double scale() const { return scale_; }
    glm::dvec2 offset() const { return offset_; }
    glm::dvec2 toWidget(glm::dvec2 image) const { return offset_ + scale_ * image; }
    glm::dvec2 toImage(glm::dvec2 widget) const { return (widget - offset_) / scale_; }

    /// Zoomed by \p factor (clamped to the zoom range) keeping the image point under
    /// widget point \p anchor where it is (the cursor, for the mouse wheel).
    ViewTransform zoomedAbout(glm::dvec2 anchor, double factor) const;
    /// Moved by \p delta widget pixels (a middle-button drag).
    ViewTransform panned(glm::dvec2 delta) const { return {scale_, offset_ + delta}; }

    bool operator==(const ViewTransform&) const = default;

private:
    double scale_ = 1;
    glm::dvec2 offset_{0, 0};
};

/// The zoom factor of a mouse wheel turn of \p angleDelta eighths of a degree (Qt's and X11's
/// unit: one notch is 120): 2^(1/4) per notch, so four notches double the size.
double wheelZoomFactor(int angleDelta);

}  // namespace envy::nodes
