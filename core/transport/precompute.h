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

#include "core/scene/raytracer.h"
#include "core/scene/scene.h"
#include "core/transport/transport_source.h"

namespace envy {

/// Receives finished rows of consecutive pixels [firstPixel, firstPixel + count), row-major
/// (count·texelCount values). Called from worker threads, concurrently, for disjoint ranges
/// in no particular order.
using RowBlockSink = std::function<void(uint32_t firstPixel, uint32_t count, std::span<const Rgb> rows)>;

struct PrecomputeOptions {
    /// Pixels per sink call, consecutive in pixel order (a strip of a scanline when it
    /// divides the width); also the unit of parallel work.
    uint32_t blockPixels = 16;
};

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
/// Parallel over blocks (TBB). \p progress may cancel: envy::Cancelled is thrown and
/// blocks already handed to the sink stay handed.
PrecomputeStats precomputeTransport(const Scene& scene, const RayTracer& tracer,
                                    std::span<PixelSample> pixels, const RowBlockSink& sink,
                                    ProgressFn progress = {}, const PrecomputeOptions& options = {});

/// The whole matrix in memory (float): for tests and small scenes. Its key() is
/// transportKey(scene).
std::unique_ptr<InMemoryTransport> precomputeInMemory(const Scene& scene, ProgressFn progress = {},
                                                      PrecomputeStats* stats = nullptr);

}  // namespace envy
