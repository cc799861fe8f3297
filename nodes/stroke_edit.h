#pragma once
/// \file The viewer's stroke interaction as graph logic, without Qt: which nodes take strokes
/// painted on the viewer and into which groups, the stroke list edits a paint or an erase
/// makes on a node's `strokes` parameter, and which Render's image the strokes are painted on.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/util/math.h"
#include "nodes/graph.h"

namespace envy::nodes {

/// The two stroke groups a viewer paints for nodes of type \p typeId — the first with the
/// left button, the second with the right — or two empty names if the type takes none:
/// Select {"in", "out"} (§3.1), TranslateHighlight and TranslateShadow {"reference",
/// "target"} (§3.2).
std::array<std::string, 2> strokeGroupsOf(std::string_view typeId);
/// Whether nodes of \p typeId take strokes from the viewer.
inline bool takesStrokes(std::string_view typeId) { return !strokeGroupsOf(typeId)[0].empty(); }

/// A stroke of a `strokes` value: its group and its index in that group.
struct StrokeRef {
    std::string group;
    size_t index = 0;
    bool operator==(const StrokeRef&) const = default;
};

/// \p strokes with one more stroke at the end of \p group (points in image pixels).
nlohmann::json withStroke(nlohmann::json strokes, const std::string& group, const std::vector<Vec2>& points, double radius);
/// The stroke of \p groups in \p strokes under image point \p p (within its radius plus
/// \p tolerance pixels), the one drawn on top if several: later groups are drawn over
/// earlier ones and later strokes over earlier ones. Malformed strokes are skipped.
std::optional<StrokeRef> strokeUnder(const nlohmann::json& strokes, const std::array<std::string, 2>& groups, Vec2 p,
                                     float tolerance);
/// \p strokes without stroke \p ref (a group left empty is removed, as strokesToJson writes
/// it); \p strokes unchanged if \p ref names none.
nlohmann::json withoutStroke(nlohmann::json strokes, const StrokeRef& ref);

/// Where the strokes of a node are painted: the Render node (and its Image output) whose
/// image the viewer shows while the node is selected, or why there is none.
struct StrokeCanvas {
    std::string render;  ///< "" when there is none
    std::string error;   ///< why not (when render is "")
};

/// The Render downstream of stroke node \p node that renders the same scene the node's
/// strokes are drawn on (its `scene` input's source): \p preferred if it is one (the viewed
/// node), else the one named "render", else the first by id. A node that takes no strokes,
/// has no scene connected, or feeds no such Render gets the reason.
StrokeCanvas strokeCanvasOf(const GraphData& g, std::string_view node, std::string_view preferred = {});

/// What painting a stroke at \p currentFrame does to a stroke node's `frame` parameter (§3.3:
/// strokes are drawn on one frame, whose scene their transport is read at). \p frameParam is
/// the parameter's value (0: the graph's first frame, \p firstFrame). Strokes so far empty:
/// the frame becomes \p currentFrame (the returned value; nullopt when it already is). With
/// strokes drawn on another frame the paint is refused: \p refusal says which frame to go to.
struct StrokeFramePlan {
    std::optional<int> setFrame;
    std::string refusal;
};
StrokeFramePlan strokeFrameForPaint(const nlohmann::json& strokes, int frameParam, int firstFrame, int currentFrame);

}  // namespace envy::nodes
