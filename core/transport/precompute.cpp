#include "core/transport/precompute.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/envmap/cubemap.h"
#include "core/transport/texel_integrator.h"
#include "core/util/hash.h"

namespace envy {

namespace {

inline uint64_t mix64(uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

inline float unit(uint64_t h) { return float(h >> 40) * (1.0f / 16777216.0f); }

std::string sceneWhere(const Scene& s) { return s.path.empty() ? std::string("scene") : s.path; }

/// Rays traced per occludedStream() call: enough to amortise the call, few enough for the
/// rays and their bookkeeping to stay in the L2 cache.
constexpr size_t kRayChunk = 4096;

/// One sub-sample that hit the scene: its terms are terms[begin, end).
struct Segment {
    size_t begin, end;
    Vec3 origin;
    Rgb kd, ks;      ///< the material's, times the sub-sample weight 1/spp
    size_t rowBase;  ///< where its pixel's row starts in the block's rows
};

/// Per-thread scratch, reused from pixel to pixel (no allocation once warm).
struct Worker {
    explicit Worker(int n)
        : integrator(n), rays(kRayChunk), rayTarget(kRayChunk), rayValue(kRayChunk), occluded(kRayChunk) {}
    TexelIntegrator integrator;
    std::vector<TexelTerm> terms;
    std::vector<Segment> segments;
    std::vector<size_t> cursors;
    std::vector<uint32_t> nextTexel;
    std::vector<Ray> rays;
    std::vector<size_t> rayTarget;  ///< index into rows
    std::vector<Rgb> rayValue;
    std::vector<uint8_t> occluded;
    std::vector<Rgb> rows;
    uint64_t primaryRays = 0, occlusionRays = 0, hitSamples = 0;
};

}  // namespace

uint64_t transportKey(const Scene& scene) {
    return Hasher().str("envy-transport").pod(kTransportAlgorithmVersion).pod(scene.contentHash()).digest();
}

Vec2 subpixelPosition(int x, int y, int s, int spp) {
    // One sample sits at the pixel centre, as an unfiltered render would put it.
    if (spp <= 1) return Vec2(float(x) + 0.5f, float(y) + 0.5f);
    const int k = std::max(1, int(std::lround(std::sqrt(double(spp)))));
    const int sx = s % k, sy = (s / k) % k;
    const uint64_t h =
        mix64((uint64_t(uint32_t(y)) << 32 | uint32_t(x)) ^ mix64(uint64_t(s) + 0x9E3779B97F4A7C15ull));
    const float jx = unit(h), jy = unit(mix64(h));
    return Vec2(float(x) + (float(sx) + jx) / float(k), float(y) + (float(sy) + jy) / float(k));
}

int coarseLevelStep(int x, int y) {
    for (int step = kCoarsestStep; step > 1; step /= 2)
        if (x % step == 0 && y % step == 0) return step;
    return 1;
}

std::vector<uint32_t> pixelVisitOrder(int width, int height, PixelOrder order) {
    std::vector<uint32_t> out;
    out.reserve(size_t(width) * size_t(height));
    if (order == PixelOrder::Raster) {
        for (uint32_t p = 0; p < uint32_t(width) * uint32_t(height); ++p) out.push_back(p);
        return out;
    }
    for (int step = kCoarsestStep; step >= 1; step /= 2)
        for (int y = 0; y < height; y += (step == 1 ? 1 : step))
            for (int x = 0; x < width; x += (step == 1 ? 1 : step))
                if (coarseLevelStep(x, y) == step) out.push_back(uint32_t(y) * uint32_t(width) + uint32_t(x));
    return out;
}

void validateTransportSettings(const Scene& scene) {
    const std::string where = sceneWhere(scene);
    const TransportSettings& t = scene.transport;
    if (t.lightFaceRes < 1)
        throw Error(where,
                    "transport light_face_res must be at least 1, found " + std::to_string(t.lightFaceRes));
    const int k = int(std::lround(std::sqrt(double(std::max(t.samplesPerPixel, 0)))));
    if (t.samplesPerPixel < 1 || k * k != t.samplesPerPixel)
        throw Error(where, "transport samples_per_pixel must be a square number (1, 4, 9, …), found " +
                               std::to_string(t.samplesPerPixel));
    if (scene.camera.width < 1 || scene.camera.height < 1)
        throw Error(where, "camera resolution must be positive, found " + std::to_string(scene.camera.width) +
                               "×" + std::to_string(scene.camera.height));
    if (uint64_t(scene.camera.width) * uint64_t(scene.camera.height) > uint64_t(UINT32_MAX))
        throw Error(where, "camera resolution is too large for the transport matrix");
}

float rayOffset(const Bounds& bounds) {
    if (bounds.empty()) return 1e-4f;
    const Vec3 s = bounds.size();
    const Vec3 far = glm::max(glm::abs(bounds.lo), glm::abs(bounds.hi));
    // 10⁻⁴ of the scene's size, and well above float resolution at the farthest coordinate.
    const float extent = std::max({s.x, s.y, s.z, 1e-6f});
    return std::max(1e-4f * extent, 64.0f * 1.2e-7f * std::max({far.x, far.y, far.z}));
}

PrecomputeStats precomputeTransport(const Scene& scene, const RayTracer& tracer,
                                    std::span<PixelSample> pixels, const RowBlockSink& sink,
                                    ProgressFn progress, const PrecomputeOptions& options) {
    validateTransportSettings(scene);
    const auto start = std::chrono::steady_clock::now();
    const Camera& cam = scene.camera;
    const int n = scene.transport.lightFaceRes;
    const int spp = scene.transport.samplesPerPixel;
    const uint32_t width = uint32_t(cam.width);
    const uint32_t pixelCount = width * uint32_t(cam.height);
    if (pixels.size() != pixelCount)
        throw Error("precomputeTransport", "pixel buffer holds " + std::to_string(pixels.size()) +
                                               " samples for " + std::to_string(pixelCount) + " pixels");
    const size_t texels = 6 * size_t(n) * size_t(n);
    const float weight = 1.0f / float(spp);
    const CubeMap lookup(n);  // texelIndexOf() for the view direction of misses
    const float eps = rayOffset(scene.bounds());
    const uint32_t block = std::max(1u, options.blockPixels);
    const uint32_t blocks = (pixelCount + block - 1) / block;
    const std::vector<uint32_t> order = pixelVisitOrder(cam.width, cam.height, options.order);
    ProgressTracker tracker(progress, pixelCount);
    tbb::enumerable_thread_specific<Worker> workers([n] { return Worker(n); });

    // Sub-samples of the block's pixels: primary ray, then the integrator's terms.
    auto shadeBlock = [&](Worker& w, std::span<const uint32_t> blockPixels) {
        w.terms.clear();
        w.segments.clear();
        for (uint32_t q = 0; q < blockPixels.size(); ++q) {
            const uint32_t p = blockPixels[q];
            const uint32_t x = p % width, y = p / width;
            Rgb* row = w.rows.data() + size_t(q) * texels;
            uint32_t hits = 0;
            for (int s = 0; s < spp; ++s) {
                const Vec2 pos = subpixelPosition(int(x), int(y), s, spp);
                const Vec3 dir = cam.rayDirection(pos.x, pos.y);
                const Hit hit = tracer.intersect(Ray{cam.eye, dir});
                ++w.primaryRays;
                if (!hit.valid) {
                    row[lookup.texelIndexOf(dir)] += Rgb(weight);  // B = L(view) there
                    continue;
                }
                ++hits;
                const Material& m = scene.materials[hit.material];
                const ShadingPoint sp{hit.position, hit.shadingNormal, hit.geometricNormal, -dir, m};
                const size_t begin = w.terms.size();
                w.integrator.integrate(sp, w.terms);
                if (w.terms.size() > begin)
                    w.segments.push_back({begin, w.terms.size(), hit.position + eps * hit.geometricNormal,
                                          m.kd * weight, m.ks * weight, size_t(q) * texels});
            }
            w.hitSamples += hits;
            // What the centre of the pixel sees, for selection and display.
            const Vec3 dir = cam.rayDirection(float(x) + 0.5f, float(y) + 0.5f);
            const Hit hit = tracer.intersect(Ray{cam.eye, dir});
            ++w.primaryRays;
            PixelSample& ps = pixels[p];
            ps = PixelSample{};
            ps.hit = hit.valid;
            ps.viewDir = dir;
            ps.coverage = float(hits) / float(spp);
            if (hit.valid) {
                ps.position = hit.position;
                ps.normal = hit.shadingNormal;
                ps.material = hit.material;
            }
            if (!tracker.advance()) throw Cancelled();
        }
    };

    // Visibility of every term of the block. Rays go pixel by pixel, and within a pixel in
    // texel-major order: its sub-samples towards one texel, then the next texel. Those are
    // near-parallel rays from origins a fraction of a pixel apart, so consecutive rays walk
    // the same BVH nodes. Measured on the demo scene (bunny + ground, N = 32): Embree's
    // single-ray stream path is fastest on that order, ~1.5× a point's fan of directions
    // and ~1.3× its own packet path on the same order; grouping several pixels per texel
    // is slower (the rays then spread over too much of the scene).
    auto traceBlock = [&](Worker& w) {
        size_t pending = 0;
        auto flush = [&] {
            if (pending == 0) return;
            tracer.occludedStream(std::span<const Ray>(w.rays.data(), pending),
                                  std::span<uint8_t>(w.occluded.data(), pending), StreamHint::Incoherent);
            w.occlusionRays += pending;
            for (size_t i = 0; i < pending; ++i)
                if (!w.occluded[i]) w.rows[w.rayTarget[i]] += w.rayValue[i];
            pending = 0;
        };
        const size_t segs = w.segments.size();
        w.cursors.resize(segs);
        w.nextTexel.resize(segs);
        for (size_t g0 = 0; g0 < segs;) {
            size_t g1 = g0 + 1;  // [g0, g1): the sub-samples of one pixel
            while (g1 < segs && w.segments[g1].rowBase == w.segments[g0].rowBase) ++g1;
            // Each sub-sample's next texel, kept apart from its terms: the scan below tests
            // it for every texel, and touches a term only when it is that texel's.
            uint32_t lo = UINT32_MAX, hi = 0;
            for (size_t i = g0; i < g1; ++i) {
                w.cursors[i] = w.segments[i].begin;
                w.nextTexel[i] = w.terms[w.segments[i].begin].texel;
                lo = std::min(lo, w.nextTexel[i]);
                hi = std::max(hi, w.terms[w.segments[i].end - 1].texel);
            }
            const size_t rowBase = w.segments[g0].rowBase;
            for (uint32_t j = lo; j <= hi; ++j) {
                for (size_t i = g0; i < g1; ++i) {
                    if (w.nextTexel[i] != j) continue;
                    const Segment& seg = w.segments[i];
                    size_t& c = w.cursors[i];
                    const TexelTerm& t = w.terms[c];
                    w.nextTexel[i] = ++c < seg.end ? w.terms[c].texel : UINT32_MAX;
                    w.rays[pending] = Ray{seg.origin, t.direction};
                    w.rayTarget[pending] = rowBase + j;
                    w.rayValue[pending] = seg.kd * t.diffuse + seg.ks * t.specular;
                    if (++pending == kRayChunk) flush();
                }
            }
            g0 = g1;
        }
        flush();
    };

    // Blocks are handed out in visiting order from one counter (a parallel_for would split
    // the range and start a thread on its second half, the finest pixels).
    std::atomic<uint32_t> nextBlock{0};
    const int threads = std::max(1, tbb::this_task_arena::max_concurrency());
    tbb::parallel_for(0, threads, [&](int) {
        Worker& w = workers.local();
        for (uint32_t b = nextBlock.fetch_add(1); b < blocks; b = nextBlock.fetch_add(1)) {
            const uint32_t first = b * block;
            const uint32_t count = std::min(block, pixelCount - first);
            const std::span<const uint32_t> blockPixels(order.data() + first, count);
            w.rows.assign(size_t(count) * texels, Rgb(0));
            shadeBlock(w, blockPixels);
            traceBlock(w);
            const std::span<const Rgb> rows(w.rows.data(), size_t(count) * texels);
            sink(blockPixels, rows);
            if (options.observer) options.observer(blockPixels, rows);
        }
    });
    tracker.throwIfCancelled();

    PrecomputeStats stats;
    for (const Worker& w : workers) {
        stats.primaryRays += w.primaryRays;
        stats.occlusionRays += w.occlusionRays;
        stats.hitSamples += w.hitSamples;
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

std::unique_ptr<InMemoryTransport> precomputeInMemory(const Scene& scene, ProgressFn progress,
                                                      PrecomputeStats* stats, const PrecomputeOptions& options) {
    validateTransportSettings(scene);
    const RayTracer tracer(scene);
    auto t = std::make_unique<InMemoryTransport>(scene.camera.width, scene.camera.height,
                                                 scene.transport.lightFaceRes, transportKey(scene));
    std::vector<PixelSample> pixels(t->pixelCount());
    InMemoryTransport* out = t.get();
    const size_t texels = t->texelCount();
    const PrecomputeStats s = precomputeTransport(
        scene, tracer, pixels,
        [out, texels](std::span<const uint32_t> done, std::span<const Rgb> rows) {
            for (size_t q = 0; q < done.size(); ++q) {
                auto src = rows.subspan(q * texels, texels);
                std::copy(src.begin(), src.end(), out->row(done[q]).begin());
            }
        },
        std::move(progress), options);
    for (uint32_t p = 0; p < pixels.size(); ++p) t->pixelMut(p) = pixels[p];
    if (stats) *stats = s;
    return t;
}

}  // namespace envy
