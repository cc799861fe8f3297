#pragma once
/// \file The transport precompute: for every pixel of the scene's camera, the row T[p][·]
/// of its light transport over the 6·N² light texels (transport_source.h, §3 and §4
/// "Rendering" of the paper: 256² pixels, 6×64² texels, 9 samples per pixel).
///
/// Each pixel is the mean of Scene::transport.samplesPerPixel jittered, stratified
/// sub-pixel samples (subpixelPosition()). A sub-sample that hits the scene adds its
/// point's TexelIntegrator terms, each times the visibility of one occlusion ray (Embree
/// stream) towards the texel; one that misses adds 1 to the texel containing its view
/// direction, so the rendered pixel is the map itself there.
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "core/scene/raytracer.h"
#include "core/scene/scene.h"
#include "core/transport/transport_source.h"

namespace envy {

/// Receives the finished rows of \p pixels (pixel indices y·width + x, in visiting order),
/// row-major (pixels.size()·texelCount values). Called from worker threads, concurrently,
/// for disjoint sets of pixels.
using RowBlockSink = std::function<void(std::span<const uint32_t> pixels, std::span<const Rgb> rows)>;

/// The order the precompute visits pixels in (docs/transport-cache.md, "Visiting order").
enum class PixelOrder {
    /// Row by row.
    Raster,
    /// Coarse to fine: every 8th pixel of every 8th row first, then the pixels of the
    /// 4-grid not yet done, then the 2-grid's, then the rest, each level in raster order.
    /// A viewer of what is done so far sees the whole image early (1/64 of the work), at
    /// 1/8 resolution, sharpening as the levels complete.
    CoarseToFine,
};

struct PrecomputeOptions {
    /// Pixels per sink call, consecutive in visiting order; also the unit of parallel work.
    uint32_t blockPixels = 16;
    PixelOrder order = PixelOrder::CoarseToFine;
    /// Also handed every finished block, after the sink (e.g. a ProgressiveRender).
    RowBlockSink observer;
};

/// The coarsest grid step of PixelOrder::CoarseToFine.
constexpr int kCoarsestStep = 8;

/// Every pixel of a \p width × \p height image once, in \p order.
std::vector<uint32_t> pixelVisitOrder(int width, int height, PixelOrder order);
/// The grid step of the coarse-to-fine level pixel (x, y) belongs to: 8, 4, 2 or 1.
int coarseLevelStep(int x, int y);

struct PrecomputeStats {
    double seconds = 0;          ///< wall-clock time of the whole precompute
    uint64_t primaryRays = 0;    ///< camera rays (sub-samples and pixel centres)
    uint64_t occlusionRays = 0;  ///< visibility rays
    uint64_t hitSamples = 0;     ///< sub-samples that hit the scene
    /// Visibility rays per second of wall-clock time, everything included.
    double raysPerSecond() const { return seconds > 0 ? double(occlusionRays) / seconds : 0.0; }
};

/// Version of the integration scheme; part of every transport key, so that changing how
/// transport is computed invalidates caches of the old one.
constexpr uint32_t kTransportAlgorithmVersion = 1;

/// Identifies the transport a scene produces: its content hash (geometry, materials,
/// camera, transport settings) and kTransportAlgorithmVersion.
uint64_t transportKey(const Scene& scene);

/// Sub-pixel position (pixel units) of sample \p s of pixel (x, y) with \p spp samples per
/// pixel: cell (s mod k, s div k) of a k×k grid (k = √spp), jittered by a hash of the
/// pixel and the sample, so every run and every renderer sees the same positions.
Vec2 subpixelPosition(int x, int y, int s, int spp);

/// Throws envy::Error naming the scene if its camera or transport settings cannot be used
/// (non-positive sizes, a samples-per-pixel count that is not a square).
void validateTransportSettings(const Scene& scene);

/// Offset of visibility-ray origins along the geometric normal, for a scene of \p bounds:
/// large enough to step off the surface, small against any feature of the scene.
float rayOffset(const Bounds& bounds);

/// Computes the transport of every pixel of \p scene (traced with \p tracer, built over the
/// same scene), writing the centre sample of pixel p to \p pixels[p] and handing rows to
/// \p sink. Memory use is a few blocks of rows per thread, whatever the image size.
/// Parallel over blocks (TBB), handed out in visiting order (options.order), so that what
/// is done at any time is close to a prefix of that order. A pixel's row and sample depend
/// on the pixel alone (its sub-pixel positions are hashed from (x, y, s)), never on the
/// order, the block size or the thread that computed it: every order gives the same bytes.
/// \p progress may cancel: envy::Cancelled is thrown and blocks already handed to the sink
/// stay handed.
PrecomputeStats precomputeTransport(const Scene& scene, const RayTracer& tracer,
                                    std::span<PixelSample> pixels, const RowBlockSink& sink,
                                    ProgressFn progress = {}, const PrecomputeOptions& options = {});

/// The whole matrix in memory (float): for tests and small scenes. Its key() is
/// transportKey(scene).
std::unique_ptr<InMemoryTransport> precomputeInMemory(const Scene& scene, ProgressFn progress = {},
                                                      PrecomputeStats* stats = nullptr,
                                                      const PrecomputeOptions& options = {});

}  // namespace envy
