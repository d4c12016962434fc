// Colour transfer: the identity transfer is exact up to rounding on every bundled shape,
// a re-modelled copy (vertices moved, faces split) reproduces the colors within
// interpolation error, a new part far from the old surface is reported unmatched, and the
// result does not depend on the thread count.

#include "meshcolors/transfer/transfer.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::transfer {
namespace {

using subdiv::LimitSurface;
using subdiv::Scheme;

subdiv::SurfaceOptions options_for(Scheme s) {
    subdiv::SurfaceOptions o;
    o.scheme = s;
    o.topology.allow_non_manifold_edges = true;
    o.topology.allow_inconsistent_orientation = true;
    return o;
}

// A smooth function of position with values in about [0, 1] over the cage, |gradient|
// = sqrt(14) / (6 diagonal).
struct Smooth {
    glm::dvec3 lo;
    double diag;
    explicit Smooth(const Cage& c) : lo(1e300), diag(testing::bounding_diagonal(c)) {
        for (const auto& p : c.positions) lo = glm::min(lo, glm::dvec3(p));
    }
    float operator()(const glm::vec3& p) const {
        return float(glm::dot(glm::dvec3(p) - lo, glm::dvec3(1, 2, 3)) / (6.0 * diag));
    }
};

// Mesh colors holding `f` at every color's surface position.
MeshColors colors_of(const ColorLayout& l, const std::vector<glm::vec3>& positions, const Smooth& f,
                     uint32_t channels, ColorType type) {
    MeshColors mc(l, channels, type);
    std::vector<float> v(channels);
    for (uint64_t i = 0; i < l.num_colors(); ++i) {
        for (uint32_t c = 0; c < channels; ++c)
            v[c] = f(positions[i]) * float(c + 1) / float(channels);
        mc.colors().set_color(i, v.data());
    }
    return mc;
}

TEST(Transfer, IdentityIsExactUpToRoundingOnEveryShape) {
    size_t shapes = 0;
    for (const std::string& path : testing::opensubdiv_shapes()) {
        const std::string name = testing::shape_name(path);
        if (name.find("pole360") != std::string::npos) continue;  // 360-valent: slow, no news
        // Valence-2 shapes put sheets on each other (back to back, folded over): the closest point
        // of the old surface is on either sheet, so the identity cannot be told from a swap.
        if (name.find("val2") != std::string::npos) continue;
        SCOPED_TRACE(name);
        const Cage cage = io::read_cage(path);
        for (bool with_scheme : {true, false}) {
            SCOPED_TRACE(with_scheme ? "limit surface" : "cage");
            std::unique_ptr<LimitSurface> surface;
            std::shared_ptr<const Topology> topology;
            FaceDivision division = FaceDivision::natural;
            try {
                if (with_scheme) {
                    surface = std::make_unique<LimitSurface>(LimitSurface::build(
                        cage, options_for(subdiv::scheme_from_file_name(path))));
                    topology = surface->topology();
                    division = surface->division();
                } else {
                    TopologyOptions o;
                    o.allow_non_manifold_edges = true;
                    o.allow_inconsistent_orientation = true;
                    topology = std::make_shared<const Topology>(cage.topology(o));
                }
            } catch (const Error&) {
                continue;
            }
            // Resolution 5: color sites are not points of the seed grid, so the refinement counts.
            const ColorLayout l = ColorLayout::uniform(topology, 5, Positioning::quad, division);
            const std::vector<glm::vec3> pos =
                surface ? surface->color_positions(l) : color_positions(cage, l);
            std::mt19937 rng(7);
            MeshColors mc(l, 2, ColorType::f32);
            std::uniform_real_distribution<float> d(0.0f, 1.0f);
            for (uint64_t i = 0; i < l.num_colors(); ++i) {
                const float v[2] = {d(rng), d(rng)};
                mc.colors().set_color(i, v);
            }
            const TransferResult r =
                transfer_colors(mc, cage, surface.get(), l, cage, surface.get());
            // Colors with only hole faces around them sit at cage positions, off the surface.
            // So do the colors of vertices that belong to no face.
            auto is_hole = [&](uint32_t f) { return surface && surface->is_hole(f); };
            uint64_t off_surface = 0;
            for (uint64_t i = 0; i < l.num_colors(); ++i) {
                const ColorSite s = l.locate(i);
                bool hole = true;
                if (s.kind == SiteKind::face) hole = is_hole(s.element);
                if (s.kind == SiteKind::edge)
                    for (const FaceCorner& fc : topology->edge_faces(s.element))
                        hole = hole && is_hole(fc.face);
                if (s.kind == SiteKind::vertex)
                    for (const FaceCorner& fc : topology->vertex_faces(s.element))
                        hole = hole && is_hole(fc.face);
                off_surface += hole;
            }
            EXPECT_LE(r.report.unmatched, off_surface);
            EXPECT_LT(r.report.largest_distance, 1e-4 * testing::bounding_diagonal(cage));
            // Random colors: any slip in (u, v) shows. Positions are floats (the new colors'
            // positions and the cage's), a few 1e-7 of the model's coordinates: on the
            // smallest faces (the bishop's crown) that is ~1e-3 of their (u, v); 5e-3 is
            // still far below the colors' spread (~0.3 between neighbours).
            uint64_t far = 0;
            for (uint64_t i = 0; i < l.num_colors(); ++i)
                for (uint32_t c = 0; c < 2; ++c)
                    far += std::abs(r.colors.colors().get(i, c) - mc.colors().get(i, c)) > 5e-3f;
            EXPECT_LE(far, off_surface * 2) << "of " << l.num_colors() * 2;
        }
        ++shapes;
    }
    EXPECT_GT(shapes, 100u);
}

// A re-modelled copy: every vertex moved by up to `jitter` (times the diagonal), some
// quads split along a diagonal, some faces fanned into triangles around a new centroid
// vertex, and optionally a new square (two triangles, its own four vertices last) far from
// the model.
Cage remodel(const Cage& old, double jitter, bool far_part, std::mt19937& rng) {
    Cage c;
    c.name = old.name + " (re-modelled)";
    const double diag = testing::bounding_diagonal(old);
    std::uniform_real_distribution<float> d(-1.0f, 1.0f);
    for (const auto& p : old.positions)
        c.positions.push_back(p + float(jitter * diag) * glm::vec3(d(rng), d(rng), d(rng)));
    uint32_t corner = 0;
    for (uint32_t f = 0; f < old.num_faces(); ++f) {
        const uint32_t n = old.face_sizes[f];
        const uint32_t* v = old.face_vertices.data() + corner;
        corner += n;
        if (n == 4 && f % 7 == 3) {  // two triangles
            c.face_sizes.insert(c.face_sizes.end(), {3, 3});
            c.face_vertices.insert(c.face_vertices.end(), {v[0], v[1], v[2], v[0], v[2], v[3]});
        } else if (f % 11 == 5) {  // a fan around a new centroid vertex
            glm::vec3 centroid(0.0f);
            for (uint32_t k = 0; k < n; ++k) centroid += c.positions[v[k]];
            const uint32_t m = c.num_vertices();
            c.positions.push_back(centroid / float(n));
            for (uint32_t k = 0; k < n; ++k) {
                c.face_sizes.push_back(3);
                c.face_vertices.insert(c.face_vertices.end(), {v[k], v[(k + 1) % n], m});
            }
        } else {
            c.face_sizes.push_back(n);
            c.face_vertices.insert(c.face_vertices.end(), v, v + n);
        }
    }
    if (far_part) {
        const uint32_t m = c.num_vertices();
        const glm::vec3 o = old.positions[0] + glm::vec3(float(3 * diag), 0.0f, 0.0f);
        const float s = float(0.1 * diag);
        c.positions.insert(c.positions.end(), {o, o + glm::vec3(s, 0, 0), o + glm::vec3(s, s, 0),
                                               o + glm::vec3(0, s, 0)});
        // Two triangles (a quad would not do under Loop).
        c.face_sizes.insert(c.face_sizes.end(), {3, 3});
        c.face_vertices.insert(c.face_vertices.end(), {m, m + 1, m + 2, m, m + 2, m + 3});
    }
    return c;
}

struct Model {
    std::string path;
    Scheme scheme;
    bool with_scheme;
};

TEST(Transfer, RemodelledCopyKeepsTheColorsAndReportsTheFarPart) {
    const std::vector<Model> models = {
        {testing::data_path("opensubdiv-shapes/catmark_bishop.obj"), Scheme::catmark, true},
        {testing::spot_cow(), Scheme::loop, true},
        {testing::spot_cow(), Scheme::loop, false},
        {testing::data_path("opensubdiv-shapes/catmark_bishop.obj"), Scheme::catmark, false},
    };
    for (const Model& m : models) {
        SCOPED_TRACE(m.path + (m.with_scheme ? " (limit)" : " (cage)"));
        std::mt19937 rng(11);
        const Cage old_cage = io::read_cage(m.path);
        const Cage new_cage = remodel(old_cage, 0.001, true, rng);
        const Smooth f(old_cage);
        std::unique_ptr<LimitSurface> old_surface, new_surface;
        std::shared_ptr<const Topology> old_t, new_t;
        FaceDivision division = FaceDivision::natural;
        if (m.with_scheme) {
            old_surface = std::make_unique<LimitSurface>(
                LimitSurface::build(old_cage, options_for(m.scheme)));
            new_surface = std::make_unique<LimitSurface>(
                LimitSurface::build(new_cage, options_for(m.scheme)));
            old_t = old_surface->topology();
            new_t = new_surface->topology();
            division = old_surface->division();
        } else {
            old_t = std::make_shared<const Topology>(old_cage.topology());
            new_t = std::make_shared<const Topology>(new_cage.topology());
        }
        const uint32_t R = 8;
        const ColorLayout old_l = ColorLayout::uniform(old_t, R, Positioning::quad, division);
        const ColorLayout new_l = ColorLayout::uniform(new_t, R, Positioning::quad, division);
        const std::vector<glm::vec3> old_pos =
            old_surface ? old_surface->color_positions(old_l) : color_positions(old_cage, old_l);
        const std::vector<glm::vec3> new_pos =
            new_surface ? new_surface->color_positions(new_l) : color_positions(new_cage, new_l);
        const MeshColors old_colors = colors_of(old_l, old_pos, f, 1, ColorType::f32);

        TransferOptions options;
        options.unmatched_value = {-1.0f};
        const TransferResult r = transfer_colors(old_colors, old_cage, old_surface.get(), new_l,
                                                 new_cage, new_surface.get(), options);
        // The far square (the last two faces) and only it is unmatched, every one of its
        // colors: counted by brute force over the new layout's sites.
        const uint32_t F = new_cage.num_faces(), V = new_cage.num_vertices();
        auto far_color = [&](uint64_t i) {
            const ColorSite s = new_l.locate(i);
            if (s.kind == SiteKind::vertex) return s.element + 4 >= V;
            if (s.kind == SiteKind::face) return s.element + 2 >= F;
            const auto ev = new_t->edge_vertices(s.element);
            return ev[0] + 4 >= V && ev[1] + 4 >= V;
        };
        uint64_t far_colors = 0;
        for (uint64_t i = 0; i < new_l.num_colors(); ++i) far_colors += far_color(i);
        ASSERT_EQ(r.report.unmatched_faces, (std::vector<uint32_t>{F - 2, F - 1}));
        EXPECT_EQ(r.report.unmatched, far_colors);
        EXPECT_EQ(r.report.matched + r.report.unmatched, new_l.num_colors());
        // Everything else: f at the new position, within interpolation error. f changes by
        // sqrt(14) / 6 / diagonal per unit length; the copy moved by up to sqrt(3) * 0.001
        // diagonals, and the new limit surface differs from the old one by a little more
        // where faces were split: allow 0.01 (the colors span about 1).
        float worst = 0.0f;
        for (uint64_t i = 0; i < new_l.num_colors(); ++i) {
            const float got = r.colors.colors().get(i, 0);
            if (far_color(i)) {
                EXPECT_EQ(got, -1.0f) << "color " << i;
                continue;
            }
            worst = std::max(worst, std::abs(got - f(new_pos[i])));
        }
        EXPECT_LT(worst, 0.01f);
        EXPECT_LT(r.report.largest_distance, 0.01 * testing::bounding_diagonal(old_cage));
    }
}

TEST(Transfer, SameForAnyThreadCount) {
    std::mt19937 rng(12);
    const Cage old_cage = io::read_cage(testing::spot_cow());
    const Cage new_cage = remodel(old_cage, 0.002, false, rng);
    const LimitSurface old_s = LimitSurface::build(old_cage, options_for(Scheme::loop));
    const LimitSurface new_s = LimitSurface::build(new_cage, options_for(Scheme::loop));
    const ColorLayout old_l = ColorLayout::uniform(old_s.topology(), 4);
    const ColorLayout new_l = ColorLayout::uniform(new_s.topology(), 4);
    const MeshColors old_colors =
        colors_of(old_l, old_s.color_positions(old_l), Smooth(old_cage), 3, ColorType::u8);
    std::vector<TransferResult> results;
    for (int threads : {1, 2}) {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, size_t(threads));
        results.push_back(transfer_colors(old_colors, old_cage, &old_s, new_l, new_cage, &new_s));
    }
    ASSERT_EQ(results[0].report.matched, results[1].report.matched);
    for (uint64_t i = 0; i < new_l.num_colors(); ++i)
        for (uint32_t c = 0; c < 3; ++c)
            ASSERT_EQ(results[0].colors.colors().get(i, c), results[1].colors.colors().get(i, c));
}

TEST(Transfer, ProgressReportsAndCancels) {
    const Cage cage = io::read_cage(testing::spot_cow());
    const auto t = std::make_shared<const Topology>(cage.topology());
    const ColorLayout l = ColorLayout::uniform(t, 4);
    const MeshColors mc(l, 1, ColorType::u8);
    TransferOptions o;
    uint64_t last = 0, calls = 0;
    o.progress = [&](uint64_t done, uint64_t total) {
        EXPECT_LE(done, total);
        EXPECT_GE(done, last);
        last = done;
        ++calls;
        return true;
    };
    (void)transfer_colors(mc, cage, nullptr, l, cage, nullptr, o);
    EXPECT_EQ(last, l.num_colors());
    EXPECT_GT(calls, 2u);
    o.progress = [](uint64_t done, uint64_t) { return done == 0; };
    try {
        (void)transfer_colors(mc, cage, nullptr, l, cage, nullptr, o);
        FAIL() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
    }
}

TEST(Transfer, BadArgumentsGiveClearErrors) {
    const Cage cube = io::read_cage(testing::data_path("opensubdiv-shapes/catmark_cube.obj"));
    const Cage cow = io::read_cage(testing::spot_cow());
    const auto ct = std::make_shared<const Topology>(cube.topology());
    const ColorLayout l = ColorLayout::uniform(ct, 2);
    const MeshColors mc(l, 3, ColorType::u8);
    auto message = [&](const Cage& old_cage, const TransferOptions& o) {
        try {
            (void)transfer_colors(mc, old_cage, nullptr, l, cube, nullptr, o);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(cow, {}).find("old cage"), std::string::npos);
    TransferOptions o;
    o.unmatched_value = {1.0f};
    EXPECT_NE(message(cube, o).find("1 unmatched values for 3 channels"), std::string::npos);
    o = {};
    o.max_distance = NAN;
    EXPECT_NE(message(cube, o).find("maximum distance"), std::string::npos);
    o = {};
    o.seed_tessellation = 0;
    EXPECT_NE(message(cube, o).find("seed tessellation"), std::string::npos);
    // Colors of another face division than the surface's: accepted where the two are one
    // lattice (the cube has no triangles), refused where they are not (the cow's
    // triangles).
    const LimitSurface s = LimitSurface::build(cube, options_for(Scheme::catmark));
    const ColorLayout natural = ColorLayout::uniform(s.topology(), 2);
    const MeshColors mn(natural, 1, ColorType::u8);
    EXPECT_NO_THROW((void)transfer_colors(mn, cube, &s, natural, cube, nullptr));
    const LimitSurface cs = LimitSurface::build(cow, options_for(Scheme::catmark));
    const ColorLayout cow_natural = ColorLayout::uniform(cs.topology(), 2);
    const MeshColors cn(cow_natural, 1, ColorType::u8);
    EXPECT_THROW((void)transfer_colors(cn, cow, &cs, cow_natural, cow, nullptr), Error);
    EXPECT_EQ(message(cube, {}), "no error");
}

}  // namespace
}  // namespace meshcolors::transfer
