#include "test_data.hpp"

#include <unistd.h>

#include <algorithm>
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

}  // namespace meshcolors::testing
