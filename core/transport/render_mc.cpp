#include "core/transport/render_mc.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "core/transport/precompute.h"
#include "core/util/error.h"

namespace envy {

namespace {

/// PCG32 (O'Neill 2014): small, fast and good enough for estimators.
class Pcg32 {
public:
    Pcg32(uint64_t seed, uint64_t stream) : inc_((stream << 1u) | 1u) {
        next();
        state_ += seed;
        next();
    }
    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ull + inc_;
        const uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    float uniform() { return float(next() >> 8) * (1.0f / 16777216.0f); }  ///< in [0, 1)

private:
    uint64_t state_ = 0, inc_;
};

/// Orthonormal frame around a unit vector (Duff et al. 2017).
void frame(const Vec3& n, Vec3* t, Vec3* b) {
    const float s = std::copysign(1.0f, n.z);
    const float a = -1.0f / (s + n.z);
    const float c = n.x * n.y * a;
    *t = Vec3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
    *b = Vec3(c, s + n.y * n.y * a, -n.y);
}

/// The map's texels as a piecewise-constant distribution over directions.
class EnvSampler {
public:
    explicit EnvSampler(const CubeMap& map) : map_(map), n_(map.faceRes()) {
        const size_t count = map.texelCount();
        cdf_.resize(count + 1, 0.0);
        prob_.resize(count, 0.0f);
        for (size_t j = 0; j < count; ++j) {
            const Rgb& l = map[j];
            const double w =
                double(std::max({std::abs(l.r), std::abs(l.g), std::abs(l.b)})) * map.solidAngle(j);
            cdf_[j + 1] = cdf_[j] + w;
        }
        total_ = cdf_.back();
        if (total_ > 0)
            for (size_t j = 0; j < count; ++j) prob_[j] = float((cdf_[j + 1] - cdf_[j]) / total_);
        cellArea_ = (2.0f / float(n_)) * (2.0f / float(n_));
    }

    bool usable() const { return total_ > 0; }

    /// A direction and its solid-angle pdf.
    Vec3 sample(Pcg32& rng, float* pdf) const {
        const double u = double(rng.uniform()) * total_;
        size_t j = size_t(std::upper_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
        j = std::clamp<size_t>(j, 1, prob_.size()) - 1;
        while (prob_[j] == 0.0f && j + 1 < prob_.size()) ++j;  // u hit an empty texel's edge
        const int face = int(j / (size_t(n_) * size_t(n_)));
        const size_t rem = j % (size_t(n_) * size_t(n_));
        const float step = 2.0f / float(n_);
        const float a = -1.0f + (float(rem % size_t(n_)) + rng.uniform()) * step;
        const float b = -1.0f + (float(rem / size_t(n_)) + rng.uniform()) * step;
        const Vec3 dir = directionOf(Face(face), a, b);
        *pdf = density(j, a, b);
        return dir;
    }

    float pdf(const Vec3& dir) const {
        const CubeCoord c = cubeCoordOf(dir);
        return density(map_.texelIndexOf(dir), c.a, c.b);
    }

private:
    /// pdf by solid angle: P_j / cell area × dA/dω, with dA/dω = (1 + a² + b²)^{3/2}.
    float density(size_t j, float a, float b) const {
        const float r2 = 1.0f + a * a + b * b;
        return prob_[j] * r2 * std::sqrt(r2) / cellArea_;
    }

    const CubeMap& map_;
    int n_;
    std::vector<double> cdf_;
    std::vector<float> prob_;
    double total_ = 0;
    float cellArea_ = 0;
};

}  // namespace

MonteCarloImage renderMonteCarlo(const Scene& scene, const RayTracer& tracer, const CubeMap& light,
                                 const MonteCarloOptions& options, ProgressFn progress) {
    if (light.empty()) throw Error("renderMonteCarlo", "the light map is empty");
    if (options.samplesPerSubpixel < 1)
        throw Error("renderMonteCarlo", "samples per sub-pixel must be positive, found " +
                                            std::to_string(options.samplesPerSubpixel));
    const Camera& cam = scene.camera;
    const int subpixels =
        options.subpixelSamples > 0 ? options.subpixelSamples : scene.transport.samplesPerPixel;
    if (subpixels < 1) throw Error("renderMonteCarlo", "sub-pixel sample count must be positive");
    const int spp = options.samplesPerSubpixel;
    const EnvSampler env(light);
    const float eps = rayOffset(scene.bounds());

    MonteCarloImage out;
    out.image = ImageRgb(cam.width, cam.height);
    out.standardError = ImageRgb(cam.width, cam.height);
    const uint32_t pixelCount = uint32_t(cam.width) * uint32_t(cam.height);
    ProgressTracker tracker(progress, pixelCount);
    std::atomic<uint64_t> rays{0};

    tbb::parallel_for(uint32_t(0), pixelCount, [&](uint32_t p) {
        const int x = int(p % uint32_t(cam.width)), y = int(p / uint32_t(cam.width));
        uint64_t localRays = 0;
        DVec3 pixelSum(0), pixelVar(0);
        for (int s = 0; s < subpixels; ++s) {
            const Vec2 pos = subpixelPosition(x, y, s, subpixels);
            const Vec3 dir = cam.rayDirection(pos.x, pos.y);
            const Hit hit = tracer.intersect(Ray{cam.eye, dir});
            if (!hit.valid) {
                pixelSum += DVec3(light.sampleNearest(dir));
                continue;
            }
            const Material& m = scene.materials[hit.material];
            const Vec3 ns = hit.shadingNormal, ng = hit.geometricNormal, wo = -dir;
            const Vec3 origin = hit.position + eps * ng;
            const Vec3 mirror = 2.0f * glm::dot(ns, wo) * ns - wo;
            Vec3 mt, mb, nt, nb;
            frame(mirror, &mt, &mb);
            frame(ns, &nt, &nb);
            const float wd = average(m.kd), ws = average(m.ks);
            const float pSpec = wd + ws > 0 ? ws / (wd + ws) : 0.0f;
            const float e = std::max(m.exponent, 0.0f);

            auto brdfPdf = [&](const Vec3& w) {
                const float cd = std::max(0.0f, glm::dot(ns, w)) / kPi;
                const float ca = std::max(0.0f, glm::dot(mirror, w));
                const float cs = ca > 0 ? (e + 1.0f) / (2.0f * kPi) * std::pow(ca, e) : 0.0f;
                return (1.0f - pSpec) * cd + pSpec * cs;
            };
            // f(ω) = L ρ V cos for one direction; zero below either horizon.
            auto integrand = [&](const Vec3& w) -> Rgb {
                const float cs = glm::dot(ns, w);
                if (cs <= 0.0f || glm::dot(ng, w) <= 0.0f) return Rgb(0);
                const Rgb l = light.sampleNearest(w);
                if (l == Rgb(0)) return Rgb(0);
                const Rgb f = m.eval(w, wo, ns) * cs * l;
                if (f == Rgb(0)) return f;
                ++localRays;
                return tracer.occluded(Ray{origin, w}) ? Rgb(0) : f;
            };

            Pcg32 rng(options.seed ^ (uint64_t(p) * 0x9E3779B97F4A7C15ull), uint64_t(s) + 1);
            DVec3 mean(0), m2(0);
            for (int k = 0; k < spp; ++k) {
                Rgb est(0);
                if (env.usable()) {
                    float pl;
                    const Vec3 w = env.sample(rng, &pl);
                    const float pb = brdfPdf(w);
                    if (pl + pb > 0) est += integrand(w) / (pl + pb);
                }
                if (wd + ws > 0) {
                    Vec3 w;
                    const float u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
                    const float phi = 2.0f * kPi * u3;
                    if (u1 < pSpec) {
                        const float ca = std::pow(u2, 1.0f / (e + 1.0f));
                        const float sa = std::sqrt(std::max(0.0f, 1.0f - ca * ca));
                        w = ca * mirror + sa * (std::cos(phi) * mt + std::sin(phi) * mb);
                    } else {
                        const float r = std::sqrt(u2);
                        w = std::sqrt(std::max(0.0f, 1.0f - u2)) * ns +
                            r * (std::cos(phi) * nt + std::sin(phi) * nb);
                    }
                    w = glm::normalize(w);
                    const float pl = env.usable() ? env.pdf(w) : 0.0f;
                    const float pb = brdfPdf(w);
                    if (pl + pb > 0) est += integrand(w) / (pl + pb);
                }
                // Welford's running mean and variance.
                const DVec3 v(est);
                const DVec3 d = v - mean;
                mean += d / double(k + 1);
                m2 += d * (v - mean);
            }
            pixelSum += mean;
            if (spp > 1) pixelVar += m2 / double(spp - 1) / double(spp);
        }
        out.image.pixels[p] = Rgb(pixelSum / double(subpixels));
        out.standardError.pixels[p] = Rgb(glm::sqrt(pixelVar) / double(subpixels));
        rays.fetch_add(localRays, std::memory_order_relaxed);
        if (!tracker.advance()) throw Cancelled();
    });
    tracker.throwIfCancelled();
    out.occlusionRays = rays.load();
    return out;
}

}  // namespace envy
