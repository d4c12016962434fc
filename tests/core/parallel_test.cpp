// The core stages that run on TBB give the same bytes for any thread count: fills, color
// positions and mip-maps, on every bundled cage and on a torus large enough for many
// chunks; and the streamed .mcol file paths write and read exactly what the in-memory
// encoder and decoder do.

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <glm/common.hpp>
#include <initializer_list>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../../bench/bench_torus.hpp"
#include "fixtures.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/edit.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/mipmap.hpp"

namespace meshcolors {
namespace {

using testing::loaded_cages;

/// fn() run with TBB limited to `threads` threads.
template <typename Fn>
auto with_threads(size_t threads, Fn&& fn) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return fn();
}

/// A bundled cage, or the generated torus (128 x 64 quads: many chunks of every loop).
struct Model {
    std::string name;
    Cage cage;
    std::shared_ptr<const Topology> topology;
};

std::vector<Model> models() {
    std::vector<Model> out;
    for (const auto& c : loaded_cages()) out.push_back({c.name, c.cage, c.topology});
    Cage torus = bench::torus_cage(128, 64);
    auto topology = std::make_shared<const Topology>(torus.topology());
    out.push_back({"torus 128 x 64", std::move(torus), std::move(topology)});
    return out;
}

glm::vec3 box_min(const Cage& cage) {
    glm::vec3 m(1e30f);
    for (const auto& p : cage.positions) m = glm::min(m, p);
    return m;
}
glm::vec3 box_max(const Cage& cage) {
    glm::vec3 m(-1e30f);
    for (const auto& p : cage.positions) m = glm::max(m, p);
    return m;
}

TEST(Parallel, FillsAndPositionsAreTheSameForAnyThreadCount) {
    for (const Model& m : models()) {
        SCOPED_TRACE(m.name);
        const ColorLayout layout = ColorLayout::uniform(m.topology, 8);
        const FillFunction noise = builtin_fill("noise", box_min(m.cage), box_max(m.cage), 3);
        auto positions_with = [&](size_t threads) {
            return with_threads(threads, [&] { return color_positions(m.cage, layout); });
        };
        const std::vector<glm::vec3> p1 = positions_with(1), p2 = positions_with(2);
        ASSERT_EQ(p1.size(), layout.num_colors());
        ASSERT_EQ(std::memcmp(p1.data(), p2.data(), p1.size() * sizeof(glm::vec3)), 0);

        // The ranged form gives the same positions, in any piece.
        std::vector<glm::vec3> piece(p1.size());
        const uint64_t cut = p1.size() / 3;
        color_positions(m.cage, layout, 0, cut, piece.data());
        color_positions(m.cage, layout, cut, p1.size(), piece.data() + cut);
        ASSERT_EQ(std::memcmp(p1.data(), piece.data(), p1.size() * sizeof(glm::vec3)), 0);

        for (ColorType type : {ColorType::u8, ColorType::f32}) {
            auto fill_with = [&](size_t threads, bool in_place) {
                return with_threads(threads, [&] {
                    MeshColors colors(layout, 3, type);
                    if (in_place)
                        fill_on_cage(colors, m.cage, noise);
                    else
                        fill(colors, p1, noise);
                    return colors;
                });
            };
            const MeshColors reference = fill_with(1, false);
            EXPECT_TRUE(fill_with(2, false).colors() == reference.colors());
            // Filling in place (positions computed chunk by chunk) is the same fill.
            EXPECT_TRUE(fill_with(1, true).colors() == reference.colors());
            EXPECT_TRUE(fill_with(2, true).colors() == reference.colors());
        }
    }
}

/// Cage position of color i the plain way: locate its site, take site_point and
/// cage_position (the cage's own position for vertex colors).
glm::vec3 located_position(const Cage& cage, const ColorLayout& layout, uint64_t i) {
    const ColorSite site = layout.locate(i);
    if (site.kind == SiteKind::vertex) return cage.positions[site.element];
    return cage_position(cage, layout, layout.site_point(site));
}

TEST(Parallel, PositionsWalkEveryLatticeAsLocateAndSitePointDo) {
    // fill_on_cage and color_positions walk each face's lattice instead of locating every
    // color: the same bits as locate + site_point + cage_position, on every bundled cage
    // and both divisions, with mixed face resolutions (1 to 6: empty faces, triangles with
    // one row, divided faces with and without spokes), whole or cut anywhere, 1 or 2 threads.
    std::mt19937 random(14);
    for (const Model& m : models()) {
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            SCOPED_TRACE(m.name + (division == FaceDivision::quads ? ", quads" : ", natural"));
            std::vector<uint32_t> resolutions(m.topology->num_faces());
            for (uint32_t f = 0; f < resolutions.size(); ++f) resolutions[f] = 1 + (f * 7) % 6;
            const ColorLayout layout =
                ColorLayout::build(m.topology, resolutions, {}, Positioning::quad, division);
            const uint64_t n = layout.num_colors();
            std::vector<glm::vec3> reference(n);
            for (uint64_t i = 0; i < n; ++i) reference[i] = located_position(m.cage, layout, i);
            for (size_t threads : {1, 2}) {
                const std::vector<glm::vec3> whole =
                    with_threads(threads, [&] { return color_positions(m.cage, layout); });
                ASSERT_EQ(whole.size(), n);
                EXPECT_EQ(std::memcmp(whole.data(), reference.data(), n * sizeof(glm::vec3)), 0);
            }
            std::vector<glm::vec3> pieces(n);
            uint64_t begin = 0;
            while (begin < n) {
                const uint64_t end = std::min(n, begin + 1 + random() % 97);
                color_positions(m.cage, layout, begin, end, pieces.data() + begin);
                begin = end;
            }
            EXPECT_EQ(std::memcmp(pieces.data(), reference.data(), n * sizeof(glm::vec3)), 0);

            const FillFunction position = builtin_fill("position", m.cage, 3);
            MeshColors expected(layout, 3, ColorType::f32);
            fill(expected, reference, position);
            for (size_t threads : {1, 2}) {
                MeshColors colors(layout, 3, ColorType::f32);
                with_threads(threads, [&] {
                    fill_on_cage(colors, m.cage, position);
                    return 0;
                });
                EXPECT_TRUE(colors.colors() == expected.colors()) << threads << " threads";
            }
        }
    }
}

TEST(Parallel, BuiltinFillsWriteBlocksAsOneCallPerColorDoes) {
    // fill and fill_on_cage hand a built-in fill whole blocks of positions and write each
    // block with one ColorBuffer::set_colors; any other FillFunction is called per color.
    // Both give the bytes of calling the fill per color and setting every channel, for
    // every built-in fill, color type and 1 or 4 channels (RGB and a repeat), at 1 and 2
    // threads.
    for (const Model& m : models()) {
        SCOPED_TRACE(m.name);
        const ColorLayout layout = ColorLayout::uniform(m.topology, 5);
        const std::vector<glm::vec3> positions = color_positions(m.cage, layout);
        for (const char* name : {"checker", "noise", "position", "linear", "constant:0.3"}) {
            for (uint32_t channels : {1u, 4u}) {
                const FillFunction builtin = builtin_fill(name, m.cage, channels);
                const FillFunction wrapped = [&](const glm::vec3& p, float* out) {
                    builtin(p, out);
                };
                for (ColorType type : {ColorType::u8, ColorType::f16, ColorType::f32}) {
                    SCOPED_TRACE(std::string(name) + ", " + std::to_string(channels) + " " +
                                 to_string(type));
                    MeshColors expected(layout, channels, type);
                    float value[kMaxChannels];
                    for (uint64_t i = 0; i < positions.size(); ++i) {
                        builtin(positions[i], value);
                        for (uint32_t c = 0; c < channels; ++c)
                            expected.colors().set(i, c, value[c]);
                    }
                    for (size_t threads : {1, 2}) {
                        for (const FillFunction* fn : {&builtin, &wrapped}) {
                            MeshColors on_cage(layout, channels, type),
                                given(layout, channels, type);
                            with_threads(threads, [&] {
                                fill_on_cage(on_cage, m.cage, *fn);
                                fill(given, positions, *fn);
                                return 0;
                            });
                            EXPECT_TRUE(on_cage.colors() == expected.colors()) << threads;
                            EXPECT_TRUE(given.colors() == expected.colors()) << threads;
                        }
                    }
                }
            }
        }
    }
}

TEST(Parallel, FillOnCageReportsProgressAndCancels) {
    Cage torus = bench::torus_cage(256, 256);
    MeshColors colors(ColorLayout::uniform(std::make_shared<const Topology>(torus.topology()), 8),
                      1, ColorType::u8);
    const FillFunction constant = builtin_fill("constant:0.5", glm::vec3(0), glm::vec3(1), 1);
    uint64_t last = 0, calls = 0;
    fill_on_cage(colors, torus, constant, [&](uint64_t done, uint64_t total) {
        EXPECT_GT(done, last);
        EXPECT_EQ(total, colors.num_colors());
        last = done;
        ++calls;
        return true;
    });
    EXPECT_EQ(last, colors.num_colors());
    EXPECT_GT(calls, 1u);
    try {
        fill_on_cage(colors, torus, constant, [](uint64_t, uint64_t) { return false; });
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
    }
}

/// build_mip_chain of `base` with 1 thread against each of `thread_counts` (several runs
/// with more threads than cores).
void expect_same_mip_chains(const MeshColors& base, std::initializer_list<size_t> thread_counts) {
    const auto one = with_threads(1, [&] { return build_mip_chain(base); });
    for (size_t threads : thread_counts) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const auto other = with_threads(threads, [&] { return build_mip_chain(base); });
        ASSERT_EQ(one.size(), other.size());
        for (size_t l = 0; l < one.size(); ++l)
            ASSERT_TRUE(one[l].colors() == other[l].colors()) << "level " << l;
    }
}

// Edits copy or resample every new color on TBB (detail::apply_plan): the same colors
// and counts for any thread count, with random resolutions (so colors are resampled, not
// only copied) on every bundled cage and the torus (many chunks of every loop).
TEST(Parallel, EditsAreTheSameForAnyThreadCount) {
    std::mt19937 rng(11);
    uint64_t resampled = 0;
    for (const Model& m : models()) {
        const ColorLayout l =
            testing::random_layout(m.topology, rng, 8, false, true, Positioning::quad);
        const MeshColors mc = testing::random_colors(l, 3, ColorType::f32, rng);
        std::vector<uint32_t> faces;
        for (uint32_t f = 0; f < m.topology->num_faces(); f += 2) faces.push_back(f);
        const std::pair<std::string, std::function<EditResult()>> edits[] = {
            {"subdivide_faces", [&] { return subdivide_faces(m.cage, mc, faces); }},
            {"split_face quads", [&] { return split_face(m.cage, mc, faces, FaceSplit::quads); }},
            {"split_edge", [&] { return split_edge(m.cage, mc, 0, 0.3f); }},
        };
        for (const auto& [name, edit] : edits) {
            const std::string what = m.name + ": " + name;
            EditResult one;
            try {
                one = with_threads(1, edit);
            } catch (const Error&) {
                continue;  // refused on this cage (non-manifold or degenerate result)
            }
            resampled += one.colors_resampled;
            for (size_t threads : {2, 4}) {
                const EditResult r = with_threads(threads, edit);
                ASSERT_EQ(r.colors.num_colors(), one.colors.num_colors()) << what;
                EXPECT_EQ(r.colors_copied, one.colors_copied) << what << ", " << threads;
                EXPECT_EQ(r.colors_resampled, one.colors_resampled) << what << ", " << threads;
                EXPECT_EQ(0, std::memcmp(r.colors.colors().data(), one.colors.colors().data(),
                                         one.colors.colors().size_bytes()))
                    << what << ", " << threads << " threads";
            }
        }
    }
    EXPECT_GT(resampled, 0u);  // the loops that evaluate ran, not only the copies
}

TEST(Parallel, MipChainsAreTheSameForAnyThreadCount) {
    std::mt19937 rng(5);
    for (const Model& m : models()) {
        SCOPED_TRACE(m.name);
        for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
            const ColorLayout layout =
                testing::random_layout(m.topology, rng, 8, true, true, Positioning::quad, division);
            for (ColorType type : {ColorType::u8, ColorType::f32}) {
                expect_same_mip_chains(testing::random_colors(layout, 3, type, rng),
                                       {2, 4, 2, 4});
            }
        }
    }
}

TEST(Parallel, MipChainsOfManyFacesAreTheSameForAnyThreadCount) {
    // 256 x 256 quads at R = 4 (1M float colors): 256 chunks of the gather, each sharing
    // edge and vertex colors with its neighbours, run with up to 8 threads. (A race whose
    // window is one addition, shared colors summed in place, did not show here on the
    // loaded 2-core dev VM: docs/performance.md.)
    std::mt19937 rng(21);
    const auto topology = bench::torus_topology(256);
    expect_same_mip_chains(
        testing::random_colors(ColorLayout::uniform(topology, 4), 3, ColorType::f32, rng),
        {2, 4, 8, 4, 8});
}

TEST(Parallel, StreamedFilesAreTheEncodedBytes) {
    const std::string dir = ::testing::TempDir() + "/meshcolors_parallel_test";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/colors.mcol";
    std::mt19937 rng(9);
    for (const Model& m : models()) {
        SCOPED_TRACE(m.name);
        for (ColorType type : {ColorType::u8, ColorType::f16, ColorType::f32}) {
            const bool uniform = rng() % 2;
            const ColorLayout layout = uniform
                                           ? ColorLayout::uniform(m.topology, 4)
                                           : testing::random_layout(m.topology, rng, 8, false,
                                                                    rng() % 2, Positioning::quad);
            const MeshColors colors = testing::random_colors(layout, 2, type, rng);
            write_mesh_colors(path, colors);
            const std::vector<uint8_t> encoded = encode_mesh_colors(colors);
            ASSERT_EQ(read_whole_file(path), encoded);
            const MeshColors back = read_mesh_colors(path, m.topology);
            EXPECT_TRUE(back.colors() == colors.colors());
            EXPECT_EQ(back.layout().face_resolutions(), layout.face_resolutions());
            EXPECT_EQ(back.layout().edge_resolutions(), layout.edge_resolutions());
            const MeshColorsFileInfo info = read_mesh_colors_info(path);
            EXPECT_EQ(info.num_colors, colors.num_colors());
            EXPECT_EQ(info.type, type);
        }
    }
    std::filesystem::remove_all(dir);
}

TEST(Parallel, StreamedReadingChecksTheWholeFile) {
    // A flipped byte anywhere (header, resolutions, colors, checksum) is found by the
    // chunked checksum before any color is read.
    const Model m = models().back();
    std::mt19937 rng(3);
    const MeshColors colors = testing::random_colors(
        testing::random_layout(m.topology, rng, 8, false, true, Positioning::quad), 3,
        ColorType::u8, rng);
    const std::vector<uint8_t> good = encode_mesh_colors(colors);
    const std::string dir = ::testing::TempDir() + "/meshcolors_parallel_flip";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/flipped.mcol";
    for (size_t at : {size_t(70), good.size() / 2, good.size() - 5, good.size() - 1}) {
        std::vector<uint8_t> bad = good;
        bad[at] ^= 0x10;
        write_file_atomically(path, bad.data(), bad.size());
        try {
            read_mesh_colors(path, m.topology);
            ADD_FAILURE() << "read a file with byte " << at << " flipped";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::corrupt_file);
            EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
        }
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace meshcolors
