#include "nodes/param_json.h"

#include <cmath>

#include "core/scene/json_check.h"

namespace envy::nodes {

using nlohmann::json;

namespace {

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

bool readNumbers(const json& j, size_t n, double* out) {
    if (!j.is_array() || j.size() != n) return false;
    for (size_t i = 0; i < n; ++i) {
        if (!j[i].is_number()) return false;
        out[i] = j[i].get<double>();
    }
    return true;
}

}  // namespace

json paramToJson(const ParamSpec& spec, const ParamValue& v) {
    switch (spec.type) {
        case ParamType::Float: return std::get<double>(v);
        case ParamType::Int: return std::get<int>(v);
        case ParamType::Bool: return std::get<bool>(v);
        case ParamType::Enum:
        case ParamType::Path:
        case ParamType::String: return std::get<std::string>(v);
        case ParamType::Color:
        case ParamType::Direction: return vec(std::get<glm::dvec3>(v));
        case ParamType::Rotation: {
            const Rotation& r = std::get<Rotation>(v);
            if (r.form == Rotation::Form::Euler) return json{{"euler_deg", vec(r.eulerDeg)}};
            return json{{"quat", json::array({r.quat.w, r.quat.x, r.quat.y, r.quat.z})}};
        }
        case ParamType::Strokes: return std::get<JsonBlob>(v).json();
    }
    return nullptr;
}

std::optional<ParamValue> paramFromJson(const ParamSpec& spec, const json& j, std::string* why) {
    auto fail = [&](const std::string& expected) -> std::optional<ParamValue> {
        *why = "expected " + expected + ", found " + describeJson(j);
        return std::nullopt;
    };
    switch (spec.type) {
        case ParamType::Float:
            if (!j.is_number()) return fail("a number");
            return ParamValue(j.get<double>());
        case ParamType::Int: {
            if (j.is_number_integer()) {
                const long long i = j.get<long long>();
                if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) return fail("a 32-bit integer");
                return ParamValue(int(i));
            }
            if (j.is_number_float()) {
                const double d = j.get<double>();
                if (std::floor(d) == d && std::abs(d) < 2e9) return ParamValue(int(d));
            }
            return fail("an integer");
        }
        case ParamType::Bool:
            if (!j.is_boolean()) return fail("true or false");
            return ParamValue(j.get<bool>());
        case ParamType::Enum:
        case ParamType::Path:
        case ParamType::String:
            if (!j.is_string()) return fail("a string");
            return ParamValue(j.get<std::string>());
        case ParamType::Color:
        case ParamType::Direction: {
            double c[3];
            if (!readNumbers(j, 3, c)) return fail("an array of three numbers");
            return ParamValue(glm::dvec3(c[0], c[1], c[2]));
        }
        case ParamType::Rotation: {
            const char* shape = "{\"euler_deg\": [x, y, z]} or {\"quat\": [w, x, y, z]}";
            if (!j.is_object() || j.size() != 1) return fail(shape);
            double c[4];
            if (j.contains("euler_deg")) {
                if (!readNumbers(j["euler_deg"], 3, c)) return fail(shape);
                return ParamValue(Rotation::euler(glm::dvec3(c[0], c[1], c[2])));
            }
            if (j.contains("quat")) {
                if (!readNumbers(j["quat"], 4, c)) return fail(shape);
                return ParamValue(Rotation::quaternion(glm::dquat(c[0], c[1], c[2], c[3])));
            }
            return fail(shape);
        }
        case ParamType::Strokes:
            if (!j.is_object()) return fail("an object of stroke data");
            return ParamValue(JsonBlob(j));
    }
    return fail("a value");
}

}  // namespace envy::nodes
