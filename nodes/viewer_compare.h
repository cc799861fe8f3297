#pragma once
/// \file A compositor's viewer's ways to compare nodes, without Qt: input slots 1–9 (Nuke's
/// viewer inputs: a digit assigns the selected node to a slot and recalls it) and the A/B
/// wipe (A left of a vertical line, B right of it, the line dragged across the image).
#include <array>
#include <string>
#include <string_view>

#include "nodes/graph.h"

namespace envy::nodes {

/// Nine slots, 1 to 9, each empty or holding a node id.
class ViewerSlots {
public:
    static constexpr int kCount = 9;

    /// Puts \p node in slot \p n (1–9; another number does nothing). A node may be in
    /// several slots.
    void assign(int n, std::string node);
    /// The node in slot \p n, "" if empty or \p n is not 1–9.
    const std::string& at(int n) const;
    /// The lowest slot holding \p node, 0 if none.
    int slotOf(std::string_view node) const;
    /// Empties the slots whose node \p g no longer has (removed, or another graph opened).
    void forgetMissing(const GraphData& g);
    void clear() { ids_ = {}; }

private:
    std::array<std::string, kCount> ids_;
};

/// What a digit key does (Nuke's binding): with the node graph focused and a node selected,
/// the selected node goes into the slot and is shown; anywhere else (the viewer focused, or
/// nothing selected) the slot's node is shown.
enum class SlotKey { AssignAndShow, Recall };
SlotKey slotKeyAction(bool graphFocused, bool hasSelection);

/// The wipe between two images drawn through the same view transform.
struct Wipe {
    bool on = false;
    std::string a;          ///< the shown node (for the label; the viewer's image is A's)
    std::string b;          ///< the node compared with it
    double position = 0.5;  ///< the line, as a fraction of the image width

    /// The line's x in image pixels of an image \p width wide.
    double lineX(double width) const { return position * width; }
    /// Whether image column \p x (a pixel's centre) shows A (left of the line) rather than B.
    bool showsA(double x, double width) const { return x < lineX(width); }
    /// The position putting the line at image x \p x, clamped into the image.
    static double positionAt(double x, double width);
    /// Whether widget x \p cursorX grabs a line drawn at widget x \p lineWidgetX (within
    /// \p tolerance widget pixels).
    static bool grabs(double cursorX, double lineWidgetX, double tolerance = 6.0);
};

}  // namespace envy::nodes
