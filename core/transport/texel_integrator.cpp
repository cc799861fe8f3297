#include "core/transport/texel_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>

#include "core/envmap/cubemap.h"

namespace envy {

namespace {

/// The un-normalised direction of face-plane point (a, b): the table in cubemap.h.
template <class V, class T>
inline V faceDirection(int face, T a, T b) {
    switch (face) {
        case 0:
            return V(1, a, b);
        case 1:
            return V(-1, a, b);
        case 2:
            return V(a, 1, b);
        case 3:
            return V(a, -1, b);
        case 4:
            return V(a, b, 1);
        default:
            return V(a, b, -1);
    }
}

inline bool anyPositive(const Rgb& c) { return c.r > 0.0f || c.g > 0.0f || c.b > 0.0f; }

}  // namespace

DVec3 sphericalPolygonFirstMoment(std::span<const DVec3> v) {
    // Arvo, "Applications of irradiance tensors" (1995): ∫_P ω dω = ½ Σ_i Θ_i û_i, with Θ_i
    // the arc length of edge i and û_i the unit normal of its great-circle plane, for a
    // counter-clockwise polygon. The winding is fixed afterwards: for polygons inside a
    // hemisphere the moment points into the polygon.
    DVec3 w(0), mean(0);
    const size_t n = v.size();
    std::array<DVec3, 8> small;
    std::vector<DVec3> large;
    DVec3* u = small.data();
    if (n > small.size()) {
        large.resize(n);
        u = large.data();
    }
    for (size_t i = 0; i < n; ++i) {
        u[i] = glm::normalize(v[i]);
        mean += u[i];
    }
    for (size_t i = 0; i < n; ++i) {
        const DVec3& a = u[i];
        const DVec3& b = u[(i + 1) % n];
        const DVec3 c = glm::cross(a, b);
        const double len = glm::length(c);
        if (len <= 0.0) continue;
        w += (std::atan2(len, glm::dot(a, b)) / len) * c;
    }
    w *= 0.5;
    return glm::dot(w, mean) < 0.0 ? -w : w;
}

size_t clipToHemisphere(std::span<const DVec3> in, const DVec3& n, std::span<DVec3> out) {
    size_t m = 0;
    const size_t count = in.size();
    for (size_t i = 0; i < count; ++i) {
        const DVec3& p = in[i];
        const DVec3& q = in[(i + 1) % count];
        const double dp = glm::dot(n, p), dq = glm::dot(n, q);
        if (dp >= 0.0) out[m++] = p;
        // The plane passes through the origin, so the crossing of the chord p→q is the
        // direction where the great-circle arc crosses the horizon.
        if ((dp > 0.0 && dq < 0.0) || (dp < 0.0 && dq > 0.0)) out[m++] = p + (dp / (dp - dq)) * (q - p);
    }
    return m;
}

const TexelTables& TexelTables::of(int n) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<TexelTables>> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = cache[n];
    if (slot) return *slot;

    const CubeGeometry& geo = CubeGeometry::of(n);  // validates n
    auto t = std::make_unique<TexelTables>();
    t->faceRes = n;
    const size_t count = geo.directions.size();
    t->centres = geo.directions;
    t->solidAngles = geo.solidAngles;
    t->corners.resize(count);
    t->centreX.resize(count);
    t->centreY.resize(count);
    t->centreZ.resize(count);
    for (size_t k = 0; k < count; ++k) {
        t->centreX[k] = t->centres[k].x;
        t->centreY[k] = t->centres[k].y;
        t->centreZ[k] = t->centres[k].z;
    }
    t->sinRadius.resize(count);
    t->cosRadius.resize(count);
    t->firstMoments.resize(count);
    t->sideAngles.resize(count);
    const double step = 2.0 / n;
    for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const size_t k = (size_t(f) * size_t(n) + size_t(j)) * size_t(n) + size_t(i);
                const double a0 = -1 + i * step, b0 = -1 + j * step, a1 = a0 + step, b1 = b0 + step;
                const std::array<DVec3, 4> c = {
                    faceDirection<DVec3>(f, a0, b0), faceDirection<DVec3>(f, a1, b0),
                    faceDirection<DVec3>(f, a1, b1), faceDirection<DVec3>(f, a0, b1)};
                double minCos = 1.0;
                const DVec3 centre = glm::normalize(faceDirection<DVec3>(f, a0 + step / 2, b0 + step / 2));
                for (int q = 0; q < 4; ++q) {
                    const DVec3 u = glm::normalize(c[size_t(q)]);
                    t->corners[k][size_t(q)] = Vec3(u);
                    minCos = std::min(minCos, glm::dot(u, centre));
                }
                // A hair of slack so that the float pre-tests in integrate() stay
                // conservative; exact corner tests follow for texels near a horizon.
                const double radius = std::acos(std::clamp(minCos, -1.0, 1.0)) * (1 + 1e-5) + 1e-6;
                t->cosRadius[k] = float(std::cos(radius));
                t->sinRadius[k] = float(std::sin(radius));
                t->firstMoments[k] = Vec3(sphericalPolygonFirstMoment(c));
                t->sideAngles[k] = std::sqrt(t->solidAngles[k]);
            }
    slot = std::move(t);
    return *slot;
}

TexelIntegrator::TexelIntegrator(int lightFaceRes) : tables_(TexelTables::of(lightFaceRes)) {}

float TexelIntegrator::specularIntegral(uint32_t texel, int k, const ShadingPoint& p, const Vec3& mirror,
                                        bool clipped) const {
    const float e = std::max(p.material.exponent, 0.0f);
    const float norm = (e + 2.0f) / (2.0f * kPi);  // Material::eval's lobe normalisation
    const Vec3& ns = p.shadingNormal;
    if (k == 1 && !clipped) {
        const Vec3& w = tables_.centres[texel];
        const float ca = glm::dot(mirror, w), cs = glm::dot(ns, w);
        if (ca <= 0.0f || cs <= 0.0f) return 0.0f;
        return tables_.solidAngles[texel] * norm * std::pow(ca, e) * cs;
    }
    // Composite 2-point Gauss–Legendre over k/2 × k/2 face-plane sub-cells (k×k nodes):
    // fourth order, so a lobe tail that falls steeply across a texel is still integrated to
    // a fraction of a percent, where the midpoint rule would need several times the nodes.
    // A node's solid angle is the texel's exact one apportioned by the cube's area density
    // dω/dA = (1+a²+b²)^(−3/2) at the node: exact in sum, fourth order per node.
    const int n = tables_.faceRes;
    const int face = int(texel / (uint32_t(n) * uint32_t(n)));
    const uint32_t rem = texel % (uint32_t(n) * uint32_t(n));
    const int tj = int(rem / uint32_t(n)), ti = int(rem % uint32_t(n));
    const float step = 2.0f / float(n);
    std::array<float, kMaxSubdivision> off{};  // node offsets from the texel's low edge
    const int cells = std::max(1, k / 2);
    const float g = 0.5f / std::sqrt(3.0f), h = step / float(cells);
    for (int c = 0; c < cells; ++c) {
        off[size_t(2 * c)] = (float(c) + 0.5f - g) * h;
        off[size_t(2 * c + 1)] = (float(c) + 0.5f + g) * h;
    }
    const float a0 = -1.0f + float(ti) * step, b0 = -1.0f + float(tj) * step;
    double weighted = 0.0, density = 0.0;
    for (int v = 0; v < k; ++v) {
        const float b = b0 + off[size_t(v)];
        for (int u = 0; u < k; ++u) {
            const float a = a0 + off[size_t(u)];
            const float inv = 1.0f / std::sqrt(1.0f + a * a + b * b);
            const float dens = inv * inv * inv;
            density += dens;
            const Vec3 w = faceDirection<Vec3>(face, a, b) * inv;
            const float cs = glm::dot(ns, w);
            if (cs <= 0.0f) continue;
            if (clipped && glm::dot(p.geometricNormal, w) <= 0.0f) continue;
            const float ca = glm::dot(mirror, w);
            if (ca <= 0.0f) continue;
            weighted += double(dens * std::pow(ca, e) * cs);
        }
    }
    return float(double(tables_.solidAngles[texel]) * double(norm) * weighted / density);
}

void TexelIntegrator::integrate(const ShadingPoint& p, std::vector<TexelTerm>& out) {
    const Material& m = p.material;
    const bool hasDiffuse = anyPositive(m.kd);
    const bool hasSpecular = anyPositive(m.ks);
    if (!hasDiffuse && !hasSpecular) return;
    const Vec3& ns = p.shadingNormal;
    const Vec3& ng = p.geometricNormal;
    // Mirror direction of ω_o about n_s, as Material::eval.
    const Vec3 mirror = 2.0f * glm::dot(ns, p.toViewer) * ns - p.toViewer;
    const float e = std::max(m.exponent, 0.0f);
    // The lobe max(0, cos α)ᵉ drops below kLobeCutoff of its peak at α_cut; a texel can
    // hold lobe energy only if its centre is within α_cut + its radius of the mirror.
    double cosCut = 0.0;
    if (e > 0.0f) cosCut = std::pow(kLobeCutoff, 1.0 / double(e));
    const float cc = float(cosCut), sc = float(std::sqrt(std::max(0.0, 1.0 - cosCut * cosCut)));
    const float sqrtE = std::sqrt(e);

    const TexelTables& t = tables_;
    const size_t count = t.texelCount();
    const bool flat = glm::dot(ns, ng) >= 1.0f - 1e-7f;  // flat shading: n_s = n_g
    // Classify every texel against both horizons first, in a loop the compiler vectorises
    // (structure-of-arrays centres): 0 wholly below one (T_j = 0, no ray), 1 wholly above
    // both, 2 near a horizon.
    classes_.resize(count);
    {
        const float *x = t.centreX.data(), *y = t.centreY.data(), *z = t.centreZ.data();
        const float* r = t.sinRadius.data();
        uint8_t* cls = classes_.data();
        const float gx = ng.x, gy = ng.y, gz = ng.z, sx = ns.x, sy = ns.y, sz = ns.z;
        // GCC vector extensions: eight texels at a time on any target.
        using V8 = float __attribute__((vector_size(32)));
        using I8 = int32_t __attribute__((vector_size(32)));
        size_t j = 0;
        for (; j + 8 <= count; j += 8) {
            V8 vx, vy, vz, vr;
            std::memcpy(&vx, x + j, sizeof vx);
            std::memcpy(&vy, y + j, sizeof vy);
            std::memcpy(&vz, z + j, sizeof vz);
            std::memcpy(&vr, r + j, sizeof vr);
            const V8 dg = gx * vx + gy * vy + gz * vz;
            const V8 ds = sx * vx + sy * vy + sz * vz;
            const I8 below = (dg <= -vr) | (ds <= -vr);  // lanes −1 (true) or 0
            const I8 above = (dg >= vr) & (ds >= vr);
            const I8 c = (2 + above) & ~below;  // 0, 1 or 2 as above
            for (int k = 0; k < 8; ++k) cls[j + size_t(k)] = uint8_t(c[k]);
        }
        for (; j < count; ++j) {
            const float dg = gx * x[j] + gy * y[j] + gz * z[j];
            const float ds = sx * x[j] + sy * y[j] + sz * z[j];
            const bool below = (dg <= -r[j]) | (ds <= -r[j]);
            const bool above = (dg >= r[j]) & (ds >= r[j]);
            cls[j] = below ? 0 : (above ? 1 : 2);
        }
    }
    std::array<DVec3, 6> polyA, polyB;
    for (size_t j = 0; j < count; ++j) {
        const uint8_t cls = classes_[j];
        if (cls == 0) continue;
        const Vec3& c = t.centres[j];
        const float sR = t.sinRadius[j];
        bool aboveG = cls == 1, aboveS = cls == 1;
        if (cls == 2) {
            aboveG = glm::dot(ng, c) >= sR;
            aboveS = glm::dot(ns, c) >= sR;
        }
        // Near a horizon decide exactly from the corners: the texel is a convex spherical
        // quadrilateral, so it is above (below) a plane iff its four corners are.
        const auto& corners = t.corners[j];
        auto side = [&corners](const Vec3& nrm, bool* above) {
            int pos = 0, neg = 0;
            for (const Vec3& q : corners) {
                const float d = glm::dot(nrm, q);
                pos += d > 0.0f;
                neg += d < 0.0f;
            }
            *above = neg == 0;
            return pos > 0;  // false: nothing strictly above
        };
        if (!aboveG && !side(ng, &aboveG)) continue;
        if (flat)
            aboveS = aboveG;  // one horizon: clip once
        else if (!aboveS && !side(ns, &aboveS))
            continue;
        const bool clipped = !(aboveG && aboveS);

        TexelTerm term;
        term.texel = uint32_t(j);
        term.direction = c;
        if (!clipped) {
            term.diffuse = std::max(0.0f, glm::dot(ns, t.firstMoments[j])) * (1.0f / kPi);
        } else {
            // Exact: clip the texel to both hemispheres and integrate the cosine in closed
            // form; trace visibility towards the clipped part's centroid, which lies inside it.
            DVec3* poly = polyA.data();
            DVec3* spare = polyB.data();
            for (size_t q = 0; q < 4; ++q) poly[q] = DVec3(corners[q]);
            size_t nv = 4;
            auto clip = [&](const Vec3& nrm) {
                nv = clipToHemisphere(std::span<const DVec3>(poly, nv), DVec3(nrm),
                                      std::span<DVec3>(spare, 6));
                std::swap(poly, spare);
            };
            if (!aboveG) clip(ng);
            if (!aboveS && !flat && nv >= 3) clip(ns);
            if (nv < 3) continue;
            const DVec3 w = sphericalPolygonFirstMoment(std::span<const DVec3>(poly, nv));
            const double len = glm::length(w);
            // Slivers (a corner or an edge on the horizon) hold nothing measurable.
            if (!(len > 1e-9 * double(t.solidAngles[j]))) continue;
            term.direction = Vec3(w / len);
            term.diffuse = float(std::max(0.0, glm::dot(DVec3(ns), w)) / kPiD);
        }
        if (hasSpecular) {
            const float cosReach = cc * t.cosRadius[j] - sc * sR;  // cos(α_cut + radius)
            const float rc = glm::dot(mirror, c);
            if (rc >= cosReach) {
                const double side = t.sideAngles[j];
                int k =
                    int(std::ceil(side * std::max(kSubcellsPerSigma * double(sqrtE), 1.0 / kMaxNodeSpacing)));
                if (k > 1) k += k & 1;  // composite 2-point Gauss–Legendre: even counts
                const bool kinked = clipped || std::abs(rc) < sR;  // a horizon or the lobe's edge
                k = std::clamp(k, kinked ? kHorizonSubdivision : 1, kMaxSubdivision);
                term.specular = specularIntegral(uint32_t(j), k, p, mirror, clipped);
            }
        }
        if ((hasDiffuse && term.diffuse > 0.0f) || term.specular > 0.0f) out.push_back(term);
    }
}

void TexelIntegrator::accumulateUnoccluded(const ShadingPoint& point, float weight, std::span<Rgb> row) {
    scratch_.clear();
    integrate(point, scratch_);
    for (const TexelTerm& t : scratch_)
        row[t.texel] += weight * (point.material.kd * t.diffuse + point.material.ks * t.specular);
}

}  // namespace envy
