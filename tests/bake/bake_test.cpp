// bake_texture and texture_info: smooth and constant textures reproduced at every color,
// the seam rule, channels, progress and cancellation, and the error cases.

#include "meshcolors/bake/bake.hpp"

#include <OpenImageIO/texture.h>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "fixtures.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "test_data.hpp"

namespace meshcolors::bake {
namespace {

using testing::cow;

/// Where a texture coordinate reads the 512^2 texture under `wrap`: the cow has a few
/// UVs outside [0, 1]. Under repeat (bake's default) the periodic smooth function reads
/// itself everywhere, across the border too; under clamp the border texels' centres
/// extend outwards.
double wrapped(double s, WrapMode wrap = WrapMode::repeat) {
    if (wrap == WrapMode::clamp) return std::clamp(s, 0.5 / 512.0, 1.0 - 0.5 / 512.0);
    return wrap_coordinate(s, wrap);
}

/// The expected value of color i: the mean of f over the UVs of its face points (every
/// face around a vertex or edge color, as bake.hpp's seam rule says), computed here from
/// the topology without bake's own gathering code.
/// The face points color i is looked up at: its own for a face color, its corner or edge
/// point on every face around a vertex or edge color (cage UVs: no holes), in face order.
std::vector<FacePoint> lookup_points(const ColorLayout& layout, uint64_t i) {
    const Topology& t = layout.topology();
    const ColorSite site = layout.locate(i);
    std::vector<FacePoint> points;
    if (site.kind == SiteKind::face) {
        points.push_back(layout.site_point(site));
    } else if (site.kind == SiteKind::vertex) {
        for (const FaceCorner& fc : t.vertex_faces(site.element))
            points.push_back(layout.corner_point(fc.face, fc.corner));
    } else {
        for (const FaceCorner& fc : t.edge_faces(site.element))
            points.push_back(layout.edge_point(fc.face, fc.corner, site.i,
                                               layout.edge_resolution(site.element)));
    }
    return points;
}

double expected_color(const ColorLayout& layout, const UvMap& uvs, uint64_t i,
                      const std::function<double(double, double)>& f,
                      WrapMode wrap = WrapMode::repeat) {
    const std::vector<FacePoint> points = lookup_points(layout, i);
    double sum = 0.0;
    for (const UvSample& s : uvs.sample(points)) sum += f(wrapped(s.uv.x, wrap), wrapped(1.0 - s.uv.y, wrap));
    return points.empty() ? 0.0 : sum / double(points.size());
}

struct Deviation {
    double max = 0.0;
    double mean = 0.0;
};

/// Largest and mean deviation of every channel of `colors` from smooth_function.
Deviation deviation(const MeshColors& colors, const UvMap& uvs,
                    WrapMode wrap = WrapMode::repeat) {
    Deviation d;
    for (uint32_t c = 0; c < colors.channels(); ++c) {
        const auto f = [c](double s, double t) { return testing::smooth_function(s, t, c); };
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            const double e = std::abs(double(colors.colors().get(i, c)) -
                                      expected_color(colors.layout(), uvs, i, f, wrap));
            d.max = std::max(d.max, e);
            d.mean += e;
        }
    }
    d.mean /= double(colors.num_colors() * colors.channels());
    return d;
}

// Smooth texture, 512^2, f = 0.5 + 0.4 sin(2 pi s) cos(2 pi t). A filtered lookup of a
// smooth function differs from the point value by the filter's blur (~ (2 pi w)^2 f / 2
// for a footprint of w in texture units: w <= 0.003 on the cow at R = 8, so ~1e-4) plus
// bilinear/bicubic interpolation between texels (~ (2 pi / 512)^2 / 8 * 0.4 ~ 1e-5) and
// the MIP levels OpenImageIO builds. Measured on the cow at R = 8: max 0.00008, mean 9e-6
// (both channels, f32 colors, repeat wrap; 0.0031 with clamp, whose border texels
// differ from the function beyond the square). The thresholds leave a factor of 1.6 on the max and 10 on
// the mean; a flipped t (channel 1) or a dropped seam face gives errors of 0.1 and more.
TEST(Bake, SmoothTextureIsReproducedAtEveryColor) {
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 8);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    BakeOptions options;
    options.type = ColorType::f32;
    const MeshColors colors = bake_texture(layout, uvs, testing::smooth_texture(), options);
    ASSERT_EQ(colors.channels(), 2u);
    ASSERT_EQ(colors.num_colors(), layout.num_colors());
    const Deviation d = deviation(colors, uvs);
    std::printf("smooth texture on the cow, R = 8: max error %.5f, mean %.6f\n", d.max, d.mean);
    EXPECT_LT(d.max, 0.005);
    EXPECT_LT(d.mean, 1e-4);
}

TEST(Bake, WrapModesReadOutsideTheSquareAsTheySay) {
    // The cow has UVs outside [0, 1]. Baked with clamp, the colors there follow the border
    // texels; with repeat (the default) the periodic function itself; with mirror its
    // reflection. Each matches its own expectation, and clamp and repeat differ there.
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 8);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    BakeOptions options;
    options.type = ColorType::f32;
    std::vector<MeshColors> baked;
    for (WrapMode wrap : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror}) {
        options.wrap = wrap;
        baked.push_back(bake_texture(layout, uvs, testing::smooth_texture(), options));
        const Deviation d = deviation(baked.back(), uvs, wrap);
        std::printf("wrap %s: max error %.5f, mean %.6f\n", to_string(wrap), d.max, d.mean);
        // Measured: repeat 0.00008, clamp 0.0031, mirror 0.0066 (a bilinear tap in the
        // outer half texel reads the border texel twice, as GL_MIRRORED_REPEAT does).
        EXPECT_LT(d.max, wrap == WrapMode::mirror ? 0.01 : 0.005) << to_string(wrap);
    }
    double largest = 0.0;
    for (uint64_t i = 0; i < layout.num_colors(); ++i)
        for (uint32_t c = 0; c < 2; ++c)
            largest = std::max(largest, std::abs(double(baked[0].colors().get(i, c)) -
                                                 double(baked[1].colors().get(i, c))));
    EXPECT_GT(largest, 0.05);
}

TEST(Bake, SmoothTextureOnTheLoopLimitUvs) {
    subdiv::SurfaceOptions options;
    options.scheme = subdiv::Scheme::loop;
    const subdiv::LimitSurface surface = subdiv::LimitSurface::build(cow().cage, options);
    const UvMap uvs = UvMap::from_surface(cow().cage, surface);
    const ColorLayout layout =
        ColorLayout::uniform(cow().topology, 4, Positioning::quad, surface.division());
    BakeOptions bake;
    bake.type = ColorType::f32;
    const MeshColors colors = bake_texture(layout, uvs, testing::smooth_texture(), bake);
    const Deviation d = deviation(colors, uvs);
    std::printf("smooth texture on the cow (Loop UVs), R = 4: max error %.5f, mean %.6f\n", d.max,
                d.mean);
    // Measured: max 0.0058, mean 1.8e-5 (coarser lattice, so wider footprints).
    EXPECT_LT(d.max, 0.01);
    EXPECT_LT(d.mean, 2e-4);
}

TEST(Bake, WiderFiltersBlurMore) {
    // The footprint follows the lattice step: a wide filter averages the sine away.
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 2);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    BakeOptions narrow, wide;
    narrow.type = wide.type = ColorType::f32;
    wide.filter_width = 64.0f;
    const Deviation dn =
        deviation(bake_texture(layout, uvs, testing::smooth_texture(), narrow), uvs);
    const Deviation dw = deviation(bake_texture(layout, uvs, testing::smooth_texture(), wide), uvs);
    EXPECT_GT(dw.mean, 2.0 * dn.mean);
}

TEST(Bake, ConstantTextureGivesTheConstantEverywhere) {
    const std::string texture = testing::constant_texture(153, 40, 220);
    for (FaceDivision division : {FaceDivision::natural, FaceDivision::quads}) {
        const ColorLayout layout =
            ColorLayout::uniform(cow().topology, 4, Positioning::quad, division);
        const UvMap uvs = UvMap::from_cage(cow().cage, division);
        const MeshColors colors = bake_texture(layout, uvs, texture);
        ASSERT_EQ(colors.channels(), 3u);
        ASSERT_EQ(colors.type(), ColorType::u8);
        const float expected[3] = {153.0f / 255, 40.0f / 255, 220.0f / 255};
        for (uint64_t i = 0; i < colors.num_colors(); ++i)
            for (uint32_t c = 0; c < 3; ++c)
                ASSERT_NEAR(colors.colors().get(i, c), expected[c], 1.0f / 255 + 1e-6f)
                    << "color " << i << " channel " << c;
    }
}

TEST(Bake, ChannelsAndTypes) {
    const std::string texture = testing::constant_texture(10, 20, 30);
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 1);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    BakeOptions options;
    options.channels = 2;
    options.type = ColorType::f16;
    const MeshColors two = bake_texture(layout, uvs, texture, options);
    EXPECT_EQ(two.channels(), 2u);
    EXPECT_EQ(two.type(), ColorType::f16);
    EXPECT_NEAR(two.colors().get(5, 1), 20.0f / 255, 1e-3f);
    options.channels = 4;  // more than the texture has
    EXPECT_THROW(bake_texture(layout, uvs, texture, options), Error);
}

TEST(Bake, TextureInfoReadsTheHeader) {
    const TextureInfo info = texture_info(testing::data_path("spot/cow_texture.png"));
    EXPECT_EQ(info.width, 1024u);
    EXPECT_EQ(info.height, 1024u);
    EXPECT_EQ(info.channels, 3u);
    EXPECT_EQ(info.texels(), 1024u * 1024u);
    EXPECT_EQ(info.bytes, 1024u * 1024u * 3u);
    const TextureInfo smooth = texture_info(testing::smooth_texture());
    EXPECT_EQ(smooth.channels, 2u);
    EXPECT_EQ(smooth.bytes, 512u * 512u * 2u * 4u);
}

TEST(Bake, ProgressIsReportedAndCanCancel) {
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 16);  // > 1 batch
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    const std::string texture = testing::constant_texture(1, 2, 3);
    std::vector<uint64_t> done;
    BakeOptions options;
    options.progress = [&](uint64_t d, uint64_t total) {
        EXPECT_EQ(total, layout.num_colors());
        done.push_back(d);
        return true;
    };
    bake_texture(layout, uvs, texture, options);
    ASSERT_GE(done.size(), 2u);
    EXPECT_TRUE(std::is_sorted(done.begin(), done.end()));
    EXPECT_EQ(done.back(), layout.num_colors());

    int calls = 0;
    options.progress = [&](uint64_t, uint64_t) { return ++calls < 2; };
    try {
        bake_texture(layout, uvs, texture, options);
        ADD_FAILURE() << "not cancelled";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::cancelled);
        EXPECT_STREQ(e.what(), "bake cancelled");
    }
    EXPECT_EQ(calls, 2);
}

TEST(Bake, UnreadableTexturesNameTheFile) {
    const ColorLayout layout = ColorLayout::uniform(cow().topology, 1);
    const UvMap uvs = UvMap::from_cage(cow().cage, FaceDivision::natural);
    const std::string dir = testing::scratch_dir("bake_unreadable");
    const std::string missing = dir + "/missing.png";
    const std::string garbage = dir + "/garbage.png";
    std::ofstream(garbage) << "this is not a PNG file\n";
    for (const std::string& path : {missing, garbage}) {
        try {
            bake_texture(layout, uvs, path);
            ADD_FAILURE() << path << " was read";
        } catch (const Error& e) {
            // A file that cannot be opened is an I/O failure; one that opens but is no
            // image is input this build cannot read.
            EXPECT_EQ(e.code(), path == missing ? ErrorCode::io : ErrorCode::unsupported);
            EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
        }
        EXPECT_THROW(texture_info(path), Error);
    }
}

TEST(Bake, RejectsALayoutOfAnotherDivision) {
    const ColorLayout natural = ColorLayout::uniform(cow().topology, 2);
    const UvMap quads = UvMap::from_cage(cow().cage, FaceDivision::quads);
    try {
        bake_texture(natural, quads, testing::constant_texture(1, 2, 3));
        ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        const std::string m = e.what();
        EXPECT_NE(m.find("natural"), std::string::npos) << m;
        EXPECT_NE(m.find("quads"), std::string::npos) << m;
    }
    // And a layout of another cage.
    const testing::BakeCage hand =
        testing::load_bake_cage(testing::data_path("opensubdiv-shapes/catmark_righthanded.obj"));
    EXPECT_THROW(bake_texture(ColorLayout::uniform(hand.topology, 2),
                              UvMap::from_cage(cow().cage, FaceDivision::natural),
                              testing::constant_texture(1, 2, 3)),
                 Error);
}

TEST(Bake, HoleFacesDoNotEnterSharedColors) {
    // catmark_hole_test1: vertex colors between a hole and other faces take those faces'
    // limit UVs only. A linear texture is reproduced exactly by any symmetric filter, so
    // the colors match the mean of the function over those UVs (the hole's cage UVs
    // would pull them elsewhere).
    const testing::BakeCage c =
        testing::load_bake_cage(testing::data_path("opensubdiv-shapes/catmark_hole_test1.obj"));
    const subdiv::LimitSurface surface =
        subdiv::LimitSurface::build(c.cage, subdiv::SurfaceOptions{});
    const UvMap uvs = UvMap::from_surface(c.cage, surface);
    const ColorLayout layout =
        ColorLayout::uniform(c.topology, 4, Positioning::quad, surface.division());
    BakeOptions options;
    options.type = ColorType::f32;
    const MeshColors colors = bake_texture(layout, uvs, testing::linear_texture(), options);
    const Topology& t = layout.topology();
    uint32_t checked = 0;
    for (uint32_t v = 0; v < t.num_vertices(); ++v) {
        std::vector<FacePoint> points;
        bool next_to_hole = false;
        for (const FaceCorner& fc : t.vertex_faces(v)) {
            if (surface.is_hole(fc.face))
                next_to_hole = true;
            else
                points.push_back(layout.corner_point(fc.face, fc.corner));
        }
        if (!next_to_hole || points.empty()) continue;
        double sum = 0.0;
        for (const UvSample& s : uvs.sample(points))
            sum += testing::linear_function(s.uv.x, 1.0 - s.uv.y);
        EXPECT_NEAR(colors.colors().get(v, 0), sum / double(points.size()), 0.002)
            << "vertex " << v;
        ++checked;
    }
    EXPECT_GT(checked, 0u);
}

/// Bake's colors computed the plain way, for comparison: one scalar OpenImageIO lookup per
/// face point of lookup_points (TextureSystem::texture with a TextureOpt), summed in face
/// order in float and scaled by 1 / count, as bake.hpp says.
std::vector<float> scalar_lookups(const ColorLayout& layout, const UvMap& uvs,
                                  const std::string& texture, uint32_t channels) {
    OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
    ts->attribute("automip", 1);
    ts->attribute("autotile", 0);
    OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(OIIO::ustring(texture));
    OIIO::TextureSystem::Perthread* thread = ts->create_thread_info();
    OIIO::TextureOpt opt;
    opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
    std::vector<float> out(layout.num_colors() * channels, 0.0f);
    for (uint64_t i = 0; i < layout.num_colors(); ++i) {
        const std::vector<FacePoint> points = lookup_points(layout, i);
        if (points.empty()) continue;
        const std::vector<UvSample> samples = uvs.sample(points);
        float sum[4] = {0, 0, 0, 0}, value[4];
        for (size_t p = 0; p < points.size(); ++p) {
            const UvSample& s = samples[p];
            const float h = 1.0f / float(layout.lattice_resolution(points[p].face));
            EXPECT_TRUE(ts->texture(handle, thread, opt, float(s.uv.x), float(1.0 - s.uv.y),
                                    float(s.duv_du.x) * h, float(-s.duv_du.y) * h,
                                    float(s.duv_dv.x) * h, float(-s.duv_dv.y) * h, int(channels),
                                    value));
            for (uint32_t c = 0; c < channels; ++c) sum[c] += value[c];
        }
        const float w = 1.0f / float(points.size());
        for (uint32_t c = 0; c < channels; ++c) out[i * channels + c] = sum[c] * w;
    }
    ts->destroy_thread_info(thread);
    OIIO::TextureSystem::destroy(ts, true);
    return out;
}

TEST(Bake, ColorsAreTheMeanOfScalarLookupsForAnyThreadCount) {
    // Batched lookups in TBB chunks are the scalar lookups, bit for bit, at 1 and 2
    // threads: on the cow (triangles and quads, UV seams) and on every bundled shape with
    // UVs under the Catmull-Clark division (divided faces, sub-face footprints).
    std::vector<std::pair<std::string, FaceDivision>> shapes = {
        {testing::spot_cow(), FaceDivision::natural}};
    for (const char* name : {"catmark_nonquads", "catmark_fvar_bound1", "loop_fvar_bound0",
                             "bilinear_nonquads1", "catmark_torus"})
        shapes.push_back({testing::data_path(std::string("opensubdiv-shapes/") + name + ".obj"),
                          FaceDivision::quads});
    const std::string texture = testing::smooth_texture();
    for (const auto& [path, division] : shapes) {
        SCOPED_TRACE(path);
        const testing::BakeCage c = testing::load_bake_cage(path);
        const UvMap uvs = UvMap::from_cage(c.cage, division);
        const ColorLayout layout = ColorLayout::uniform(c.topology, path == shapes[0].first ? 3 : 5,
                                                        Positioning::quad, division);
        const std::vector<float> reference = scalar_lookups(layout, uvs, texture, 2);
        for (int threads : {1, 2}) {
            tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            BakeOptions options;
            options.type = ColorType::f32;
            const MeshColors colors = bake_texture(layout, uvs, texture, options);
            uint64_t differ = 0;
            for (uint64_t i = 0; i < layout.num_colors(); ++i)
                for (uint32_t ch = 0; ch < 2; ++ch)
                    differ += colors.colors().get(i, ch) != reference[i * 2 + ch];
            EXPECT_EQ(differ, 0u) << threads << " threads, " << layout.num_colors() << " colors";
        }
    }
}

}  // namespace
}  // namespace meshcolors::bake
