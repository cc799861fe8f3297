// Our PLY reader (core/scene/mesh_ply.cpp): ASCII and binary files built here byte by byte,
// and the malformed files that crashed VTK's reader (issue 12), each with its located error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "core/scene/scene_loader.h"
#include "core/util/error.h"
#include "test_util.h"

namespace envy {
namespace {

using test::TempDir;

const char* kHeader =
    "ply\nformat ascii 1.0\n"
    "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

/// readMesh()'s error for \p bytes written as \p name, less the scratch folder ("" if none).
std::string plyError(const TempDir& dir, const std::string& bytes, const std::string& name = "bad.ply") {
    const std::string p = dir.write(name, bytes);
    try {
        readMesh(p);
    } catch (const Error& e) {
        const std::string m = e.what();
        return m.rfind(p, 0) == 0 ? m.substr(p.size()) : "unexpected: " + m;
    }
    return "";
}

/// Appends \p v to \p out in little or big endian.
template <class T>
void put(std::string& out, T v, bool bigEndian) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

/// A binary PLY of a unit square as one quad plus a triangle (5 vertices with normals,
/// 2 faces), the faces carrying a colour property to skip.
std::string binaryPly(bool bigEndian) {
    std::string s = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\ncomment made by the test\n"
                    "element vertex 5\nproperty float x\nproperty float y\nproperty double z\n"
                    "property float nx\nproperty float ny\nproperty float nz\n"
                    "element face 2\nproperty list uchar uint vertex_indices\nproperty uchar red\n"
                    "end_header\n";
    const float xy[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}};
    for (const auto& v : xy) {
        put(s, v[0], bigEndian);
        put(s, v[1], bigEndian);
        put(s, 0.0, bigEndian);
        for (float n : {0.0f, 0.0f, 1.0f}) put(s, n, bigEndian);
    }
    put(s, uint8_t(4), bigEndian);
    for (uint32_t i : {0u, 1u, 2u, 3u}) put(s, i, bigEndian);
    put(s, uint8_t(255), bigEndian);
    put(s, uint8_t(3), bigEndian);
    for (uint32_t i : {1u, 4u, 2u}) put(s, i, bigEndian);
    put(s, uint8_t(7), bigEndian);
    return s;
}

TEST(Ply, ReadsBinaryLittleAndBigEndian) {
    TempDir dir;
    for (bool big : {false, true}) {
        const MeshData m = readMesh(dir.write(big ? "be.ply" : "le.ply", binaryPly(big)));
        ASSERT_EQ(m.positions.size(), 5u);
        EXPECT_EQ(m.positions[2], Vec3(1, 1, 0));
        EXPECT_EQ(m.positions[4], Vec3(2, 0, 0));
        ASSERT_EQ(m.triangles.size(), 3u);
        EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
        EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
        EXPECT_EQ(m.triangles[2], glm::uvec3(1, 4, 2));
    }
}

TEST(Ply, ReadsAsciiWithNormalsOtherElementsAndCrlf) {
    TempDir dir;
    const MeshData m = readMesh(dir.write(
        "n.ply",
        "ply\r\nformat ascii 1.0\r\nobj_info x\r\n"
        "element vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
        "property float nx\r\nproperty float ny\r\nproperty float nz\r\n"
        "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\n"
        "element face 1\r\nproperty list uint8 int32 vertex_index\r\nend_header\r\n"
        "0 0 0 0 0 1\r\n+1 0 0 0 0 1\r\n0 1.5e0 -0 0 0 1\r\n\r\n0 1\r\n3 0 1 2\r\n"));
    ASSERT_EQ(m.positions.size(), 3u);
    EXPECT_EQ(m.positions[1], Vec3(1, 0, 0));
    EXPECT_EQ(m.positions[2], Vec3(0, 1.5f, 0));
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
}

TEST(Ply, MalformedFilesThatCrashedVtkGiveLocatedErrors) {
    TempDir dir;
    const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    auto with = [&](std::string from, std::string to) {
        std::string h = kHeader;
        h.replace(h.find(from), from.size(), to);
        return h;
    };
    // A garbage vertex count.
    EXPECT_EQ(plyError(dir, with("vertex 3", "vertex 3x") + body),
              ":3: element 'vertex': count '3x' is not a number of elements (0 to 2147483648)");
    EXPECT_EQ(plyError(dir, with("vertex 3", "vertex 4000000000") + body),
              ":3: element 'vertex': count '4000000000' is not a number of elements (0 to 2147483648)");
    EXPECT_EQ(plyError(dir, with("vertex 3", "vertex 2000000000") + body),
              ":3: element 'vertex' claims 2000000000 elements of at least 6 bytes each, but only 26 bytes follow "
              "the header: the file is truncated or the count is wrong");
    // A vertex with only x: in the header, and in the data.
    EXPECT_EQ(plyError(dir, with("property float y\nproperty float z\n", "") + body),
              ":3: element 'vertex' has no property 'y'");
    EXPECT_EQ(plyError(dir, std::string(kHeader) + "0 0 0\n1\n0 1 0\n3 0 1 2\n"),
              ":11: vertex 1: expected property 'y', found the end of the line");
    // A face list longer than its data.
    EXPECT_EQ(plyError(dir, std::string(kHeader) + "0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"),
              ":13: face 0: expected item 3 of list 'vertex_indices', found the end of the line");
    EXPECT_EQ(plyError(dir, std::string(kHeader) + "0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n"),
              ":13: face 0: expected item 3 of list 'vertex_indices', found the end of the line");
    // Truncated ASCII: in a line, after blank lines, right after the header.
    EXPECT_EQ(plyError(dir, std::string(kHeader) + "0 0 0\n1 0 0\n0 1 0\n3 0 1"),
              ":13: face 0: expected item 2 of list 'vertex_indices', found the end of the line");
    EXPECT_EQ(plyError(dir, std::string(kHeader) + "0 0 0\n1 0 0\n\n\n\n\n\n\n\n"),
              ":18: expected 3 'vertex' elements, found 2 (end of file)");
    EXPECT_EQ(plyError(dir, std::string(kHeader)), ":3: element 'vertex' claims 3 elements of at least 6 bytes each, "
                                                   "but only 0 bytes follow the header: the file is truncated or "
                                                   "the count is wrong");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 1.0\nelement vertex 3\n"),
              ":3: the header has no 'end_header' line (end of file)");
    // Truncated binary: inside a vertex, inside a face's list.
    const std::string bin = binaryPly(false);
    const size_t headerSize = bin.find("end_header\n") + 11;
    EXPECT_EQ(plyError(dir, bin.substr(0, headerSize + 30)),
              ":4: element 'vertex' claims 5 elements of at least 28 bytes each, but only 30 bytes follow the "
              "header: the file is truncated or the count is wrong");
    const size_t faces = headerSize + 5 * 28;
    EXPECT_EQ(plyError(dir, bin.substr(0, faces + 10)),
              ": byte offset " + std::to_string(faces + 9) + ": face 0: the file ends inside item 2 of list "
              "'vertex_indices' (1 of 4 bytes)");
    // The last face's list claims more items than the file has.
    std::string longList = bin;
    longList[faces + 18] = char(200);
    EXPECT_EQ(plyError(dir, longList),
              ": byte offset " + std::to_string(bin.size() - 1) + ": face 1: the file ends inside item 3 of list "
              "'vertex_indices' (1 of 4 bytes)");
}

TEST(Ply, BadValuesAndHeadersGiveLocatedErrors) {
    TempDir dir;
    EXPECT_EQ(plyError(dir, ""), ":0: empty file: expected a 'ply' header (end of file)");
    EXPECT_EQ(plyError(dir, "this is not a ply file\n"),
              ":1: expected 'ply' as the first line, found 'this is not a ply file'");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 2.0\nend_header\n"), ":2: unsupported PLY version '2.0' (1.0 is read)");
    EXPECT_EQ(plyError(dir, "ply\nformat utf8 1.0\nend_header\n"),
              ":2: unknown PLY format 'utf8' (ascii, binary_little_endian and binary_big_endian are read)");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 1.0\nproperty float x\n"), ":3: 'property' before any 'element' line");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n"),
              ":4: unknown property type 'quad'");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n"),
              ":4: a list's count type must be an integer type, found 'float'");
    EXPECT_EQ(plyError(dir, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n0 0 0\n"),
              ": no 'face' element in the header: a PLY point cloud has no surface to render");
    const std::string h = kHeader;
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 1e39\n0 1 0\n3 0 1 2\n"),
              ":11: vertex 1: coordinate 'z' is not a finite single-precision number");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
              ":11: vertex 1: coordinate 'z' is not a finite single-precision number");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n"), ":11: vertex 1: property 'z' is not a number: 'x'");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n"),
              ":11: vertex 1: more values than the header's properties, found '7'");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), ":13: face 0: vertex index 3 out of range (0..2)");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"),
              ":13: face 0: vertex index -1 out of range (0..2)");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"), ":13: face 0: 2 vertices (at least 3 needed)");
    EXPECT_EQ(plyError(dir, h + "0 0 0\n1 0 0\n0 1 0\n256 0 1 2\n"),
              ":13: face 0: the length of list 'vertex_indices' must be an integer from 0 to 255, found '256'");
}

}  // namespace
}  // namespace envy
