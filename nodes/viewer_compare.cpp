#include "nodes/viewer_compare.h"

#include <algorithm>
#include <cmath>

namespace envy::nodes {

namespace {
const std::string kNone;
}

void ViewerSlots::assign(int n, std::string node) {
    if (n >= 1 && n <= kCount) ids_[size_t(n - 1)] = std::move(node);
}

const std::string& ViewerSlots::at(int n) const { return n >= 1 && n <= kCount ? ids_[size_t(n - 1)] : kNone; }

int ViewerSlots::slotOf(std::string_view node) const {
    for (int n = 1; n <= kCount; ++n)
        if (!node.empty() && ids_[size_t(n - 1)] == node) return n;
    return 0;
}

void ViewerSlots::forgetMissing(const GraphData& g) {
    for (std::string& id : ids_)
        if (!id.empty() && !g.findNode(id)) id.clear();
}

SlotKey slotKeyAction(bool graphFocused, bool hasSelection) {
    return graphFocused && hasSelection ? SlotKey::AssignAndShow : SlotKey::Recall;
}

double Wipe::positionAt(double x, double width) { return width > 0 ? std::clamp(x / width, 0.0, 1.0) : 0.5; }

bool Wipe::grabs(double cursorX, double lineWidgetX, double tolerance) { return std::abs(cursorX - lineWidgetX) <= tolerance; }

}  // namespace envy::nodes
