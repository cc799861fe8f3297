#include "core/edit/edit_benchmark.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "core/edit/cube_topology.h"
#include "core/edit/edits.h"
#include "core/edit/fill_in.h"
#include "core/edit/selection.h"
#include "core/edit/translate.h"
#include "core/scene/primitives.h"
#include "core/scene/raytracer.h"
#include "core/util/error.h"

namespace envy::bench {

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

/// CPU time of the whole process (all threads), in ms: the work a call did, which unlike
/// wall time does not grow when other programs share the cores.
double cpuMs() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

/// Keeps freed memory in the process (glibc): each edit returns new 1.2 MB maps, and
/// where first-touch page faults are slow (tens of µs in some VMs) handing those pages
/// back to the kernel after every call costs more than the edit. The CLI and GUI set
/// the same at start-up; a benchmark must measure the same configuration.
void keepFreedMemory() {
#if defined(__GLIBC__)
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

double medianOf(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

/// Median wall and CPU times of \p f over \p repeats runs after one warm-up run.
struct Timing {
    double wall = 0, cpu = 0;
};
template <class F>
Timing timeMedian(int repeats, F&& f) {
    f();
    std::vector<double> wall, cpu;
    for (int r = 0; r < std::max(1, repeats); ++r) {
        const auto t0 = Clock::now();
        const double c0 = cpuMs();
        f();
        cpu.push_back(cpuMs() - c0);
        wall.push_back(msSince(t0));
    }
    return {medianOf(std::move(wall)), medianOf(std::move(cpu))};
}

/// Transport of a scene ray traced on demand: a pixel's row is computed (one occlusion
/// ray per light texel above its horizon) the first time it is read and kept, so a first
/// read is a row "not yet stored" and later reads are rows "in the store". Texels are
/// point-sampled at their centres — enough for timing, which is all this is for.
class ProceduralTransport final : public TransportSource {
public:
    ProceduralTransport(const Scene& scene, const RayTracer& tracer, int lightRes)
        : scene_(scene),
          tracer_(tracer),
          n_(lightRes),
          pixels_(size_t(scene.camera.width) * scene.camera.height) {
        const Bounds b = scene.bounds();
        offset_ = 1e-4f * (b.empty() ? 1.0f : glm::length(b.size()));
        const Camera& cam = scene.camera;
        tbb::parallel_for(0, cam.height, [&](int y) {
            for (int x = 0; x < cam.width; ++x) {
                PixelSample& s = pixels_[size_t(y) * cam.width + x];
                s.viewDir = cam.rayDirection(float(x) + 0.5f, float(y) + 0.5f);
                const Hit h = tracer_.intersect(Ray{cam.eye, s.viewDir, 0.0f, 1e30f});
                if (!h.valid) continue;
                s.hit = true;
                s.coverage = 1;
                s.position = h.position;
                s.normal = h.shadingNormal;
                s.material = h.material;
            }
        });
    }

    int width() const override { return scene_.camera.width; }
    int height() const override { return scene_.camera.height; }
    int lightFaceRes() const override { return n_; }
    uint64_t key() const override { return scene_.contentHash() ^ uint64_t(n_); }
    const PixelSample& pixel(uint32_t p) const override { return pixels_[p]; }

    void readRow(uint32_t p, std::span<Rgb> out) const override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (auto it = rows_.find(p); it != rows_.end()) {
                std::copy(it->second.begin(), it->second.end(), out.begin());
                return;
            }
        }
        std::vector<Rgb> row(texelCount());
        computeRow(p, row);
        std::copy(row.begin(), row.end(), out.begin());
        std::lock_guard<std::mutex> lock(mutex_);
        rows_.emplace(p, std::move(row));
    }

    void forEachBlock(const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit,
                      ProgressFn progress) const override {
        const uint32_t block = 64, count = uint32_t(pixelCount());
        std::vector<Rgb> rows(size_t(block) * texelCount());
        for (uint32_t first = 0; first < count; first += block) {
            const uint32_t m = std::min(block, count - first);
            tbb::parallel_for(uint32_t(0), m, [&](uint32_t i) {
                readRow(first + i, std::span<Rgb>(rows).subspan(size_t(i) * texelCount(), texelCount()));
            });
            visit(first, m, std::span<const Rgb>(rows).subspan(0, size_t(m) * texelCount()));
            if (progress && !progress(double(first + m) / count)) throw Cancelled();
        }
    }

private:
    void computeRow(uint32_t p, std::span<Rgb> out) const {
        std::fill(out.begin(), out.end(), Rgb(0));
        const PixelSample& s = pixels_[p];
        const CubeGeometry& g = CubeGeometry::of(n_);
        if (!s.hit) {  // the pixel sees the map: weight 1 on the view texel
            out[CubeTopology::of(n_).texelOf(s.viewDir)] = Rgb(1);
            return;
        }
        const Material& m = scene_.materials[s.material];
        std::vector<Ray> rays;
        std::vector<uint32_t> texels;
        for (uint32_t j = 0; j < g.directions.size(); ++j)
            if (glm::dot(g.directions[j], s.normal) > 0) {
                rays.push_back(Ray{s.position + s.normal * offset_, g.directions[j], 0.0f, 1e30f});
                texels.push_back(j);
            }
        std::vector<uint8_t> blocked(rays.size());
        tracer_.occludedStream(rays, blocked);
        for (size_t q = 0; q < texels.size(); ++q) {
            if (blocked[q]) continue;
            const uint32_t j = texels[q];
            const Vec3& w = g.directions[j];
            out[j] = m.eval(w, -s.viewDir, s.normal) * glm::dot(w, s.normal) * g.solidAngles[j];
        }
    }

    const Scene& scene_;
    const RayTracer& tracer_;
    int n_;
    float offset_ = 1e-4f;
    std::vector<PixelSample> pixels_;
    mutable std::mutex mutex_;
    mutable std::unordered_map<uint32_t, std::vector<Rgb>> rows_;
};

/// A glossy ground, a sphere standing over it, a perspective camera.
Scene benchScene(int size) {
    Scene scene;
    Material ground;
    ground.kd = Rgb(0.5f);
    ground.ks = Rgb(0.3f);
    ground.exponent = 40;
    addShape(scene, "ground", makePlane(4.0f), glm::mat4(1), ground);
    Material ball;
    ball.kd = Rgb(0.6f, 0.5f, 0.4f);
    addShape(scene, "ball", makeSphere(0.5f, 48), composeTransform(Vec3(1), Vec3(0), Vec3(0, 0.7f, 0)), ball);
    scene.camera.eye = Vec3(0, 2.5f, 3.5f);
    scene.camera.target = Vec3(0, 0, 0);
    scene.camera.fovYDeg = 40;
    scene.camera.width = scene.camera.height = size;
    return scene;
}

const Vec3 kSun = glm::normalize(Vec3(0.4f, 1.0f, 0.25f));

/// A sky gradient over a darker ground with a 3° sun of 3000.
CubeMap benchSky(int faceRes) {
    CubeMap m(faceRes);
    const float cosSun = std::cos(3.0f * kPi / 180);
    const auto& dirs = m.geometry().directions;
    for (size_t k = 0; k < m.texelCount(); ++k) {
        const Vec3 d = dirs[k];
        m[k] = d.y > 0 ? Rgb(0.3f, 0.4f, 0.6f) * (0.5f + 0.5f * d.y) : Rgb(0.15f);
        if (glm::dot(d, kSun) >= cosSun) m[k] = Rgb(3000, 2800, 2500);
    }
    return m;
}

Vec2 projectOrThrow(const Camera& cam, const Vec3& p) {
    Vec2 px;
    if (!cam.project(p, &px) || px.x < 0 || px.y < 0 || px.x >= cam.width || px.y >= cam.height)
        throw Error("bench", "the benchmark scene's stroke point falls outside the image");
    return px;
}

nlohmann::json settingsJson(const EditBenchmarkOptions& o, int threads) {
    return {{"edit_face_res", o.editFaceRes},
            {"light_face_res", o.lightFaceRes},
            {"image", o.imageSize},
            {"repeats", o.repeats},
            {"threads", threads}};
}

}  // namespace

nlohmann::json benchEdits(const EditBenchmarkOptions& o, ProgressFn progress) {
    keepFreedMemory();
    std::optional<tbb::global_control> limit;
    if (o.threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(o.threads));
    const int threads = int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    auto step = [&](double f) {
        if (progress && !progress(f)) throw Cancelled();
    };

    const Scene scene = benchScene(o.imageSize);
    const RayTracer tracer(scene);
    ProceduralTransport transport(scene, tracer, o.lightFaceRes);
    const CubeMap env = benchSky(o.editFaceRes);

    // In stroke on the ball's shadow, out stroke on lit ground; each about half the pixels.
    const Vec3 ballCentre(0, 0.7f, 0);
    const Vec3 shadow = ballCentre - kSun * (ballCentre.y / kSun.y);
    const float radius = std::sqrt(float(o.strokePixels) / 2 / kPi);
    StrokeSet strokes;
    strokes.source = "bench";
    strokes.in = {Stroke{{projectOrThrow(scene.camera, shadow)}, radius}};
    strokes.out = {Stroke{{projectOrThrow(scene.camera, shadow + Vec3(-1.0f, 0, 0.6f))}, radius}};
    strokes.reference = strokes.in;
    strokes.target = {Stroke{{projectOrThrow(scene.camera, shadow + Vec3(0.7f, 0, 0.5f))}, radius}};
    SelectOptions so;
    so.meanAlbedo = scene.meanAlbedo();

    nlohmann::json out, cpu;
    // Cold: the stroked rows are traced as they are first read.
    auto t0 = Clock::now();
    const double c0 = cpuMs();
    Selection sel = selectFeature(env, transport, strokes, so);
    const double cold = msSince(t0), coldCpu = cpuMs() - c0;
    step(0.2);
    const Timing warm = timeMedian(o.repeats, [&] { sel = selectFeature(env, transport, strokes, so); });
    const auto inPx = rasterizeGroup(strokes, "in", transport.width(), transport.height());
    const auto outPx = rasterizeGroup(strokes, "out", transport.width(), transport.height());
    const Timing rows = timeMedian(o.repeats, [&] {
        averageTransport(transport, inPx, o.editFaceRes);
        averageTransport(transport, outPx, o.editFaceRes);
    });
    out["select_ms"] = {{"cold", cold}, {"warm", warm.wall}};
    cpu["select_ms"] = {{"cold", coldCpu}, {"warm", warm.cpu}};
    out["select_rows_ms"] = rows.wall;
    cpu["select_rows_ms"] = rows.cpu;
    out["selected_texels"] = sel.selectedTexels;
    out["selected_kind"] = toString(sel.layers.context->kind);
    out["stroke_pixels"] = {{"in", inPx.size()}, {"out", outPx.size()}};
    step(0.3);

    const Layers& l = sel.layers;
    nlohmann::json edit, editCpu;
    auto record = [&](const char* name, const Timing& t) {
        edit[name] = t.wall;
        editCpu[name] = t.cpu;
    };
    record("brightness", timeMedian(o.repeats, [&] { adjustBrightness(l, Rgb(1.5f)); }));
    record("contrast", timeMedian(o.repeats, [&] { adjustContrast(l, Rgb(2)); }));
    record("rotate", timeMedian(o.repeats, [&] { rotateLayer(l, eulerXyzDegrees(Vec3(10, 25, 5))); }));
    record("translate_highlight", timeMedian(o.repeats, [&] { translateHighlight(l, transport, strokes); }));
    record("translate_shadow",
           timeMedian(o.repeats, [&] { translateShadow(l, transport, tracer, strokes); }));
    step(0.5);
    // Blur of the foreground (sparse: the sun) and of a dense layer (the whole sky, the
    // worst case for any k); edit_ms.blur is the worst of both over all k.
    // blur_dense_fast_ms_by_k: the same with BlurSettings::levelSigmaRatio = 0.4 (coarser
    // boxes: faster, less exact), for comparison; not part of edit_ms.
    nlohmann::json byK = nlohmann::json::object(), denseByK = nlohmann::json::object(),
                   fastByK = nlohmann::json::object(), byKCpu, denseByKCpu, fastByKCpu;
    Timing worstBlur;
    Layers dense = l;
    dense.background = env;
    BlurSettings fast;
    fast.levelSigmaRatio = 0.4;
    for (double k : o.blurK) {
        const std::string key = std::to_string(int(std::lround(k)));
        const Timing a = timeMedian(o.repeats, [&] { blurLayer(l, k); });
        const Timing b = timeMedian(o.repeats, [&] { blurLayer(dense, k, LayerTarget::Background); });
        const Timing c =
            timeMedian(o.repeats, [&] { blurLayer(dense, k, LayerTarget::Background, {}, fast); });
        byK[key] = a.wall;
        denseByK[key] = b.wall;
        fastByK[key] = c.wall;
        byKCpu[key] = a.cpu;
        denseByKCpu[key] = b.cpu;
        fastByKCpu[key] = c.cpu;
        worstBlur.wall = std::max({worstBlur.wall, a.wall, b.wall});
        worstBlur.cpu = std::max({worstBlur.cpu, a.cpu, b.cpu});
    }
    record("blur", worstBlur);
    step(0.8);
    record("sharpen", timeMedian(o.repeats, [&] { sharpenLayer(l, 0.5); }));
    record("fill_in", timeMedian(o.repeats, [&] { fillIn(l, sel.mask); }));
    out["edit_ms"] = edit;
    cpu["edit_ms"] = editCpu;
    out["blur_ms_by_k"] = byK;
    out["blur_dense_ms_by_k"] = denseByK;
    out["blur_dense_fast_ms_by_k"] = fastByK;
    cpu["blur_ms_by_k"] = byKCpu;
    cpu["blur_dense_ms_by_k"] = denseByKCpu;
    cpu["blur_dense_fast_ms_by_k"] = fastByKCpu;

    // Fill-in of a large selection: a 60° cap (a quarter of the sphere), about a thousand
    // boundary texels against twenty-five thousand inside.
    {
        Layers cap;
        cap.foreground = CubeMap(o.editFaceRes);
        cap.background = env;
        CubeMap mask(o.editFaceRes);
        const auto& dirs = env.geometry().directions;
        for (size_t k = 0; k < env.texelCount(); ++k)
            if (glm::dot(dirs[k], kSun) > std::cos(60.0f * kPi / 180)) {
                mask[k] = Rgb(1);
                cap.foreground[k] = env[k];
                cap.background[k] = Rgb(0);
            }
        const Timing t = timeMedian(o.repeats, [&] { fillIn(cap, mask); });
        out["fill_in_large_ms"] = t.wall;
        cpu["fill_in_large_ms"] = t.cpu;
    }
    out["cpu_ms"] = cpu;
    out["settings"] = settingsJson(o, threads);
    step(1.0);
    return out;
}

nlohmann::json benchSelection(const TransportSource& transport, const CubeMap& env, const StrokeSet& strokes,
                              float meanAlbedo, int repeats, int threads) {
    keepFreedMemory();
    std::optional<tbb::global_control> limit;
    if (threads > 0) limit.emplace(tbb::global_control::max_allowed_parallelism, size_t(threads));
    SelectOptions so;
    so.meanAlbedo = meanAlbedo;
    auto t0 = Clock::now();
    Selection sel = selectFeature(env, transport, strokes, so);
    const double cold = msSince(t0);
    const Timing warm = timeMedian(repeats, [&] { sel = selectFeature(env, transport, strokes, so); });
    const auto inPx = rasterizeGroup(strokes, "in", transport.width(), transport.height());
    const auto outPx = rasterizeGroup(strokes, "out", transport.width(), transport.height());
    const Timing rows = timeMedian(repeats, [&] {
        averageTransport(transport, inPx, env.faceRes());
        averageTransport(transport, outPx, env.faceRes());
    });
    return {
        {"select_ms", {{"cold", cold}, {"warm", warm.wall}}},
        {"select_rows_ms", rows.wall},
        {"cpu_ms", {{"select_warm", warm.cpu}, {"select_rows", rows.cpu}}},
        {"selected_texels", sel.selectedTexels},
        {"stroke_pixels", {{"in", inPx.size()}, {"out", outPx.size()}}},
        {"threads", int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))}};
}

}  // namespace envy::bench
