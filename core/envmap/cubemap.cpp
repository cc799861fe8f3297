#include "core/envmap/cubemap.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>

#include "core/util/error.h"

namespace envy {

CubeCoord cubeCoordOf(const Vec3& d) {
    // Same face choice and face-plane axes as Imf::CubeMap::faceAndPixelPosition.
    const float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    if (ax >= ay && ax >= az) {
        if (ax == 0) return {Face::PosX, 0, 0};
        return {d.x > 0 ? Face::PosX : Face::NegX, d.y / ax, d.z / ax};
    }
    if (ay >= az) return {d.y > 0 ? Face::PosY : Face::NegY, d.x / ay, d.z / ay};
    return {d.z > 0 ? Face::PosZ : Face::NegZ, d.x / az, d.y / az};
}

Vec3 directionOf(Face face, float a, float b) {
    Vec3 d;
    switch (face) {
        case Face::PosX: d = Vec3(1, a, b); break;
        case Face::NegX: d = Vec3(-1, a, b); break;
        case Face::PosY: d = Vec3(a, 1, b); break;
        case Face::NegY: d = Vec3(a, -1, b); break;
        case Face::PosZ: d = Vec3(a, b, 1); break;
        default: d = Vec3(a, b, -1); break;
    }
    return glm::normalize(d);
}

double faceRectSolidAngle(double a0, double b0, double a1, double b1) {
    // The solid angle of [0,x]×[0,y] on the plane at unit distance is
    // atan(xy / sqrt(x² + y² + 1)); inclusion–exclusion gives any rectangle.
    auto f = [](double x, double y) { return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0)); };
    return f(a1, b1) - f(a0, b1) - f(a1, b0) + f(a0, b0);
}

const CubeGeometry& CubeGeometry::of(int n) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<CubeGeometry>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[n];
    if (!slot) {
        if (n <= 0) throw Error("cube map face resolution must be positive, got " + std::to_string(n));
        auto g = std::make_unique<CubeGeometry>();
        g->faceRes = n;
        const size_t count = 6 * size_t(n) * size_t(n);
        g->directions.resize(count);
        g->solidAngles.resize(count);
        const double step = 2.0 / n;
        for (int f = 0; f < kFaceCount; ++f)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    const size_t k = (size_t(f) * size_t(n) + size_t(j)) * size_t(n) + size_t(i);
                    const double a0 = -1 + i * step, b0 = -1 + j * step;
                    g->directions[k] = directionOf(Face(f), float(a0 + step / 2), float(b0 + step / 2));
                    g->solidAngles[k] = float(faceRectSolidAngle(a0, b0, a0 + step, b0 + step));
                }
        slot = std::move(g);
    }
    return *slot;
}

CubeMap::CubeMap(int faceRes, Rgb fill) : n_(faceRes) {
    if (faceRes <= 0) throw Error("cube map face resolution must be positive, got " + std::to_string(faceRes));
    geometry_ = &CubeGeometry::of(faceRes);
    texels_.assign(6 * size_t(faceRes) * size_t(faceRes), fill);
}

namespace {
inline int cellOf(float a, int n) {
    return std::clamp(int(std::floor((a + 1.0f) * 0.5f * float(n))), 0, n - 1);
}
}  // namespace

size_t CubeMap::texelIndexOf(const Vec3& dir) const {
    const CubeCoord c = cubeCoordOf(dir);
    return index(c.face, cellOf(c.a, n_), cellOf(c.b, n_));
}

Rgb CubeMap::sampleNearest(const Vec3& dir) const { return texels_[texelIndexOf(dir)]; }

void CubeMap::bilinearTaps(const Vec3& dir, std::array<uint32_t, 4>& taps, std::array<float, 4>& weight) const {
    const CubeCoord c = cubeCoordOf(dir);
    const float fx = (c.a + 1.0f) * 0.5f * float(n_) - 0.5f;
    const float fy = (c.b + 1.0f) * 0.5f * float(n_) - 0.5f;
    const int i0 = int(std::floor(fx)), j0 = int(std::floor(fy));
    const float tx = fx - float(i0), ty = fy - float(j0);
    // A neighbour outside the face is fetched from the adjacent face through the
    // direction of its (virtual) centre, so interpolation is seamless across edges.
    auto texel = [&](int i, int j) -> uint32_t {
        if (i >= 0 && i < n_ && j >= 0 && j < n_) return uint32_t(index(c.face, i, j));
        const float a = (float(i) + 0.5f) * 2.0f / float(n_) - 1.0f;
        const float b = (float(j) + 0.5f) * 2.0f / float(n_) - 1.0f;
        return uint32_t(texelIndexOf(directionOf(c.face, a, b)));
    };
    taps = {texel(i0, j0), texel(i0 + 1, j0), texel(i0, j0 + 1), texel(i0 + 1, j0 + 1)};
    weight = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
}

Rgb CubeMap::sampleBilinear(const Vec3& dir) const {
    std::array<uint32_t, 4> taps;
    std::array<float, 4> weight;
    bilinearTaps(dir, taps, weight);
    return texels_[taps[0]] * weight[0] + texels_[taps[1]] * weight[1] + texels_[taps[2]] * weight[2] +
           texels_[taps[3]] * weight[3];
}

Rgb CubeMap::integral() const {
    const auto& omega = geometry().solidAngles;
    glm::dvec3 sum(0);
    for (size_t k = 0; k < texels_.size(); ++k) sum += glm::dvec3(texels_[k]) * double(omega[k]);
    return Rgb(sum);
}

Rgb CubeMap::mean() const { return integral() / (4.0f * kPi); }

float CubeMap::meanIntensity() const { return average(mean()); }

Vec3 CubeMap::brightestDirection() const {
    size_t best = 0;
    float bestValue = -1;
    for (size_t k = 0; k < texels_.size(); ++k) {
        const float v = luminance(texels_[k]);
        if (v > bestValue) {
            bestValue = v;
            best = k;
        }
    }
    return direction(best);
}

bool CubeMap::hasNonFinite() const {
    return std::any_of(texels_.begin(), texels_.end(), [](const Rgb& c) {
        return !std::isfinite(c.r) || !std::isfinite(c.g) || !std::isfinite(c.b);
    });
}

namespace {
void requireSameSize(const CubeMap& a, const CubeMap& b) {
    if (a.faceRes() != b.faceRes())
        throw Error("cube maps differ in face resolution (" + std::to_string(a.faceRes()) + " vs " +
                    std::to_string(b.faceRes()) + ")");
}
}  // namespace

CubeMap& CubeMap::operator+=(const CubeMap& o) {
    requireSameSize(*this, o);
    for (size_t k = 0; k < texels_.size(); ++k) texels_[k] += o.texels_[k];
    return *this;
}

CubeMap& CubeMap::operator-=(const CubeMap& o) {
    requireSameSize(*this, o);
    for (size_t k = 0; k < texels_.size(); ++k) texels_[k] -= o.texels_[k];
    return *this;
}

CubeMap& CubeMap::operator*=(const Rgb& s) {
    for (Rgb& t : texels_) t *= s;
    return *this;
}

CubeMap operator+(CubeMap a, const CubeMap& b) { return a += b; }
CubeMap operator-(CubeMap a, const CubeMap& b) { return a -= b; }
CubeMap operator*(CubeMap a, const Rgb& s) { return a *= s; }

}  // namespace envy
