#pragma once
/// \file Keyframed vectors: the animation curves of scene files (docs/scene-format.md,
/// "Animation"), for the camera and the object transforms.
///
/// The semantics are those of graph-file keyframes (nodes/param.h, docs/graph-format.md), so
/// one product interpolates one way. A curve is a list of keys (frame, value, interp) in
/// strictly increasing frame order; key i's interp says how the value goes to key i+1. With
/// s = (f − f_i)/(f_{i+1} − f_i):
///  - Step: v_i until the next key.
///  - Linear: (1 − s)·v_i + s·v_{i+1}, per component.
///  - Smooth: per component, the cubic Hermite spline with Catmull-Rom tangents
///    m_i = (v_{i+1} − v_{i−1})/(f_{i+1} − f_{i−1}) at interior keys and m = 0 at the first
///    and last key: two keys ease in and out (smoothstep in time), and the curve is C¹
///    through interior keys.
/// Before the first key the first value holds, after the last key the last.
#include <cstdint>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>
#include <vector>

namespace envy {

/// How a keyed value goes from one key to the next.
enum class KeyInterp : uint8_t { Linear, Smooth, Step };

/// "linear", "smooth", "step".
std::string_view keyInterpName(KeyInterp i);
/// The interpolation named \p name, or nothing if there is none of that name.
std::optional<KeyInterp> parseKeyInterp(std::string_view name);

/// One key of a vector curve. Scalars (a field of view) use x and leave y, z at 0.
struct VecKey {
    int frame = 0;
    glm::dvec3 value{0.0};
    KeyInterp interp = KeyInterp::Linear;  ///< from this key to the next
};

/// A keyframed three-component value (interpolated in double precision).
class VecCurve {
public:
    VecCurve() = default;
    /// Throws envy::Error unless \p keys is non-empty with strictly increasing frames (the
    /// scene loader reports where in the file first; this guards code-built curves).
    explicit VecCurve(std::vector<VecKey> keys);

    bool empty() const { return keys_.empty(); }
    const std::vector<VecKey>& keys() const { return keys_; }
    /// Frame of the first (last) key; the curve must not be empty.
    int firstFrame() const { return keys_.front().frame; }
    int lastFrame() const { return keys_.back().frame; }

    /// The value at \p frame (the curve must not be empty). Exactly v_i at key frames.
    glm::dvec3 at(double frame) const;
    /// Whether every key holds the same value, so that at() is the same at every frame.
    bool isConstant() const;

private:
    std::vector<VecKey> keys_;
};

/// A property of the scene that is either constant or keyframed.
struct AnimatedVec {
    glm::dvec3 constant{0.0};  ///< the value when there are no keys
    VecCurve curve;            ///< empty: the property is not keyframed

    glm::dvec3 at(double frame) const { return curve.empty() ? constant : curve.at(frame); }
    /// Whether the value changes over time (keyframed with two different values).
    bool animated() const { return !curve.empty() && !curve.isConstant(); }
};

}  // namespace envy
