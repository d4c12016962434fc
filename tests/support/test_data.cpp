#include "test_data.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <string>

#include "meshcolors/core/cage.hpp"

namespace fs = std::filesystem;

namespace meshcolors::testing {

double bounding_diagonal(const Cage& cage) {
    if (cage.positions.empty()) return 0.0;
    glm::dvec3 lo(cage.positions[0]), hi(cage.positions[0]);
    for (const auto& p : cage.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    return glm::length(hi - lo);
}

std::vector<float> edge_test_parameters(std::mt19937& rng) {
    std::vector<float> ts = {0.0f, 1.0f, 0.5f, 0.25f, 0.75f, 0.125f, 0.375f, 1.0f / 1024.0f};
    for (uint32_t den : {3u, 5u, 7u, 12u})
        for (uint32_t k = 1; k < den; ++k) ts.push_back(float(k) / float(den));
    std::uniform_real_distribution<float> any(0.0f, 1.0f);
    for (int k = 0; k < 6; ++k) {
        const float x = any(rng);
        ts.push_back(x);
        ts.push_back(1.0f - x);   // the same point measured from the other end
        ts.push_back(x * 1e-3f);  // close to a vertex, where floats are finest
    }
    std::uniform_int_distribution<uint32_t> d(0, 1u << 22);
    for (int k = 0; k < 4; ++k) ts.push_back(float(d(rng)) / float(1u << 22));
    return ts;
}

Cage spindle_cage(uint32_t segments) {
    Cage c;
    c.name = "spindle" + std::to_string(segments);
    c.positions.push_back({0.0f, 0.0f, -1.0f});
    for (uint32_t i = 0; i < segments; ++i) {
        const double a = 6.283185307179586 * double(i) / double(segments);
        c.positions.push_back({float(std::cos(a)), float(std::sin(a)), 0.0f});
    }
    c.positions.push_back({0.0f, 0.0f, 1.0f});
    const uint32_t south = 0, north = segments + 1;
    auto ring = [&](uint32_t i) { return 1 + i % segments; };
    // Span rows of a sphere: v from the south pole to the equator, then to the north pole;
    // corners (u_i, v_j), (u_i+1, v_j), (u_i+1, v_j+1), (u_i, v_j+1).
    for (uint32_t i = 0; i < segments; ++i) {
        c.face_sizes.push_back(4);
        c.face_vertices.insert(c.face_vertices.end(), {south, south, ring(i + 1), ring(i)});
    }
    for (uint32_t i = 0; i < segments; ++i) {
        c.face_sizes.push_back(4);
        c.face_vertices.insert(c.face_vertices.end(), {ring(i), ring(i + 1), north, north});
    }
    return c;
}

std::string data_path(const std::string& relative) {
    return (fs::path(MESHCOLORS_DATA_DIR) / relative).string();
}

std::vector<std::string> opensubdiv_shapes() {
    std::vector<std::string> paths;
    for (const auto& entry : fs::directory_iterator(data_path("opensubdiv-shapes"))) {
        if (entry.path().extension() == ".obj") paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    return paths;
}

std::string spot_cow() { return data_path("spot/cow.obj"); }

std::vector<std::string> all_cages() {
    auto paths = opensubdiv_shapes();
    paths.push_back(spot_cow());
    return paths;
}

std::string shape_name(const std::string& path) { return fs::path(path).stem().string(); }

std::string scratch_dir(const std::string& test_name) {
    // One directory per process: CTest runs the tests of a binary as parallel processes,
    // and a shared directory would be emptied by one under another's feet.
    fs::path dir = fs::path(MESHCOLORS_BINARY_DIR) / "test-scratch" /
                   (test_name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir.string();
}

std::function<bool(uint64_t, uint64_t)> ProgressRecord::callback() {
    return [this](uint64_t done, uint64_t all) {
        increasing = increasing && done > last;
        last = done;
        total = all;
        ++calls;
        return true;
    };
}

}  // namespace meshcolors::testing
