// read_cage: the extension picks the reader, case-insensitively; unknown extensions and
// unreadable files are errors naming the file.

#include "meshcolors/io/mesh_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "meshcolors/core/error.hpp"
#include "test_data.hpp"

namespace meshcolors::io {
namespace {

namespace fs = std::filesystem;

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n";
const char* kQuadOff = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
const char* kQuadPly =
    "ply\nformat ascii 1.0\nelement vertex 4\n"
    "property float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

void write_text(const std::string& path, const char* text) {
    std::ofstream(path, std::ios::binary) << text;
}

ErrorCode error_code(const std::string& path, std::string* message = nullptr) {
    try {
        (void)read_cage(path);
    } catch (const Error& e) {
        if (message) *message = e.what();
        return e.code();
    }
    ADD_FAILURE() << path << " was read";
    return ErrorCode::invalid_argument;
}

TEST(ReadCage, DispatchesOnTheExtensionInAnyCase) {
    const std::string dir = testing::scratch_dir("ReadCage.Dispatch");
    write_text(dir + "/tri.obj", kTriangleObj);
    write_text(dir + "/TRI.OBJ", kTriangleObj);
    write_text(dir + "/quad.off", kQuadOff);
    write_text(dir + "/Quad.Off", kQuadOff);
    write_text(dir + "/quad.ply", kQuadPly);
    write_text(dir + "/quad.PLY", kQuadPly);

    for (const char* name : {"/tri.obj", "/TRI.OBJ"}) {
        const Cage cage = read_cage(dir + name);
        EXPECT_EQ(cage.name, dir + name);
        EXPECT_EQ(cage.num_faces(), 1u);
        EXPECT_TRUE(cage.has_uvs()) << "an OBJ must go through the OBJ parser";
    }
    for (const char* name : {"/quad.off", "/Quad.Off", "/quad.ply", "/quad.PLY"}) {
        const Cage cage = read_cage(dir + name);
        EXPECT_EQ(cage.name, dir + name);
        EXPECT_EQ(cage.num_vertices(), 4u) << name;
        EXPECT_EQ(cage.face_sizes, (std::vector<uint32_t>{4})) << name;
    }
    // The whole bundled set goes through read_cage too.
    EXPECT_EQ(read_cage(testing::spot_cow()).num_faces(), 5856u);
}

TEST(ReadCage, UnknownExtensionIsUnsupportedNamingTheFile) {
    const std::string dir = testing::scratch_dir("ReadCage.Unknown");
    write_text(dir + "/tri.stl", kTriangleObj);
    write_text(dir + "/noext", kTriangleObj);
    write_text(dir + "/dir.obj.txt", kTriangleObj);
    for (const char* name : {"/tri.stl", "/noext", "/dir.obj.txt", "/missing.fbx"}) {
        std::string message;
        EXPECT_EQ(error_code(dir + name, &message), ErrorCode::unsupported) << name;
        EXPECT_NE(message.find(dir + name), std::string::npos) << message;
    }
}

TEST(ReadCage, MissingOrUnreadableFilesAreIoErrorsWithTheReason) {
    const std::string dir = testing::scratch_dir("ReadCage.Missing");
    for (const char* name : {"/nothing.obj", "/nothing.off", "/nothing.ply"}) {
        std::string message;
        EXPECT_EQ(error_code(dir + name, &message), ErrorCode::io) << name;
        EXPECT_NE(message.find(dir + name + ": No such file or directory"), std::string::npos)
            << message;
    }
    fs::create_directories(dir + "/folder.obj");
    std::string message;
    EXPECT_EQ(error_code(dir + "/folder.obj", &message), ErrorCode::io);
    EXPECT_NE(message.find("Is a directory"), std::string::npos) << message;
}

TEST(ReadCage, ParseErrorsComeThroughWithTheFileName) {
    const std::string dir = testing::scratch_dir("ReadCage.Parse");
    write_text(dir + "/bad.obj", "v 0 0 0\nf 1 1\n");
    std::string message;
    EXPECT_EQ(error_code(dir + "/bad.obj", &message), ErrorCode::parse);
    EXPECT_EQ(message.rfind(dir + "/bad.obj:2: ", 0), 0u) << message;
}

}  // namespace
}  // namespace meshcolors::io
