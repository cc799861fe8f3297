#pragma once
/// \file What a node type is: its ports, its parameters and the function that computes.
///
/// A node type lives in one file (nodes/types/<name>.cpp) with a declare() that lists its
/// inputs, outputs and parameters, and an evaluate() that reads inputs and parameters from
/// an EvalContext and sets its outputs. Its id ("envy.Merge") is stable — files store it —
/// and separate from the display name the GUI shows ("Merge").
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/util/error.h"
#include "core/util/progress.h"
#include "nodes/param.h"
#include "nodes/value.h"

namespace envy::nodes {

class EvalContext;
class SharedResources;

/// One input or output of a node type.
struct PortSpec {
    std::string name;  ///< identifier, unique among the type's inputs (resp. outputs)
    PortType type = PortType::EnvMap;
    bool optional = false;  ///< inputs only: may stay unconnected
    /// Inputs only: if set, the name of an Int parameter of the node giving the frame this
    /// input is pulled at, whatever frame the node is evaluated at; 0 stands for the graph's
    /// first frame (GraphData::frames.start). Select's scene is pulled at the frame its
    /// strokes were drawn on (§3.3: select once, on one frame; the edits apply at all).
    std::string frameParam;
    std::string doc;

    PortSpec& describe(std::string text) {
        doc = std::move(text);
        return *this;
    }
    PortSpec& makeOptional() {
        optional = true;
        return *this;
    }
    PortSpec& pulledAtFrameOf(std::string intParam) {
        frameParam = std::move(intParam);
        return *this;
    }
};

using EvaluateFn = std::function<void(EvalContext&)>;
/// For a time-dependent type: a number that is equal for frames whose results are equal
/// (e.g. 0 for every frame of a static scene file, the last key's frame for frames after
/// it). \p params are the node's parameters sampled at \p frame, paths resolved. Called
/// for every evaluation before anything runs, so it must be cheap once warm; thread-safe;
/// must not throw for bad input: return the frame itself, and let the evaluation report it.
using FrameKeyFn = std::function<int64_t(const std::vector<ParamValue>& params, int frame)>;

/// A registered node type.
struct NodeType {
    std::string id;           ///< stable, "namespace.Name" ("envy.Merge")
    std::string displayName;  ///< for people ("Merge")
    std::string category;     ///< GUI menu grouping ("Layers", "Input", "Output", …)
    std::string doc;
    std::vector<PortSpec> inputs;
    std::vector<PortSpec> outputs;
    std::vector<ParamSpec> params;
    /// The result depends on the frame even where no parameter is animated (a scene's
    /// animated camera), so the frame enters the cache key.
    bool timeDependent = false;
    /// With timeDependent: what of the frame enters the key (the frame itself if empty).
    FrameKeyFn frameKey;
    /// False for nodes with effects outside the graph (writing files): they run every time
    /// they are asked, and their results are never cached.
    bool cacheable = true;
    EvaluateFn evaluate;

    int inputIndex(std::string_view name) const;   ///< −1 if none
    int outputIndex(std::string_view name) const;  ///< −1 if none
    int paramIndex(std::string_view name) const;   ///< −1 if none
    const ParamSpec* findParam(std::string_view name) const {
        const int i = paramIndex(name);
        return i < 0 ? nullptr : &params[size_t(i)];
    }
};

/// Fills a NodeType from a declare() function. The references returned stay valid only until
/// the next call (use them at once: `b.addFloat("alpha", 1, 0, 100).describe("…")`).
class NodeDeclBuilder {
public:
    explicit NodeDeclBuilder(NodeType& type) : t_(type) {}

    NodeDeclBuilder& category(std::string c);
    NodeDeclBuilder& doc(std::string d);
    NodeDeclBuilder& timeDependent();
    /// Time-dependent, with frames of equal \p key sharing one result (see FrameKeyFn).
    NodeDeclBuilder& timeDependent(FrameKeyFn key);
    NodeDeclBuilder& notCached();

    PortSpec& input(std::string name, PortType type);
    PortSpec& output(std::string name, PortType type);

    ParamSpec& addFloat(std::string name, double def, double min, double max);
    ParamSpec& addInt(std::string name, int def, int min, int max);
    ParamSpec& addBool(std::string name, bool def);
    ParamSpec& addEnum(std::string name, std::vector<std::string> choices, std::string def);
    ParamSpec& addColor(std::string name, const glm::dvec3& def, double min = 0.0,
                        double max = std::numeric_limits<double>::infinity());
    ParamSpec& addRotation(std::string name, const Rotation& def = Rotation::euler(glm::dvec3(0.0)));
    ParamSpec& addDirection(std::string name, const glm::dvec3& def);
    ParamSpec& addStrokes(std::string name);
    ParamSpec& addPath(std::string name, PathRole role, std::string def = "");
    ParamSpec& addString(std::string name, std::string def = "");

private:
    ParamSpec& add(std::string name, ParamType type, ParamValue def);
    NodeType& t_;
};

/// What the evaluator provides to a running node; implemented by the evaluator (and by tests
/// that run one node type directly).
class EvalHost {
public:
    virtual ~EvalHost() = default;
    /// The value on input \p index (evaluating upstream on demand, at the frame
    /// inputFrame(index)), or null if unconnected.
    virtual ValuePtr pullInput(int index) = 0;
    /// The frame input \p index is pulled at: the frame evaluated, or for an input with a
    /// PortSpec::frameParam the frame that parameter names.
    virtual int inputFrame(int index) const = 0;
    /// Whether input \p index has an upstream connection (nothing is evaluated).
    virtual bool isConnected(int index) const = 0;
    virtual bool cancelled() const = 0;
    /// \p step names what the fraction is of ("transport precompute"; "" when unnamed).
    virtual void reportProgress(double fraction, const std::string& step) = 0;
    /// Something the user should know that is not an error (a clamped edit).
    virtual void warn(const std::string& message) = 0;
    /// A preview of the node's image while a long step runs (EvalOptions::partialImage).
    virtual void reportPartialImage(std::shared_ptr<const ImageRgb>) {}
    virtual SharedResources& resources() = 0;
};

/// A node's view of one evaluation: its inputs (pulled on demand), its parameters sampled at
/// the frame, its outputs, progress and cancellation.
class EvalContext {
public:
    /// \p params are sampled at \p frame, in the type's declaration order, with Path values
    /// already frame-expanded and resolved against the graph file's folder.
    EvalContext(const NodeType& type, std::string nodeId, int frame, std::vector<ParamValue> params, EvalHost& host);

    const std::string& nodeId() const { return nodeId_; }
    int frame() const { return frame_; }
    const NodeType& type() const { return type_; }

    bool isConnected(std::string_view input) const;
    /// The frame \p input is pulled at (see PortSpec::frameParam).
    int inputFrame(std::string_view input) const;
    /// The value on \p input, or null if an optional input is unconnected. Throws envy::Error
    /// if a required input is unconnected.
    ValuePtr inputValue(std::string_view input);
    /// The value on \p input as a T (nullptr if unconnected and optional).
    template <class T>
    std::shared_ptr<const T> input(std::string_view name) {
        ValuePtr v = inputValue(name);
        auto t = valueAs<T>(v);
        if (v && !t) throw Error("input '" + std::string(name) + "' carries " + std::string(portTypeName(v->type())) +
                                 ", not " + std::string(portTypeName(T::kType)));
        return t;
    }

    const ParamValue& param(std::string_view name) const;
    double getFloat(std::string_view name) const;
    int getInt(std::string_view name) const;
    bool getBool(std::string_view name) const;
    const std::string& getEnum(std::string_view name) const;
    Rgb getColor(std::string_view name) const;
    Quat getRotation(std::string_view name) const;
    Mat3 getRotationMatrix(std::string_view name) const;
    /// Unit vector.
    Vec3 getDirection(std::string_view name) const;
    const nlohmann::json& getStrokes(std::string_view name) const;
    /// The resolved file name (frame pattern expanded, relative to the graph file).
    const std::string& getPath(std::string_view name) const;
    const std::string& getString(std::string_view name) const;

    /// Sets output \p name; \p v must match the port's type.
    void setOutput(std::string_view name, ValuePtr v);
    /// Outputs in declaration order (null where not set).
    const std::vector<ValuePtr>& outputs() const { return outputs_; }

    /// A ProgressFn for long operations: reports the fraction (of \p step, a name the GUI
    /// shows: "transport precompute") and returns false once the evaluation was cancelled
    /// (the operation then throws envy::Cancelled).
    ProgressFn progress(std::string step = {});
    /// Throws envy::Cancelled if the evaluation was cancelled.
    void checkCancelled() const;
    /// Reports \p message to EvalOptions::warning (as "node 'id': message" in the CLI).
    void warn(const std::string& message) { host_.warn(message); }
    /// Hands EvalOptions::partialImage an image of the work so far (the precompute's).
    void partialImage(std::shared_ptr<const ImageRgb> image) { host_.reportPartialImage(std::move(image)); }
    /// The evaluator's store of shared resources (weak: see resources.h).
    SharedResources& resources() { return host_.resources(); }

private:
    const ParamValue& typed(std::string_view name, ParamType t) const;
    const NodeType& type_;
    std::string nodeId_;
    int frame_;
    std::vector<ParamValue> params_;
    EvalHost& host_;
    std::vector<ValuePtr> outputs_;
};

}  // namespace envy::nodes
