#pragma once
/// \file The node editor's Tab search, without Qt: which node types match what was typed,
/// best first, and which ports connect a new node after the selected one.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nodes/graph.h"

namespace envy::nodes {

/// The types of \p reg that match \p query, best first. Matching ignores case and spaces;
/// a type matches when the query is a prefix of its display name (best), a prefix of a word
/// of it ("high" finds "Translate Highlight"), a substring of its name, or a substring of
/// its category or id ("layers", "envy.blur"). Ties go by category, then display name. An
/// empty query lists every type by category, then name.
std::vector<const NodeType*> searchNodeTypes(const NodeRegistry& reg, std::string_view query);

/// How a node of \p type added after node \p after of \p g is connected: the first output of
/// \p after whose type matches an input of \p type (a required input before an optional
/// one, else in declaration order). nullopt when \p after is not in \p g or no port fits.
/// The returned connection's `to.node` is empty: the new node has no id yet.
std::optional<Connection> connectionAfter(const GraphData& g, const std::string& after, const NodeType& type);

}  // namespace envy::nodes
