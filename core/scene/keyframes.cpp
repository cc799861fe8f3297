#include "core/scene/keyframes.h"

#include <algorithm>
#include <string>

#include "core/util/error.h"

namespace envy {

std::string_view keyInterpName(KeyInterp i) {
    switch (i) {
        case KeyInterp::Linear:
            return "linear";
        case KeyInterp::Smooth:
            return "smooth";
        case KeyInterp::Step:
            return "step";
    }
    return "?";
}

std::optional<KeyInterp> parseKeyInterp(std::string_view name) {
    if (name == "linear") return KeyInterp::Linear;
    if (name == "smooth") return KeyInterp::Smooth;
    if (name == "step") return KeyInterp::Step;
    return std::nullopt;
}

VecCurve::VecCurve(std::vector<VecKey> keys) : keys_(std::move(keys)) {
    if (keys_.empty()) throw Error("a keyframed value needs at least one key");
    for (size_t i = 1; i < keys_.size(); ++i)
        if (keys_[i].frame <= keys_[i - 1].frame)
            throw Error("keys must be in increasing frame order (frame " + std::to_string(keys_[i].frame) +
                        " after frame " + std::to_string(keys_[i - 1].frame) + ")");
}

namespace {

/// Cubic Hermite between (0, v0) and (1, v1); the tangents m0, m1 are per frame, so they
/// are scaled by the segment's length dt in frames.
double hermite(double s, double dt, double v0, double m0, double v1, double m1) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * dt * m0 + (-2 * s3 + 3 * s2) * v1 +
           (s3 - s2) * dt * m1;
}

}  // namespace

glm::dvec3 VecCurve::at(double frame) const {
    const std::vector<VecKey>& k = keys_;
    // Values hold outside the keys, as in every animation package.
    if (frame <= k.front().frame) return k.front().value;
    if (frame >= k.back().frame) return k.back().value;
    // Segment i: k[i].frame <= frame < k[i+1].frame.
    const size_t i = size_t(std::upper_bound(k.begin(), k.end(), frame,
                                             [](double f, const VecKey& key) { return f < key.frame; }) -
                            k.begin()) -
                     1;
    const VecKey& a = k[i];
    const VecKey& b = k[i + 1];
    if (a.interp == KeyInterp::Step) return a.value;
    const double dt = double(b.frame - a.frame);
    const double s = (frame - double(a.frame)) / dt;
    if (a.interp == KeyInterp::Linear) return a.value + s * (b.value - a.value);
    // Smooth: Catmull-Rom tangents at interior keys, zero at the ends (see the header).
    auto tangent = [&](size_t j, int c) {
        if (j == 0 || j + 1 >= k.size()) return 0.0;
        return (k[j + 1].value[c] - k[j - 1].value[c]) / double(k[j + 1].frame - k[j - 1].frame);
    };
    glm::dvec3 out;
    for (int c = 0; c < 3; ++c)
        out[c] = hermite(s, dt, a.value[c], tangent(i, c), b.value[c], tangent(i + 1, c));
    return out;
}

bool VecCurve::isConstant() const {
    for (const VecKey& key : keys_)
        if (key.value != keys_.front().value) return false;
    return true;
}

}  // namespace envy
