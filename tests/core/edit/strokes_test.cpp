// Stroke files and rasterisation: structure, coverage, and the errors users get.
#include "core/edit/strokes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/util/error.h"

namespace envy {
namespace {

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(Strokes, ParsesAllGroupsAndDefaults) {
    const StrokeSet s = parseStrokes(R"({"in": [{"points": [[1, 2], [3.5, 4]], "radius": 2}],
                                         "out": [{"points": [[10, 10]]}],
                                         "reference": [{"points": [[5, 5]], "radius": 1}],
                                         "target": [{"points": [[6, 6]], "radius": 1}]})",
                                     "s.json");
    ASSERT_EQ(s.in.size(), 1u);
    EXPECT_EQ(s.in[0].points.size(), 2u);
    EXPECT_FLOAT_EQ(s.in[0].points[1].x, 3.5f);
    EXPECT_FLOAT_EQ(s.in[0].radius, 2.0f);
    EXPECT_FLOAT_EQ(s.out[0].radius, kDefaultStrokeRadius);
    EXPECT_EQ(s.reference.size(), 1u);
    EXPECT_EQ(s.target.size(), 1u);
    EXPECT_EQ(s.source, "s.json");
    // Round trip.
    const StrokeSet back = strokesFromJson(strokesToJson(s));
    EXPECT_EQ(hashStrokes(back), hashStrokes(s));
}

TEST(Strokes, MalformedJsonSaysLineAndColumn) {
    const std::string msg =
        errorOf([] { parseStrokes("{\"in\": [\n  {\"points\": [[1, 2]],}\n]}", "bad.json"); });
    EXPECT_NE(msg.find("bad.json:2:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("malformed stroke file"), std::string::npos) << msg;
}

// Issue 12: a number overflow printed nlohmann's "[json.exception.out_of_range.406]" with no
// place, and a folder given as the stroke file said "syntax error".
TEST(Strokes, NumberOverflowsAndFoldersAreLocatedErrors) {
    EXPECT_EQ(errorOf([] { parseStrokes("{\"in\": [\n  {\"points\": [[1, 2e999]]}\n]}", "big.json"); }),
              "big.json:2:19: malformed stroke file: the number 2e999 is beyond the range of a double (±1.8e308)");
    const std::string dir = std::filesystem::temp_directory_path().string();
    EXPECT_EQ(errorOf([&] { loadStrokes(dir); }), dir + ": is a folder, not a stroke file");
}

TEST(Strokes, StructuralErrorsNameTheJsonPath) {
    EXPECT_NE(errorOf([] {
                  parseStrokes(R"({"inn": []})", "f");
              }).find("f: /inn: unknown key (did you mean 'in'?)"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  parseStrokes(R"({"in": [{"points": [[1, 2], [3]]}]})", "f");
              }).find("f: /in/0/points/1: expected a point [x, y]"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  parseStrokes(R"({"in": [{"points": []}]})", "f");
              }).find("/in/0/points: a stroke needs"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  parseStrokes(R"({"in": [{"points": [[1, 1]], "radius": 0}]})", "f");
              }).find("/in/0/radius"),
              std::string::npos);
    EXPECT_NE(errorOf([] {
                  parseStrokes(R"({"in": [{"points": [["a", 1]]}]})", "f");
              }).find("/in/0/points/0/0: expected a number"),
              std::string::npos);
    EXPECT_NE(errorOf([] { parseStrokes(R"([1, 2])", "f"); }).find("expected an object"), std::string::npos);
}

TEST(Strokes, DiscCoversPixelsWithinTheRadius) {
    const std::vector<Stroke> s{{{Vec2(10.5f, 20.5f)}, 3.0f}};
    const auto px = rasterizeStrokes(s, 64, 64, "t");
    // Pixel centres (x+½, y+½) within 3 of (10.5, 20.5): the lattice points of a radius-3 disc.
    size_t expected = 0;
    for (int dy = -3; dy <= 3; ++dy)
        for (int dx = -3; dx <= 3; ++dx) expected += dx * dx + dy * dy <= 9;
    EXPECT_EQ(px.size(), expected);
    for (uint32_t p : px) {
        const float x = float(p % 64) + 0.5f - 10.5f, y = float(p / 64) + 0.5f - 20.5f;
        EXPECT_LE(x * x + y * y, 9.0f);
    }
    EXPECT_TRUE(std::is_sorted(px.begin(), px.end()));
}

TEST(Strokes, PolylineCoversItsSegments) {
    const std::vector<Stroke> s{{{Vec2(2, 2), Vec2(30, 2), Vec2(30, 20)}, 1.0f}};
    const auto px = rasterizeStrokes(s, 40, 40, "t");
    // Every pixel centre along both segments is covered, nothing far from them is.
    for (int x = 2; x < 30; ++x)
        EXPECT_TRUE(std::binary_search(px.begin(), px.end(), uint32_t(1 * 40 + x))) << x;
    for (int y = 2; y < 20; ++y)
        EXPECT_TRUE(std::binary_search(px.begin(), px.end(), uint32_t(y * 40 + 29))) << y;
    EXPECT_FALSE(std::binary_search(px.begin(), px.end(), uint32_t(10 * 40 + 15)));
}

TEST(Strokes, BadStrokesGetClearErrors) {
    StrokeSet set;
    set.source = "strokes.json";
    EXPECT_NE(errorOf([&] { rasterizeGroup(set, "in", 32, 32); }).find("strokes.json: /in: no stroke given"),
              std::string::npos);
    set.in.push_back({{Vec2(40, 3)}, 2.0f});
    const std::string outside = errorOf([&] { rasterizeGroup(set, "in", 32, 32); });
    EXPECT_NE(outside.find("strokes.json: /in/0/points/0: point (40, 3) lies outside the 32x32 image"),
              std::string::npos)
        << outside;
    set.in[0] = {{}, 2.0f};
    EXPECT_NE(errorOf([&] { rasterizeGroup(set, "in", 32, 32); }).find("/in/0: the stroke has no points"),
              std::string::npos);
    set.in[0] = {{Vec2(3.0f, 3.0f)}, 0.2f};  // a pixel corner, tiny brush: no centre inside
    EXPECT_NE(errorOf([&] { rasterizeGroup(set, "in", 32, 32); }).find("cover no pixel"), std::string::npos);
}

}  // namespace
}  // namespace envy

namespace envy {
namespace {

TEST(Strokes, DistanceToAStrokeIsToItsNearestSegment) {
    const Stroke line{{{0, 0}, {10, 0}, {10, 10}}, 2.0f};
    EXPECT_FLOAT_EQ(distanceToStroke(line, {5, 3}), 3.0f);     // above the first segment
    EXPECT_FLOAT_EQ(distanceToStroke(line, {13, 5}), 3.0f);    // beside the second
    EXPECT_FLOAT_EQ(distanceToStroke(line, {-3, -4}), 5.0f);   // past the first end: to the point
    const Stroke dab{{{4, 4}}, 1.0f};
    EXPECT_FLOAT_EQ(distanceToStroke(dab, {7, 8}), 5.0f);
    EXPECT_TRUE(std::isinf(distanceToStroke(Stroke{}, {0, 0})));
}

TEST(Strokes, StrokeAtFindsTheTopmostStrokeWithinItsRadius) {
    const std::vector<Stroke> strokes = {Stroke{{{0, 0}, {20, 0}}, 3.0f}, Stroke{{{10, 2}}, 2.0f}, Stroke{{{40, 40}}, 1.0f}};
    EXPECT_EQ(strokeAt(strokes, {5, 2.5f}), 0);
    EXPECT_EQ(strokeAt(strokes, {10, 2}), 1);   // under both: the later one is on top
    EXPECT_EQ(strokeAt(strokes, {5, 3.5f}), -1);
    EXPECT_EQ(strokeAt(strokes, {5, 3.5f}, 1.0f), 0);  // the tolerance grows every radius
    EXPECT_EQ(strokeAt(strokes, {41, 40}), 2);          // exactly on the rim counts
    EXPECT_EQ(strokeAt({}, {0, 0}), -1);
}

}  // namespace
}  // namespace envy
