#pragma once
/// \file The set of node types a graph may use.
///
/// Types are registered explicitly, in one place (registerBuiltinNodeTypes in registry.cpp),
/// never by static constructors: a static library drops object files nothing refers to, and
/// a type registered from one would silently vanish (Blender's NOD_register.hh).
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "nodes/node_type.h"

namespace envy::nodes {

class NodeRegistry {
public:
    using DeclareFn = void (*)(NodeDeclBuilder&);

    /// Registers a type built by \p declare. Throws envy::Error if \p id is taken or
    /// malformed ("namespace.Name"), or the declaration is inconsistent (duplicate or
    /// malformed names, a default outside its range): those are programming errors, caught
    /// by the registry tests.
    void add(std::string id, std::string displayName, DeclareFn declare, EvaluateFn evaluate);
    /// Registers a type declared by hand (tests).
    void add(NodeType type);

    /// The type \p id, or nullptr.
    const NodeType* find(std::string_view id) const;
    /// The type \p id; throws envy::Error "unknown node type 'X' (did you mean 'Y'?)".
    const NodeType& get(std::string_view id) const;
    /// Every type, sorted by id.
    std::vector<const NodeType*> types() const;
    /// Every id, sorted (for did-you-mean hints).
    std::vector<std::string> ids() const;

private:
    std::map<std::string, std::unique_ptr<const NodeType>, std::less<>> types_;
};

/// Adds every built-in node type (nodes/types/*.cpp) to \p reg.
void registerBuiltinNodeTypes(NodeRegistry& reg);

/// A registry holding the built-in types, made on first use.
const NodeRegistry& builtinNodeRegistry();

/// Whether \p s is an identifier: [A-Za-z_][A-Za-z0-9_]* (node ids, port and parameter names).
bool isIdentifier(std::string_view s);

/// " (did you mean 'x'?)" for the candidate closest to \p word, or "".
std::string didYouMean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace envy::nodes
