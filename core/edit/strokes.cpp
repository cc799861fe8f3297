#include "core/edit/strokes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/scene/json_check.h"
#include "core/util/error.h"
#include "core/util/hash.h"

namespace envy {

namespace {

constexpr const char* kGroups[] = {"in", "out", "reference", "target"};

std::vector<Stroke>& groupOf(StrokeSet& s, const std::string& name) {
    if (name == "in") return s.in;
    if (name == "out") return s.out;
    if (name == "reference") return s.reference;
    return s.target;
}

const std::vector<Stroke>& groupOf(const StrokeSet& s, const std::string& name) {
    return groupOf(const_cast<StrokeSet&>(s), name);
}

Stroke parseStroke(const JsonField& f) {
    f.requireObject({"points", "radius"});
    if (!f.has("points")) f.fail("missing key 'points' (a list of [x, y] pixel positions)");
    const JsonField pts = f["points"];
    pts.requireArray();
    if (pts.value().empty()) pts.fail("a stroke needs at least one point");
    Stroke s;
    s.radius = float(f.number("radius", kDefaultStrokeRadius, 0, 1e6));
    if (!(s.radius > 0)) f["radius"].fail("the brush radius must be positive");
    for (size_t i = 0; i < pts.value().size(); ++i) {
        const JsonField p = pts.at(i);
        if (!p.value().is_array() || p.value().size() != 2)
            p.fail("expected a point [x, y], found " + describeJson(p.value()));
        s.points.emplace_back(float(p.at(0).asNumber()), float(p.at(1).asNumber()));
    }
    return s;
}

/// Squared distance from \p p to segment [a, b].
float segmentDistance2(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float t = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    const Vec2 d = p - (a + t * ab);
    return glm::dot(d, d);
}

std::string formatPoint(const Vec2& p) {
    std::ostringstream s;
    s << "(" << p.x << ", " << p.y << ")";
    return s.str();
}

}  // namespace

StrokeSet strokesFromJson(const nlohmann::json& j, const std::string& where) {
    const JsonField root(j, where);
    root.requireObject({"in", "out", "reference", "target"});
    StrokeSet set;
    set.source = where;
    for (const char* g : kGroups) {
        if (!root.has(g)) continue;
        const JsonField list = root[g];
        list.requireArray();
        for (size_t i = 0; i < list.value().size(); ++i) groupOf(set, g).push_back(parseStroke(list.at(i)));
    }
    return set;
}

StrokeSet parseStrokes(const std::string& text, const std::string& where) {
    // Located syntax errors and number overflows (1e400), as the scene loader's.
    return strokesFromJson(parseJsonText(where, text, "malformed stroke file: "), where);
}

StrokeSet loadStrokes(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "is a folder, not a stroke file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, std::string("cannot open stroke file: ") + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    return parseStrokes(text.str(), path);
}

nlohmann::json strokesToJson(const StrokeSet& set) {
    nlohmann::json j = nlohmann::json::object();
    for (const char* g : kGroups) {
        const auto& strokes = groupOf(set, g);
        if (strokes.empty()) continue;
        nlohmann::json list = nlohmann::json::array();
        for (const Stroke& s : strokes) {
            nlohmann::json pts = nlohmann::json::array();
            for (const Vec2& p : s.points) pts.push_back({p.x, p.y});
            list.push_back({{"points", pts}, {"radius", s.radius}});
        }
        j[g] = list;
    }
    return j;
}

std::vector<uint32_t> rasterizeStrokes(const std::vector<Stroke>& strokes, int width, int height,
                                       const std::string& where) {
    if (strokes.empty()) throw Error(where, "no stroke given (draw at least one)");
    std::vector<uint8_t> covered(size_t(width) * size_t(height), 0);
    for (size_t s = 0; s < strokes.size(); ++s) {
        const Stroke& st = strokes[s];
        const std::string at = where + "/" + std::to_string(s);
        if (st.points.empty()) throw Error(at, "the stroke has no points");
        if (!(st.radius > 0) || !std::isfinite(st.radius))
            throw Error(at, "the brush radius must be positive");
        Vec2 lo(1e30f), hi(-1e30f);
        for (size_t i = 0; i < st.points.size(); ++i) {
            const Vec2& p = st.points[i];
            if (!(p.x >= 0 && p.y >= 0 && p.x <= float(width) && p.y <= float(height)))
                throw Error(at + "/points/" + std::to_string(i),
                            "point " + formatPoint(p) + " lies outside the " + std::to_string(width) + "x" +
                                std::to_string(height) +
                                " image (were the strokes drawn at another resolution?)");
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const float r2 = st.radius * st.radius;
        const int x0 = std::max(0, int(std::floor(lo.x - st.radius))),
                  x1 = std::min(width - 1, int(hi.x + st.radius));
        const int y0 = std::max(0, int(std::floor(lo.y - st.radius))),
                  y1 = std::min(height - 1, int(hi.y + st.radius));
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const Vec2 c(float(x) + 0.5f, float(y) + 0.5f);
                float d2 = 1e30f;
                if (st.points.size() == 1) d2 = glm::dot(c - st.points[0], c - st.points[0]);
                for (size_t i = 0; i + 1 < st.points.size() && d2 > r2; ++i)
                    d2 = std::min(d2, segmentDistance2(c, st.points[i], st.points[i + 1]));
                if (d2 <= r2) covered[size_t(y) * size_t(width) + size_t(x)] = 1;
            }
    }
    std::vector<uint32_t> pixels;
    for (size_t p = 0; p < covered.size(); ++p)
        if (covered[p]) pixels.push_back(uint32_t(p));
    if (pixels.empty())
        throw Error(where, "the strokes cover no pixel centre (use a brush radius of at least 0.5 pixels)");
    return pixels;
}

std::string groupWhere(const StrokeSet& set, const char* group) {
    return (set.source.empty() ? std::string("strokes") : set.source) + ": /" + group;
}

std::vector<uint32_t> rasterizeGroup(const StrokeSet& set, const char* group, int width, int height) {
    return rasterizeStrokes(groupOf(set, group), width, height, groupWhere(set, group));
}

float distanceToStroke(const Stroke& stroke, Vec2 p) {
    if (stroke.points.empty()) return std::numeric_limits<float>::infinity();
    float best = glm::dot(p - stroke.points[0], p - stroke.points[0]);
    for (size_t i = 1; i < stroke.points.size(); ++i)
        best = std::min(best, segmentDistance2(p, stroke.points[i - 1], stroke.points[i]));
    return std::sqrt(best);
}

int strokeAt(const std::vector<Stroke>& strokes, Vec2 p, float tolerance) {
    for (size_t i = strokes.size(); i-- > 0;)  // last drawn first: it is drawn on top
        if (distanceToStroke(strokes[i], p) <= strokes[i].radius + tolerance) return int(i);
    return -1;
}

uint64_t hashStrokes(const StrokeSet& set) {
    Hasher h;
    for (const char* g : kGroups) {
        const auto& strokes = groupOf(set, g);
        h.str(g).pod(uint64_t(strokes.size()));
        for (const Stroke& s : strokes) {
            h.pod(s.radius).pod(uint64_t(s.points.size()));
            for (const Vec2& p : s.points) h.pod(p.x).pod(p.y);
        }
    }
    return h.digest();
}

}  // namespace envy
