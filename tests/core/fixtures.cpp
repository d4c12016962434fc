#include "fixtures.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {

const std::vector<LoadedCage>& loaded_cages() {
    static const std::vector<LoadedCage> cages = [] {
        std::vector<LoadedCage> out;
        TopologyOptions permissive;
        permissive.allow_non_manifold_edges = true;
        permissive.allow_inconsistent_orientation = true;
        for (const std::string& path : all_cages()) {
            LoadedCage c;
            c.name = shape_name(path);
            c.cage = io::read_cage(path);
            if (c.cage.num_faces() == 0) continue;
            try {
                c.topology = std::make_shared<const Topology>(c.cage.topology(permissive));
            } catch (const Error&) {
                continue;  // degenerate faces: covered by the topology tests
            }
            out.push_back(std::move(c));
        }
        return out;
    }();
    return cages;
}

std::vector<const LoadedCage*> strict_cages() {
    std::vector<const LoadedCage*> out;
    for (const LoadedCage& c : loaded_cages()) {
        try {
            (void)c.cage.topology();
            out.push_back(&c);
        } catch (const Error&) {
        }
    }
    return out;
}

ColorLayout random_layout(std::shared_ptr<const Topology> t, std::mt19937& rng, uint32_t max_res,
                          bool pow2, bool random_edges, Positioning positioning,
                          FaceDivision division) {
    auto draw = [&]() -> uint32_t {
        if (pow2) {
            uint32_t levels = 0;
            while ((2u << levels) <= max_res) ++levels;
            return 1u << std::uniform_int_distribution<uint32_t>(0, levels)(rng);
        }
        return std::uniform_int_distribution<uint32_t>(1, max_res)(rng);
    };
    std::vector<uint32_t> face_res(t->num_faces());
    for (auto& r : face_res) r = draw();
    std::vector<uint32_t> edge_res;
    if (random_edges) {
        edge_res.resize(t->num_edges());
        for (auto& r : edge_res) r = draw();
    }
    return ColorLayout::build(std::move(t), face_res, edge_res, positioning, division);
}

MeshColors random_colors(const ColorLayout& layout, uint32_t channels, ColorType type,
                         std::mt19937& rng) {
    MeshColors mc(layout, channels, type);
    std::uniform_real_distribution<float> dist(0.0f, 1.0f);
    for (uint64_t i = 0; i < mc.num_colors(); ++i)
        for (uint32_t c = 0; c < channels; ++c) mc.colors().set(i, c, dist(rng));
    return mc;
}

FacePoint point_on_edge(const ColorLayout& l, uint32_t f, uint32_t k, float param) {
    const Topology& t = l.topology();
    const uint32_t n = t.face_size(f);
    const bool divided = n != 4 && (n != 3 || l.division() == FaceDivision::quads);
    const float s = t.face_edge_reversed(f, k) ? 1.0f - param : param;  // face direction
    if (n == 4) {
        switch (k) {
            case 0:
                return {f, 0, s, 0.0f};
            case 1:
                return {f, 0, 1.0f, s};
            case 2:
                return {f, 0, 1.0f - s, 1.0f};
            default:
                return {f, 0, 0.0f, 1.0f - s};
        }
    }
    if (!divided && n == 3) {
        switch (k) {
            case 0:
                return {f, 0, s, 0.0f};
            case 1:
                return {f, 0, 1.0f - s, s};
            default:
                return {f, 0, 0.0f, 1.0f - s};
        }
    }
    if (s <= 0.5f) return {f, k, 2.0f * s, 0.0f};
    return {f, (k + 1) % n, 0.0f, 2.0f * (1.0f - s)};
}

bool huge_pages_on() {
    std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string mode;
    return thp && std::getline(thp, mode) && mode.find("[never]") == std::string::npos;
}

long huge_page_kb(const void* p, size_t bytes) {
    std::ifstream smaps("/proc/self/smaps");
    if (!smaps) return -1;
    const uintptr_t lo = reinterpret_cast<uintptr_t>(p), hi = lo + bytes;
    std::string line;
    bool inside = false, seen = false;
    long total = 0;
    while (std::getline(smaps, line)) {
        unsigned long begin = 0, end = 0;
        char dash = 0;
        std::istringstream head(line);
        // A mapping's first line: "begin-end perms ..." (the field lines are "Name: value").
        if (line.find(':') > line.find(' ') && head >> std::hex >> begin >> dash >> end &&
            dash == '-') {
            inside = begin < hi && end > lo;
            continue;
        }
        long kb = 0;
        if (inside && std::sscanf(line.c_str(), "AnonHugePages: %ld kB", &kb) == 1) {
            total += kb;
            seen = true;
        }
    }
    return seen ? total : -1;
}

}  // namespace meshcolors::testing
