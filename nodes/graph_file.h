#pragma once
/// \file Graph files (.envy): JSON, versioned, loaded in stages (docs/graph-format.md).
///
///     text ──parse──► JSON ──upgrade──► JSON (current version) ──validate──► ──build──► GraphData
///
/// parse reports syntax errors as "FILE:LINE:COL: …" (and duplicate keys); upgrade applies one
/// JSON→JSON step per version and refuses files newer than this program; validate reports
/// every problem with its JSON pointer and node id ("FILE: /nodes/2/params/exposre: node 'env':
/// unknown parameter 'exposre' of envy.EnvMap (did you mean 'exposure'?)"); build makes the
/// GraphData. Saving writes keys in a fixed order and numbers in shortest round-trip form, so
/// save → load → save gives the same bytes; it writes atomically.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/util/error.h"
#include "nodes/graph.h"

namespace envy::nodes {

constexpr const char* kGraphFormat = "envylight-graph";
/// The version this program writes, and the newest it reads.
constexpr int kGraphVersion = 2;

/// One problem in a graph file.
struct GraphDiagnostic {
    std::string where;  ///< "FILE: /json/pointer"
    std::string what;   ///< "node 'id': …" where a node is concerned
};

/// Every problem validation found; where()/what_only() are the first one's, what() lists all,
/// one per line.
class GraphFileError : public Error {
public:
    explicit GraphFileError(std::vector<GraphDiagnostic> diagnostics);
    const std::vector<GraphDiagnostic>& diagnostics() const { return diagnostics_; }
    const char* what() const noexcept override { return all_.c_str(); }

private:
    std::vector<GraphDiagnostic> diagnostics_;
    std::string all_;
};

/// Upgrades a document of version `from` to version `from + 1`, in place.
struct GraphMigration {
    int from;
    std::string summary;  ///< what changed, for the log and the docs
    std::function<void(nlohmann::json&)> apply;
    /// The step only adds keys, so a JSON pointer into the upgraded document names the same
    /// value in the old file's text: diagnostics can still say its line and column.
    bool onlyAdds = false;
};

/// The steps from every older version to kGraphVersion, in order (docs/graph-format.md
/// lists them); a format change appends a step here and a fixture to tests/nodes/.
const std::vector<GraphMigration>& graphMigrations();

/// Stage 1: JSON text → document. // and /* */ comments are allowed (graphs are also written
/// by hand; a save drops them). Throws envy::Error("SOURCE:LINE:COL", …) on a syntax error,
/// and Error("SOURCE: /pointer", "duplicate key 'k'") when an object repeats a key.
nlohmann::json parseGraphText(const std::string& text, const std::string& source);

/// Stage 2: checks "format" and "version" and applies \p steps until the document is at
/// \p target; returns the version it had. Throws envy::Error if the file is not a graph, is
/// newer than \p target ("… was written by a newer envyLight …"), or no step leads on.
int upgradeGraphJson(nlohmann::json& doc, const std::string& source,
                     const std::vector<GraphMigration>& steps = graphMigrations(), int target = kGraphVersion);

/// Whether every step from \p version up to kGraphVersion only adds keys (GraphMigration::
/// onlyAdds), so locateDiagnostics() may be given the text of a version-\p version file.
bool upgradeKeepsPointers(int version, const std::vector<GraphMigration>& steps = graphMigrations());

/// Stage 3: every problem of a current-version document (empty if none).
std::vector<GraphDiagnostic> validateGraphJson(const nlohmann::json& doc, const std::string& source, const NodeRegistry& reg);

/// Adds the line and column to each of \p problems ("FILE: /ptr" → "FILE:LINE:COL: /ptr")
/// whose value \p text (the file as written, which must be a current-version document, so
/// the pointers name its own layout) holds.
void locateDiagnostics(std::vector<GraphDiagnostic>& problems, const std::string& text, const std::string& source);

/// Stage 4: the graph of a valid current-version document; relative paths stay as written
/// and resolve against \p baseDir.
GraphData buildGraph(const nlohmann::json& doc, const NodeRegistry& reg, const std::string& baseDir);

/// All four stages on \p text; throws GraphFileError with every validation problem.
GraphData parseGraph(const std::string& text, const std::string& source, const std::string& baseDir,
                     const NodeRegistry& reg = builtinNodeRegistry());
/// Reads and parses the file \p path (its folder becomes baseDir).
GraphData loadGraph(const std::string& path, const NodeRegistry& reg = builtinNodeRegistry());

/// The file text of \p g, with Path parameters rewritten relative to \p fileDir (the folder the
/// file will be in). Parameters at their default value are omitted.
std::string graphToText(const GraphData& g, const std::string& fileDir);
/// Writes \p g to \p path atomically (a temporary file in the same folder, then rename).
void saveGraph(const GraphData& g, const std::string& path);

}  // namespace envy::nodes
