#include "core/edit/cube_topology.h"

#include <map>
#include <memory>
#include <mutex>

#include "core/util/error.h"

namespace envy {

namespace {

inline int cellOf(float a, int n) {
    return std::clamp(int(std::floor((a + 1.0f) * 0.5f * float(n))), 0, n - 1);
}

inline uint32_t texelIndex(int n, Face f, int i, int j) {
    return uint32_t((size_t(f) * size_t(n) + size_t(j)) * size_t(n) + size_t(i));
}

/// One table per resolution, built under a lock on first use and never freed (the
/// same pattern as CubeGeometry::of; resolutions in use are few).
template <class T>
const T& tableOf(int faceRes, T* (*make)(int)) {
    static std::mutex mutex;
    static std::map<int, std::unique_ptr<T>> tables;
    std::lock_guard<std::mutex> lock(mutex);
    auto& slot = tables[faceRes];
    if (!slot) {
        if (faceRes <= 0)
            throw Error("cube map face resolution must be positive, got " + std::to_string(faceRes));
        slot.reset(make(faceRes));
    }
    return *slot;
}

}  // namespace

const CubeTopology& CubeTopology::of(int faceRes) {
    return tableOf<CubeTopology>(faceRes, [](int n) { return new CubeTopology(n); });
}

Vec3 CubeTopology::directionAt(Face face, float x, float y) const {
    return directionOf(face, 2.0f * x / float(n_) - 1.0f, 2.0f * y / float(n_) - 1.0f);
}

uint32_t CubeTopology::texelOf(const Vec3& dir) const {
    const CubeCoord c = cubeCoordOf(dir);
    return texelIndex(n_, c.face, cellOf(c.a, n_), cellOf(c.b, n_));
}

uint32_t CubeTopology::acrossEdge(Face f, int i, int j, int di, int dj) const {
    // A point a quarter texel past the edge lies in the adjacent face's edge texel, and
    // its along-edge coordinate moves by less than a quarter texel, so it lands in the
    // texel that shares the edge segment with (i, j).
    return texelOf(directionAt(f, float(i) + 0.5f + 0.75f * float(di), float(j) + 0.5f + 0.75f * float(dj)));
}

CubeTopology::CubeTopology(int n) : n_(n), geometry_(&CubeGeometry::of(n)) {
    const size_t count = 6 * size_t(n) * size_t(n);
    neighbours_.resize(count);
    dx_.resize(count);
    dy_.resize(count);
    dz_.resize(count);
    radius_.resize(count);
    const auto& dirs = CubeGeometry::of(n).directions;
    for (int f = 0; f < kFaceCount; ++f)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const uint32_t k = texelIndex(n, Face(f), i, j);
                auto step = [&](int di, int dj) {
                    const int ii = i + di, jj = j + dj;
                    if (ii >= 0 && ii < n && jj >= 0 && jj < n) return texelIndex(n, Face(f), ii, jj);
                    return acrossEdge(Face(f), i, j, di, dj);
                };
                neighbours_[k] = {step(-1, 0), step(1, 0), step(0, -1), step(0, 1)};
                dx_[k] = dirs[k].x;
                dy_[k] = dirs[k].y;
                dz_[k] = dirs[k].z;
                float r = 0;
                for (int c = 0; c < 4; ++c)
                    r = std::max(r, angleBetween(dirs[k], directionAt(Face(f), float(i + (c & 1)),
                                                                      float(j + (c >> 1)))));
                radius_[k] = r;
            }
}

BilinearTaps CubeTopology::bilinear(const Vec3& dir) const {
    const CubeCoord c = cubeCoordOf(dir);
    const float x = std::clamp((c.a + 1.0f) * 0.5f * float(n_) - 0.5f, -0.5f, float(n_) - 0.5f);
    const float y = std::clamp((c.b + 1.0f) * 0.5f * float(n_) - 0.5f, -0.5f, float(n_) - 0.5f);
    const int i0 = std::min(int(std::floor(x)), n_ - 1), j0 = std::min(int(std::floor(y)), n_ - 1);
    const float fx = x - float(i0), fy = y - float(j0);
    BilinearTaps t;
    float total = 0;
    for (int q = 0; q < 4; ++q) {
        const int i = i0 + (q & 1), j = j0 + (q >> 1);
        const float w = ((q & 1) ? fx : 1 - fx) * ((q >> 1) ? fy : 1 - fy);
        const bool inI = i >= 0 && i < n_, inJ = j >= 0 && j < n_;
        uint32_t k = 0;
        float wk = w;
        if (inI && inJ) {
            k = texelIndex(n_, c.face, i, j);
        } else if (inJ) {  // past a vertical edge: the texel across it
            k = neighbours_[texelIndex(n_, c.face, i < 0 ? 0 : n_ - 1, j)][i < 0 ? 0 : 1];
        } else if (inI) {  // past a horizontal edge
            k = neighbours_[texelIndex(n_, c.face, i, j < 0 ? 0 : n_ - 1)][j < 0 ? 2 : 3];
        } else {  // past a cube corner: three faces meet, there is no fourth texel
            k = texelIndex(n_, c.face, std::clamp(i, 0, n_ - 1), std::clamp(j, 0, n_ - 1));
            wk = 0;
        }
        t.index[q] = k;
        t.weight[q] = wk;
        total += wk;
    }
    for (float& w : t.weight) w /= total;
    return t;
}

Cone faceRectCone(int n, Face face, int i0, int j0, int i1, int j1) {
    auto at = [&](float x, float y) {
        return directionOf(face, 2.0f * x / float(n) - 1.0f, 2.0f * y / float(n) - 1.0f);
    };
    Cone c;
    c.axis = at(0.5f * float(i0 + i1), 0.5f * float(j0 + j1));
    // The projected rectangle is geodesically convex and within 55° of its centre, so
    // its farthest point from the centre is a corner.
    for (int q = 0; q < 4; ++q)
        c.radius =
            std::max(c.radius, angleBetween(c.axis, at(float((q & 1) ? i1 : i0), float((q >> 1) ? j1 : j0))));
    c.radius += 1e-5f;
    return c;
}

Components connectedComponents(int faceRes, std::span<const uint8_t> selected) {
    const CubeTopology& topo = CubeTopology::of(faceRes);
    if (selected.size() != topo.texelCount())
        throw Error("connectedComponents: mask has " + std::to_string(selected.size()) +
                    " texels, expected " + std::to_string(topo.texelCount()));
    Components out;
    out.label.assign(selected.size(), -1);
    std::vector<uint32_t> stack;
    for (uint32_t seed = 0; seed < selected.size(); ++seed) {
        if (!selected[seed] || out.label[seed] >= 0) continue;
        const int32_t id = out.count++;
        out.label[seed] = id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            const uint32_t k = stack.back();
            stack.pop_back();
            for (uint32_t m : topo.neighbours(k))
                if (selected[m] && out.label[m] < 0) {
                    out.label[m] = id;
                    stack.push_back(m);
                }
        }
    }
    return out;
}

const CubeTiles& CubeTiles::of(int faceRes) {
    return tableOf<CubeTiles>(faceRes, [](int n) { return new CubeTiles(n); });
}

CubeTiles::CubeTiles(int n) : n_(n), t_(n % 4 == 0 ? 4 : n % 2 == 0 ? 2 : 1) {
    const int r = n / t_;
    cones_.resize(6 * size_t(r) * size_t(r));
    cosRadius_.resize(cones_.size());
    sinRadius_.resize(cones_.size());
    texels_.resize(cones_.size() * size_t(t_) * size_t(t_));
    for (int f = 0; f < kFaceCount; ++f)
        for (int tj = 0; tj < r; ++tj)
            for (int ti = 0; ti < r; ++ti) {
                const uint32_t tile = texelIndex(r, Face(f), ti, tj);
                cones_[tile] = faceRectCone(n, Face(f), ti * t_, tj * t_, (ti + 1) * t_, (tj + 1) * t_);
                cosRadius_[tile] = std::cos(cones_[tile].radius);
                sinRadius_[tile] = std::sin(cones_[tile].radius);
                for (int v = 0; v < t_; ++v)
                    for (int u = 0; u < t_; ++u)
                        texels_[size_t(tile) * t_ * t_ + size_t(v) * t_ + u] =
                            texelIndex(n, Face(f), ti * t_ + u, tj * t_ + v);
            }
}

void CubeTiles::tilesNear(const Cone& c, float angle, std::vector<uint32_t>& out,
                          std::vector<uint32_t>& stamp, uint32_t generation) const {
    const CubeTopology& topo = tileTopology();
    const size_t first = out.size();
    const uint32_t start = tileOf(c.axis);
    stamp[start] = generation;
    out.push_back(start);
    // Tile m is near when ∠(c, m) ≤ A + r_m, A = r_c + angle, i.e. (for A + r_m < π)
    // c·m ≥ cos(A + r_m) = cos A cos r_m − sin A sin r_m: no trigonometry per test.
    const float a = c.radius + angle;
    const float cosA = std::cos(std::min(a, kPi)), sinA = std::sin(std::min(a, kPi));
    // Breadth-first over tile adjacency: the tiles meeting a cap form one edge-connected
    // set containing the cap's centre tile, so the flood finds them all.
    for (size_t q = first; q < out.size(); ++q)
        for (uint32_t m : topo.neighbours(out[q])) {
            if (stamp[m] == generation) continue;
            stamp[m] = generation;
            const bool near = a + cones_[m].radius >= kPi ||
                              glm::dot(c.axis, cones_[m].axis) >= cosA * cosRadius_[m] - sinA * sinRadius_[m];
            if (near) out.push_back(m);
        }
}

}  // namespace envy
