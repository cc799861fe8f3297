#pragma once
/// \file Copy and paste of node-editor selections, without Qt.
///
/// A fragment is an ordinary graph file (docs/graph-format.md) holding the copied nodes and
/// the connections between them, so the clipboard's text can be pasted into a text editor,
/// another envyLight window, or saved and opened as a graph. Path parameters are written
/// absolute, so a fragment means the same files wherever it is pasted.
#include <string>
#include <vector>

#include "nodes/graph.h"

namespace envy::nodes {

/// The graph-file text of nodes \p ids of \p g (unknown ids are skipped) and the connections
/// whose both ends are among them; the frame range is \p g's.
std::string copyFragment(const GraphData& g, const std::vector<std::string>& ids);

/// \p wanted if \p g has no node of that id, else the first "<stem><n>" free in \p g and not
/// in \p taken ("blur1" → "blur2"; "merge" → "merge1").
std::string uniqueNodeId(const GraphData& g, const std::string& wanted, const std::vector<std::string>& taken = {});

/// Adds the nodes and connections of fragment \p text to \p g, each node moved by \p offset
/// and renamed where its id is taken (connections follow the renames). Returns the new ids
/// in the fragment's order. Throws envy::Error (a GraphFileError naming the "clipboard" and
/// the JSON pointer of each problem) when \p text is not a valid graph fragment; then \p g
/// is unchanged.
std::vector<std::string> pasteFragment(Graph& g, const std::string& text, glm::dvec2 offset);

}  // namespace envy::nodes
