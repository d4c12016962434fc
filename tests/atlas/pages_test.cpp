// Atlases of several pages (AtlasOptions::max_height; docs/atlas.md, "Pages"), over every
// bundled cage: a page limit of at least max_width that the packing fits changes nothing
// (every block, level and texel as without pages); small pages put every block inside its page on
// every level, no two blocks overlapping on a page; sampling the paged atlas reproduces the
// single-page atlas's lookups (and so the mesh colors, as exactly); place_atlas + fill_atlas_page
// is pack_atlas; filling is bit-identical on 1 and 2 threads; paged directories round-trip
// (atlas.mca version 2, one image per level and page) while one page stays version 1.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "fixtures.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {
namespace {

// Uniform resolution R on every cage, 3 channels of random colors in [0, 1].
MeshColors colors_on(const AtlasCage& c, uint32_t R, std::mt19937& rng,
                     FaceDivision division = FaceDivision::natural) {
    return random_mesh_colors(ColorLayout::uniform(c.topology, R, Positioning::quad, division), 3,
                              ColorType::f32, rng);
}

// Small pages: a few shelves each, so that most cages need several.
atlas::AtlasOptions small_pages(uint32_t side) {
    atlas::AtlasOptions o;
    o.max_width = side;
    o.max_height = side;
    return o;
}

bool same_block(const atlas::AtlasBlock& x, const atlas::AtlasBlock& y) {
    return x.face == y.face && x.sub == y.sub && x.shape == y.shape &&
           x.resolution == y.resolution && x.origin_s == y.origin_s && x.origin_d == y.origin_d &&
           x.transpose == y.transpose && x.mirror_x == y.mirror_x && x.mirror_y == y.mirror_y &&
           x.partner == y.partner && x.twin == y.twin && x.half == y.half &&
           x.corners == y.corners && x.page == y.page;
}

TEST(AtlasPages, APageTheAtlasFitsChangesNothing) {
    std::mt19937 rng(21);
    int cages = 0;
    for (const AtlasCage& c : atlas_cages()) {
        SCOPED_TRACE(c.name);
        const MeshColors colors = colors_on(c, 4, rng);
        const atlas::MeshColorAtlas one = atlas::pack_atlas(colors);
        // --page-size N with N = max_width (4096), and pages higher than max_width.
        for (uint32_t height : {4096u, 16384u}) {
            atlas::AtlasOptions options;
            options.max_height = height;
            const atlas::MeshColorAtlas paged = atlas::pack_atlas(colors, options);
            ASSERT_EQ(paged.pages, 1u) << "page height " << height;
            ASSERT_EQ(paged.blocks.size(), one.blocks.size());
            for (size_t k = 0; k < one.blocks.size(); ++k)
                ASSERT_TRUE(same_block(paged.blocks[k], one.blocks[k]))
                    << "block " << k << ", page height " << height << " of " << one.height(0);
            ASSERT_EQ(paged.levels.size(), one.levels.size());
            for (size_t l = 0; l < one.levels.size(); ++l) {
                EXPECT_EQ(paged.width(uint32_t(l)), one.width(uint32_t(l)));
                EXPECT_EQ(paged.height(uint32_t(l)), one.height(uint32_t(l)));
                EXPECT_EQ(paged.levels[l].texels, one.levels[l].texels) << "level " << l;
                EXPECT_EQ(paged.stats[l].texels, one.stats[l].texels);
            }
        }
        ++cages;
    }
    EXPECT_GT(cages, 100);
}

TEST(AtlasPages, SmallPagesHoldEveryBlockWithoutOverlap) {
    std::mt19937 rng(22);
    int cages = 0, several = 0;
    for (const AtlasCage& c : atlas_cages()) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const MeshColors colors = colors_on(c, 4, rng, division);
            const atlas::AtlasOptions options = small_pages(24);
            atlas::MeshColorAtlas a;
            try {
                a = atlas::place_atlas(colors, options);
            } catch (const Error& e) {
                ADD_FAILURE() << c.name << ": " << e.what();
                continue;
            }
            // Pages at most 24 x 24 at level 0; levels only shrink.
            EXPECT_LE(a.width(0), 24u) << c.name;
            EXPECT_LE(a.height(0), 24u) << c.name;
            EXPECT_GE(a.pages, 1u);
            uint64_t colors_per_level = 0;
            for (const atlas::AtlasBlock& b : a.blocks) colors_per_level += b.page < a.pages;
            EXPECT_EQ(colors_per_level, a.blocks.size());
            expect_blocks_inside_their_pages(a, c.name);  // fixtures.hpp
            // Every page holds at least one block (no empty pages).
            std::vector<uint8_t> used(a.pages, 0);
            for (const atlas::AtlasBlock& b : a.blocks) used[b.page] = 1;
            EXPECT_EQ(std::count(used.begin(), used.end(), 1), long(a.pages)) << c.name;
            several += a.pages > 1;
            ++cages;
        }
    }
    EXPECT_GT(cages, 200);
    EXPECT_GT(several, 60) << "24 x 24 pages should split most cages";
}

// Quads and sub-faces: the paged atlas's lookups are the single-page atlas's at random
// points of every block on every level (the same texels under the same weights; blocks
// may be transposed or mirrored differently, which only reorders the bilinear sums'
// roundings). Triangles pair and twin the same way, but another pairing changes a block's
// interior, so their exactness is checked against the mesh colors instead
// (AtlasRoundTrip.SmallPagesEveryCage in atlas_test.cpp, for every shape).
TEST(AtlasPages, SamplingReproducesTheSinglePageAtlas) {
    std::mt19937 rng(23);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int cages = 0;
    uint64_t points = 0;
    for (const AtlasCage& c : atlas_cages()) {
        SCOPED_TRACE(c.name);
        const MeshColors colors = colors_on(c, 4, rng, FaceDivision::quads);
        const atlas::MeshColorAtlas one = atlas::pack_atlas(colors);
        const atlas::MeshColorAtlas paged = atlas::pack_atlas(colors, small_pages(20));
        ASSERT_EQ(paged.levels.size(), one.levels.size());
        float worst = 0.0f;
        float a[3], b[3];
        for (uint32_t l = 0; l < one.levels.size(); ++l) {
            for (const atlas::AtlasBlock& blk : one.blocks) {
                for (int q = 0; q < 6; ++q) {
                    const FacePoint p{blk.face, blk.sub, unit(rng), unit(rng)};
                    atlas::sample_atlas(one, p, l, a);
                    atlas::sample_atlas(paged, p, l, b);
                    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(a[k] - b[k]));
                    ++points;
                }
            }
        }
        EXPECT_LE(worst, 2e-6f);
        ++cages;
    }
    EXPECT_GT(cages, 100);
    EXPECT_GT(points, 100000u);
}

TEST(AtlasPages, PlaceThenFillPageByPageIsPackAtlas) {
    std::mt19937 rng(24);
    for (const char* name : {"cow", "catmark_car", "catmark_bishop", "loop_triangle_edgeonly"}) {
        SCOPED_TRACE(name);
        const MeshColors colors = colors_on(atlas_cage(name), 8, rng);
        const atlas::AtlasOptions options = small_pages(40);
        const atlas::MeshColorAtlas packed = atlas::pack_atlas(colors, options);
        const atlas::MeshColorAtlas placed = atlas::place_atlas(colors, options);
        ASSERT_GT(placed.pages, 1u);
        ASSERT_EQ(placed.pages, packed.pages);
        MeshColors level = colors;
        std::vector<float> page;
        for (uint32_t l = 0; l < placed.levels.size(); ++l) {
            if (l > 0) level = downsample(level);
            EXPECT_TRUE(placed.levels[l].texels.empty());
            EXPECT_EQ(placed.stats[l].unique_colors, packed.stats[l].unique_colors);
            EXPECT_EQ(placed.stats[l].texels,
                      uint64_t(placed.width(l)) * placed.height(l) * placed.pages);
            for (uint32_t p = 0; p < placed.pages; ++p) {
                atlas::fill_atlas_page(level, placed, l, p, page);
                ASSERT_EQ(page.size(), packed.page_values(l));
                EXPECT_TRUE(std::equal(page.begin(), page.end(), packed.page_texels(l, p)))
                    << "level " << l << " page " << p;
            }
        }
        // Level colors of another level are an error naming the face.
        if (placed.levels.size() > 1) {
            EXPECT_THROW(atlas::fill_atlas_page(colors, placed, 1, 0, page), Error);
        }
    }
}

// fill_atlas_rows is fill_atlas_page's rows, row for row, for bands of any height (1 row,
// fewer rows than a block, more, the whole page) on every level and page of every bundled
// cage; rows beyond the page are an error.
TEST(AtlasPages, BandsOfRowsAreThePagesRows) {
    std::mt19937 rng(26);
    size_t cages = 0;
    for (const AtlasCage& cage : atlas_cages()) {
        SCOPED_TRACE(cage.name);
        const MeshColors colors = colors_on(cage, 4, rng);
        const atlas::MeshColorAtlas placed = atlas::place_atlas(colors, small_pages(48));
        MeshColors level = colors;
        std::vector<float> page, band;
        for (uint32_t l = 0; l < placed.levels.size(); ++l) {
            if (l > 0) level = downsample(level);
            const size_t row_values = size_t(placed.width(l)) * placed.channels;
            for (uint32_t p = 0; p < placed.pages; ++p) {
                atlas::fill_atlas_page(level, placed, l, p, page);
                for (uint32_t rows : {1u, 3u, 7u, placed.height(l)}) {
                    for (uint32_t first = 0; first < placed.height(l); first += rows) {
                        const uint32_t n = std::min(rows, placed.height(l) - first);
                        atlas::fill_atlas_rows(level, placed, l, p, first, n, band);
                        ASSERT_EQ(band.size(), row_values * n);
                        ASSERT_TRUE(std::equal(band.begin(), band.end(),
                                               page.begin() + ptrdiff_t(row_values * first)))
                            << "level " << l << " page " << p << " rows " << first << "+" << n;
                    }
                }
            }
            EXPECT_THROW(atlas::fill_atlas_rows(level, placed, l, 0, placed.height(l), 1, band),
                         Error);
        }
        ++cages;
    }
    EXPECT_GT(cages, 50u);
}

TEST(AtlasPages, BitIdenticalOnOneAndTwoThreads) {
    std::mt19937 rng(25);
    const MeshColors colors = colors_on(atlas_cage("cow"), 8, rng);
    atlas::MeshColorAtlas one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = atlas::pack_atlas(colors, small_pages(128));
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = atlas::pack_atlas(colors, small_pages(128));
    }
    ASSERT_GT(one.pages, 1u);
    ASSERT_EQ(one.levels.size(), two.levels.size());
    for (size_t l = 0; l < one.levels.size(); ++l)
        EXPECT_EQ(one.levels[l].texels, two.levels[l].texels) << "level " << l;
}

TEST(AtlasPages, CoordinatesNameThePageAndPagesAreErrorsWhereTheyCannotHold) {
    std::mt19937 rng(26);
    const MeshColors colors = colors_on(atlas_cage("catmark_car"), 8, rng);
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors, small_pages(40));
    ASSERT_GT(a.pages, 1u);
    for (const atlas::AtlasBlock& b : a.blocks)
        EXPECT_EQ(a.coordinate(FacePoint{b.face, b.sub, 0.5f, 0.25f}).page, b.page);
    // A block of 9 texels does not fit under a page of 8.
    atlas::AtlasOptions tiny = small_pages(40);
    tiny.max_height = 8;
    try {
        (void)atlas::pack_atlas(colors, tiny);
        ADD_FAILURE() << "a page lower than a block packed";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("max_height 8"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("face "), std::string::npos) << e.what();
    }
    // More than kMaxPages pages.
    const MeshColors many = colors_on(atlas_cage("cow"), 8, rng);
    try {
        (void)atlas::place_atlas(many, small_pages(10));
        ADD_FAILURE() << "an atlas of more than kMaxPages pages packed";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("pages"), std::string::npos) << e.what();
    }
    // Out of range.
    std::vector<float> page;
    EXPECT_THROW(atlas::fill_atlas_page(colors, a, 0, a.pages, page), Error);
    EXPECT_THROW((void)atlas::level_top_down(a, 0, a.pages), Error);
}

TEST(AtlasPages, DirectoriesRoundTripAndOnePageStaysVersionOne) {
    std::mt19937 rng(27);
    const std::string root = scratch_dir("AtlasPages.DirectoriesRoundTrip");
    const std::string path = data_path("opensubdiv-shapes/catmark_car.obj");
    const Cage cage = io::read_cage(path);
    auto topology = std::make_shared<const Topology>(cage.topology());
    const MeshColors colors = random_mesh_colors(
        ColorLayout::uniform(topology, 4, Positioning::quad), 3, ColorType::u8, rng);
    for (const bool paged : {false, true}) {
        const atlas::AtlasOptions options = paged ? small_pages(48) : atlas::AtlasOptions{};
        const atlas::MeshColorAtlas a = atlas::pack_atlas(colors, options);
        ASSERT_EQ(a.pages > 1, paged);
        const atlas::AtlasDescription d =
            atlas::describe_atlas(a, colors, options, atlas::LevelFormat::u8);
        const std::string dir = root + (paged ? "/paged" : "/one");
        std::filesystem::create_directories(dir);
        AtomicFileSet files;
        atlas::write_atlas_directory(dir, cage, d, files);
        files.commit();
        const std::vector<uint8_t> bytes = read_whole_file(dir + "/atlas.mca");
        ASSERT_GT(bytes.size(), 12u);
        EXPECT_EQ(bytes[8], paged ? 2 : 1) << "atlas.mca version";
        for (uint32_t l = 0; l < a.levels.size(); ++l)
            for (uint32_t p = 0; p < a.pages; ++p)
                EXPECT_TRUE(std::filesystem::exists(
                    dir + "/" + atlas::level_file_name(l, atlas::LevelFormat::u8, p, a.pages)));
        if (paged) EXPECT_TRUE(std::filesystem::exists(dir + "/level0.1002.png"));
        if (!paged) EXPECT_TRUE(std::filesystem::exists(dir + "/level0.png"));
        const atlas::AtlasDirectory back = atlas::read_atlas_directory(dir);
        const atlas::MeshColorAtlas& b = back.description.atlas;
        EXPECT_EQ(atlas::encode_atlas_description(back.description), bytes);
        ASSERT_EQ(b.pages, a.pages);
        ASSERT_EQ(b.blocks.size(), a.blocks.size());
        for (size_t k = 0; k < a.blocks.size(); ++k)
            EXPECT_TRUE(same_block(a.blocks[k], b.blocks[k])) << "block " << k;
        for (size_t l = 0; l < a.levels.size(); ++l) {
            ASSERT_EQ(b.levels[l].texels.size(), a.levels[l].texels.size());
            size_t differ = 0;
            for (size_t i = 0; i < a.levels[l].texels.size(); ++i)
                differ += std::lround(a.levels[l].texels[i] * 255.0f) !=
                          std::lround(b.levels[l].texels[i] * 255.0f);
            EXPECT_EQ(differ, 0u) << "level " << l;
        }
        if (!paged) continue;
        // A block on a page the file does not have is named (the CRC recomputed so that
        // only the forged field is wrong). The page of block 0 is the last u32 of its record.
        atlas::AtlasDescription forged = back.description;
        forged.atlas.pages = 2;
        for (atlas::AtlasBlock& blk : forged.atlas.blocks) blk.page = std::min(blk.page, 1u);
        forged.atlas.blocks[0].page = 5;
        for (atlas::AtlasLevelStats& s : forged.atlas.stats)
            s.texels = uint64_t(s.width) * s.height * 2;
        const std::vector<uint8_t> bad = atlas::encode_atlas_description(forged);
        try {
            (void)atlas::decode_atlas_description(bad.data(), bad.size(), "forged.mca");
            ADD_FAILURE() << "a block on page 5 of 2 decoded";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("page 5 of 2"), std::string::npos) << e.what();
        }
    }
}

TEST(AtlasPages, APageBufferHandedOverWritesTheSameFiles) {
    // pack's path: fill a page, hand the buffer to write_atlas_page (its rows turned in
    // place, no copy); the files are those of the pointer overload, page by page.
    std::mt19937 rng(28);
    const std::string root = scratch_dir("AtlasPages.APageBufferHandedOver");
    const Cage cage = io::read_cage(data_path("opensubdiv-shapes/catmark_car.obj"));
    auto topology = std::make_shared<const Topology>(cage.topology());
    const MeshColors colors = random_mesh_colors(
        ColorLayout::uniform(topology, 4, Positioning::quad), 3, ColorType::u8, rng);
    const atlas::AtlasOptions options = small_pages(48);
    const atlas::MeshColorAtlas a = atlas::place_atlas(colors, options);
    ASSERT_GT(a.pages, 1u);
    const atlas::AtlasDescription d =
        atlas::describe_atlas(a, colors, options, atlas::LevelFormat::u8);
    const std::string by_pointer = root + "/pointer", handed = root + "/handed";
    std::filesystem::create_directories(by_pointer);
    std::filesystem::create_directories(handed);
    AtomicFileSet files;
    for (uint32_t p = 0; p < a.pages; ++p) {
        std::vector<float> page;
        atlas::fill_atlas_page(colors, a, 0, p, page);
        atlas::write_atlas_page(by_pointer, d, 0, p, page.data(), files);
        atlas::write_atlas_page(handed, d, 0, p, std::move(page), files);
        EXPECT_TRUE(page.empty()) << "page " << p;  // NOLINT(bugprone-use-after-move)
    }
    files.commit();
    for (uint32_t p = 0; p < a.pages; ++p) {
        const std::string name = atlas::level_file_name(0, atlas::LevelFormat::u8, p, a.pages);
        EXPECT_EQ(read_whole_file(handed + "/" + name), read_whole_file(by_pointer + "/" + name))
            << name;
    }
    // A buffer of another size than the page is refused, nothing written.
    AtomicFileSet refused;
    EXPECT_THROW(atlas::write_atlas_page(handed, d, 0, 0, std::vector<float>(5, 0.0f), refused),
                 Error);
}

}  // namespace
}  // namespace meshcolors::testing
