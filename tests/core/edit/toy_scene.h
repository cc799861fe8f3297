#pragma once
// Synthetic transport for the edit tests: tiny "scenes" whose rows are analytic lobes
// (diffuse cosine lobes, Phong lobes around the mirror direction, zeroed shadow regions),
// integrated over light texels by sub-cell quadrature, in an InMemoryTransport. Also
// env maps with a small sun, the exact render B = Σ_j T_j L_j, and the highlight selection
// on the toy sphere that several edit tests start from.
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "core/edit/cube_topology.h"
#include "core/edit/selection.h"
#include "core/edit/strokes.h"
#include "core/envmap/convert.h"
#include "core/envmap/cubemap.h"
#include "core/image/image.h"
#include "core/transport/transport_source.h"

namespace envy::test {

/// Modified Phong: kd/π + ks(e+2)/(2π)·max(0, r·ω)^e, r the mirror of the view direction.
struct ToyMaterial {
    float kd = 0.5f;
    float ks = 0.0f;
    float exponent = 1.0f;
};

/// Visibility of direction ω from a point (true = unblocked).
using Visibility = std::function<bool(const Vec3& point, const Vec3& dir)>;

/// Row of a shading point: Σ over sub×sub sub-cells of each texel of ρ·V·max(0, n·ω)·Ω_cell.
inline void shadeRow(std::span<Rgb> row, int n, const Vec3& p, const Vec3& normal, const Vec3& toViewer,
                     const ToyMaterial& m, const Visibility& vis, int sub = 3) {
    const Vec3 mirror = 2.0f * glm::dot(normal, toViewer) * normal - toViewer;
    const double cell = 2.0 / (double(n) * sub);
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                double sum = 0;
                for (int v = 0; v < sub; ++v)
                    for (int u = 0; u < sub; ++u) {
                        const double a0 = -1 + (double(i) * sub + u) * cell,
                                     b0 = -1 + (double(j) * sub + v) * cell;
                        const Vec3 w = directionOf(Face(f), float(a0 + cell / 2), float(b0 + cell / 2));
                        const float c = glm::dot(normal, w);
                        if (c <= 0) continue;
                        if (vis && !vis(p, w)) continue;
                        double rho = m.kd / kPiD;
                        if (m.ks > 0)
                            rho += m.ks * (m.exponent + 2) / (2 * kPiD) *
                                   std::pow(std::max(0.0f, glm::dot(mirror, w)), m.exponent);
                        sum += rho * c * faceRectSolidAngle(a0, b0, a0 + cell, b0 + cell);
                    }
                row[(size_t(f) * n + j) * n + i] = Rgb(float(sum));
            }
}

/// A unit sphere at the origin seen by an orthographic camera looking down −Z, filling a
/// size×size image (x right = +X, y down = −Y). Pixels off the sphere see the map
/// straight ahead (weight 1 on the texel of the view direction −Z, as transport_source.h
/// says).
inline std::unique_ptr<InMemoryTransport> sphereScene(int size, int lightRes, const ToyMaterial& m,
                                                      int sub = 3) {
    auto t = std::make_unique<InMemoryTransport>(size, size, lightRes, 1234);
    const CubeTopology& topo = CubeTopology::of(lightRes);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const uint32_t p = uint32_t(y * size + x);
            const float px = (x + 0.5f) / size * 2 - 1, py = 1 - (y + 0.5f) / size * 2;
            PixelSample& s = t->pixelMut(p);
            s.viewDir = Vec3(0, 0, -1);
            const float r2 = px * px + py * py;
            if (r2 >= 1) {
                t->row(p)[topo.texelOf(s.viewDir)] = Rgb(1);
                continue;
            }
            s.hit = true;
            s.coverage = 1;
            s.position = Vec3(px, py, std::sqrt(1 - r2));
            s.normal = s.position;
            shadeRow(t->row(p), lightRes, s.position, s.normal, Vec3(0, 0, 1), m, {}, sub);
        }
    return t;
}

/// Pixel (x, y) of sphereScene() whose normal is \p n (n.z > 0).
inline Vec2 spherePixelOf(const Vec3& n, int size) {
    return Vec2((n.x + 1) * 0.5f * size, (1 - n.y) * 0.5f * size);
}

/// A diffuse ground square y = 0, [−1,1]² in x and z, seen from straight above
/// (orthographic, x right = +X, y down = +Z), under a sphere occluder of radius \p r at
/// \p c; visibility is the analytic ray–sphere test. Pixels over the sphere see the
/// ground below it (the occluder itself is not imaged, which keeps the rows simple).
inline std::unique_ptr<InMemoryTransport> groundScene(int size, int lightRes, const Vec3& c, float r,
                                                      float kd = 0.6f, int sub = 2) {
    auto t = std::make_unique<InMemoryTransport>(size, size, lightRes, 5678);
    const Visibility vis = [c, r](const Vec3& p, const Vec3& w) {
        const Vec3 oc = p - c;
        const float b = glm::dot(oc, w), cc = glm::dot(oc, oc) - r * r;
        const float disc = b * b - cc;
        return !(disc > 0 && -b - std::sqrt(disc) > 0);
    };
    ToyMaterial m;
    m.kd = kd;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const uint32_t p = uint32_t(y * size + x);
            PixelSample& s = t->pixelMut(p);
            s.hit = true;
            s.coverage = 1;
            s.viewDir = Vec3(0, -1, 0);
            s.position = Vec3((x + 0.5f) / size * 2 - 1, 0, (y + 0.5f) / size * 2 - 1);
            s.normal = Vec3(0, 1, 0);
            shadeRow(t->row(p), lightRes, s.position, s.normal, Vec3(0, 1, 0), m, vis, sub);
        }
    return t;
}

/// Pixel of groundScene() over ground point (x, 0, z).
inline Vec2 groundPixelOf(float x, float z, int size) {
    return Vec2((x + 1) * 0.5f * size, (z + 1) * 0.5f * size);
}

/// A map of constant \p sky with a disc sun of angular radius \p radiusDeg around \p dir.
inline CubeMap sunMap(int faceRes, const Vec3& dir, float radiusDeg, const Rgb& sun, const Rgb& sky) {
    CubeMap m(faceRes, sky);
    const float cosR = std::cos(radiusDeg * kPi / 180);
    const Vec3 d = glm::normalize(dir);
    for (size_t k = 0; k < m.texelCount(); ++k)
        if (glm::dot(m.direction(k), d) >= cosR) m[k] = sun;
    return m;
}

/// B_p = Σ_j T[p][j]·L_j, L box-filtered to the light resolution.
inline ImageRgb renderToy(const InMemoryTransport& t, const CubeMap& env) {
    const CubeMap l = env.faceRes() == t.lightFaceRes() ? env : downsample(env, t.lightFaceRes());
    ImageRgb img(t.width(), t.height());
    for (uint32_t p = 0; p < t.pixelCount(); ++p) {
        glm::dvec3 sum(0);
        auto row = t.row(p);
        for (size_t j = 0; j < row.size(); ++j) sum += glm::dvec3(row[j]) * glm::dvec3(l[j]);
        img.pixels[p] = Rgb(sum);
    }
    return img;
}

/// Mean of an image over pixels.
inline Rgb meanOver(const ImageRgb& img, std::span<const uint32_t> pixels) {
    glm::dvec3 s(0);
    for (uint32_t p : pixels) s += glm::dvec3(img.pixels[p]);
    return Rgb(s / double(pixels.size()));
}

/// A stroke: one dab (or a polyline) with a radius.
inline Stroke dab(Vec2 at, float radius) { return Stroke{{at}, radius}; }

/// The highlight the edit tests select: a glossy sphere (kd 0.3, ks 0.6, exponent 60; 32²
/// pixels, a 6·8² light) under a 16² map with an 8° sun, the in stroke on the sun's
/// highlight, the out stroke on the sphere's dimmer side, selected with ρ̄ = 0.9.
struct SphereHighlight {
    static constexpr int kImage = 32, kLight = 8, kEdit = 16;
    Vec3 sun = glm::normalize(Vec3(0.3f, 0.4f, 1.0f));
    std::unique_ptr<InMemoryTransport> t;
    CubeMap env;
    StrokeSet strokes;
    Selection sel;
    /// Selected in \p channels; \p strokeSource is the strokes' StrokeSet::source (what a
    /// layer set's context records).
    explicit SphereHighlight(ChannelMode channels = ChannelMode::Rgb, std::string strokeSource = {}) {
        t = sphereScene(kImage, kLight, ToyMaterial{0.3f, 0.6f, 60.0f});
        env = sunMap(kEdit, sun, 8.0f, Rgb(200, 180, 150), Rgb(0.5f, 0.6f, 0.8f));
        strokes.in = {dab(spherePixelOf(glm::normalize(sun + Vec3(0, 0, 1)), kImage), 1.5f)};
        strokes.out = {dab(spherePixelOf(glm::normalize(Vec3(-0.5f, -0.3f, 0.8f)), kImage), 2.5f)};
        strokes.source = std::move(strokeSource);
        SelectOptions o;
        o.meanAlbedo = 0.9f;
        o.channels = channels;
        sel = selectFeature(env, *t, strokes, o);
    }
};

}  // namespace envy::test
