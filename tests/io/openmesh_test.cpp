// PLY and OFF through OpenMesh: vertex and face order survive, and a face OpenMesh cannot
// add is an error naming it, never a silently dropped or re-wired face.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::io {
namespace {

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    ASSERT_TRUE(out.good()) << path;
}

/// A square split into a quad and two triangles, vertices deliberately not in face order:
///   3---2---4      faces: quad (0 1 2 3), triangle (1 5 4), triangle (1 4 2)
///   |   | / |
///   0---1---5
const std::vector<glm::vec3> kPositions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0},
                                           {0, 1, 0}, {2, 1, 0}, {2, 0, 0}};
const std::vector<uint32_t> kFaceSizes = {4, 3, 3};
const std::vector<uint32_t> kFaceVertices = {0, 1, 2, 3, 1, 5, 4, 1, 4, 2};

void expect_square(const Cage& cage) {
    EXPECT_EQ(cage.positions, kPositions);
    EXPECT_EQ(cage.face_sizes, kFaceSizes);
    EXPECT_EQ(cage.face_vertices, kFaceVertices);
    EXPECT_FALSE(cage.has_uvs());
    EXPECT_TRUE(cage.tags.empty());
}

const char* kSquareOff =
    "OFF\n"
    "6 3 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 1 0\n2 0 0\n"
    "4 0 1 2 3\n"
    "3 1 5 4\n"
    "3 1 4 2\n";

const char* kSquarePlyHeader =
    "ply\n"
    "format ascii 1.0\n"
    "comment made by hand\n"
    "element vertex 6\n"
    "property float x\nproperty float y\nproperty float z\n"
    "element face 3\n"
    "property list uchar int vertex_indices\n"
    "end_header\n";

std::string square_ply_ascii() {
    return std::string(kSquarePlyHeader) +
           "0 0 0\n1 0 0\n1 1 0\n0 1 0\n2 1 0\n2 0 0\n"
           "4 0 1 2 3\n3 1 5 4\n3 1 4 2\n";
}

std::string square_ply_binary() {
    std::string text =
        "ply\n"
        "format binary_little_endian 1.0\n"
        "element vertex 6\n"
        "property float x\nproperty float y\nproperty float z\n"
        "element face 3\n"
        "property list uchar int vertex_indices\n"
        "end_header\n";
    auto put = [&text](const void* data, size_t size) {
        text.append(static_cast<const char*>(data), size);  // this machine is little-endian
    };
    for (const auto& p : kPositions) put(&p[0], 3 * sizeof(float));
    size_t corner = 0;
    for (const uint32_t size : kFaceSizes) {
        const uint8_t n = uint8_t(size);
        put(&n, 1);
        for (uint32_t k = 0; k < size; ++k, ++corner) {
            const int32_t v = int32_t(kFaceVertices[corner]);
            put(&v, sizeof v);
        }
    }
    return text;
}

Error read_error(const std::string& path) {
    try {
        (void)read_openmesh(path);
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << path << " was accepted";
    return Error(ErrorCode::invalid_argument, "");
}

TEST(OpenMeshReader, AsciiOffKeepsOrder) {
    const std::string dir = testing::scratch_dir("OpenMeshReader.AsciiOff");
    write_text(dir + "/square.off", kSquareOff);
    const Cage cage = read_openmesh(dir + "/square.off");
    expect_square(cage);
    EXPECT_EQ(cage.name, dir + "/square.off");
}

TEST(OpenMeshReader, AsciiPlyKeepsOrder) {
    const std::string dir = testing::scratch_dir("OpenMeshReader.AsciiPly");
    write_text(dir + "/square.ply", square_ply_ascii());
    expect_square(read_openmesh(dir + "/square.ply"));
}

TEST(OpenMeshReader, BinaryPlyKeepsOrder) {
    const std::string dir = testing::scratch_dir("OpenMeshReader.BinaryPly");
    write_text(dir + "/square.ply", square_ply_binary());
    expect_square(read_openmesh(dir + "/square.ply"));
}

TEST(OpenMeshReader, NonManifoldEdgeIsAnErrorNamingTheFace) {
    // Faces 0, 1 and 2 all use edge 0-1 (face 2 is consistently oriented with face 0's
    // neighbour, so only the third face on the edge is at fault). OpenMesh's own importer
    // would re-add face 2 on duplicated vertices.
    const std::string dir = testing::scratch_dir("OpenMeshReader.NonManifold");
    const std::string body =
        "0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
        "3 0 1 2\n"
        "3 1 0 3\n"
        "3 0 1 4\n";
    write_text(dir + "/fan.off", "OFF\n5 3 0\n" + body);
    write_text(dir + "/fan.ply",
               "ply\nformat ascii 1.0\nelement vertex 5\n"
               "property float x\nproperty float y\nproperty float z\n"
               "element face 3\nproperty list uchar int vertex_indices\nend_header\n" +
                   body);
    for (const char* name : {"/fan.off", "/fan.ply"}) {
        const Error e = read_error(dir + name);
        SCOPED_TRACE(e.what());
        EXPECT_EQ(e.code(), ErrorCode::invalid_topology);
        const std::string message = e.what();
        EXPECT_NE(message.find(dir + name), std::string::npos);
        EXPECT_NE(message.find("face 2 (vertices 0 1 4)"), std::string::npos);
        EXPECT_NE(message.find("non-manifold"), std::string::npos);
    }
}

TEST(OpenMeshReader, FacesOpenMeshWouldDropAreErrors) {
    const std::string dir = testing::scratch_dir("OpenMeshReader.Dropped");
    write_text(dir + "/repeat.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 1\n");
    Error e = read_error(dir + "/repeat.off");
    EXPECT_EQ(e.code(), ErrorCode::invalid_topology) << e.what();
    EXPECT_NE(std::string(e.what()).find("face 1 (vertices 0 1 1) repeats vertex 1"),
              std::string::npos)
        << e.what();

    write_text(dir + "/index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    e = read_error(dir + "/index.off");
    EXPECT_EQ(e.code(), ErrorCode::parse) << e.what();
    EXPECT_NE(std::string(e.what()).find("face 0 references vertex 7"), std::string::npos)
        << e.what();

    write_text(dir + "/two.ply",
               "ply\nformat ascii 1.0\nelement vertex 3\n"
               "property float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
               "0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
    e = read_error(dir + "/two.ply");
    EXPECT_EQ(e.code(), ErrorCode::parse) << e.what();
    EXPECT_NE(std::string(e.what()).find("face 0 has 2 corners"), std::string::npos) << e.what();
}

TEST(OpenMeshReader, TruncatedFilesAreParseErrorsNotMadeUpFaces) {
    // OpenMesh's readers repeat the last values they read past the end of the file.
    const std::string dir = testing::scratch_dir("OpenMeshReader.Truncated");
    const std::string off = kSquareOff;
    const std::string ascii = square_ply_ascii();
    const std::string binary = square_ply_binary();
    write_text(dir + "/short.off", off.substr(0, off.rfind("3 1 4 2")));
    write_text(dir + "/short_ascii.ply", ascii.substr(0, ascii.size() - 4));
    write_text(dir + "/short_binary.ply", binary.substr(0, binary.size() - 9));
    for (const char* name : {"/short.off", "/short_ascii.ply", "/short_binary.ply"}) {
        const Error e = read_error(dir + name);
        EXPECT_EQ(e.code(), ErrorCode::parse) << e.what();
        EXPECT_NE(std::string(e.what()).find(dir + name + ": the file ends early"),
                  std::string::npos)
            << e.what();
    }
    write_text(dir + "/garbage.ply", "ply\nthis is not a header\n");
    EXPECT_EQ(read_error(dir + "/garbage.ply").code(), ErrorCode::parse);
}

TEST(OpenMeshReader, OffCommentsAreRefusedNotMisread) {
    // OpenMesh's OFF reader would read this as an empty mesh and report success.
    const std::string dir = testing::scratch_dir("OpenMeshReader.OffComments");
    write_text(dir + "/commented.off",
               "OFF\n# made by hand\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
               "4 0 1 2 3\n");
    const Error e = read_error(dir + "/commented.off");
    EXPECT_EQ(e.code(), ErrorCode::unsupported) << e.what();
    EXPECT_NE(std::string(e.what()).find("commented.off:2: '#' comments"), std::string::npos)
        << e.what();
}

TEST(OpenMeshReader, MissingFileIsAnIoErrorWithTheReason) {
    const std::string dir = testing::scratch_dir("OpenMeshReader.Missing");
    const Error e = read_error(dir + "/nothing.ply");
    EXPECT_EQ(e.code(), ErrorCode::io);
    EXPECT_NE(std::string(e.what()).find("nothing.ply: No such file or directory"),
              std::string::npos)
        << e.what();
}

}  // namespace
}  // namespace meshcolors::io
