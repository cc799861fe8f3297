#pragma once
/// \file Typed, keyframeable node parameters.
///
/// A node type declares each parameter with a ParamSpec (type, default, range, choices); a
/// node in a graph holds a Param for each: a constant or a list of keyframes. The evaluator
/// samples every parameter at the frame asked (sampleParam) before a node runs, and those
/// sampled values — not the keyframes — enter the node's cache key, so two frames where an
/// animated value happens to be equal share one result.
///
/// Interpolation between key i and key i+1 is chosen by key i (§3.3 asks that α, 1/k, s and
/// rotations be interpolated over time):
///  - Step: hold key i's value until key i+1.
///  - Linear: (1−s)·v_i + s·v_{i+1}, s = (f − f_i)/(f_{i+1} − f_i); rotations and directions
///    by slerp along the shorter arc.
///  - Smooth: scalars and colours by a cubic Hermite spline whose tangent at an interior key
///    is Catmull-Rom's (v_{i+1} − v_{i−1})/(f_{i+1} − f_{i−1}) and at the first and last key is
///    0 (so a two-key animation eases in and out: smoothstep in time); rotations and
///    directions by slerp with s replaced by smoothstep(s) = 3s² − 2s³.
/// Before the first key the first value holds, after the last the last. Interpolated numbers
/// are clamped to the declared range (a Hermite spline may overshoot); ints are rounded to
/// nearest. Strokes are keyed per frame and always hold the last key (Step).
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/util/hash.h"
#include "core/util/math.h"

namespace envy::nodes {

enum class ParamType : uint8_t {
    Float,      ///< double
    Int,        ///< int
    Bool,       ///< bool (not keyframeable)
    Enum,       ///< std::string, one of ParamSpec::choices (not keyframeable)
    Color,      ///< glm::dvec3, linear RGB
    Rotation,   ///< Rotation (Euler XYZ degrees or quaternion)
    Direction,  ///< glm::dvec3, any non-zero vector (normalised when sampled)
    Strokes,    ///< JsonBlob: stroke data, keyed per frame (hold last)
    Path,       ///< std::string: a file, relative to the graph file; "####" is the frame number
    String,     ///< std::string (not keyframeable)
};

/// "float", "int", "bool", "enum", "color", "rotation", "direction", "strokes", "path", "string".
std::string_view paramTypeName(ParamType t);
/// Float, Int, Color, Rotation, Direction and Strokes can be keyframed.
bool isKeyframeable(ParamType t);

/// A rotation in the form the user gave it, so a file saves back as it was written. Euler
/// angles follow envy::eulerXyzDegrees: X first, then Y, then Z (R = Rz·Ry·Rx).
struct Rotation {
    enum class Form : uint8_t { Euler, Quaternion };
    Form form = Form::Euler;
    glm::dvec3 eulerDeg{0.0};
    glm::dquat quat{1.0, 0.0, 0.0, 0.0};

    static Rotation euler(const glm::dvec3& degrees) { return {Form::Euler, degrees, {1.0, 0.0, 0.0, 0.0}}; }
    /// \p q need not be normalised; it must not be zero.
    static Rotation quaternion(const glm::dquat& q) { return {Form::Quaternion, glm::dvec3(0.0), q}; }
    /// The unit quaternion, with w ≥ 0 (q and −q are the same rotation).
    glm::dquat toQuat() const;
    /// Euler angles (X, Y, Z degrees) of the rotation: as given for the Euler form,
    /// envy::eulerXyzDegreesOf of the quaternion otherwise (single precision).
    glm::dvec3 eulerDegrees() const;
    bool operator==(const Rotation& o) const;
};

/// An immutable JSON document (stroke data), shared on copy and hashed once.
class JsonBlob {
public:
    JsonBlob();  ///< an empty object
    explicit JsonBlob(const nlohmann::json& j);
    const nlohmann::json& json() const { return *json_; }
    uint64_t hash() const { return hash_; }
    bool operator==(const JsonBlob& o) const;

private:
    std::shared_ptr<const nlohmann::json> json_;
    uint64_t hash_ = 0;
};

/// A parameter value; which alternative is used follows from the ParamType (see ParamType).
using ParamValue = std::variant<bool, int, double, std::string, glm::dvec3, Rotation, JsonBlob>;

/// Whether a Path names something read (its modification time enters cache keys) or written.
enum class PathRole : uint8_t { Input, Output };

/// The declaration of one parameter of a node type.
struct ParamSpec {
    std::string name;  ///< identifier, unique within the node type
    ParamType type = ParamType::Float;
    ParamValue defaultValue;
    double min = -std::numeric_limits<double>::infinity();  ///< Float, Int, Color (per channel)
    double max = std::numeric_limits<double>::infinity();
    std::vector<std::string> choices;  ///< Enum
    PathRole pathRole = PathRole::Input;
    /// Path: the extensions (lower case, with the dot) the file must have; empty: any. So a
    /// Write to x.png is an error, not EXR bytes under a PNG name.
    std::vector<std::string> extensions;
    /// Path of role Output: a file (or set) that only this node writes, so that two nodes
    /// naming one path are a validation error instead of overwriting each other silently;
    /// false for folders nodes share (a transport cache).
    bool exclusiveOutput = false;
    std::string doc;
    /// Strokes: extra validation of the document; returns "" if fine, else why not.
    std::function<std::string(const nlohmann::json&)> checkJson;
    /// Path of role Input: the other files that reading this one reads (those a sidecar names),
    /// given its resolved name; their size and modification time enter the cache key with the
    /// file's own. Must not throw; it runs each time a key is computed.
    std::function<std::vector<std::string>(const std::string& resolvedPath)> referencedFiles;

    ParamSpec& describe(std::string text) {
        doc = std::move(text);
        return *this;
    }
    bool keyframeable() const { return isKeyframeable(type); }
};

enum class Interp : uint8_t { Linear, Smooth, Step };
/// "linear", "smooth", "step".
std::string_view interpName(Interp i);
std::optional<Interp> parseInterp(std::string_view name);

struct Keyframe {
    int frame = 0;
    ParamValue value;
    Interp interp = Interp::Linear;  ///< how to go from this key to the next
    bool operator==(const Keyframe&) const = default;
};

/// A node's parameter: a constant, or keyframes sorted by frame (no two on one frame).
class Param {
public:
    Param() = default;
    explicit Param(ParamValue constant) : constant_(std::move(constant)) {}
    /// \p keys must be non-empty; they are sorted, and must not share a frame.
    static Param animated(std::vector<Keyframe> keys);

    bool isAnimated() const { return !keys_.empty(); }
    /// The constant value (for an animated parameter, the value it had before animation).
    const ParamValue& constant() const { return constant_; }
    const std::vector<Keyframe>& keys() const { return keys_; }

    /// Adds \p k, replacing a key on the same frame.
    void setKey(Keyframe k);
    /// Removes the key on \p frame; when the last key goes, its value becomes the constant.
    bool removeKey(int frame);

    bool operator==(const Param&) const = default;

private:
    ParamValue constant_;
    std::vector<Keyframe> keys_;
};

/// "" if \p v has the type \p spec asks and lies in its range / choices, else the reason
/// ("expected a float", "3.5 is out of range [0, 2]", "'bg' is not one of: foreground, background").
std::string checkParamValue(const ParamSpec& spec, const ParamValue& v);
/// "" if \p interp may be used by keys of \p spec (strokes are step-only), else the reason.
std::string checkInterp(const ParamSpec& spec, Interp interp);

/// The value of \p p at \p frame, interpolated as the file comment above says. Rotations
/// come back as a unit quaternion (Form::Quaternion, w ≥ 0), directions normalised.
ParamValue sampleParam(const ParamSpec& spec, const Param& p, double frame);

/// Feeds \p v to \p h (type tag and bytes) for cache keys.
void hashParamValue(Hasher& h, const ParamValue& v);

/// Short text for messages: 0.5, 3, true, "foreground", [1, 0.5, 0], euler_deg [0, 90, 0]…
std::string describeParamValue(const ParamValue& v);

}  // namespace envy::nodes
