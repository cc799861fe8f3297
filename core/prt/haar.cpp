#include "core/prt/haar.h"

#include <string>
#include <vector>

#include "core/util/error.h"

namespace envy::haar {

namespace {

void check(size_t size, int n, size_t faces) {
    if (!isPowerOfTwo(n))
        throw Error("haar", "face resolution " + std::to_string(n) + " is not a power of two");
    if (size != faces * size_t(n) * size_t(n))
        throw Error("haar", "expected " + std::to_string(faces * size_t(n) * size_t(n)) + " values for " +
                                std::to_string(faces) + " face(s) of " + std::to_string(n) + "², got " +
                                std::to_string(size));
}

// One scratch buffer per thread: compression calls this once per pixel row, from TBB workers.
template <class T>
std::vector<T>& scratch(size_t size) {
    thread_local std::vector<T> buf;
    if (buf.size() < size) buf.resize(size);
    return buf;
}

template <class T>
void forwardImpl(T* f, int n) {
    if (n == 1) return;
    std::vector<T>& tmp = scratch<T>(size_t(n) * size_t(n));
    for (int s = n; s >= 2; s /= 2) {
        const int h = s / 2;
        for (int y = 0; y < h; ++y) {
            const T* r0 = f + size_t(2 * y) * n;
            const T* r1 = r0 + n;
            T* avg = tmp.data() + size_t(y) * n;
            T* low = tmp.data() + size_t(y + h) * n;
            for (int x = 0; x < h; ++x) {
                const T a = r0[2 * x], b = r0[2 * x + 1], c = r1[2 * x], d = r1[2 * x + 1];
                avg[x] = (a + b + c + d) * 0.5f;
                avg[x + h] = (a - b + c - d) * 0.5f;
                low[x] = (a + b - c - d) * 0.5f;
                low[x + h] = (a - b - c + d) * 0.5f;
            }
        }
        for (int y = 0; y < s; ++y)
            for (int x = 0; x < s; ++x) f[size_t(y) * n + x] = tmp[size_t(y) * n + x];
    }
}

template <class T>
void inverseImpl(T* f, int n) {
    if (n == 1) return;
    std::vector<T>& tmp = scratch<T>(size_t(n) * size_t(n));
    for (int s = 2; s <= n; s *= 2) {
        const int h = s / 2;
        for (int y = 0; y < h; ++y) {
            const T* top = f + size_t(y) * n;
            const T* bot = f + size_t(y + h) * n;
            T* r0 = tmp.data() + size_t(2 * y) * n;
            T* r1 = r0 + n;
            for (int x = 0; x < h; ++x) {
                const T A = top[x], H = top[x + h], V = bot[x], D = bot[x + h];
                r0[2 * x] = (A + H + V + D) * 0.5f;
                r0[2 * x + 1] = (A - H + V - D) * 0.5f;
                r1[2 * x] = (A + H - V - D) * 0.5f;
                r1[2 * x + 1] = (A - H - V + D) * 0.5f;
            }
        }
        for (int y = 0; y < s; ++y)
            for (int x = 0; x < s; ++x) f[size_t(y) * n + x] = tmp[size_t(y) * n + x];
    }
}

template <class T>
void cube(std::span<T> c, int n, bool fwd) {
    check(c.size(), n, 6);
    const size_t face = size_t(n) * size_t(n);
    for (size_t f = 0; f < 6; ++f)
        fwd ? forwardImpl(c.data() + f * face, n) : inverseImpl(c.data() + f * face, n);
}

}  // namespace

void forward(std::span<float> face, int n) { check(face.size(), n, 1), forwardImpl(face.data(), n); }
void forward(std::span<Rgb> face, int n) { check(face.size(), n, 1), forwardImpl(face.data(), n); }
void inverse(std::span<float> face, int n) { check(face.size(), n, 1), inverseImpl(face.data(), n); }
void inverse(std::span<Rgb> face, int n) { check(face.size(), n, 1), inverseImpl(face.data(), n); }
void forwardCube(std::span<float> c, int n) { cube(c, n, true); }
void forwardCube(std::span<Rgb> c, int n) { cube(c, n, true); }
void inverseCube(std::span<float> c, int n) { cube(c, n, false); }
void inverseCube(std::span<Rgb> c, int n) { cube(c, n, false); }

int supportSide(int i, int j, int n) {
    int m = i > j ? i : j;
    if (m == 0) return n;
    // Details of level size s sit at max(i, j) ∈ [s/2, s); their blocks are N/(s/2) wide.
    int h = 1;
    while (h * 2 <= m) h *= 2;
    return n / h;
}

}  // namespace envy::haar
