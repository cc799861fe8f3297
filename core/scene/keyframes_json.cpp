#include "core/scene/keyframes_json.h"

#include <cstdlib>
#include <string>

#include "core/util/frames.h"

namespace envy {

namespace {

std::string quotedList(std::span<const KeyedProperty> props) {
    std::string s;
    for (size_t i = 0; i < props.size(); ++i) {
        if (i) s += ", ";
        s += "'" + std::string(props[i].name) + "'";
    }
    return s;
}

}  // namespace

KeyInterp interpOf(const JsonField& f) {
    const std::string expected = "expected \"linear\", \"smooth\" or \"step\", found ";
    if (!f.value().is_string()) f.fail(expected + describeJson(f.value()));
    const std::string name = f.value().get<std::string>();
    if (auto i = parseKeyInterp(name)) return *i;
    std::string what = expected + describeJson(f.value());
    // Blender and Nuke users reach for their own names first.
    std::optional<std::string> hint;
    if (name == "bezier" || name == "cubic" || name == "spline" || name == "catmull-rom" || name == "ease")
        hint = "smooth";
    else if (name == "constant" || name == "hold")
        hint = "step";
    else
        hint = closestMatch(name, {"linear", "smooth", "step"});
    if (hint) what += "; did you mean '" + *hint + "'?";
    f.fail(what);
}

glm::dvec3 keyedValue(const JsonField& f, const KeyedProperty& p) {
    switch (p.kind) {
        case KeyedProperty::Kind::Vec3:
            return glm::dvec3(f.asVec3());
        case KeyedProperty::Kind::ScalarOrVec3: {
            const Vec3 v = f.asScalarOrVec3();
            for (int i = 0; i < 3; ++i)
                if (v[i] == 0.0f)
                    f.fail(std::string(p.name) + " must not be zero (the object would be flat)");
            return glm::dvec3(v);
        }
        case KeyedProperty::Kind::Number: {
            const double v = f.asNumber();
            if (!(v >= p.lo && v <= p.hi))
                f.fail("must be between " + formatNumber(p.lo) + " and " + formatNumber(p.hi) + ", found " +
                       formatNumber(v));
            return glm::dvec3(v, 0.0, 0.0);
        }
    }
    return glm::dvec3(0.0);
}

std::vector<VecCurve> parseKeyframes(const JsonField& owner, std::span<const KeyedProperty> props,
                                     std::span<const std::string_view> fixed, std::string_view fixedWhy) {
    std::vector<VecCurve> curves(props.size());
    const bool hasKeys = owner.has("keyframes");
    KeyInterp listInterp = KeyInterp::Linear;
    if (owner.has("interp")) {
        listInterp = interpOf(owner["interp"]);
        if (!hasKeys) owner["interp"].fail("sets how keyframes interpolate, but there are no \"keyframes\"");
    }
    if (!hasKeys) return curves;

    const JsonField list = owner["keyframes"];
    list.requireArray(1);
    std::vector<std::string_view> allowed = {"frame", "interp"};
    for (const KeyedProperty& p : props) allowed.push_back(p.name);

    std::vector<std::vector<VecKey>> keys(props.size());
    std::vector<std::string> firstKeyed(props.size());  // the pointer of the first key of each
    long long previous = 0;
    std::string previousAt;
    for (size_t i = 0; i < list.value().size(); ++i) {
        const JsonField k = list.at(i);
        if (!k.value().is_object())
            k.fail("expected a key object ({\"frame\": 1, ...}), found " + describeJson(k.value()));
        for (std::string_view name : fixed) {
            const std::string key(name);
            if (k.has(key.c_str())) k[key.c_str()].fail("cannot be keyframed: " + std::string(fixedWhy));
        }
        k.requireObject(allowed);
        if (!k.has("frame")) k.fail("missing required key 'frame'");
        const JsonField frameField = k["frame"];
        const long long frame = frameField.asInteger();
        if (const std::string why = frameProblem(frame); !why.empty()) frameField.fail(why);
        if (i > 0 && frame == previous)
            frameField.fail("two keys on frame " + std::to_string(frame) + " (also " + previousAt + ")");
        if (i > 0 && frame < previous)
            frameField.fail("keys must be in increasing frame order (frame " + std::to_string(frame) +
                            " after frame " + std::to_string(previous) + ")");
        const KeyInterp interp = k.has("interp") ? interpOf(k["interp"]) : listInterp;
        bool setsAny = false;
        for (size_t p = 0; p < props.size(); ++p) {
            const std::string name(props[p].name);
            if (!k.has(name.c_str())) continue;
            const JsonField v = k[name.c_str()];
            keys[p].push_back(VecKey{int(frame), keyedValue(v, props[p]), interp});
            if (firstKeyed[p].empty()) firstKeyed[p] = v.pointer();
            setsAny = true;
        }
        if (!setsAny) k.fail("the key sets nothing (it needs at least one of " + quotedList(props) + ")");
        previous = frame;
        previousAt = k.pointer();
    }
    for (size_t p = 0; p < props.size(); ++p) {
        if (keys[p].empty()) continue;
        const std::string name(props[p].name);
        // Blender lets keys override a value silently; a file written by hand is clearer with
        // one place per value (graph files refuse "params" and "keys" for one parameter too).
        if (owner.has(name.c_str()))
            owner[name.c_str()].fail("'" + name + "' is also keyframed (" + firstKeyed[p] +
                                     "): give it either here or in the keys, not both");
        curves[p] = VecCurve(std::move(keys[p]));
    }
    return curves;
}

}  // namespace envy
