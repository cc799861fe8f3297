// Stages 1 and 2 of loading a graph file: parse (with positions for syntax errors and a
// duplicate-key check nlohmann's DOM parser does not make) and upgrade.
#include <algorithm>
#include <set>

#include "core/scene/json_check.h"
#include "nodes/graph_file.h"

namespace envy::nodes {

using nlohmann::json;

namespace {


/// Builds the DOM from SAX events, refusing an object that repeats a key (nlohmann's own
/// parser would keep the last value silently, so a misspelled-then-corrected key could hide).
class DomBuilder final : public nlohmann::json_sax<json> {
public:
    json root;
    std::string duplicateKey;      ///< set when parsing stopped on a duplicate
    std::string duplicatePointer;  ///< the object that repeats it
    size_t errorPosition = 0;
    std::string errorMessage;

    bool null() override { return put(json(nullptr)); }
    bool boolean(bool v) override { return put(json(v)); }
    bool number_integer(number_integer_t v) override { return put(json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return put(json(v)); }
    bool number_float(number_float_t v, const string_t&) override { return put(json(v)); }
    bool string(string_t& v) override { return put(json(std::move(v))); }
    bool binary(binary_t& v) override { return put(json::binary(std::move(v))); }

    bool start_object(std::size_t) override { return open(json::object()); }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(json::array()); }
    bool end_array() override { return close(); }

    bool key(string_t& k) override {
        Level& top = stack_.back();
        if (!top.keys.insert(k).second) {
            duplicateKey = k;
            duplicatePointer = pointer();
            return false;
        }
        top.key = k;
        return true;
    }

    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) override {
        errorPosition = position;
        errorMessage = ex.what();
        return false;
    }

private:
    struct Level {
        json* value;
        std::string key;  ///< objects: the key being read
        std::set<std::string> keys;
    };

    json* place(json v) {
        if (stack_.empty()) {
            root = std::move(v);
            return &root;
        }
        json& c = *stack_.back().value;
        if (c.is_array()) {
            c.push_back(std::move(v));
            return &c.back();
        }
        json& slot = c[stack_.back().key];
        slot = std::move(v);
        return &slot;
    }
    bool put(json v) {
        place(std::move(v));
        return true;
    }
    bool open(json v) {
        stack_.push_back(Level{place(std::move(v)), {}, {}});
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }
    std::string pointer() const {
        std::string p;
        for (size_t i = 0; i + 1 < stack_.size(); ++i) {
            const json& c = *stack_[i].value;
            p += "/" + (c.is_array() ? std::to_string(c.size() - 1) : escapePointer(stack_[i].key));
        }
        return p.empty() ? "/" : p;
    }

    std::vector<Level> stack_;
};

}  // namespace

json parseGraphText(const std::string& text, const std::string& source) {
    DomBuilder b;
    const bool ok = json::sax_parse(text, &b, json::input_format_t::json, true, /*ignore_comments=*/true);
    if (ok) return std::move(b.root);
    if (!b.duplicateKey.empty())
        throw Error(source + ": " + b.duplicatePointer, "duplicate key '" + b.duplicateKey + "'");
    // nlohmann says "[json.exception.parse_error.101] parse error at line L, column C: cause";
    // keep the cause and put SOURCE:LINE:COL first, as compilers do.
    std::string msg = b.errorMessage;
    if (size_t p = msg.find("parse error"); p != std::string::npos)
        if (size_t colon = msg.find(": ", p); colon != std::string::npos) msg = msg.substr(colon + 2);
    // The position counts the characters read, the offending one included.
    const size_t byte = b.errorPosition > 0 ? b.errorPosition - 1 : 0;
    throw Error(lineColumnOf(source, text, byte), msg);
}

namespace {

/// Version 1 → 2: the nodes that read strokes drawn on the rendered image pull their scene
/// at the frame the strokes were drawn on (§3.3), a new parameter "frame". A version-1
/// file did not record that frame (its Select read the scene at every frame evaluated, so
/// an animated camera or object changed the split from frame to frame); the upgrade pins
/// its strokes to the graph's first frame, written out so the file says so. Malformed
/// parts are left for validation to report.
void upgradeFromVersion1(json& doc) {
    int start = 1;
    if (doc.contains("frames") && doc["frames"].is_object() && doc["frames"].contains("start") &&
        doc["frames"]["start"].is_number_integer())
        start = doc["frames"]["start"].get<int>();
    if (!doc.contains("nodes") || !doc["nodes"].is_array()) return;
    for (json& node : doc["nodes"]) {
        if (!node.is_object() || !node.contains("type") || !node["type"].is_string()) continue;
        const std::string type = node["type"].get<std::string>();
        if (type != "envy.Select" && type != "envy.TranslateHighlight" && type != "envy.TranslateShadow") continue;
        const bool keyed = node.contains("keys") && node["keys"].is_object() && node["keys"].contains("frame");
        if (node.contains("params") && !node["params"].is_object()) continue;
        if (keyed || (node.contains("params") && node["params"].contains("frame"))) continue;
        node["params"]["frame"] = start;
    }
}

}  // namespace

const std::vector<GraphMigration>& graphMigrations() {
    // One step per version: {N, "what changed", f} turns a version-N document into version
    // N+1 (rename a parameter, split a node type, change a default by writing the old one
    // explicitly), with a fixture of the old version in tests/nodes/.
    static const std::vector<GraphMigration> steps = {
        {1,
         "Select, TranslateHighlight and TranslateShadow read their scene at the frame their strokes were drawn on "
         "(new parameter 'frame'); version-1 graphs get the graph's first frame",
         upgradeFromVersion1, /*onlyAdds=*/true},
    };
    return steps;
}

bool upgradeKeepsPointers(int version, const std::vector<GraphMigration>& steps) {
    for (int at = version; at < kGraphVersion; ++at) {
        const auto step = std::find_if(steps.begin(), steps.end(), [at](const GraphMigration& s) { return s.from == at; });
        if (step == steps.end() || !step->onlyAdds) return false;
    }
    return true;
}

int upgradeGraphJson(json& doc, const std::string& source, const std::vector<GraphMigration>& steps, int target) {
    if (!doc.is_object()) throw Error(source + ": /", "expected an object, found " + describeJson(doc));
    if (!doc.contains("format")) throw Error(source + ": /", "missing key 'format': not an envyLight graph file");
    const json& format = doc["format"];
    if (!format.is_string() || format.get<std::string>() != kGraphFormat)
        throw Error(source + ": /format", "expected \"" + std::string(kGraphFormat) + "\", found " + describeJson(format) +
                                              ": not an envyLight graph file");
    if (!doc.contains("version")) throw Error(source + ": /", "missing key 'version'");
    const json& v = doc["version"];
    if (!v.is_number_integer()) throw Error(source + ": /version", "expected an integer, found " + describeJson(v));
    const long long version = v.get<long long>();
    if (version > target)
        throw Error(source + ": /version",
                    "graph format version " + std::to_string(version) + " was written by a newer envyLight; this one reads versions up to " +
                        std::to_string(target) + " (please upgrade envyLight)");
    if (version < 1) throw Error(source + ": /version", "graph format version " + std::to_string(version) + " does not exist (the first is 1)");
    for (int at = int(version); at < target; ++at) {
        const GraphMigration* step = nullptr;
        for (const GraphMigration& s : steps)
            if (s.from == at) step = &s;
        if (!step) throw Error(source + ": /version", "no upgrade from graph format version " + std::to_string(at));
        try {
            step->apply(doc);
        } catch (const Error& e) {
            throw Error(source, "upgrading from graph format version " + std::to_string(at) + ": " + e.what());
        }
        doc["version"] = at + 1;
    }
    return int(version);
}

}  // namespace envy::nodes
