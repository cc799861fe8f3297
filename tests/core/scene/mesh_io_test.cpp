// Mesh readers: our OFF parser on inline files (and its errors), every format's round trip,
// the sample meshes' counts.
#include <gtest/gtest.h>

#include "core/scene/scene_loader.h"
#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

/// The message readMesh() throws for \p path, or "" if it does not.
std::string meshError(const std::string& path) {
    try {
        readMesh(path);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(Off, ReadsPolygonsWithCommentsAndFanTriangulates) {
    TempDir dir;
    const std::string p = dir.write("quad.off",
                                    "# a unit square and a triangle\n"
                                    "OFF\n"
                                    "\n"
                                    "5 2 0   # counts\n"
                                    "0 0 0\n"
                                    "1 0 0\n"
                                    "  1 1 0\n"
                                    "# between vertices\n"
                                    "0 1 0\n"
                                    "0.5 2.5e-1 -1.0E+0\n"
                                    "4 0 1 2 3\n"
                                    "3 1 2 4 255 0 0   # face colour is ignored\n");
    const MeshData m = readMesh(p);
    ASSERT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.positions[4], Vec3(0.5f, 0.25f, -1.0f));
    ASSERT_EQ(m.triangles.size(), 3u);
    EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(m.triangles[2], glm::uvec3(1, 2, 4));
}

TEST(Off, AcceptsCountsOnTheHeaderLineAndColouredVertices) {
    TempDir dir;
    const MeshData a = readMesh(dir.write("a.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
    EXPECT_EQ(a.triangles.size(), 1u);
    const MeshData c = readMesh(
        dir.write("c.off", "COFF\n3 1 0\n0 0 0 192 192 192 255\n1 0 0 1 2 3 4\n0 1 0 0 0 0 0\n3 2 1 0\n"));
    ASSERT_EQ(c.positions.size(), 3u);
    EXPECT_EQ(c.positions[1], Vec3(1, 0, 0));
    EXPECT_EQ(c.triangles[0], glm::uvec3(2, 1, 0));
    // CRLF line ends, as files from Windows tools have.
    const MeshData w = readMesh(dir.write("w.off", "OFF\r\n3 1 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2\r\n"));
    EXPECT_EQ(w.triangles.size(), 1u);
}

TEST(Off, ErrorsNameFileAndLine) {
    TempDir dir;
    auto err = [&](const std::string& text) {
        const std::string p = dir.write("bad.off", text);
        std::string e = meshError(p);
        // Tests compare the part after the file name.
        return e.rfind(p, 0) == 0 ? e.substr(p.size()) : "unexpected: " + e;
    };
    EXPECT_EQ(err(""), ":0: empty file: expected an 'OFF' header (end of file)");
    EXPECT_EQ(err("PLY\n"), ":1: expected an 'OFF' header, found 'PLY'");
    EXPECT_EQ(err("4OFF\n"), ":1: unsupported OFF variant '4OFF' (OFF, COFF, NOFF and CNOFF are read)");
    EXPECT_EQ(err("OFF BINARY\n"), ":1: binary OFF is not supported");
    EXPECT_EQ(err("OFF\n# c\nthree 1 0\n"), ":3: expected vertex, face and edge counts, found 'three 1 0'");
    EXPECT_EQ(err("OFF\n0 1 0\n"), ":2: vertex count 0 out of range");
    EXPECT_EQ(err("OFF\n900000000 1 0\n0 0 0\n"), ":3: expected 900000000 vertices, found 1 (end of file)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n"), ":4: expected 3 vertices, found 2 (end of file)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"),
              ":4: vertex 1: expected three coordinates, found '1 0'");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"),
              ":4: vertex 1: expected three coordinates, found '1 0 x'");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
              ":4: vertex 1: coordinates must be finite, found '1 0 nan'");
    EXPECT_EQ(err("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
              ":6: expected 2 faces, found 1 (end of file)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n\n3 0 1 3\n"),
              ":7: face 0: vertex index 3 out of range (0..2)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
              ":6: face 0: vertex index -1 out of range (0..2)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), ":6: face 0: 2 vertices (at least 3 needed)");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
              ":6: face 0: expected 4 vertex indices, found '4 0 1 2'");
    EXPECT_EQ(err("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"),
              ":6: face 0: expected 3 vertex indices, found '3 0 1.5 2'");
}

TEST(MeshIo, MissingUnknownAndUnreadableFiles) {
    TempDir dir;
    const std::string missing = dir.file("nope.off");
    EXPECT_EQ(meshError(missing), missing + ": mesh file not found");
    const std::string txt = dir.write("mesh.txt", "hello");
    EXPECT_EQ(meshError(txt), txt + ": unknown mesh format '.txt' (.off, .ply, .obj and .stl are read)");
    EXPECT_EQ(meshError(dir.path().string()), dir.path().string() + ": is a directory, not a mesh file");
    EXPECT_EQ(meshError("/dev/zero"), "/dev/zero: is not a regular file, not a mesh file");
    const std::string junk = dir.write("junk.ply", "this is not a ply file\n");
    const std::string e = meshError(junk);
    EXPECT_EQ(e, junk + ":1: expected 'ply' as the first line, found 'this is not a ply file'");
}

/// A unit square (two triangles as one quad) and a triangle, 5 vertices, per format.
void expectSquareAndTriangle(const MeshData& m, size_t vertices) {
    ASSERT_EQ(m.positions.size(), vertices);
    ASSERT_EQ(m.triangles.size(), 3u);
    double area = 0;
    for (const auto& t : m.triangles)
        area += 0.5 * glm::length(glm::cross(m.positions[t.y] - m.positions[t.x],
                                             m.positions[t.z] - m.positions[t.x]));
    // Square of area 1, triangle (1,0,0) (1,1,0) (2,0,0) of area ½.
    EXPECT_NEAR(area, 1.5, 1e-6);
    for (const auto& t : m.triangles) {
        const Vec3 n = glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
        EXPECT_GT(n.z, 0.0f) << "winding kept";
    }
}

TEST(MeshIo, PlyRoundTrip) {
    TempDir dir;
    const std::string p = dir.write("m.ply",
                                    "ply\nformat ascii 1.0\ncomment by hand\n"
                                    "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
                                    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 0 0\n"
                                    "4 0 1 2 3\n3 1 4 2\n");
    expectSquareAndTriangle(readMesh(p), 5);
}

TEST(MeshIo, ObjRoundTrip) {
    TempDir dir;
    const std::string p = dir.write("m.obj",
                                    "# by hand\no thing\n"
                                    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                                    "f 1 2 3 4\nf 2 5 3\n");
    expectSquareAndTriangle(readMesh(p), 5);
}

TEST(MeshIo, StlRoundTripMergesVertices) {
    TempDir dir;
    auto facet = [](const char* a, const char* b, const char* c) {
        return std::string("facet normal 0 0 1\n outer loop\n  vertex ") + a + "\n  vertex " + b +
               "\n  vertex " + c + "\n endloop\nendfacet\n";
    };
    const std::string p = dir.write("m.STL", "solid hand\n" + facet("0 0 0", "1 0 0", "1 1 0") +
                                                 facet("0 0 0", "1 1 0", "0 1 0") +
                                                 facet("1 0 0", "2 0 0", "1 1 0") + "endsolid hand\n");
    // STL repeats each corner per facet; the reader merges them back to 5.
    expectSquareAndTriangle(readMesh(p), 5);
}

TEST(MeshIo, SampleMeshesHaveTheirPublishedCounts) {
    struct Expect {
        const char* name;
        size_t vertices, faces;
    };
    const Expect all[] = {{"bunny00.off", 37706, 75408},
                          {"armadillo.off", 26002, 52000},
                          {"ChineseDragon-10kv.off", 10000, 19994},
                          {"elephant.off", 2775, 5558},
                          {"cow.off", 2904, 5804},
                          {"lion-head.off", 8356, 16674}};
    if (test::sampleMesh("bunny00.off").empty())
        GTEST_SKIP() << "sample meshes not installed (scripts/fetch-samples.sh)";
    for (const Expect& e : all) {
        const std::string p = test::sampleMesh(e.name);
        ASSERT_FALSE(p.empty()) << e.name;
        const MeshData m = readMesh(p);
        EXPECT_EQ(m.positions.size(), e.vertices) << e.name;
        EXPECT_EQ(m.triangles.size(), e.faces) << e.name;
    }
}

}  // namespace
}  // namespace envy
