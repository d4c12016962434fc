// The compact topology (docs/design.md, "Memory") against a straightforward reference
// built here from the face lists alone: every accessor, on every bundled cage (the
// OpenSubdiv shapes, the cow, the NURBS cages) and on small non-manifold, degenerate and
// mixed cages; and the implicit uniform layout against the offsets an explicit one sums.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/layout.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

/// Connectivity computed the plain way: half-edges sorted by (lo, hi, face, corner),
/// runs of equal (lo, hi) one edge each (a degenerate half-edge, lo == hi, its own edge).
struct Reference {
    std::vector<std::array<uint32_t, 2>> edge_vertices;
    std::vector<std::vector<FaceCorner>> edge_faces;
    std::vector<std::vector<uint32_t>> face_edges;  // per face, per corner
    std::vector<std::vector<FaceCorner>> vertex_faces;
    std::vector<std::vector<uint32_t>> vertex_edges;            // sorted, distinct
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edge_of;  // non-degenerate (lo, hi)

    Reference(uint32_t num_vertices, const std::vector<uint32_t>& sizes,
              const std::vector<uint32_t>& verts) {
        struct Half {
            uint32_t lo, hi, face, corner;
        };
        std::vector<Half> halves;
        std::vector<std::vector<uint32_t>> corners_of(sizes.size());
        vertex_faces.resize(num_vertices);
        size_t at = 0;
        for (uint32_t f = 0; f < sizes.size(); ++f) {
            for (uint32_t k = 0; k < sizes[f]; ++k) {
                const uint32_t a = verts[at + k], b = verts[at + (k + 1) % sizes[f]];
                halves.push_back({std::min(a, b), std::max(a, b), f, k});
                vertex_faces[a].push_back({f, k});
            }
            at += sizes[f];
            face_edges.emplace_back(sizes[f], kInvalidIndex);
        }
        std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y) {
            return std::tie(x.lo, x.hi, x.face, x.corner) < std::tie(y.lo, y.hi, y.face, y.corner);
        });
        for (size_t i = 0; i < halves.size(); ++i) {
            const Half& h = halves[i];
            const bool same =
                i > 0 && h.lo != h.hi && halves[i - 1].lo == h.lo && halves[i - 1].hi == h.hi;
            if (!same) {
                edge_vertices.push_back({h.lo, h.hi});
                edge_faces.emplace_back();
                if (h.lo != h.hi) edge_of[{h.lo, h.hi}] = uint32_t(edge_vertices.size() - 1);
            }
            const uint32_t e = uint32_t(edge_vertices.size() - 1);
            edge_faces.back().push_back({h.face, h.corner});
            face_edges[h.face][h.corner] = e;
        }
        vertex_edges.resize(num_vertices);
        for (uint32_t e = 0; e < edge_vertices.size(); ++e) {
            vertex_edges[edge_vertices[e][0]].push_back(e);
            if (edge_vertices[e][1] != edge_vertices[e][0])
                vertex_edges[edge_vertices[e][1]].push_back(e);
        }
    }
};

bool same(FaceCorner a, FaceCorner b) { return a.face == b.face && a.corner == b.corner; }

/// Every accessor of `t` against the reference of the same face lists.
void check_against_reference(const Topology& t, uint32_t num_vertices,
                             const std::vector<uint32_t>& sizes,
                             const std::vector<uint32_t>& verts) {
    const Reference ref(num_vertices, sizes, verts);
    ASSERT_EQ(t.num_vertices(), num_vertices);
    ASSERT_EQ(t.num_faces(), sizes.size());
    ASSERT_EQ(t.num_corners(), verts.size());
    ASSERT_EQ(t.num_edges(), ref.edge_vertices.size());
    ASSERT_EQ(t.corner_vertices(), verts);

    const bool one_size = !sizes.empty() && std::all_of(sizes.begin(), sizes.end(),
                                                        [&](uint32_t n) { return n == sizes[0]; });
    EXPECT_EQ(t.uniform_face_size(), one_size ? sizes[0] : 0u);
    std::vector<uint32_t> offsets{0};
    for (uint32_t n : sizes) offsets.push_back(offsets.back() + n);
    ASSERT_EQ(t.face_offsets(), offsets);
    for (uint32_t f = 0; f < sizes.size(); ++f) {
        ASSERT_EQ(t.face_size(f), sizes[f]);
        ASSERT_EQ(t.face_offset(f), offsets[f]);
        for (uint32_t k = 0; k < sizes[f]; ++k) {
            ASSERT_EQ(t.face_vertex(f, k), verts[offsets[f] + k]);
            ASSERT_EQ(t.face_edge(f, k), ref.face_edges[f][k]) << "face " << f << " corner " << k;
            const FaceCorner fc = t.corner_face(offsets[f] + k);
            ASSERT_TRUE(same(fc, {f, k}));
        }
    }

    uint32_t boundary = 0, degenerate = 0, non_manifold = 0;
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        const auto& faces = ref.edge_faces[e];
        const bool is_degenerate = ref.edge_vertices[e][0] == ref.edge_vertices[e][1];
        ASSERT_EQ(t.edge_vertices(e), ref.edge_vertices[e]) << "edge " << e;
        ASSERT_EQ(t.edge_faces(e).size(), faces.size()) << "edge " << e;
        ASSERT_EQ(t.edge_face_count(e), faces.size());
        ASSERT_EQ(t.edge_faces(e).empty(), faces.empty());
        for (size_t i = 0; i < faces.size(); ++i) ASSERT_TRUE(same(t.edge_faces(e)[i], faces[i]));
        size_t i = 0;
        for (const FaceCorner& fc : t.edge_faces(e)) ASSERT_TRUE(same(fc, faces[i++]));
        EXPECT_EQ(t.is_degenerate_edge(e), is_degenerate);
        EXPECT_EQ(t.is_boundary_edge(e), faces.size() == 1 && !is_degenerate);
        boundary += faces.size() == 1 && !is_degenerate;
        degenerate += is_degenerate;
        non_manifold += faces.size() > 2;
        if (!is_degenerate) {
            EXPECT_EQ(t.find_edge(ref.edge_vertices[e][0], ref.edge_vertices[e][1]), e);
            EXPECT_EQ(t.find_edge(ref.edge_vertices[e][1], ref.edge_vertices[e][0]), e);
        }
    }
    EXPECT_EQ(t.num_boundary_edges(), boundary);
    EXPECT_EQ(t.num_degenerate_edges(), degenerate);
    EXPECT_EQ(t.num_non_manifold_edges(), non_manifold);
    EXPECT_EQ(t.is_closed(), boundary == 0);

    uint32_t unused = 0;
    for (uint32_t v = 0; v < num_vertices; ++v) {
        const auto& faces = ref.vertex_faces[v];
        ASSERT_EQ(t.vertex_faces(v).size(), faces.size()) << "vertex " << v;
        for (size_t i = 0; i < faces.size(); ++i) ASSERT_TRUE(same(t.vertex_faces(v)[i], faces[i]));
        const EdgeList edges = t.vertex_edges(v);
        ASSERT_EQ(std::vector<uint32_t>(edges.begin(), edges.end()), ref.vertex_edges[v])
            << "vertex " << v;
        bool on_boundary = false;
        for (uint32_t e : ref.vertex_edges[v])
            on_boundary |=
                ref.edge_faces[e].size() == 1 && ref.edge_vertices[e][0] != ref.edge_vertices[e][1];
        EXPECT_EQ(t.is_boundary_vertex(v), on_boundary) << "vertex " << v;
        EXPECT_EQ(t.find_edge(v, v), kInvalidIndex);
        unused += faces.empty();
    }
    EXPECT_EQ(t.num_unused_vertices(), unused);
    // Pairs that are not edges (and out-of-range vertices) give kInvalidIndex.
    std::mt19937 rng(7);
    std::uniform_int_distribution<uint32_t> pick(0, num_vertices ? num_vertices - 1 : 0);
    for (int i = 0; i < 200 && num_vertices > 1; ++i) {
        const uint32_t a = pick(rng), b = pick(rng);
        if (a == b) continue;
        const auto it = ref.edge_of.find({std::min(a, b), std::max(a, b)});
        EXPECT_EQ(t.find_edge(a, b), it == ref.edge_of.end() ? kInvalidIndex : it->second);
    }
    EXPECT_EQ(t.find_edge(0, num_vertices), kInvalidIndex);

    // What the compact storage costs: 4 bytes per corner for the corner vertices, corner
    // edges and vertex corners, 8 per edge, 4 per vertex; faces of several sizes add face
    // offsets and a face per corner (docs/design.md, "Memory").
    size_t bound =
        4 * (3 * size_t(t.num_corners()) + 2 * size_t(t.num_edges()) + num_vertices + 1) +
        4 * 2 * size_t(t.num_corners()) * (non_manifold > 0);
    if (!one_size) bound += 4 * (sizes.size() + 1 + t.num_corners());
    EXPECT_GT(t.memory_bytes(), 0u);
    EXPECT_LE(t.memory_bytes(), bound);
}

void check_cage(const Cage& cage, const TopologyOptions& options) {
    const Topology t = cage.topology(options);
    check_against_reference(t, cage.num_vertices(), cage.face_sizes, cage.face_vertices);
}

TopologyOptions permissive() {
    TopologyOptions o;
    o.allow_non_manifold_edges = true;
    o.allow_inconsistent_orientation = true;
    return o;
}

TEST(CompactTopology, AgreesWithTheReferenceOnEveryBundledCage) {
    ASSERT_GT(loaded_cages().size(), 100u);
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        check_against_reference(*c.topology, c.cage.num_vertices(), c.cage.face_sizes,
                                c.cage.face_vertices);
    }
}

TEST(CompactTopology, AgreesWithTheReferenceOnTheNurbsCages) {
    // NURBS span faces collapse an edge at a pole: degenerate edges.
    uint32_t degenerate = 0;
    for (const char* name : {"bezier", "bicubic", "bracket", "cylinder", "sphere", "torus"}) {
        SCOPED_TRACE(name);
        const Cage cage = io::read_cage(testing::data_path(std::string("nurbs/") + name + ".obj"));
        const Topology t = cage.topology(permissive());
        degenerate += t.num_degenerate_edges();
        check_against_reference(t, cage.num_vertices(), cage.face_sizes, cage.face_vertices);
    }
    EXPECT_GT(degenerate, 0u);  // the sphere's poles
}

TEST(CompactTopology, NonManifoldDegenerateAndMixedCages) {
    // Three quads on one edge (0, 1) and a triangle beside them: non-manifold, mixed sizes,
    // an unused vertex (9).
    Cage fan;
    fan.positions.resize(10);
    fan.face_sizes = {4, 4, 4, 3};
    fan.face_vertices = {0, 1, 2, 3, 1, 0, 4, 5, 0, 1, 6, 7, 1, 8, 2};
    check_cage(fan, permissive());
    EXPECT_EQ(fan.topology(permissive()).num_non_manifold_edges(), 1u);

    // Degenerate edges on a fan of triangles-as-quads around a pole (vertex 0 twice on
    // consecutive corners), two of them at the same pole, and a bow-tie vertex (4) shared
    // by two fans.
    Cage pole;
    pole.positions.resize(8);
    pole.face_sizes = {4, 4, 3, 3};
    pole.face_vertices = {0, 0, 1, 2, 0, 0, 2, 3, 4, 5, 6, 4, 7, 5};
    TopologyOptions degenerate = permissive();
    degenerate.allow_degenerate_edges = true;
    check_cage(pole, degenerate);
    EXPECT_EQ(pole.topology(degenerate).num_degenerate_edges(), 2u);

    // Every face size at once: triangle, quad, pentagon, hexagon sharing edges.
    Cage mixed;
    mixed.positions.resize(12);
    mixed.face_sizes = {3, 4, 5, 6};
    mixed.face_vertices = {0, 1, 2, 2, 1, 3, 4, 4, 3, 5, 6, 7, 7, 6, 8, 9, 10, 11};
    check_cage(mixed, permissive());

    // Many faces around one vertex (more than EdgeList keeps inline).
    Cage wheel;
    const uint32_t n = 40;
    wheel.positions.resize(n + 1);
    for (uint32_t k = 0; k < n; ++k) {
        wheel.face_sizes.push_back(3);
        wheel.face_vertices.insert(wheel.face_vertices.end(), {0, 1 + k, 1 + (k + 1) % n});
    }
    check_cage(wheel, {});
    EXPECT_EQ(wheel.topology().vertex_edges(0).size(), n);
}

TEST(CompactTopology, CopiesAndMovesKeepTheirRanges) {
    const auto& c = loaded_cages().front();
    Topology copy = *c.topology;
    const Topology moved = std::move(copy);
    check_against_reference(moved, c.cage.num_vertices(), c.cage.face_sizes, c.cage.face_vertices);
}

// Evaluation reads a face's corner vertices and edges at random (they name its border
// colors), so Topology::build puts both tables in huge pages where the system gives them:
// on a 512 x 512 torus of quads (1M corners, 4 MB per table) each has at least one whole
// 2 MB huge page, and holds what it was built from.
TEST(CompactTopology, CornerTablesOfALargeCageAreInHugePages) {
    if (!testing::huge_pages_on()) GTEST_SKIP() << "transparent huge pages are off or unknown here";
    constexpr uint32_t n = 512;
    std::vector<uint32_t> sizes(n * n, 4), verts;
    auto id = [](uint32_t x, uint32_t y) { return (y % n) * n + (x % n); };
    for (uint32_t y = 0; y < n; ++y)
        for (uint32_t x = 0; x < n; ++x)
            for (uint32_t v : {id(x, y), id(x + 1, y), id(x + 1, y + 1), id(x, y + 1)})
                verts.push_back(v);
    const Topology t = Topology::build(n * n, sizes, verts);
    EXPECT_EQ(t.corner_vertices(), verts);
    EXPECT_EQ(t.num_edges(), 2 * n * n);
    for (const auto* table : {&t.corner_vertices(), &t.corner_edges()}) {
        const size_t bytes = table->size() * sizeof(uint32_t);
        const long kb = testing::huge_page_kb(table->data(), bytes);
        if (kb < 0) GTEST_SKIP() << "no AnonHugePages line in /proc/self/smaps";
        EXPECT_GE(kb, 2048) << (table == &t.corner_vertices() ? "corner_vertices" : "corner_edges")
                            << ": of its " << bytes / 1024 << " kB";
    }
}

TEST(CompactLayout, UniformLayoutsAreImplicitAndNumberLikeExplicitOnes) {
    for (const auto& c : loaded_cages()) {
        SCOPED_TRACE(c.name);
        const Topology& t = *c.topology;
        for (uint32_t R : {1u, 2u, 5u, 8u}) {
            const ColorLayout l = ColorLayout::uniform(c.topology, R);
            const bool implicit =
                t.uniform_face_size() != 0 && (t.num_degenerate_edges() == 0 || R == 1);
            EXPECT_EQ(l.uniform_resolution(), implicit ? R : 0u);
            if (implicit) EXPECT_EQ(l.memory_bytes(), 0u);
            // The offsets an explicit layout sums, element after element.
            uint64_t next = t.num_vertices();
            for (uint32_t e = 0; e < t.num_edges(); ++e) {
                ASSERT_EQ(l.edge_resolution(e), t.is_degenerate_edge(e) ? 1u : R);
                ASSERT_EQ(l.edge_color_offset(e), next);
                next += l.edge_resolution(e) - 1;
            }
            ASSERT_EQ(l.num_vertex_colors() + l.num_edge_colors(), next);
            for (uint32_t f = 0; f < t.num_faces(); ++f) {
                ASSERT_EQ(l.face_resolution(f), R);
                ASSERT_EQ(l.face_color_offset(f), next);
                next += l.face_color_count(f);
            }
            ASSERT_EQ(l.num_colors(), next);
            EXPECT_EQ(l.face_resolutions(), std::vector<uint32_t>(t.num_faces(), R));
            EXPECT_EQ(l.edge_resolutions().size(), t.num_edges());
            // Built from the same resolutions, the layout is the same one.
            const ColorLayout b = ColorLayout::build(c.topology, l.face_resolutions());
            EXPECT_EQ(b.uniform_resolution(), l.uniform_resolution());
            // ... and holds nothing either: the resolution arrays it built on the way are
            // freed, capacity included.
            if (implicit) EXPECT_EQ(b.memory_bytes(), 0u);
            ASSERT_EQ(b.num_colors(), l.num_colors());
            std::mt19937 rng(R);
            std::uniform_int_distribution<uint64_t> pick(0, l.num_colors() - 1);
            for (int i = 0; i < 300; ++i) {
                const uint64_t index = pick(rng);
                const ColorSite s = l.locate(index);
                ASSERT_TRUE(s == b.locate(index));
                ASSERT_EQ(l.index_of(s), index);
            }
        }
    }
}

}  // namespace
}  // namespace meshcolors
