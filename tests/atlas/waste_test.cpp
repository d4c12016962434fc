// Waste (1 - unique colors / texels) at R = 8 on every bundled cage the strict topology
// accepts, under both face divisions where they differ (printed per model and level).
//
// Target: at most 15% at level 0 for every packing of at least 8 faces whose blocks share
// one resolution, that has no divided faces, and whose floor (1 - unique / texels of
// endless strips on perfect shelves: B (B + 1) per node, B + 4 columns for twins) is at most
// 12%, which leaves 3 points for strip ends and shelves. The others cannot reach it with
// blocks of this shape, and get a regression limit over their floor instead (8 points
// from 48 faces on, 15 from 8 faces, 18 below)
// (docs/atlas.md, "Waste"): sub-faces of divided faces (B = 4 at R = 8: every strip of
// (B + 1)-row blocks stores B unique rows, floor 1/(B+1) = 20%, and the sub-face mesh has no
// regular region larger than 2 x 2 to stack strips with), and small cages whose few strips
// are mostly ends.
// Issue 12's tighter target, at most 10% at level 0, holds on every quad and triangle cage
// (no divided faces) of more than 100 faces: ribbons and shelf widths (docs/atlas.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "fixtures.hpp"
#include "meshcolors/atlas/atlas.hpp"

namespace meshcolors::testing {
namespace {

// 1 - unique / (sum over packing units of their width times B + 1): the waste of endless
// strips. A node is B wide in a strip (its last column is the next one's first); twins
// are B + kTwinOffset (3) wider.
double block_floor(const atlas::MeshColorAtlas& atlas, uint64_t unique) {
    uint64_t ideal = 0;
    for (const atlas::AtlasBlock& b : atlas.blocks) {
        if (b.shape == FaceShape::triangle && b.partner != kInvalidIndex && b.half == 1) continue;
        const uint64_t B = b.resolution;
        if (b.twin != kInvalidIndex) {
            if (b.face < b.twin) ideal += (B + 3) * (B + 1);
            continue;
        }
        ideal += B * (B + 1);
    }
    return 1.0 - double(unique) / double(ideal);
}

TEST(AtlasWaste, EveryModelAtResolution8) {
    size_t models = 0, at_target = 0, targeted = 0, ribbon_targeted = 0;
    for (const AtlasCage& c : atlas_cages()) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            if (division == FaceDivision::quads && !c.has_non_quads) continue;
            const ColorLayout layout =
                ColorLayout::uniform(c.topology, 8, Positioning::quad, division);
            const MeshColors mc(layout, 1, ColorType::f32);
            const atlas::MeshColorAtlas atlas = atlas::pack_atlas(mc);
            size_t lone = 0;
            for (const atlas::AtlasBlock& b : atlas.blocks)
                lone += b.shape == FaceShape::triangle && b.partner == kInvalidIndex;
            const double floor = block_floor(atlas, atlas.stats[0].unique_colors);
            bool one_resolution = true;
            for (const atlas::AtlasBlock& b : atlas.blocks)
                one_resolution &= b.resolution == atlas.blocks[0].resolution;
            bool divided = false;
            for (const atlas::AtlasBlock& b : atlas.blocks)
                divided |= b.shape == FaceShape::divided;
            const bool reachable =
                floor <= 0.12 && one_resolution && !divided && c.topology->num_faces() >= 8;
            // Known miss among the targeted: 13 of its 49 triangles have no partner in any
            // matching (checked with a maximum matching), so 6 twins (3 extra columns each)
            // and 10 strip ends leave it at 15.8%.
            const bool known_miss = c.name == "loop_triangle_edgecorner";
            // Not targeted: strip ends and shelf remainders cost a few columns per strip,
            // a share that shrinks as the cage grows; measured at most 6.4 points over the
            // floor from 48 faces on (loop_pole360), 13.8 from 8 (bilinear_nonquads1) and
            // 17.3 below (bilinear_nonquads0, 2 faces).
            const uint32_t faces = c.topology->num_faces();
            const double over = faces >= 48 ? 0.08 : faces >= 8 ? 0.15 : 0.18;
            // Issue 12's target: at most 10% on every quad and triangle cage (no divided
            // faces) of more than 100 faces, where ribbons go below the one-row floor.
            const bool ribbon_target = !divided && faces > 100;
            const double limit = ribbon_target ? 0.10
                                 : reachable   ? (known_miss ? 0.16 : 0.15)
                                               : floor + over;
            std::printf("waste %-26s %-7s faces %5u blocks %5zu lone %3zu strips %4u floor %4.1f%%",
                        c.name.c_str(), to_string(division), c.topology->num_faces(),
                        atlas.blocks.size(), lone, atlas.strips, 100.0 * floor);
            for (size_t l = 0; l < atlas.stats.size(); ++l)
                std::printf("  L%zu %ux%u %.1f%%", l, atlas.stats[l].width, atlas.stats[l].height,
                            100.0 * atlas.stats[l].waste);
            std::printf("%s\n", ribbon_target ? "  (10% target)"
                                : reachable   ? ""
                                              : "  (not targeted)");
            ++models;
            ribbon_targeted += ribbon_target;
            targeted += reachable;
            at_target += atlas.stats[0].waste <= 0.15;
            EXPECT_LE(atlas.stats[0].waste, limit) << c.name << " " << to_string(division);
            // Level statistics are consistent.
            for (size_t l = 0; l < atlas.stats.size(); ++l) {
                const atlas::AtlasLevelStats& s = atlas.stats[l];
                EXPECT_EQ(s.texels, uint64_t(s.width) * s.height);
                EXPECT_EQ(s.width, atlas.width(uint32_t(l)));
                EXPECT_EQ(s.height, atlas.height(uint32_t(l)));
                EXPECT_DOUBLE_EQ(s.waste, 1.0 - double(s.unique_colors) / double(s.texels));
            }
        }
    }
    std::printf("waste: %zu of %zu packings at most 15%% at level 0 (%zu targeted)\n", at_target,
                models, targeted);
    EXPECT_GT(models, 100u);
    EXPECT_GE(targeted, 60u);
    // bishop, car, lefthanded, pawn, pole360, pole64, righthanded, rook (Catmark), pole360,
    // pole64 (Loop) and the cow; the jittered torus: RibbonsBeatTheOneRowFloor.
    EXPECT_EQ(ribbon_targeted, 11u);
}

// The headline models meet the 15% target outright.
TEST(AtlasWaste, HeadlineModelsMeetTarget) {
    for (const char* name : {"cow", "catmark_cube", "catmark_car", "catmark_bishop", "catmark_pawn",
                             "catmark_rook", "catmark_torus", "loop_icosahedron", "loop_pole64"}) {
        const AtlasCage& c = atlas_cage(name);
        if (!c.topology) continue;
        const MeshColors mc(ColorLayout::uniform(c.topology, 8), 3, ColorType::u8);
        EXPECT_LE(atlas::pack_atlas(mc).stats[0].waste, 0.15) << name;
    }
}

// Ribbons (strips stacked where the faces form a regular grid, sharing their rows) go below
// the floor of one-row strips, 1 - B / (B + 1) = 11.1% at R = 8: at most 10% at level 0 on
// the jittered quad torus (768 quads) and on the cow (5856 triangles, paired), where
// one-row strips (max_rows = 1, the packer before ribbons) stay above that floor.
TEST(AtlasWaste, RibbonsBeatTheOneRowFloor) {
    const std::pair<const char*, std::shared_ptr<const Topology>> models[] = {
        {"jittered torus 32 x 24", jittered_torus(32, 24)}, {"cow", atlas_cage("cow").topology}};
    for (const auto& [name, topology] : models) {
        ASSERT_TRUE(topology) << name;
        const MeshColors mc(ColorLayout::uniform(topology, 8), 3, ColorType::u8);
        const atlas::MeshColorAtlas ribbons = atlas::pack_atlas(mc);
        atlas::AtlasOptions one_row;
        one_row.max_rows = 1;
        const atlas::MeshColorAtlas strips = atlas::pack_atlas(mc, one_row);
        std::printf("%s: ribbons %ux%u %.1f%%, one-row strips %ux%u %.1f%%\n", name,
                    ribbons.stats[0].width, ribbons.stats[0].height, 100.0 * ribbons.stats[0].waste,
                    strips.stats[0].width, strips.stats[0].height, 100.0 * strips.stats[0].waste);
        EXPECT_LE(ribbons.stats[0].waste, 0.10) << name;
        EXPECT_GT(strips.stats[0].waste, 1.0 / 9.0) << name;
    }
}

// Every model (the bundled cages under both divisions where they differ, the cow, the
// jittered torus) at R = 4, 8 and 16: never more waste than one-row strips (pack_atlas keeps
// the smaller of the two), less on a good share of them, and the table of
// docs/atlas-waste.md, printed as its rows (columns: model, division, faces, R, one-row
// strips' level-0 waste, level-0 size, waste of levels 0 to 4).
TEST(AtlasWaste, EveryModelAtResolutions4To16) {
    struct Model {
        std::string name;
        std::shared_ptr<const Topology> topology;
        bool has_non_quads;
    };
    std::vector<Model> models;
    for (const AtlasCage& c : atlas_cages())
        models.push_back({c.name, c.topology, c.has_non_quads});
    models.push_back({"jittered_torus_32x24", jittered_torus(32, 24), false});
    size_t better = 0, packings = 0;
    for (const Model& m : models) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            if (division == FaceDivision::quads && !m.has_non_quads) continue;
            for (uint32_t R : {4u, 8u, 16u}) {
                const MeshColors mc(
                    ColorLayout::uniform(m.topology, R, Positioning::quad, division), 1,
                    ColorType::f32);
                const atlas::MeshColorAtlas a = atlas::pack_atlas(mc);
                atlas::AtlasOptions one_row;
                one_row.max_rows = 1;
                one_row.levels = 1;
                const double strips = atlas::pack_atlas(mc, one_row).stats[0].waste;
                EXPECT_LE(a.stats[0].waste, strips) << m.name << " R " << R;
                better += a.stats[0].waste < strips;
                ++packings;
                std::printf("| %s | %s | %u | %u | %.1f%% |", m.name.c_str(), to_string(division),
                            m.topology->num_faces(), R, 100.0 * strips);
                for (size_t l = 0; l < 5; ++l) {
                    if (l >= a.stats.size())
                        std::printf(" |");
                    else if (l == 0)
                        std::printf(" %u x %u | **%.1f%%** |", a.stats[0].width, a.stats[0].height,
                                    100.0 * a.stats[0].waste);
                    else
                        std::printf(" %.1f%% |", 100.0 * a.stats[l].waste);
                }
                std::printf("\n");
            }
        }
    }
    std::printf("ribbons: %zu of %zu packings waste less than one-row strips\n", better, packings);
    // Measured 194 of 495: the small and irregular cages keep one-row strips.
    EXPECT_GE(better, 180u);
}

TEST(AtlasWaste, SharingBeatsSeparateBlocks) {
    const AtlasCage& c = atlas_cage("catmark_car");
    const MeshColors mc(ColorLayout::uniform(c.topology, 8), 1, ColorType::f32);
    atlas::AtlasOptions separate;
    separate.share_edges = false;
    const atlas::MeshColorAtlas shared = atlas::pack_atlas(mc),
                                apart = atlas::pack_atlas(mc, separate);
    EXPECT_EQ(apart.strips, apart.blocks.size());
    EXPECT_LT(shared.stats[0].texels, apart.stats[0].texels);
    EXPECT_GT(apart.stats[0].waste, 0.2);  // 1 - 64/81 at best
}

}  // namespace
}  // namespace meshcolors::testing
