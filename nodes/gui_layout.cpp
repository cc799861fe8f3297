#include "nodes/gui_layout.h"

#include <algorithm>

namespace envy::nodes {

namespace {

/// \p total split into a first part \p wanted (clamped to [lo, hi]) and the rest, keeping
/// both at least their minimum when the total allows it, else in proportion to the minimums.
void split(int total, int wanted, int lo, int hi, int minFirst, int minSecond, int& first, int& second) {
    total = std::max(total, 0);
    if (total < minFirst + minSecond) {
        first = int(double(total) * minFirst / (minFirst + minSecond));
    } else {
        first = std::clamp(wanted, std::max(lo, minFirst), std::max(std::min(hi, total - minSecond), std::max(lo, minFirst)));
        first = std::min(first, total - minSecond);
    }
    second = total - first;
}

}  // namespace

PaneSizes defaultPaneSizes(int width, int height) {
    PaneSizes s;
    split(width, width / 4, 320, 480, PaneMinimums::kParamsWidth, PaneMinimums::kViewerWidth, s.paramsWidth, s.leftWidth);
    split(height, int(height * 0.38), 220, 1 << 20, PaneMinimums::kGraphHeight, PaneMinimums::kViewerHeight, s.graphHeight,
          s.viewerHeight);
    return s;
}

}  // namespace envy::nodes
