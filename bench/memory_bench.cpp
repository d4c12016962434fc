// Heap bytes of the topology and the color layout (Topology::memory_bytes,
// ColorLayout::memory_bytes) per face and per color: the 1M-quad torus
// (bench_torus.hpp) and a cage of triangles and quads (catmark_bishop), at R = 1, 8, 32,
// uniform (the implicit layout) and non-uniform (one face at R - 1: every offset stored).
// docs/performance.md, "Bytes per face". Prints a table; not a timing benchmark.
//   build/bench/memory_bench [N]   (torus of N x N quads, default 1024)

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench_torus.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace {

using namespace meshcolors;

void report(const std::string& name, const std::shared_ptr<const Topology>& t) {
    const double F = t->num_faces();
    std::printf(
        "%s: %u faces, %u edges, %u vertices, %u corners; topology %zu bytes (%.1f per face)\n",
        name.c_str(), t->num_faces(), t->num_edges(), t->num_vertices(), t->num_corners(),
        t->memory_bytes(), double(t->memory_bytes()) / F);
    std::printf(
        "| R | layout | colors | layout bytes | topology + layout per face | per color |\n");
    std::printf("| ---: | --- | ---: | ---: | ---: | ---: |\n");
    for (uint32_t R : {1u, 8u, 32u}) {
        for (bool uniform : {true, false}) {
            std::vector<uint32_t> res(t->num_faces(), R);
            if (!uniform) res[0] = R > 1 ? R - 1 : 2;
            const ColorLayout l = uniform ? ColorLayout::uniform(t, R) : ColorLayout::build(t, res);
            const double bytes = double(t->memory_bytes() + l.memory_bytes());
            std::printf("| %u | %s | %llu | %zu | %.1f | %.3f |\n", R,
                        l.uniform_resolution() ? "implicit" : "explicit",
                        (unsigned long long)l.num_colors(), l.memory_bytes(), bytes / F,
                        bytes / double(l.num_colors()));
        }
    }
    std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
    const uint32_t n = argc > 1 ? uint32_t(std::atoi(argv[1])) : 1024;
    report("torus " + std::to_string(n) + "x" + std::to_string(n), bench::torus_topology(n));
    const Cage bishop =
        io::read_cage(std::string(MESHCOLORS_DATA_DIR) + "/opensubdiv-shapes/catmark_bishop.obj");
    report("catmark_bishop (triangles and quads)",
           std::make_shared<const Topology>(bishop.topology()));
    return 0;
}
