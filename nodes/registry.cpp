#include "nodes/registry.h"

#include <set>

#include "core/scene/json_check.h"
#include "core/util/error.h"
#include "nodes/types/types.h"

namespace envy::nodes {

bool isIdentifier(std::string_view s) {
    if (s.empty()) return false;
    auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
    if (!alpha(s[0])) return false;
    for (char c : s)
        if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
    return true;
}

std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates) {
    std::vector<std::string_view> views(candidates.begin(), candidates.end());
    auto best = closestMatch(word, std::span<const std::string_view>(views));
    return best ? " (did you mean '" + *best + "'?)" : "";
}

namespace {

void checkNames(const std::string& id, const char* what, const std::vector<std::string>& names) {
    std::set<std::string> seen;
    for (const std::string& n : names) {
        if (!isIdentifier(n)) throw Error(id, std::string(what) + " name '" + n + "' is not an identifier");
        if (!seen.insert(n).second) throw Error(id, "two " + std::string(what) + "s named '" + n + "'");
    }
}

template <class V>
std::vector<std::string> namesOf(const V& v) {
    std::vector<std::string> out;
    for (const auto& x : v) out.push_back(x.name);
    return out;
}

}  // namespace

void NodeRegistry::add(std::string id, std::string displayName, DeclareFn declare, EvaluateFn evaluate) {
    NodeType t;
    t.id = std::move(id);
    t.displayName = std::move(displayName);
    t.evaluate = std::move(evaluate);
    NodeDeclBuilder b(t);
    declare(b);
    add(std::move(t));
}

void NodeRegistry::add(NodeType t) {
    const size_t dot = t.id.find('.');
    if (dot == std::string::npos || !isIdentifier(std::string_view(t.id).substr(0, dot)) ||
        !isIdentifier(std::string_view(t.id).substr(dot + 1)))
        throw Error(t.id, "a node type id is 'namespace.Name'");
    if (types_.count(t.id)) throw Error(t.id, "node type registered twice");
    if (!t.evaluate) throw Error(t.id, "node type has no evaluate function");
    if (t.displayName.empty()) t.displayName = t.id.substr(dot + 1);
    checkNames(t.id, "input", namesOf(t.inputs));
    checkNames(t.id, "output", namesOf(t.outputs));
    checkNames(t.id, "parameter", namesOf(t.params));
    for (const PortSpec& p : t.outputs)
        if (p.optional) throw Error(t.id, "output '" + p.name + "' cannot be optional");
    for (const PortSpec& p : t.inputs) {
        if (p.frameParam.empty()) continue;
        const ParamSpec* f = t.findParam(p.frameParam);
        if (!f || f->type != ParamType::Int)
            throw Error(t.id, "input '" + p.name + "' is pulled at the frame of '" + p.frameParam + "', which is not an Int parameter");
    }
    for (const ParamSpec& p : t.params) {
        if (p.type == ParamType::Enum && p.choices.empty()) throw Error(t.id, "enum parameter '" + p.name + "' has no choices");
        const std::string why = checkParamValue(p, p.defaultValue);
        if (!why.empty()) throw Error(t.id, "default of parameter '" + p.name + "': " + why);
    }
    std::string key = t.id;
    types_.emplace(std::move(key), std::make_unique<const NodeType>(std::move(t)));
}

const NodeType* NodeRegistry::find(std::string_view id) const {
    auto it = types_.find(id);
    return it == types_.end() ? nullptr : it->second.get();
}

const NodeType& NodeRegistry::get(std::string_view id) const {
    if (const NodeType* t = find(id)) return *t;
    throw Error("unknown node type '" + std::string(id) + "'" + didYouMean(id, ids()));
}

std::vector<const NodeType*> NodeRegistry::types() const {
    std::vector<const NodeType*> out;
    for (const auto& [id, t] : types_) out.push_back(t.get());
    return out;
}

std::vector<std::string> NodeRegistry::ids() const {
    std::vector<std::string> out;
    for (const auto& [id, t] : types_) out.push_back(id);
    return out;
}

void registerBuiltinNodeTypes(NodeRegistry& reg) {
    // Inputs and outputs.
    registerEnvMap(reg);
    registerScene(reg);
    registerWrite(reg);
    registerWriteImage(reg);
    registerRender(reg);
    // Layers to and from an external editor, with their selection (§6).
    registerWriteLayers(reg);
    registerReadLayers(reg);
    // Selection (§3.1) and layer plumbing.
    registerSelect(reg);
    registerFillIn(reg);
    registerMerge(reg);
    registerSwap(reg);
    // Editing operations (§3.2).
    registerBrightness(reg);
    registerContrast(reg);
    registerRotate(reg);
    registerTranslateHighlight(reg);
    registerTranslateShadow(reg);
    registerBlur(reg);
    registerSharpen(reg);
}

const NodeRegistry& builtinNodeRegistry() {
    static const NodeRegistry reg = [] {
        NodeRegistry r;
        registerBuiltinNodeTypes(r);
        return r;
    }();
    return reg;
}

}  // namespace envy::nodes
