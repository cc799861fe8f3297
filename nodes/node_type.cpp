#include "nodes/node_type.h"

#include <nlohmann/json.hpp>

#include "core/util/error.h"

namespace envy::nodes {

namespace {
template <class V>
int indexOf(const V& v, std::string_view name) {
    for (size_t i = 0; i < v.size(); ++i)
        if (v[i].name == name) return int(i);
    return -1;
}
}  // namespace

int NodeType::inputIndex(std::string_view name) const { return indexOf(inputs, name); }
int NodeType::outputIndex(std::string_view name) const { return indexOf(outputs, name); }
int NodeType::paramIndex(std::string_view name) const { return indexOf(params, name); }

NodeDeclBuilder& NodeDeclBuilder::category(std::string c) {
    t_.category = std::move(c);
    return *this;
}
NodeDeclBuilder& NodeDeclBuilder::doc(std::string d) {
    t_.doc = std::move(d);
    return *this;
}
NodeDeclBuilder& NodeDeclBuilder::timeDependent() {
    t_.timeDependent = true;
    return *this;
}
NodeDeclBuilder& NodeDeclBuilder::timeDependent(FrameKeyFn key) {
    t_.timeDependent = true;
    t_.frameKey = std::move(key);
    return *this;
}
NodeDeclBuilder& NodeDeclBuilder::notCached() {
    t_.cacheable = false;
    return *this;
}

PortSpec& NodeDeclBuilder::input(std::string name, PortType type) {
    t_.inputs.push_back(PortSpec{std::move(name), type, false, {}});
    return t_.inputs.back();
}
PortSpec& NodeDeclBuilder::output(std::string name, PortType type) {
    t_.outputs.push_back(PortSpec{std::move(name), type, false, {}});
    return t_.outputs.back();
}

ParamSpec& NodeDeclBuilder::add(std::string name, ParamType type, ParamValue def) {
    ParamSpec s;
    s.name = std::move(name);
    s.type = type;
    s.defaultValue = std::move(def);
    t_.params.push_back(std::move(s));
    return t_.params.back();
}

ParamSpec& NodeDeclBuilder::addFloat(std::string name, double def, double min, double max) {
    ParamSpec& s = add(std::move(name), ParamType::Float, def);
    s.min = min;
    s.max = max;
    return s;
}
ParamSpec& NodeDeclBuilder::addInt(std::string name, int def, int min, int max) {
    ParamSpec& s = add(std::move(name), ParamType::Int, def);
    s.min = min;
    s.max = max;
    return s;
}
ParamSpec& NodeDeclBuilder::addBool(std::string name, bool def) { return add(std::move(name), ParamType::Bool, def); }
ParamSpec& NodeDeclBuilder::addEnum(std::string name, std::vector<std::string> choices, std::string def) {
    ParamSpec& s = add(std::move(name), ParamType::Enum, std::move(def));
    s.choices = std::move(choices);
    return s;
}
ParamSpec& NodeDeclBuilder::addColor(std::string name, const glm::dvec3& def, double min, double max) {
    ParamSpec& s = add(std::move(name), ParamType::Color, def);
    s.min = min;
    s.max = max;
    return s;
}
ParamSpec& NodeDeclBuilder::addRotation(std::string name, const Rotation& def) {
    return add(std::move(name), ParamType::Rotation, def);
}
ParamSpec& NodeDeclBuilder::addDirection(std::string name, const glm::dvec3& def) {
    return add(std::move(name), ParamType::Direction, def);
}
ParamSpec& NodeDeclBuilder::addStrokes(std::string name) { return add(std::move(name), ParamType::Strokes, JsonBlob()); }
ParamSpec& NodeDeclBuilder::addPath(std::string name, PathRole role, std::string def) {
    ParamSpec& s = add(std::move(name), ParamType::Path, std::move(def));
    s.pathRole = role;
    return s;
}
ParamSpec& NodeDeclBuilder::addString(std::string name, std::string def) {
    return add(std::move(name), ParamType::String, std::move(def));
}

EvalContext::EvalContext(const NodeType& type, std::string nodeId, int frame, std::vector<ParamValue> params,
                         EvalHost& host)
    : type_(type), nodeId_(std::move(nodeId)), frame_(frame), params_(std::move(params)), host_(host),
      outputs_(type.outputs.size()) {
    if (params_.size() != type_.params.size())
        throw Error("internal: " + type_.id + " evaluated with " + std::to_string(params_.size()) + " parameters, declares " +
                    std::to_string(type_.params.size()));
}

bool EvalContext::isConnected(std::string_view input) const {
    const int i = type_.inputIndex(input);
    if (i < 0) throw Error("internal: " + type_.id + " has no input '" + std::string(input) + "'");
    return host_.isConnected(i);
}

int EvalContext::inputFrame(std::string_view input) const {
    const int i = type_.inputIndex(input);
    if (i < 0) throw Error("internal: " + type_.id + " has no input '" + std::string(input) + "'");
    return host_.inputFrame(i);
}

ValuePtr EvalContext::inputValue(std::string_view input) {
    const int i = type_.inputIndex(input);
    if (i < 0) throw Error("internal: " + type_.id + " has no input '" + std::string(input) + "'");
    ValuePtr v = host_.pullInput(i);
    if (!v && !type_.inputs[size_t(i)].optional) throw Error("input '" + std::string(input) + "' is not connected");
    return v;
}

const ParamValue& EvalContext::param(std::string_view name) const {
    const int i = type_.paramIndex(name);
    if (i < 0) throw Error("internal: " + type_.id + " has no parameter '" + std::string(name) + "'");
    return params_[size_t(i)];
}

const ParamValue& EvalContext::typed(std::string_view name, ParamType t) const {
    const int i = type_.paramIndex(name);
    if (i < 0 || type_.params[size_t(i)].type != t)
        throw Error("internal: " + type_.id + " has no " + std::string(paramTypeName(t)) + " parameter '" + std::string(name) + "'");
    return params_[size_t(i)];
}

double EvalContext::getFloat(std::string_view name) const { return std::get<double>(typed(name, ParamType::Float)); }
int EvalContext::getInt(std::string_view name) const { return std::get<int>(typed(name, ParamType::Int)); }
bool EvalContext::getBool(std::string_view name) const { return std::get<bool>(typed(name, ParamType::Bool)); }
const std::string& EvalContext::getEnum(std::string_view name) const {
    return std::get<std::string>(typed(name, ParamType::Enum));
}
Rgb EvalContext::getColor(std::string_view name) const { return Rgb(std::get<glm::dvec3>(typed(name, ParamType::Color))); }
Quat EvalContext::getRotation(std::string_view name) const {
    return Quat(std::get<Rotation>(typed(name, ParamType::Rotation)).toQuat());
}
Mat3 EvalContext::getRotationMatrix(std::string_view name) const {
    return Mat3(glm::mat3_cast(std::get<Rotation>(typed(name, ParamType::Rotation)).toQuat()));
}
Vec3 EvalContext::getDirection(std::string_view name) const {
    return glm::normalize(Vec3(std::get<glm::dvec3>(typed(name, ParamType::Direction))));
}
const nlohmann::json& EvalContext::getStrokes(std::string_view name) const {
    return std::get<JsonBlob>(typed(name, ParamType::Strokes)).json();
}
const std::string& EvalContext::getPath(std::string_view name) const {
    return std::get<std::string>(typed(name, ParamType::Path));
}
const std::string& EvalContext::getString(std::string_view name) const {
    return std::get<std::string>(typed(name, ParamType::String));
}

void EvalContext::setOutput(std::string_view name, ValuePtr v) {
    const int i = type_.outputIndex(name);
    if (i < 0) throw Error("internal: " + type_.id + " has no output '" + std::string(name) + "'");
    if (!v) throw Error("internal: output '" + std::string(name) + "' set to null");
    const PortType want = type_.outputs[size_t(i)].type;
    if (v->type() != want)
        throw Error("internal: output '" + std::string(name) + "' is " + std::string(portTypeName(want)) + ", set to " +
                    std::string(portTypeName(v->type())));
    outputs_[size_t(i)] = std::move(v);
}

ProgressFn EvalContext::progress(std::string step) {
    EvalHost* host = &host_;
    return [host, step = std::move(step)](double f) {
        host->reportProgress(f, step);
        return !host->cancelled();
    };
}

void EvalContext::checkCancelled() const {
    if (host_.cancelled()) throw Cancelled();
}

}  // namespace envy::nodes
