// envy.Scene: a scene file (docs/scene-format.md) at the frame asked and, shared by every node
// downstream, its transport — precomputed once per scene content and kept on disk
// (core/transport), opened by the first node that needs it.
//
// Cost. The type is time-dependent, and its frame key (nodes/node_type.h, FrameKeyFn) is
// what of the frame the file really depends on: 0 for a static file, the frame clamped to
// the key range for an animated one. So every frame of a static scene shares one Scene
// value, and the nodes downstream (Select, Render) run once for all of them unless their
// own parameters are animated; an animated file gives each frame of its key range its own
// scene. What is expensive is shared, not re-done:
//  - the file is parsed and its meshes read once (a SceneDescription, held by every scene made
//    from it, found again by path and file stamp; the read that finds the frame key serves the
//    evaluation too), and each frame only evaluates the curves and flattens the objects
//    (milliseconds);
//  - the transport store is keyed by Scene::contentHash(), so frames that look the same share
//    one store: one transport, one ray tracer, one compressed transport.
#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>

#include "core/scene/scene_loader.h"
#include "nodes/registry.h"
#include "nodes/resources.h"
#include "nodes/types/types.h"

namespace envy::nodes {

namespace {

int64_t frameKey(const std::vector<ParamValue>& params, int frame);
std::vector<std::string> meshesOf(const std::string& file);

void declare(NodeDeclBuilder& b) {
    b.category("Input").doc(
        "Loads a scene (meshes, materials, camera, transport settings) at the frame evaluated.");
    b.timeDependent(frameKey);
    b.output("scene", PortType::Scene);
    b.addPath("file", PathRole::Input).describe("envylight-scene JSON file, relative to the graph file").referencedFiles =
        meshesOf;
    b.addPath("cache_dir", PathRole::Output)
        .describe("folder of transport caches; empty: $ENVY_CACHE_DIR or ~/.cache/envylight");
}

/// The last description read of each scene file, shared by the frame key and the evaluation.
/// A scene's first evaluation computes its frame key (factsOf, which must parse the file to
/// learn its key range and meshes) and then evaluates it (description): one read serves both.
/// One slot per path, served while the scene file and its meshes are as they were when read.
/// The frame key's read is held (parked) until an evaluation takes it — a key asked for and
/// never evaluated keeps at most one description per path — after that only weakly, so the
/// meshes live no longer than the scenes made from them.
class RecentReads {
public:
    enum class For { Key, Evaluation };

    std::shared_ptr<const SceneDescription> read(const std::string& file, For purpose) {
        Slot& slot = slotOf(file);
        // Per path, so that a read waits only for another read of the same file.
        std::lock_guard lock(slot.mu);
        auto d = slot.live.lock();
        if (!d || d->filesChanged()) {
            slot.parked.reset();
            d = loadSceneDescription(file);  // throws: nothing is remembered
            slot.live = d;
            if (purpose == For::Key) slot.parked = d;
        } else if (purpose == For::Evaluation) {
            slot.parked.reset();  // the evaluation's scenes hold it from now on
        }
        return d;
    }

private:
    struct Slot {
        std::mutex mu;
        std::weak_ptr<const SceneDescription> live;
        std::shared_ptr<const SceneDescription> parked;
    };
    Slot& slotOf(const std::string& file) {
        std::lock_guard lock(mu_);
        auto& slot = slots_[file];
        if (!slot) slot = std::make_unique<Slot>();
        return *slot;  // slots are never removed, so the reference stays valid
    }
    std::mutex mu_;
    std::map<std::string, std::unique_ptr<Slot>> slots_;
};

RecentReads& recentReads() {
    static RecentReads reads;
    return reads;
}

/// The file's description, read once and shared by every frame evaluated while a scene made
/// from it is alive (each scene holds its description; RecentReads holds it only weakly). A
/// new stamp of the scene file, or a mesh changed on disk, reads the file again.
std::shared_ptr<const SceneDescription> description(const std::string& file) {
    return recentReads().read(file, RecentReads::For::Evaluation);
}

/// What the cache key needs of a scene file, read once per file stamp for the process (a
/// few integers and names, where holding the description itself would keep its meshes; the
/// read is handed on to the evaluation that follows, see RecentReads).
struct FileFacts {
    std::optional<KeyRange> keys;     ///< the key range; none for a static file
    std::vector<std::string> meshes;  ///< the files it reads besides itself
};

/// The facts of \p file, or null if it cannot be read (evaluating it reports why).
std::shared_ptr<const FileFacts> factsOf(const std::string& file) {
    static std::mutex mu;
    static std::map<std::tuple<std::string, uint64_t, int64_t>, std::shared_ptr<const FileFacts>> facts;
    const FileStamp stamp = FileStamp::of(file);
    const auto key = std::make_tuple(file, stamp.size, stamp.modified);
    std::lock_guard lock(mu);
    if (auto it = facts.find(key); it != facts.end()) return it->second;
    std::shared_ptr<const FileFacts> f;
    try {
        auto d = recentReads().read(file, RecentReads::For::Key);
        auto made = std::make_shared<FileFacts>();
        made->keys = d->keyRange();
        for (const FileStamp& input : d->inputs())
            if (input.path != file) made->meshes.push_back(input.path);
        f = std::move(made);
    } catch (const std::exception&) {
        return nullptr;  // not remembered: a fixed file is read again
    }
    facts.emplace(key, f);
    return f;
}

/// Frames with equal keys give equal scenes: 0 for a static file, else the frame clamped to
/// the file's key range (values hold outside it). A file that cannot be read keys by the
/// frame; evaluating it then reports why. (Keys live in the scene file, not in meshes.)
int64_t frameKey(const std::vector<ParamValue>& params, int frame) {
    const std::string& file = std::get<std::string>(params[0]);  // "file", declared first
    auto facts = file.empty() ? nullptr : factsOf(file);
    if (!facts) return frame;
    return facts->keys ? std::clamp(frame, facts->keys->first, facts->keys->last) : 0;
}

/// The meshes the scene reads, whose stamps enter the key with the scene file's: an edited
/// mesh is noticed without touching the scene file.
std::vector<std::string> meshesOf(const std::string& file) {
    auto facts = factsOf(file);
    return facts ? facts->meshes : std::vector<std::string>{};
}

void evaluate(EvalContext& ctx) {
    const std::string& file = ctx.getPath("file");
    if (file.empty()) throw Error("parameter 'file' names no scene file");
    auto scene = std::make_shared<const Scene>(description(file)->at(ctx.frame()));
    const uint64_t hash = scene->contentHash();
    // One store per scene content: two Scene nodes reading the same scene (or the same file
    // re-read after an unrelated edit, or two frames where nothing moved) share its transport.
    auto store = ctx.resources().acquire<SharedResources>(Hasher().str("envy.Scene").pod(hash).digest(), [] {
        return std::make_shared<const SharedResources>(SharedResources::Holding::Strong);
    });
    ctx.setOutput("scene", std::make_shared<SceneValue>(scene, hash, store, ctx.getPath("cache_dir")));
}

}  // namespace

void registerScene(NodeRegistry& reg) { reg.add("envy.Scene", "Scene", declare, evaluate); }

}  // namespace envy::nodes
