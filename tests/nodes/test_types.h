#pragma once
// Node types registered only by the tests: sources and simple maps on tiny cube maps
// (2² per face unless a test asks), each counting how often it ran, per node id, so tests
// can assert exactly which nodes an evaluation recomputed.
#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "core/util/error.h"
#include "nodes/registry.h"

namespace envy::nodes::testing {

/// How many times each node id was evaluated.
class RunCounter {
public:
    void hit(const std::string& id) {
        std::lock_guard lock(mu_);
        ++runs_[id];
    }
    int operator[](const std::string& id) const {
        std::lock_guard lock(mu_);
        auto it = runs_.find(id);
        return it == runs_.end() ? 0 : it->second;
    }
    int total() const {
        std::lock_guard lock(mu_);
        int n = 0;
        for (const auto& [id, c] : runs_) n += c;
        return n;
    }
    void reset() {
        std::lock_guard lock(mu_);
        runs_.clear();
    }

private:
    mutable std::mutex mu_;
    std::map<std::string, int> runs_;
};

inline RunCounter& runs() {
    static RunCounter c;
    return c;
}

/// test.Const: a uniform map of value·(1, 2, 3) at face resolution res.
inline void declareConst(NodeDeclBuilder& b) {
    b.output("envmap", PortType::EnvMap);
    b.addFloat("value", 1.0, -1e6, 1e6);
    b.addInt("res", 2, 1, 64);
}
inline void evalConst(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    const float v = float(ctx.getFloat("value"));
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(CubeMap(ctx.getInt("res"), Rgb(v, 2 * v, 3 * v))));
}

/// test.Add: gain·(a + b), b optional.
inline void declareAdd(NodeDeclBuilder& b) {
    b.input("a", PortType::EnvMap);
    b.input("b", PortType::EnvMap).makeOptional();
    b.output("envmap", PortType::EnvMap);
    b.addFloat("gain", 1.0, 0.0, 100.0);
}
inline void evalAdd(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    CubeMap m = ctx.input<EnvMapValue>("a")->map();
    if (auto b = ctx.input<EnvMapValue>("b")) m += b->map();
    m *= Rgb(float(ctx.getFloat("gain")));
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(std::move(m)));
}

/// test.Split: fg = fraction·L, bg = L − fg.
inline void declareSplit(NodeDeclBuilder& b) {
    b.input("envmap", PortType::EnvMap);
    b.output("layers", PortType::Layers);
    b.addFloat("fraction", 0.25, 0.0, 1.0);
}
inline void evalSplit(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    const CubeMap& m = ctx.input<EnvMapValue>("envmap")->map();
    CubeMap fg = m * Rgb(float(ctx.getFloat("fraction")));
    CubeMap bg = m - fg;
    ctx.setOutput("layers", std::make_shared<LayersValue>(std::make_shared<const CubeMap>(std::move(fg)),
                                                          std::make_shared<const CubeMap>(std::move(bg))));
}

/// test.Fail: passes its input through unless fail is set, then throws message.
inline void declareFail(NodeDeclBuilder& b) {
    b.input("envmap", PortType::EnvMap);
    b.output("envmap", PortType::EnvMap);
    b.addBool("fail", true);
    b.addString("message", "boom");
}
inline void evalFail(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    if (ctx.getBool("fail")) throw Error(ctx.getString("message"));
    ctx.setOutput("envmap", ctx.input<EnvMapValue>("envmap"));
}

/// test.Slow: passes its input through after ms milliseconds of "work", reporting progress
/// every millisecond and stopping when cancelled (as a long core operation would).
inline void declareSlow(NodeDeclBuilder& b) {
    b.input("envmap", PortType::EnvMap);
    b.output("envmap", PortType::EnvMap);
    b.addInt("ms", 50, 0, 100000);
}
inline void evalSlow(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    auto in = ctx.input<EnvMapValue>("envmap");
    ProgressFn progress = ctx.progress("slow work");
    const int ms = ctx.getInt("ms");
    for (int i = 0; i < ms; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (!progress(double(i + 1) / ms)) throw Cancelled();
    }
    ctx.setOutput("envmap", in);
}

/// test.Warn: passes its input through and warns message (as Contrast warns of a clamped β).
inline void declareWarn(NodeDeclBuilder& b) {
    b.input("envmap", PortType::EnvMap);
    b.output("envmap", PortType::EnvMap);
    b.addString("message", "careful");
}
inline void evalWarn(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    ctx.warn(ctx.getString("message"));
    ctx.setOutput("envmap", ctx.input<EnvMapValue>("envmap"));
}

/// test.Sink: no outputs, not cached; counts runs.
inline void declareSink(NodeDeclBuilder& b) {
    b.notCached();
    b.input("envmap", PortType::EnvMap);
}
inline void evalSink(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    ctx.input<EnvMapValue>("envmap");
}

/// test.AllParams: one parameter of every type, for the file-format tests.
inline void declareAllParams(NodeDeclBuilder& b) {
    b.input("envmap", PortType::EnvMap).makeOptional();
    b.output("envmap", PortType::EnvMap);
    b.addFloat("f", 0.5, 0.0, 2.0);
    b.addInt("i", 3, 0, 10);
    b.addBool("b", false);
    b.addEnum("e", {"foreground", "background"}, "foreground");
    b.addColor("c", glm::dvec3(1.0), 0.0, 10.0);
    b.addRotation("r");
    b.addDirection("d", glm::dvec3(0, 1, 0));
    b.addStrokes("s");
    b.addPath("p", PathRole::Input);
    b.addString("t", "hello");
}
inline void evalAllParams(EvalContext& ctx) {
    runs().hit(ctx.nodeId());
    ctx.setOutput("envmap", std::make_shared<EnvMapValue>(CubeMap(1, Rgb(float(ctx.getFloat("f"))))));
}

/// The built-in types plus the test types above.
inline const NodeRegistry& testRegistry() {
    static const NodeRegistry reg = [] {
        NodeRegistry r;
        registerBuiltinNodeTypes(r);
        r.add("test.Const", "Const", declareConst, evalConst);
        r.add("test.Add", "Add", declareAdd, evalAdd);
        r.add("test.Split", "Split", declareSplit, evalSplit);
        r.add("test.Fail", "Fail", declareFail, evalFail);
        r.add("test.Slow", "Slow", declareSlow, evalSlow);
        r.add("test.Sink", "Sink", declareSink, evalSink);
        r.add("test.Warn", "Warn", declareWarn, evalWarn);
        r.add("test.AllParams", "AllParams", declareAllParams, evalAllParams);
        return r;
    }();
    return reg;
}

/// The value of texel 0 of an EnvMap output.
inline Rgb texel0(const ValuePtr& v) { return valueAs<EnvMapValue>(v)->map()[0]; }

}  // namespace envy::nodes::testing
