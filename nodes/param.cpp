#include "nodes/param.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/util/error.h"

namespace envy::nodes {

std::string_view paramTypeName(ParamType t) {
    switch (t) {
        case ParamType::Float: return "float";
        case ParamType::Int: return "int";
        case ParamType::Bool: return "bool";
        case ParamType::Enum: return "enum";
        case ParamType::Color: return "color";
        case ParamType::Rotation: return "rotation";
        case ParamType::Direction: return "direction";
        case ParamType::Strokes: return "strokes";
        case ParamType::Path: return "path";
        case ParamType::String: return "string";
    }
    return "?";
}

bool isKeyframeable(ParamType t) {
    switch (t) {
        case ParamType::Float:
        case ParamType::Int:
        case ParamType::Color:
        case ParamType::Rotation:
        case ParamType::Direction:
        case ParamType::Strokes: return true;
        default: return false;
    }
}

glm::dquat Rotation::toQuat() const {
    glm::dquat q;
    if (form == Form::Euler) {
        // R = Rz·Ry·Rx (envy::eulerXyzDegrees): the quaternion product in the same order.
        const glm::dvec3 r = glm::radians(eulerDeg);
        const glm::dquat qx = glm::angleAxis(r.x, glm::dvec3(1, 0, 0));
        const glm::dquat qy = glm::angleAxis(r.y, glm::dvec3(0, 1, 0));
        const glm::dquat qz = glm::angleAxis(r.z, glm::dvec3(0, 0, 1));
        q = qz * qy * qx;
    } else {
        q = quat;
    }
    q = glm::normalize(q);
    if (q.w < 0) q = -q;
    return q;
}

glm::dvec3 Rotation::eulerDegrees() const {
    if (form == Form::Euler) return eulerDeg;
    return glm::dvec3(eulerXyzDegreesOf(Mat3(glm::mat3_cast(glm::quat(toQuat())))));
}

bool Rotation::operator==(const Rotation& o) const {
    if (form != o.form) return false;
    return form == Form::Euler ? eulerDeg == o.eulerDeg : quat == o.quat;
}

JsonBlob::JsonBlob() : JsonBlob(nlohmann::json::object()) {}

JsonBlob::JsonBlob(const nlohmann::json& j) : json_(std::make_shared<const nlohmann::json>(j)) {
    // dump() of nlohmann's std::map-backed objects is key-sorted, so equal documents hash equal.
    hash_ = Hasher().str(json_->dump()).digest();
}

bool JsonBlob::operator==(const JsonBlob& o) const { return hash_ == o.hash_ && *json_ == *o.json_; }

std::string_view interpName(Interp i) {
    switch (i) {
        case Interp::Linear: return "linear";
        case Interp::Smooth: return "smooth";
        case Interp::Step: return "step";
    }
    return "?";
}

std::optional<Interp> parseInterp(std::string_view name) {
    if (name == "linear") return Interp::Linear;
    if (name == "smooth") return Interp::Smooth;
    if (name == "step") return Interp::Step;
    return std::nullopt;
}

Param Param::animated(std::vector<Keyframe> keys) {
    if (keys.empty()) throw Error("an animated parameter needs at least one key");
    std::sort(keys.begin(), keys.end(), [](const Keyframe& a, const Keyframe& b) { return a.frame < b.frame; });
    for (size_t i = 1; i < keys.size(); ++i)
        if (keys[i].frame == keys[i - 1].frame)
            throw Error("two keys on frame " + std::to_string(keys[i].frame));
    Param p(keys.front().value);
    p.keys_ = std::move(keys);
    return p;
}

void Param::setKey(Keyframe k) {
    auto it = std::lower_bound(keys_.begin(), keys_.end(), k.frame,
                               [](const Keyframe& a, int f) { return a.frame < f; });
    if (keys_.empty()) constant_ = k.value;
    if (it != keys_.end() && it->frame == k.frame) *it = std::move(k);
    else keys_.insert(it, std::move(k));
}

bool Param::removeKey(int frame) {
    auto it = std::find_if(keys_.begin(), keys_.end(), [&](const Keyframe& k) { return k.frame == frame; });
    if (it == keys_.end()) return false;
    if (keys_.size() == 1) constant_ = it->value;
    keys_.erase(it);
    return true;
}

namespace {

std::string num(double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

std::string rangeText(const ParamSpec& s) { return "[" + num(s.min) + ", " + num(s.max) + "]"; }

bool inRange(const ParamSpec& s, double v) { return v >= s.min && v <= s.max; }

}  // namespace

std::string checkParamValue(const ParamSpec& spec, const ParamValue& v) {
    const std::string expected = "expected " + std::string(paramTypeName(spec.type)) + ", found " + describeParamValue(v);
    switch (spec.type) {
        case ParamType::Float: {
            const double* d = std::get_if<double>(&v);
            if (!d) return expected;
            if (!std::isfinite(*d)) return num(*d) + " is not a finite number";
            if (!inRange(spec, *d)) return num(*d) + " is out of range " + rangeText(spec);
            return "";
        }
        case ParamType::Int: {
            const int* i = std::get_if<int>(&v);
            if (!i) return expected;
            if (!inRange(spec, *i)) return std::to_string(*i) + " is out of range " + rangeText(spec);
            return "";
        }
        case ParamType::Bool: return std::holds_alternative<bool>(v) ? "" : expected;
        case ParamType::Enum: {
            const std::string* s = std::get_if<std::string>(&v);
            if (!s) return expected;
            if (std::find(spec.choices.begin(), spec.choices.end(), *s) != spec.choices.end()) return "";
            std::string list;
            for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
            return "'" + *s + "' is not one of: " + list;
        }
        case ParamType::Color:
        case ParamType::Direction: {
            const glm::dvec3* c = std::get_if<glm::dvec3>(&v);
            if (!c) return expected;
            for (int k = 0; k < 3; ++k)
                if (!std::isfinite((*c)[k])) return "component " + std::to_string(k) + " is not a finite number";
            if (spec.type == ParamType::Direction) return glm::length(*c) > 1e-12 ? "" : "a direction must not be zero";
            for (int k = 0; k < 3; ++k)
                if (!inRange(spec, (*c)[k]))
                    return "component " + std::to_string(k) + " (" + num((*c)[k]) + ") is out of range " + rangeText(spec);
            return "";
        }
        case ParamType::Rotation: {
            const Rotation* r = std::get_if<Rotation>(&v);
            if (!r) return expected;
            if (r->form == Rotation::Form::Euler) {
                for (int k = 0; k < 3; ++k)
                    if (!std::isfinite(r->eulerDeg[k])) return "an Euler angle is not a finite number";
                return "";
            }
            const glm::dquat& q = r->quat;
            if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                return "a quaternion component is not a finite number";
            return glm::length(q) > 1e-12 ? "" : "a rotation quaternion must not be zero";
        }
        case ParamType::Strokes: {
            const JsonBlob* b = std::get_if<JsonBlob>(&v);
            if (!b) return expected;
            if (!b->json().is_object()) return "stroke data must be a JSON object";
            return spec.checkJson ? spec.checkJson(b->json()) : "";
        }
        case ParamType::Path: {
            const std::string* p = std::get_if<std::string>(&v);
            if (!p) return expected;
            if (spec.extensions.empty() || p->empty()) return "";
            std::string ext = std::filesystem::path(*p).extension().string();
            std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
            if (std::find(spec.extensions.begin(), spec.extensions.end(), ext) != spec.extensions.end()) return "";
            std::string list;
            for (const std::string& e : spec.extensions) list += (list.empty() ? "" : " or ") + e;
            return "'" + *p + "' must end in " + list;
        }
        case ParamType::String: return std::holds_alternative<std::string>(v) ? "" : expected;
    }
    return expected;
}

std::string checkInterp(const ParamSpec& spec, Interp interp) {
    if (spec.type == ParamType::Strokes && interp != Interp::Step)
        return "strokes are keyed per frame and hold until the next key: only \"step\" applies";
    return "";
}

namespace {

double smoothstep(double s) { return s * s * (3.0 - 2.0 * s); }

/// Cubic Hermite between (f0, v0) and (f1, v1) with tangents m0, m1 in value per frame.
double hermite(double s, double dt, double v0, double m0, double v1, double m1) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * m0 + (-2 * s3 + 3 * s2) * v1 + (s3 - s2) * dt * m1;
}

/// Scalar view of component \p c of a numeric value (Float, Int, Color).
double component(const ParamValue& v, int c) {
    if (const double* d = std::get_if<double>(&v)) return *d;
    if (const int* i = std::get_if<int>(&v)) return *i;
    return std::get<glm::dvec3>(v)[c];
}

glm::dquat slerpShort(glm::dquat a, glm::dquat b, double s) {
    if (glm::dot(a, b) < 0) b = -b;
    return glm::normalize(glm::slerp(a, b, s));
}

/// Great-circle interpolation of unit vectors (constant angular speed).
glm::dvec3 slerpDir(const glm::dvec3& a, const glm::dvec3& b, double s) {
    const double d = std::clamp(glm::dot(a, b), -1.0, 1.0);
    const double theta = std::acos(d);
    if (theta < 1e-9) return a;
    if (M_PI - theta < 1e-9) {
        // Antipodal: any great circle works; turn about an axis perpendicular to a.
        const glm::dvec3 axis = glm::normalize(glm::cross(std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0), a));
        return glm::angleAxis(theta * s, axis) * a;
    }
    const double st = std::sin(theta);
    return glm::normalize((std::sin((1 - s) * theta) / st) * a + (std::sin(s * theta) / st) * b);
}

/// Puts a sampled value in canonical form: clamped numbers, unit rotations and directions.
ParamValue canonical(const ParamSpec& spec, ParamValue v) {
    switch (spec.type) {
        case ParamType::Float: return std::clamp(std::get<double>(v), spec.min, spec.max);
        case ParamType::Color: {
            glm::dvec3 c = std::get<glm::dvec3>(v);
            for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k], spec.min, spec.max);
            return c;
        }
        case ParamType::Direction: return glm::normalize(std::get<glm::dvec3>(v));
        case ParamType::Rotation: return Rotation::quaternion(std::get<Rotation>(v).toQuat());
        default: return v;
    }
}

}  // namespace

ParamValue sampleParam(const ParamSpec& spec, const Param& p, double frame) {
    if (!p.isAnimated()) return canonical(spec, p.constant());
    const std::vector<Keyframe>& k = p.keys();
    if (frame <= k.front().frame) return canonical(spec, k.front().value);
    if (frame >= k.back().frame) return canonical(spec, k.back().value);
    // Segment i: k[i].frame <= frame < k[i+1].frame.
    size_t i = size_t(std::upper_bound(k.begin(), k.end(), frame,
                                       [](double f, const Keyframe& key) { return f < key.frame; }) -
                      k.begin()) - 1;
    const Keyframe& a = k[i];
    const Keyframe& b = k[i + 1];
    const Interp interp = spec.type == ParamType::Strokes ? Interp::Step : a.interp;
    if (interp == Interp::Step) return canonical(spec, a.value);
    const double dt = double(b.frame - a.frame);
    const double s = (frame - a.frame) / dt;

    switch (spec.type) {
        case ParamType::Rotation: {
            const double t = interp == Interp::Smooth ? smoothstep(s) : s;
            return canonical(spec, Rotation::quaternion(
                                       slerpShort(std::get<Rotation>(a.value).toQuat(), std::get<Rotation>(b.value).toQuat(), t)));
        }
        case ParamType::Direction: {
            const double t = interp == Interp::Smooth ? smoothstep(s) : s;
            return slerpDir(glm::normalize(std::get<glm::dvec3>(a.value)), glm::normalize(std::get<glm::dvec3>(b.value)), t);
        }
        case ParamType::Float:
        case ParamType::Int:
        case ParamType::Color: {
            const int channels = spec.type == ParamType::Color ? 3 : 1;
            glm::dvec3 out(0.0);
            for (int c = 0; c < channels; ++c) {
                const double v0 = component(a.value, c), v1 = component(b.value, c);
                if (interp == Interp::Linear) {
                    out[c] = v0 + s * (v1 - v0);
                    continue;
                }
                // Catmull-Rom tangents at interior keys, zero at the ends (see param.h).
                auto tangent = [&](size_t j) {
                    if (j == 0 || j + 1 >= k.size()) return 0.0;
                    return (component(k[j + 1].value, c) - component(k[j - 1].value, c)) / double(k[j + 1].frame - k[j - 1].frame);
                };
                out[c] = hermite(s, dt, v0, tangent(i), v1, tangent(i + 1));
            }
            if (spec.type == ParamType::Float) return canonical(spec, out.x);
            if (spec.type == ParamType::Int)
                return int(std::clamp(double(std::lround(out.x)), spec.min, spec.max));
            return canonical(spec, out);
        }
        default: return canonical(spec, a.value);
    }
}

void hashParamValue(Hasher& h, const ParamValue& v) {
    const uint8_t tag = uint8_t(v.index());
    h.pod(tag);
    std::visit(
        [&](const auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, bool>) h.pod(uint8_t(x ? 1 : 0));
            else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, double>) h.pod(x);
            else if constexpr (std::is_same_v<T, std::string>) h.str(x);
            else if constexpr (std::is_same_v<T, glm::dvec3>) h.pod(x.x).pod(x.y).pod(x.z);
            else if constexpr (std::is_same_v<T, Rotation>) {
                const glm::dquat q = x.toQuat();
                h.pod(q.w).pod(q.x).pod(q.y).pod(q.z);
            } else if constexpr (std::is_same_v<T, JsonBlob>) h.pod(x.hash());
        },
        v);
}

std::string describeParamValue(const ParamValue& v) {
    return std::visit(
        [](const auto& x) -> std::string {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
            else if constexpr (std::is_same_v<T, int>) return std::to_string(x);
            else if constexpr (std::is_same_v<T, double>) return num(x);
            else if constexpr (std::is_same_v<T, std::string>) return "\"" + x + "\"";
            else if constexpr (std::is_same_v<T, glm::dvec3>) return "[" + num(x.x) + ", " + num(x.y) + ", " + num(x.z) + "]";
            else if constexpr (std::is_same_v<T, Rotation>) {
                if (x.form == Rotation::Form::Euler)
                    return "euler_deg [" + num(x.eulerDeg.x) + ", " + num(x.eulerDeg.y) + ", " + num(x.eulerDeg.z) + "]";
                return "quat [" + num(x.quat.w) + ", " + num(x.quat.x) + ", " + num(x.quat.y) + ", " + num(x.quat.z) + "]";
            } else return "stroke data";
        },
        v);
}

}  // namespace envy::nodes
