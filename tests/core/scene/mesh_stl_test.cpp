// Our STL reader (core/scene/mesh_stl.cpp): binary files built here byte by byte, ASCII
// ones inline, and the header that claimed 2³¹ triangles (std::bad_alloc in VTK's reader).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <cstring>

#include "core/scene/scene_loader.h"
#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

std::string stlError(const TempDir& dir, const std::string& bytes) {
    const std::string p = dir.write("bad.stl", bytes);
    try {
        readMesh(p);
    } catch (const Error& e) {
        const std::string m = e.what();
        return m.rfind(p, 0) == 0 ? m.substr(p.size()) : "unexpected: " + m;
    }
    return "";
}

void putU32(std::string& s, uint32_t v) {
    for (int i = 0; i < 4; ++i) s += char((v >> (8 * i)) & 0xff);
}
void putF32(std::string& s, float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    putU32(s, u);
}

/// A binary STL whose 80-byte comment starts with "solid" (as many writers' do), of the
/// given facets; \p claimed overrides the triangle count in the header.
std::string binaryStl(const std::vector<std::array<Vec3, 3>>& facets, std::optional<uint32_t> claimed = {}) {
    std::string s = "solid binary, despite its first word";
    s.resize(80, ' ');
    putU32(s, claimed.value_or(uint32_t(facets.size())));
    for (const auto& f : facets) {
        for (int a = 0; a < 3; ++a) putF32(s, a == 2 ? 1.0f : 0.0f);
        for (const Vec3& c : f)
            for (int a = 0; a < 3; ++a) putF32(s, c[a]);
        s += std::string(2, '\0');
    }
    return s;
}

const std::vector<std::array<Vec3, 3>> kSquareAndTriangle = {
    {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0)},
    {Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)},
    {Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(-0.0f, 1, 0) + Vec3(1, 0, 0)},
};

TEST(Stl, ReadsBinaryAndMergesSharedCorners) {
    TempDir dir;
    const MeshData m = readMesh(dir.write("b.stl", binaryStl(kSquareAndTriangle)));
    ASSERT_EQ(m.positions.size(), 5u);
    ASSERT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(m.triangles[2], glm::uvec3(1, 4, 2));
    EXPECT_EQ(m.positions[4], Vec3(2, 0, 0));
}

TEST(Stl, ClaimedCountIsCheckedAgainstTheFileLength) {
    TempDir dir;
    // 2³¹ triangles claimed by a 234-byte file.
    EXPECT_EQ(stlError(dir, binaryStl(kSquareAndTriangle, 1u << 31)),
              ": byte offset 80: the binary STL header claims 2147483648 triangles (107374182484 bytes), but the "
              "file has 234 bytes: truncated or not an STL file");
    // One facet cut off.
    std::string cut = binaryStl(kSquareAndTriangle);
    cut.resize(cut.size() - 10);
    EXPECT_EQ(stlError(dir, "x" + cut.substr(1)),
              ": byte offset 80: the binary STL header claims 3 triangles (234 bytes), but the file has 224 bytes: "
              "truncated or not an STL file");
    EXPECT_EQ(stlError(dir, "abc"),
              ": not an STL file: 3 bytes, too short for a binary STL header (84) and no ASCII 'solid' line");
    // A corner beyond float range.
    auto inf = kSquareAndTriangle;
    inf[1][2].y = std::numeric_limits<float>::infinity();
    EXPECT_EQ(stlError(dir, binaryStl(inf)), ": byte offset 174: facet 1: a corner coordinate is not finite");
}

TEST(Stl, AsciiErrorsNameTheLine) {
    TempDir dir;
    EXPECT_EQ(stlError(dir, "solid s\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0\n"),
              ":6: expected a vertex coordinate (end of file)");
    EXPECT_EQ(stlError(dir, "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 1e39\n"),
              ":5: expected a vertex coordinate as a finite single-precision number, found '1e39'");
    EXPECT_EQ(stlError(dir, "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"),
              ":6: facet 0: 2 vertices (at least 3 needed)");
    EXPECT_EQ(stlError(dir, "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 0 0\n"
                            "endloop\nendfacet\nendsolid s\n"),
              ": no facets with area read");
    EXPECT_EQ(stlError(dir, "solid s\nfacets\n"), ":2: expected 'facet' or 'endsolid', found 'facets'");
}

}  // namespace
}  // namespace envy
