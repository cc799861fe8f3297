#pragma once
/// \file The "keyframes" lists of scene files (docs/scene-format.md, "Animation"), read with
/// every problem located by JSON pointer: for the scene loader.
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "core/scene/json_check.h"
#include "core/scene/keyframes.h"

namespace envy {

/// One keyframeable property of a JSON object (a camera's "eye", a transform's "scale").
struct KeyedProperty {
    enum class Kind {
        Vec3,          ///< [x, y, z]
        ScalarOrVec3,  ///< a number (all three components) or [x, y, z], no zero component
        Number,        ///< a number in [lo, hi], kept in x
    };
    std::string_view name;
    Kind kind = Kind::Vec3;
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
};

/// The interpolation a JSON value names ("linear", "smooth", "step"); fails with the names
/// known, and a hint for the names other packages use ("bezier", "constant").
KeyInterp interpOf(const JsonField& f);

/// Reads \p owner's optional "keyframes" list and its optional "interp" (the default of the
/// keys that give none; "linear" if absent). Each key is an object with an integer "frame"
/// and any of \p props; its own "interp" says how its values go to the next key. Frames must
/// strictly increase. A property keyed here must not also be given as a constant of
/// \p owner. Keys named in \p fixed are refused as not keyframeable, with \p fixedWhy.
/// Returns one curve per property of \p props, in order (empty where no key sets it).
std::vector<VecCurve> parseKeyframes(const JsonField& owner, std::span<const KeyedProperty> props,
                                     std::span<const std::string_view> fixed = {},
                                     std::string_view fixedWhy = "");

/// The value of property \p p as written at \p f, checked as parseKeyframes() checks keys.
glm::dvec3 keyedValue(const JsonField& f, const KeyedProperty& p);

}  // namespace envy
