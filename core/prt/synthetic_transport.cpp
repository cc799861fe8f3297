#include "core/prt/synthetic_transport.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <string>

#include "core/envmap/cubemap.h"
#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy {

namespace {

struct Phong {
    Rgb kd;
    float ks;
    float exponent;
};

constexpr float kFloorY = -1.0f;

Phong materialOf(const PixelSample& s) {
    if (s.material == 0) return {Rgb(0.50f, 0.35f, 0.25f), 0.30f, 40.0f};
    // Floor checker of 0.5-unit squares.
    const int cx = int(std::floor(s.position.x * 2.0f)), cz = int(std::floor(s.position.z * 2.0f));
    const float kd = ((cx + cz) & 1) ? 0.45f : 0.25f;
    return {Rgb(kd, kd, kd * 1.05f), 0.08f, 12.0f};
}

}  // namespace

SyntheticTransport::SyntheticTransport(int width, int height, int lightFaceRes)
    : w_(width), h_(height), n_(lightFaceRes) {
    if (width <= 0 || height <= 0 || lightFaceRes <= 0)
        throw Error("synthetic transport", "sizes must be positive, got " + std::to_string(width) + "×" +
                                               std::to_string(height) + " pixels, light face " +
                                               std::to_string(lightFaceRes));
    key_ = Hasher().str("envy.prt.synthetic.v1").pod(width).pod(height).pod(lightFaceRes).digest();
    // Orthographic camera 30° above the horizon, looking at the sphere's centre.
    const float el = 30.0f * kPi / 180.0f;
    viewDir_ = Vec3(0, -std::sin(el), -std::cos(el));
    const Vec3 right(1, 0, 0);
    const Vec3 up = glm::normalize(glm::cross(right, viewDir_));
    const Vec3 eye = -viewDir_ * 5.0f;
    const float half = 1.7f;  // image-plane half size (world units)
    pixels_.resize(pixelCount());
    for (int y = 0; y < h_; ++y)
        for (int x = 0; x < w_; ++x) {
            const float u = ((x + 0.5f) / w_ * 2 - 1) * half * float(w_) / float(h_);
            const float v = (1 - (y + 0.5f) / h_ * 2) * half;
            const Vec3 o = eye + u * right + v * up;
            PixelSample& s = pixels_[size_t(y) * w_ + x];
            s.hit = true;
            s.coverage = 1;
            s.viewDir = viewDir_;
            // Unit sphere at the origin: |o + t·d|² = 1.
            const float b = glm::dot(o, viewDir_);
            const float disc = b * b - (glm::dot(o, o) - 1);
            if (disc >= 0) {
                s.position = o + (-b - std::sqrt(disc)) * viewDir_;
                s.normal = glm::normalize(s.position);
                s.material = 0;
            } else {
                s.position = o + ((kFloorY - o.y) / viewDir_.y) * viewDir_;
                s.normal = Vec3(0, 1, 0);
                s.material = 1;
            }
        }
}

void SyntheticTransport::readRow(uint32_t p, std::span<Rgb> out) const {
    if (out.size() != texelCount())
        throw Error("synthetic transport", "row buffer of " + std::to_string(out.size()) + " for " +
                                               std::to_string(texelCount()) + " texels");
    const CubeGeometry& g = CubeGeometry::of(n_);
    const PixelSample& s = pixels_[p];
    const Phong m = materialOf(s);
    const Vec3 n = s.normal;
    const Vec3 wo = -viewDir_;
    const Vec3 mirror = 2 * glm::dot(n, wo) * n - wo;
    const Rgb diffuse = m.kd * (1 / kPi);
    const float norm = m.ks * (m.exponent + 2) / (2 * kPi);
    // cosⁿα below 1e-7 of its peak is dropped, which skips pow() for most directions.
    const float cosCut = std::exp(std::log(1e-7f) / m.exponent);
    // Floor points: the sphere (centre 0, radius 1) hides the cone around the direction to it.
    Vec3 toSphere(0);
    float coneCos = 2;
    if (s.material == 1) {
        const float d = glm::length(s.position);
        toSphere = -s.position / d;
        coneCos = std::sqrt(std::max(0.0f, 1 - 1 / (d * d)));
    }
    for (size_t j = 0; j < out.size(); ++j) {
        const Vec3& w = g.directions[j];
        const float cosN = glm::dot(n, w);
        if (cosN <= 0 || (s.material == 0 && w.y < 0) || glm::dot(w, toSphere) > coneCos) {
            out[j] = Rgb(0);
            continue;
        }
        const float cosA = glm::dot(mirror, w);
        const float spec = cosA > cosCut ? norm * std::pow(cosA, m.exponent) : 0.0f;
        out[j] = (diffuse + Rgb(spec)) * (cosN * g.solidAngles[j]);
    }
}

void SyntheticTransport::forEachBlock(
    const std::function<void(uint32_t, uint32_t, std::span<const Rgb>)>& visit, ProgressFn progress) const {
    const uint32_t block = 64;
    const uint32_t total = uint32_t(pixelCount());
    const size_t texels = texelCount();
    std::vector<Rgb> rows(size_t(block) * texels);
    for (uint32_t first = 0; first < total; first += block) {
        const uint32_t count = std::min(block, total - first);
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count, 1), [&](const auto& r) {
            for (uint32_t q = r.begin(); q < r.end(); ++q)
                readRow(first + q, std::span<Rgb>(rows).subspan(size_t(q) * texels, texels));
        });
        visit(first, count, std::span<const Rgb>(rows).first(size_t(count) * texels));
        if (progress && !progress(double(first + count) / total)) throw Cancelled();
    }
}

}  // namespace envy
