// Exported assets (docs/atlas.md, "Exporting"), read back independently of the library:
// the OBJ and MTL by a reader written here (not the io layer's), the PNG through
// OpenImageIO (io::read_image), the .glb through tinygltf.
//
// The OBJ property, on every bundled cage (quads, triangles, N-gons; random power-of-two
// face resolutions, so edges and faces differ): a face point's UV, interpolated from its
// OBJ face's corner `vt`s (bilinear on quads, corners (0,0), (1,0), (1,1), (0,1);
// barycentric on triangles), sampled from the PNG with the GL bilinear rule (texel centres
// at (i + 1/2) / W, v = 0 at the bottom row), gives
//   (a) what the project's own GPU lookup gives (atlas::sample_atlas), within 8-bit
//       rounding of the texels, everywhere, on every face kind;
//   (b) the linear mesh color evaluation, within 8-bit rounding: on quads and sub-faces
//       everywhere, on triangles (pairs and lone ones) at lattice points and on edges, and
//       inside triangle cells (and triangle_pair quads) within a quarter of the cell's
//       twist |c00 + c11 - c10 - c01| (docs/atlas.md, "Exactness"), read from the 8-bit
//       texels, plus twice the rounding.
// The colors are smooth (a linear function of position in [0.25, 0.75]) so that no lone
// triangle needs its c0 shifted (checked); ShiftedTexelsBound covers the shift.

#include "meshcolors/exchange/export.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/common.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "test_data.hpp"

namespace meshcolors::testing {
namespace {

constexpr float kEightBit = 0.5f / 255.0f;  // rounding of a texel to 8 bits
constexpr float kTol = kEightBit + 2e-4f;   // plus float coordinates and weights

// --- an OBJ/MTL reader of the test's own --------------------------------------------

struct ObjCorner {
    int v = -1, vt = -1;  // 0-based
};
struct ObjText {
    std::vector<glm::vec3> v;
    std::vector<glm::vec2> vt;
    std::vector<std::vector<ObjCorner>> faces;
    std::vector<std::string> tags;  // `t` lines verbatim
    std::string mtllib, usemtl;
};

std::string slurp(const std::string& path) {
    std::ifstream file(path, std::ios::binary);
    std::ostringstream s;
    s << file.rdbuf();
    return s.str();
}

ObjText read_obj_text(const std::string& path) {
    ObjText obj;
    std::istringstream in(slurp(path));
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "v") {
            glm::vec3 p;
            ls >> p.x >> p.y >> p.z;
            obj.v.push_back(p);
        } else if (key == "vt") {
            glm::vec2 t;
            ls >> t.x >> t.y;
            obj.vt.push_back(t);
        } else if (key == "f") {
            std::vector<ObjCorner> face;
            std::string corner;
            while (ls >> corner) {
                ObjCorner c;
                const size_t slash = corner.find('/');
                c.v = std::stoi(corner.substr(0, slash)) - 1;
                if (slash != std::string::npos) c.vt = std::stoi(corner.substr(slash + 1)) - 1;
                face.push_back(c);
            }
            obj.faces.push_back(face);
        } else if (key == "t") {
            obj.tags.push_back(line);
        } else if (key == "mtllib") {
            ls >> obj.mtllib;
        } else if (key == "usemtl") {
            ls >> obj.usemtl;
        }
    }
    return obj;
}

// map_Kd of material `name` in an MTL file.
std::string mtl_texture(const std::string& path, const std::string& name) {
    std::istringstream in(slurp(path));
    std::string line, current, texture;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string key;
        ls >> key;
        if (key == "newmtl") ls >> current;
        if (key == "map_Kd" && current == name) ls >> texture;
    }
    return texture;
}

// --- the GL bilinear rule on an image read from disk --------------------------------

// Texture lookup at normalised (s, t), t = 0 at the bottom row (the image's last row),
// texel centres at (i + 1/2) / size, clamp to edge; also the bilinear cell's largest twist.
void sample_gl(const io::Image& image, glm::vec2 st, float* out, float* twist = nullptr) {
    const double x = double(st.x) * image.width - 0.5, y = double(st.y) * image.height - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const double fx = x - x0, fy = y - y0;
    auto clampi = [](double v, uint32_t n) {
        return v < 0 ? 0u : (v > double(n - 1) ? n - 1 : uint32_t(v));
    };
    const uint32_t xa = clampi(x0, image.width), xb = clampi(x0 + 1, image.width);
    const uint32_t ya = clampi(y0, image.height), yb = clampi(y0 + 1, image.height);
    auto at = [&](uint32_t ix, uint32_t iy, uint32_t c) {
        return double(image.at(ix, image.height - 1 - iy, c));  // row iy from the bottom
    };
    if (twist) *twist = 0.0f;
    for (uint32_t c = 0; c < image.channels; ++c) {
        const double b = at(xa, ya, c) + fx * (at(xb, ya, c) - at(xa, ya, c));
        const double t = at(xa, yb, c) + fx * (at(xb, yb, c) - at(xa, yb, c));
        out[c] = float(b + fy * (t - b));
        if (twist)
            *twist = std::max(*twist, float(std::fabs(at(xa, ya, c) + at(xb, yb, c) -
                                                      at(xb, ya, c) - at(xa, yb, c))));
    }
}

// The UV of (u, v) over an OBJ face: bilinear over 4 corners, barycentric over 3.
glm::vec2 interpolate_uv(const ObjText& obj, size_t face, float u, float v) {
    const std::vector<ObjCorner>& f = obj.faces[face];
    auto t = [&](size_t k) { return obj.vt[size_t(f[k].vt)]; };
    if (f.size() == 3) return (1.0f - u - v) * t(0) + u * t(1) + v * t(2);
    return (1.0f - u) * (1.0f - v) * t(0) + u * (1.0f - v) * t(1) + u * v * t(2) +
           (1.0f - u) * v * t(3);
}

// --- the cases ----------------------------------------------------------------------

struct ExportCase {
    std::string name;
    Cage cage;
    std::shared_ptr<const Topology> topology;
    FaceDivision division;
};

// Every bundled cage whose topology builds, with its scheme's division (catmark and
// bilinear: quads; loop and the cow: natural) and, for polygon cages with non-quads, the
// other division too.
const std::vector<ExportCase>& export_cases() {
    static const std::vector<ExportCase> cases = [] {
        std::vector<ExportCase> out;
        for (const std::string& path : all_cages()) {
            ExportCase c;
            c.name = shape_name(path);
            try {
                c.cage = io::read_cage(path);
                c.topology = std::make_shared<const Topology>(c.cage.topology());
            } catch (const Error&) {
                continue;  // non-manifold cages: not what this test is about
            }
            const bool quads =
                c.name.rfind("catmark_", 0) == 0 || c.name.rfind("bilinear_", 0) == 0;
            c.division = quads ? FaceDivision::quads : FaceDivision::natural;
            out.push_back(c);
            const bool non_quads = std::any_of(c.cage.face_sizes.begin(), c.cage.face_sizes.end(),
                                               [](uint32_t n) { return n != 4; });
            if (quads && non_quads) {  // the cage's own polygons: triangles kept, N-gons divided
                c.name += "-natural";
                c.division = FaceDivision::natural;
                out.push_back(c);
            }
        }
        return out;
    }();
    return cases;
}

// The case of one cage by name, or null.
const ExportCase* find_case(const std::string& name) {
    for (const ExportCase& c : export_cases())
        if (c.name == name) return &c;
    return nullptr;
}

// u8 mesh colors: a linear function of the cage position, in [0.25, 0.75], 3 channels.
MeshColors smooth_colors(const ExportCase& c, const ColorLayout& layout) {
    MeshColors colors(layout, 3, ColorType::u8);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : c.cage.positions) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    const FillFunction position = builtin_fill("position", lo, hi, 3);
    fill(colors, color_positions(c.cage, layout), [&](const glm::vec3& p, float* out) {
        position(p, out);
        for (int k = 0; k < 3; ++k) out[k] = 0.25f + 0.5f * out[k];
    });
    return colors;
}

ColorLayout random_layout(const ExportCase& c, std::mt19937& rng, Positioning positioning) {
    std::uniform_int_distribution<uint32_t> d(1, 3);
    std::vector<uint32_t> face(c.topology->num_faces());
    for (auto& r : face) r = 1u << d(rng);
    return ColorLayout::build(c.topology, face, {}, positioning, c.division);
}

// Points of face f (sub-face s) to check: lattice points of its block, points on its
// border, random interior points. `border` and `lattice` say which kind each is.
struct CheckPoint {
    FacePoint p;
    bool on_lattice_or_border;
};
std::vector<CheckPoint> check_points(const ColorLayout& layout, const atlas::MeshColorAtlas& a,
                                     uint32_t f, uint32_t s, std::mt19937& rng) {
    std::uniform_real_distribution<float> r(0.0f, 1.0f);
    const bool tri = layout.face_shape(f) == FaceShape::triangle;
    const uint32_t B = a.blocks[a.face_block[f] + s].resolution;
    std::vector<CheckPoint> out;
    for (uint32_t i = 0; i <= B; ++i)
        for (uint32_t j = 0; j <= B - (tri ? i : 0); ++j)
            if ((i * 7 + j * 3) % 5 == 0)  // a sample of the lattice, in every row
                out.push_back({{f, s, float(i) / float(B), float(j) / float(B)}, true});
    const atlas::AtlasBlock& block = a.blocks[a.face_block[f] + s];
    for (int k = 0; k < 4; ++k) {
        const float t = r(rng);
        if (tri) {
            // Edge k joins corners k and k + 1. A pair's shared diagonal (the edge between
            // corners[1] and corners[2] of its half) is exact only at its lattice points.
            const int e = k % 3;
            const int a0 = block.corners[1], a1 = block.corners[2];
            const bool diagonal =
                block.partner != kInvalidIndex &&
                ((e == a0 && (e + 1) % 3 == a1) || (e == a1 && (e + 1) % 3 == a0));
            const FacePoint ep[3] = {{f, 0, t, 0}, {f, 0, 1.0f - t, t}, {f, 0, 0, t}};
            out.push_back({ep[e], !diagonal});
        } else {
            const FacePoint e[4] = {{f, s, t, 0}, {f, s, 1, t}, {f, s, t, 1}, {f, s, 0, t}};
            out.push_back({e[k], true});
        }
    }
    for (int k = 0; k < 6; ++k) {
        float u = r(rng), v = r(rng);
        if (tri && u + v > 1.0f) {
            u = 1.0f - u;
            v = 1.0f - v;
        }
        out.push_back({{f, s, u, v}, false});
    }
    return out;
}

struct PropertyStats {
    size_t points = 0;
    float worst_gpu = 0.0f;     // against sample_atlas
    float worst_exact = 0.0f;   // against evaluation, where exact
    float worst_excess = 0.0f;  // beyond twist / 4, inside triangle cells
};

// Exports `colors` to OBJ, reads it back and checks the property on every face. With
// `page` > 0 the atlas is packed into pages of page x page texels and exported as UDIM
// tiles: each corner's UV names its tile (1001 + u + 10 v), read from NAME.<tile>.png.
PropertyStats check_obj_property(const ExportCase& c, const MeshColors& colors,
                                 const std::string& dir, std::mt19937& rng, uint32_t page = 0) {
    const ColorLayout& layout = colors.layout();
    atlas::AtlasOptions packing;
    packing.range = atlas::TexelRange::unit;
    if (page > 0) packing.max_width = packing.max_height = page;
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors, packing);
    const std::string path = dir + "/" + c.name + ".obj";
    const exchange::ExportResult result = exchange::export_obj(path, c.cage, colors, a);
    EXPECT_EQ(result.files.size(), 2u + a.pages);
    EXPECT_EQ(result.pages, a.pages);

    const ObjText obj = read_obj_text(path);
    EXPECT_EQ(obj.mtllib, c.name + ".mtl");
    const std::string texture = mtl_texture(dir + "/" + obj.mtllib, obj.usemtl);
    EXPECT_EQ(texture, a.pages > 1 ? c.name + ".<UDIM>.png" : c.name + ".png");
    std::vector<io::Image> tiles;
    for (uint32_t p = 0; p < a.pages; ++p) {
        const std::string file =
            a.pages > 1 ? c.name + "." + std::to_string(1001 + p) + ".png" : texture;
        tiles.push_back(io::read_image(dir + "/" + file));
        EXPECT_EQ(tiles.back().width, a.width(0));
        EXPECT_EQ(tiles.back().height, a.height(0));
    }
    // The tile a UV lies in, and the UV within it.
    auto lookup = [&](glm::vec2 uv, float* out, float* twist) {
        const glm::vec2 tile = glm::floor(uv);
        const int p = int(tile.x) + 10 * int(tile.y);
        EXPECT_TRUE(tile.x >= 0.0f && tile.x < 10.0f && p >= 0 && p < int(a.pages))
            << c.name << ": UV (" << uv.x << ", " << uv.y << ") outside the tiles";
        sample_gl(tiles[size_t(std::clamp(p, 0, int(a.pages) - 1))], uv - tile, out, twist);
    };

    // The cage's own vertices first, in order; one OBJ face per face or sub-face.
    const Topology& t = *c.topology;
    size_t expected_faces = 0;
    for (uint32_t f = 0; f < t.num_faces(); ++f) expected_faces += layout.num_subfaces(f);
    EXPECT_EQ(obj.faces.size(), expected_faces);
    EXPECT_GE(obj.v.size(), c.cage.positions.size());
    for (size_t i = 0; i < c.cage.positions.size() && i < obj.v.size(); ++i)
        EXPECT_EQ(obj.v[i], c.cage.positions[i]) << c.name << " vertex " << i;
    EXPECT_EQ(obj.tags.size(), c.cage.tags.size()) << c.name;

    PropertyStats stats;
    size_t obj_face = 0;
    const uint32_t C = colors.channels();
    std::vector<float> got(C), gpu(C), exact(C);
    for (uint32_t f = 0; f < t.num_faces() && obj_face < obj.faces.size(); ++f) {
        const FaceShape shape = layout.face_shape(f);
        for (uint32_t s = 0; s < layout.num_subfaces(f); ++s, ++obj_face) {
            const std::vector<ObjCorner>& face = obj.faces[obj_face];
            EXPECT_EQ(face.size(), shape == FaceShape::triangle ? 3u : 4u);
            if (shape != FaceShape::divided)
                for (uint32_t k = 0; k < face.size(); ++k)
                    EXPECT_EQ(uint32_t(face[k].v), t.face_vertex(f, k)) << c.name << " face " << f;
            // Linear per triangle cell: triangles, and quads of the triangle_pair positioning.
            const bool linear_cells =
                shape == FaceShape::triangle ||
                (shape == FaceShape::quad && layout.positioning() == Positioning::triangle_pair);
            for (const CheckPoint& q : check_points(layout, a, f, s, rng)) {
                float twist = 0.0f;
                lookup(interpolate_uv(obj, obj_face, q.p.u, q.p.v), got.data(), &twist);
                atlas::sample_atlas(a, q.p, 0, gpu.data());
                evaluate(colors, Span<const FacePoint>(&q.p, 1), Filter::linear, exact.data());
                for (uint32_t ch = 0; ch < C; ++ch) {
                    const float d_gpu = std::fabs(got[ch] - gpu[ch]);
                    const float d_exact = std::fabs(got[ch] - exact[ch]);
                    stats.worst_gpu = std::max(stats.worst_gpu, d_gpu);
                    EXPECT_LE(d_gpu, kTol) << c.name << " face " << f << " sub " << s << " at ("
                                           << q.p.u << ", " << q.p.v << ")";
                    if (!linear_cells || q.on_lattice_or_border) {
                        stats.worst_exact = std::max(stats.worst_exact, d_exact);
                        EXPECT_LE(d_exact, kTol) << c.name << " face " << f << " sub " << s
                                                 << " at (" << q.p.u << ", " << q.p.v << ")";
                    } else {
                        // The twist is read from 8-bit texels: each of its four
                        // texels is off by up to 1/510, the twist / 4 by up to 1/510 too.
                        const float excess = d_exact - 0.25f * twist;
                        stats.worst_excess = std::max(stats.worst_excess, excess);
                        EXPECT_LE(excess, kTol + kEightBit)
                            << c.name << " face " << f << " at (" << q.p.u << ", " << q.p.v
                            << "), twist " << twist;
                    }
                }
                ++stats.points;
            }
        }
    }
    return stats;
}

TEST(ExportObj, CornerUvsReproduceMeshColorsOnEveryCage) {
    const std::string dir = scratch_dir("ExportObjProperty");
    std::mt19937 rng(12);
    size_t cages = 0, points = 0;
    float worst_gpu = 0.0f, worst_exact = 0.0f;
    for (const ExportCase& c : export_cases()) {
        const MeshColors colors = smooth_colors(c, random_layout(c, rng, Positioning::quad));
        const PropertyStats s = check_obj_property(c, colors, dir, rng);
        points += s.points;
        worst_gpu = std::max(worst_gpu, s.worst_gpu);
        worst_exact = std::max(worst_exact, s.worst_exact);
        ++cages;
        if (::testing::Test::HasFailure()) {
            ADD_FAILURE() << "first failing cage: " << c.name;
            break;
        }
    }
    EXPECT_GT(cages, 100u);
    std::printf(
        "%zu cages, %zu points: worst |obj - sample_atlas| %.3g, |obj - mesh colors| "
        "%.3g (where exact)\n",
        cages, points, double(worst_gpu), double(worst_exact));
}

// UDIM tiles: every cage packed into pages of 40 x 40 texels, the corner UVs offset into
// their tiles, reproduce the mesh colors exactly as the single-page export does.
TEST(ExportObj, UdimTilesReproduceMeshColorsOnEveryCage) {
    const std::string dir = scratch_dir("ExportObjUdim");
    std::mt19937 rng(14);
    size_t cages = 0, tiled = 0;
    for (const ExportCase& c : export_cases()) {
        const MeshColors colors = smooth_colors(c, random_layout(c, rng, Positioning::quad));
        atlas::AtlasOptions probe;
        probe.max_width = probe.max_height = 40;
        tiled += atlas::place_atlas(colors, probe).pages > 1;
        check_obj_property(c, colors, dir, rng, 40);
        ++cages;
        if (::testing::Test::HasFailure()) {
            ADD_FAILURE() << "first failing cage: " << c.name;
            break;
        }
    }
    EXPECT_GT(cages, 100u);
    EXPECT_GT(tiled, 50u) << "40 x 40 tiles should split many cages";
}

TEST(ExportObj, TrianglePairPositioningWithinTheTwistBound) {
    const std::string dir = scratch_dir("ExportObjTrianglePair");
    std::mt19937 rng(7);
    for (const char* name : {"catmark_torus", "catmark_car", "bilinear_cube"}) {
        const ExportCase* c = find_case(name);
        ASSERT_NE(c, nullptr) << name;
        const MeshColors colors =
            smooth_colors(*c, random_layout(*c, rng, Positioning::triangle_pair));
        EXPECT_GT(check_obj_property(*c, colors, dir, rng).points, 0u);
    }
}

// The largest distance outside [0, 1] of the interpolated texels c3 = c1 + c2 - c0 along
// the diagonal of lone triangle f (block b, resolution B): what the 8-bit shift of c0 costs
// (docs/atlas.md, "Exporting"). Lattice points from the block's corners (AtlasBlock).
float lone_diagonal_excess(const MeshColors& colors, const atlas::AtlasBlock& b) {
    const uint32_t B = b.resolution;
    auto point = [&](uint32_t i, uint32_t j) {  // half 0: weights of corners[0], [1], [2]
        float w[3];
        w[b.corners[0]] = float(B - i - j) / float(B);
        w[b.corners[1]] = float(i) / float(B);
        w[b.corners[2]] = float(j) / float(B);
        return FacePoint{b.face, 0, w[1], w[2]};
    };
    float excess = 0.0f;
    for (uint32_t i = 1; i <= B; ++i) {
        const uint32_t j = B + 1 - i;
        const FacePoint at[3] = {point(i, j - 1), point(i - 1, j), point(i - 1, j - 1)};
        const std::vector<float> v = evaluate(colors, Span<const FacePoint>(at, 3));
        const uint32_t C = colors.channels();
        for (uint32_t c = 0; c < C; ++c) {
            const float c3 = v[c] + v[C + c] - v[2 * C + c];
            excess = std::max({excess, -c3, c3 - 1.0f});
        }
    }
    return excess;
}

// With sharp colors (random, 8-bit) lone triangles need c0 shifted where c3 = c1 + c2 - c0
// leaves [0, 1]. The OBJ lookup still gives what sample_atlas gives everywhere, and on a
// lone triangle differs from the mesh colors by at most the excess e (plus the twist term
// inside cells); paired triangles are not shifted (no interpolated texels).
TEST(ExportObj, ShiftedTexelsWithinTheExcess) {
    const std::string dir = scratch_dir("ExportObjShifted");
    std::mt19937 rng(3);
    size_t lone = 0, shifted = 0;
    float worst_lattice = 0.0f;
    for (const char* name :
         {"loop_triangle_edgeonly", "loop_triangle_edgenone", "loop_icosahedron"}) {
        const ExportCase* c = find_case(name);
        ASSERT_NE(c, nullptr) << name;
        const ColorLayout layout = ColorLayout::uniform(c->topology, 4);
        MeshColors colors(layout, 3, ColorType::u8);
        std::uniform_real_distribution<float> r(0.0f, 1.0f);
        std::vector<float> value(3);
        for (uint64_t i = 0; i < colors.num_colors(); ++i) {
            for (float& x : value) x = r(rng);
            colors.colors().set_color(i, value.data());
        }
        atlas::AtlasOptions packing;
        packing.range = atlas::TexelRange::unit;
        const atlas::MeshColorAtlas a = atlas::pack_atlas(colors, packing);
        const std::string path = dir + "/" + c->name + ".obj";
        exchange::export_obj(path, c->cage, colors, a);
        const ObjText obj = read_obj_text(path);
        const io::Image image = io::read_image(dir + "/" + c->name + ".png");
        std::vector<float> got(3), gpu(3), exact(3);
        for (uint32_t f = 0; f < c->topology->num_faces(); ++f) {
            const atlas::AtlasBlock& b = a.blocks[a.face_block[f]];
            const bool alone = b.partner == kInvalidIndex;
            const float e = alone ? lone_diagonal_excess(colors, b) : 0.0f;
            lone += alone;
            shifted += e > 0.0f;
            for (const CheckPoint& q : check_points(layout, a, f, 0, rng)) {
                float twist = 0.0f;
                sample_gl(image, interpolate_uv(obj, f, q.p.u, q.p.v), got.data(), &twist);
                atlas::sample_atlas(a, q.p, 0, gpu.data());
                evaluate(colors, Span<const FacePoint>(&q.p, 1), Filter::linear, exact.data());
                for (int ch = 0; ch < 3; ++ch) {
                    EXPECT_NEAR(got[ch], gpu[ch], kTol) << c->name;
                    if (!alone) continue;
                    const float d = std::fabs(got[ch] - exact[ch]);
                    if (q.on_lattice_or_border) {
                        worst_lattice = std::max(worst_lattice, d);
                        EXPECT_LE(d, e + kTol) << c->name << " face " << f;
                    } else {
                        EXPECT_LE(d, e + 0.25f * twist + kTol + kEightBit)
                            << c->name << " face " << f;
                    }
                }
            }
        }
    }
    EXPECT_GT(shifted, 0u);  // the case this test is about happens
    std::printf(
        "%zu lone triangles, %zu with shifted texels; worst |obj - mesh colors| at "
        "their lattice and edge points %.3f\n",
        lone, shifted, double(worst_lattice));
}

// Divided faces: one OBJ quad per sub-face around a centroid vertex, midpoints shared by
// the two faces of an edge; creases on divided edges split, holes given to every sub-face.
TEST(ExportObj, DividedFacesAndTags) {
    const std::string dir = scratch_dir("ExportObjDivided");
    for (const ExportCase& c : export_cases()) {
        if (c.name != "catmark_nonquads" && c.name != "catmark_hole_test3" &&
            c.name != "catmark_pyramid_creases0")
            continue;
        const ColorLayout layout =
            ColorLayout::uniform(c.topology, 4, Positioning::quad, c.division);
        const MeshColors colors = smooth_colors(c, layout);
        const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
        const std::string path = dir + "/" + c.name + ".obj";
        exchange::export_obj(path, c.cage, colors, a);
        const ObjText obj = read_obj_text(path);
        const Topology& t = *c.topology;
        uint32_t divided = 0, divided_edges = 0;
        std::vector<uint8_t> edge_divided(t.num_edges(), 0);
        for (uint32_t f = 0; f < t.num_faces(); ++f) {
            if (layout.face_shape(f) != FaceShape::divided) continue;
            ++divided;
            for (uint32_t k = 0; k < t.face_size(f); ++k) edge_divided[t.face_edge(f, k)] = 1;
        }
        for (uint8_t e : edge_divided) divided_edges += e;
        EXPECT_GT(divided, 0u) << c.name;
        EXPECT_EQ(obj.v.size(), c.cage.positions.size() + divided + divided_edges) << c.name;
        // The exported cage reads back through the io layer too, with its tags: a crease
        // on a divided edge as two creases through the midpoint, a hole on a divided face
        // on each of its sub-faces.
        const Cage back = io::read_cage(path);
        ASSERT_EQ(back.tags.size(), c.cage.tags.size());
        size_t split = 0, holes = 0;
        for (size_t k = 0; k < back.tags.size(); ++k) {
            const CageTag& in = c.cage.tags[k];
            const CageTag& out = back.tags[k];
            EXPECT_EQ(out.name, in.name);
            EXPECT_EQ(out.floats.size(), in.floats.size());
            if (in.name == "crease" && in.ints.size() == 2) {
                const uint32_t e = t.find_edge(uint32_t(in.ints[0]), uint32_t(in.ints[1]));
                const bool on_divided = e != kInvalidIndex && edge_divided[e];
                EXPECT_EQ(out.ints.size(), on_divided ? 4u : 2u) << c.name << " tag " << k;
                if (on_divided) {
                    ++split;
                    EXPECT_EQ(out.ints[0], in.ints[0]);
                    EXPECT_EQ(out.ints[1], out.ints[2]);  // the midpoint
                    EXPECT_EQ(out.ints[3], in.ints[1]);
                    EXPECT_GE(out.ints[1], int64_t(c.cage.positions.size()));
                }
            } else if (in.name == "hole") {
                size_t want = 0;
                for (int64_t f : in.ints) want += layout.num_subfaces(uint32_t(f));
                EXPECT_EQ(out.ints.size(), want) << c.name;
                holes += out.ints.size() - in.ints.size();
            } else {
                EXPECT_EQ(out.ints, in.ints) << c.name << " tag " << k;
            }
        }
        if (c.name == "catmark_pyramid_creases0") EXPECT_GT(split, 0u);
        if (c.name == "catmark_hole_test3") EXPECT_GT(holes, 0u);
        EXPECT_NO_THROW(back.topology()) << c.name;
    }
}

TEST(ExportObj, AllLevelsWritesLevelImagesAndTheSidecar) {
    const std::string dir = scratch_dir("ExportObjLevels");
    const ExportCase* cube = find_case("catmark_cube");
    ASSERT_NE(cube, nullptr);
    const ColorLayout layout = ColorLayout::uniform(cube->topology, 8);
    const MeshColors colors = smooth_colors(*cube, layout);
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
    exchange::ExportOptions options;
    options.all_levels = true;
    const exchange::ExportResult r =
        exchange::export_obj(dir + "/cube.obj", cube->cage, colors, a, options);
    ASSERT_EQ(a.levels.size(), 4u);
    EXPECT_EQ(r.levels, 4u);
    EXPECT_EQ(r.files.size(), 2u + 4u + 1u);
    for (uint32_t l = 1; l < 4; ++l) {
        const io::Image level = io::read_image(dir + "/cube_level" + std::to_string(l) + ".png");
        EXPECT_EQ(level.width, a.width(l));
        EXPECT_EQ(level.height, a.height(l));
    }
    // t_delta per OBJ face, and with it every level's texel coordinate of a corner:
    // t_l = ts / 2^l + td, ts = uv * size0 - td.
    const std::string json = slurp(dir + "/cube.levels.json");
    EXPECT_NE(json.find("\"faces\": 6"), std::string::npos);
    const size_t at = json.find("\"td\": [");
    ASSERT_NE(at, std::string::npos);
    std::istringstream td(json.substr(at + 7));
    const ObjText obj = read_obj_text(dir + "/cube.obj");
    for (uint32_t f = 0; f < 6; ++f) {
        float x, y;
        char comma;
        td >> x >> comma >> y;
        if (f < 5) td >> comma;
        const atlas::TexCoord4 want = a.coordinate({f, 0, 0.0f, 0.0f});
        EXPECT_EQ(x, want.td.x);
        EXPECT_EQ(y, want.td.y);
        const glm::vec2 uv = obj.vt[size_t(obj.faces[f][0].vt)];
        const glm::vec2 ts =
            uv * glm::vec2(float(a.width(0)), float(a.height(0))) - glm::vec2(x, y);
        EXPECT_NEAR(ts.x, want.ts.x, 1e-3f);
        EXPECT_NEAR(ts.y, want.ts.y, 1e-3f);
    }
}

TEST(ExportObj, BitIdenticalForOneAndTwoThreads) {
    const std::string dir = scratch_dir("ExportObjThreads");
    const ExportCase* cow = find_case("cow");
    ASSERT_NE(cow, nullptr);
    const MeshColors colors = smooth_colors(*cow, ColorLayout::uniform(cow->topology, 4));
    std::string text[2];
    for (int threads = 1; threads <= 2; ++threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
        const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
        const std::string path = dir + "/cow" + std::to_string(threads) + ".obj";
        exchange::export_obj(path, cow->cage, colors, a);
        text[threads - 1] = slurp(path);
    }
    EXPECT_EQ(text[0].substr(text[0].find("\nv ")), text[1].substr(text[1].find("\nv ")));
}

TEST(ExportObj, ErrorsWriteNothing) {
    const std::string dir = scratch_dir("ExportObjErrors");
    const ExportCase* cube = find_case("catmark_cube");
    ASSERT_NE(cube, nullptr);
    // Float colors outside [0, 1]: an 8-bit texture would clip them.
    MeshColors colors(ColorLayout::uniform(cube->topology, 2), 1, ColorType::f32);
    const float big = 1.5f;
    colors.colors().set_color(3, &big);
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
    try {
        exchange::export_obj(dir + "/x.obj", cube->cage, colors, a);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_argument);
        EXPECT_NE(std::string(e.what()).find("color 3 (vertex 3) channel 0 is 1.5"),
                  std::string::npos)
            << e.what();
    }
    // An unwritable place: nothing appears (the set is written all or nothing).
    const MeshColors fine = smooth_colors(*cube, ColorLayout::uniform(cube->topology, 2));
    const atlas::MeshColorAtlas b = atlas::pack_atlas(fine);
    std::filesystem::create_directory(dir + "/cube.png");  // the texture's name is taken
    EXPECT_THROW(exchange::export_obj(dir + "/cube.obj", cube->cage, fine, b), Error);
    EXPECT_FALSE(std::filesystem::exists(dir + "/cube.obj"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/cube.mtl"));
    // USD (the Python package writes it) and unknown extensions.
    for (const char* usd : {"/x.usda", "/x.usdc", "/x.USD"}) {
        EXPECT_TRUE(exchange::is_usd(exchange::asset_format(dir + usd))) << usd;
        EXPECT_THROW(exchange::export_asset(dir + usd, cube->cage, fine, nullptr, b), Error);
    }
    EXPECT_THROW(exchange::asset_format(dir + "/x.fbx"), Error);
    EXPECT_EQ(exchange::asset_format("A.GLB"), exchange::AssetFormat::glb);
}

// Progress: increasing reports up to done == total; a callback that says stop cancels the
// export before any file appears (OBJ set and .glb alike).
TEST(ExportProgress, ReportsIncreaseAndCancelWritesNothing) {
    const std::string dir = scratch_dir("ExportProgress");
    const ExportCase* cow = find_case("cow");
    ASSERT_NE(cow, nullptr);
    const MeshColors colors = smooth_colors(*cow, ColorLayout::uniform(cow->topology, 2));
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
    for (const char* name : {"cow.obj", "cow.glb"}) {
        std::vector<std::pair<uint64_t, uint64_t>> reports;
        exchange::ExportOptions options;
        options.progress = [&](uint64_t done, uint64_t total) {
            reports.emplace_back(done, total);
            return true;
        };
        exchange::export_asset(dir + "/" + name, cow->cage, colors, nullptr, a, options);
        ASSERT_FALSE(reports.empty()) << name;
        for (size_t k = 1; k < reports.size(); ++k) {
            EXPECT_GE(reports[k].first, reports[k - 1].first) << name;
            EXPECT_EQ(reports[k].second, reports[0].second) << name;
        }
        EXPECT_EQ(reports.back().first, reports.back().second) << name;

        const std::string cancelled = dir + "/stop_" + name;
        options.progress = [](uint64_t, uint64_t) { return false; };
        try {
            exchange::export_asset(cancelled, cow->cage, colors, nullptr, a, options);
            ADD_FAILURE() << "not cancelled: " << name;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::cancelled);
        }
        EXPECT_FALSE(std::filesystem::exists(cancelled)) << name;
    }
    EXPECT_FALSE(std::filesystem::exists(dir + "/stop_cow.png"));
    EXPECT_FALSE(std::filesystem::exists(dir + "/stop_cow.mtl"));
}

// --- glTF ---------------------------------------------------------------------------

tinygltf::Model load_glb(const std::string& path) {
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
    EXPECT_TRUE(err.empty()) << err;
    EXPECT_TRUE(warn.empty()) << warn;
    return model;
}

// The floats of a VEC2/VEC3 float accessor.
std::vector<float> accessor_floats(const tinygltf::Model& m, int index, int components) {
    const tinygltf::Accessor& a = m.accessors[size_t(index)];
    EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const tinygltf::BufferView& view = m.bufferViews[size_t(a.bufferView)];
    const unsigned char* base =
        m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + a.byteOffset;
    std::vector<float> out(a.count * size_t(components));
    std::memcpy(out.data(), base, out.size() * sizeof(float));
    return out;
}

void check_glb(const std::string& path, const atlas::MeshColorAtlas& a, uint32_t levels,
               const exchange::ExportResult& result) {
    const tinygltf::Model m = load_glb(path);
    ASSERT_EQ(m.meshes.size(), 1u);
    ASSERT_EQ(m.meshes[0].primitives.size(), 1u);
    const tinygltf::Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
    for (const char* name : {"POSITION", "NORMAL", "TEXCOORD_0"})
        ASSERT_EQ(p.attributes.count(name), 1u) << name;
    EXPECT_EQ(p.attributes.count("TEXCOORD_1"), levels > 1 ? 1u : 0u);
    const size_t V = m.accessors[size_t(p.attributes.at("POSITION"))].count;
    EXPECT_EQ(V, result.vertices);
    for (const auto& [name, index] : p.attributes)
        EXPECT_EQ(m.accessors[size_t(index)].count, V) << name;
    const tinygltf::Accessor& indices = m.accessors[size_t(p.indices)];
    EXPECT_EQ(indices.count, 3 * result.faces);
    EXPECT_EQ(indices.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    {
        const tinygltf::BufferView& view = m.bufferViews[size_t(indices.bufferView)];
        std::vector<uint32_t> idx(indices.count);
        std::memcpy(idx.data(), m.buffers[0].data.data() + view.byteOffset, idx.size() * 4);
        EXPECT_LT(*std::max_element(idx.begin(), idx.end()), V);
    }
    // The texture: embedded, the level-0 atlas, bilinear without mip-maps.
    ASSERT_EQ(m.materials.size(), 1u);
    const int tex = m.materials[0].pbrMetallicRoughness.baseColorTexture.index;
    ASSERT_EQ(tex, 0);
    ASSERT_EQ(m.images.size(), levels);
    const tinygltf::Image& image = m.images[size_t(m.textures[0].source)];
    EXPECT_EQ(image.mimeType, "image/png");
    EXPECT_GE(image.bufferView, 0);
    EXPECT_EQ(uint32_t(image.width), a.width(0));
    EXPECT_EQ(uint32_t(image.height), a.height(0));
    EXPECT_EQ(m.samplers[0].minFilter, TINYGLTF_TEXTURE_FILTER_LINEAR);
    for (uint32_t l = 1; l < levels; ++l) EXPECT_EQ(uint32_t(m.images[l].width), a.width(l));
    // With every level, the material's extras say where each level and t_delta are.
    if (levels > 1) {
        const tinygltf::Value& table = m.materials[0].extras.Get("meshcolors").Get("levels");
        ASSERT_TRUE(table.IsArray());
        ASSERT_EQ(table.ArrayLen(), size_t(levels));
        for (uint32_t l = 0; l < levels; ++l) {
            EXPECT_EQ(table.Get(int(l)).Get("texture").GetNumberAsInt(), int(l));
            EXPECT_EQ(table.Get(int(l)).Get("width").GetNumberAsInt(), int(a.width(l)));
            EXPECT_EQ(table.Get(int(l)).Get("height").GetNumberAsInt(), int(a.height(l)));
        }
        EXPECT_EQ(m.materials[0].extras.Get("meshcolors").Get("td_texcoord").GetNumberAsInt(), 1);
    }
    // Every UV inside the texture, at least half a texel from its borders (texel centres).
    const std::vector<float> uv = accessor_floats(m, p.attributes.at("TEXCOORD_0"), 2);
    for (size_t i = 0; i < V; ++i) {
        EXPECT_GE(uv[2 * i] * float(a.width(0)), 0.5f - 1e-3f);
        EXPECT_LE(uv[2 * i] * float(a.width(0)), float(a.width(0)) - 0.5f + 1e-3f);
        EXPECT_GE(uv[2 * i + 1] * float(a.height(0)), 0.5f - 1e-3f);
        EXPECT_LE(uv[2 * i + 1] * float(a.height(0)), float(a.height(0)) - 0.5f + 1e-3f);
    }
}

TEST(ExportGlb, LimitSurfaceWithEveryLevelReadsBack) {
    const std::string dir = scratch_dir("ExportGlbLimit");
    for (const char* name : {"cow", "catmark_cube", "catmark_nonquads"}) {
        {
            const ExportCase* found = find_case(name);
            ASSERT_NE(found, nullptr) << name;
            const ExportCase& c = *found;
            subdiv::SurfaceOptions so;
            so.scheme =
                c.division == FaceDivision::quads ? subdiv::Scheme::catmark : subdiv::Scheme::loop;
            const subdiv::LimitSurface surface = subdiv::LimitSurface::build(c.cage, so);
            const ColorLayout layout =
                ColorLayout::uniform(surface.topology(), 4, Positioning::quad, c.division);
            const MeshColors colors = smooth_colors(c, layout);
            const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
            exchange::ExportOptions options;
            options.all_levels = true;
            const std::string path = dir + "/" + c.name + ".glb";
            const exchange::ExportResult r =
                exchange::export_glb(path, c.cage, colors, &surface, a, options);
            check_glb(path, a, uint32_t(a.levels.size()), r);
            // A (B k)^2 grid per block, k = 1: (B + 1)^2 vertices per quad block.
            if (c.name == "catmark_cube") EXPECT_EQ(r.vertices, 6u * 25u);
        }
    }
}

// Pages in glTF (no UDIM tiles there): one primitive, material and texture per page, the
// primitives together holding every triangle once, each primitive's UVs on its own page.
TEST(ExportGlb, PagesBecomePrimitivesWithTheirOwnTextures) {
    const std::string dir = scratch_dir("ExportGlbPages");
    const ExportCase* cow = find_case("cow");
    ASSERT_NE(cow, nullptr);
    const MeshColors colors = smooth_colors(*cow, ColorLayout::uniform(cow->topology, 4));
    atlas::AtlasOptions packing;
    packing.range = atlas::TexelRange::unit;
    packing.max_width = packing.max_height = 64;
    const atlas::MeshColorAtlas a = atlas::pack_atlas(colors, packing);
    ASSERT_GT(a.pages, 2u);
    exchange::ExportOptions options;
    options.all_levels = true;
    const std::string path = dir + "/cow.glb";
    const exchange::ExportResult r =
        exchange::export_glb(path, cow->cage, colors, nullptr, a, options);
    EXPECT_EQ(r.pages, a.pages);
    const tinygltf::Model m = load_glb(path);
    ASSERT_EQ(m.meshes.size(), 1u);
    const auto& primitives = m.meshes[0].primitives;
    ASSERT_EQ(primitives.size(), size_t(a.pages));  // every page holds some face
    ASSERT_EQ(m.materials.size(), size_t(a.pages));
    const uint32_t levels = uint32_t(a.levels.size());
    ASSERT_EQ(m.images.size(), size_t(a.pages) * levels);
    size_t indices = 0;
    for (size_t p = 0; p < primitives.size(); ++p) {
        const tinygltf::Primitive& prim = primitives[p];
        EXPECT_EQ(prim.material, int(p));
        const tinygltf::Material& mat = m.materials[p];
        const int tex = mat.pbrMetallicRoughness.baseColorTexture.index;
        EXPECT_EQ(tex, int(p * levels));
        const tinygltf::Image& image = m.images[size_t(m.textures[size_t(tex)].source)];
        EXPECT_EQ(uint32_t(image.width), a.width(0));
        EXPECT_EQ(uint32_t(image.height), a.height(0));
        EXPECT_EQ(mat.extras.Get("meshcolors").Get("tile").GetNumberAsInt(), int(1001 + p));
        const tinygltf::Accessor& acc = m.accessors[size_t(prim.indices)];
        indices += acc.count;
        const tinygltf::BufferView& view = m.bufferViews[size_t(acc.bufferView)];
        std::vector<uint32_t> idx(acc.count);
        std::memcpy(idx.data(), m.buffers[0].data.data() + view.byteOffset, idx.size() * 4);
        const std::vector<float> uv = accessor_floats(m, prim.attributes.at("TEXCOORD_0"), 2);
        for (uint32_t i : idx) {
            ASSERT_LT(size_t(i), uv.size() / 2);
            EXPECT_GE(uv[2 * i] * float(a.width(0)), 0.5f - 1e-3f);
            EXPECT_LE(uv[2 * i] * float(a.width(0)), float(a.width(0)) - 0.5f + 1e-3f);
            EXPECT_GE(uv[2 * i + 1] * float(a.height(0)), 0.5f - 1e-3f);
            EXPECT_LE(uv[2 * i + 1] * float(a.height(0)), float(a.height(0)) - 0.5f + 1e-3f);
        }
    }
    EXPECT_EQ(indices, 3 * r.faces);
}

TEST(ExportGlb, CagePolygonsLevelZero) {
    const std::string dir = scratch_dir("ExportGlbCage");
    for (const ExportCase& c : export_cases()) {
        if (c.name != "loop_icosahedron" && c.name != "catmark_torus") continue;
        const MeshColors colors = smooth_colors(
            c, ColorLayout::uniform(c.topology, 2, Positioning::quad, FaceDivision::natural));
        const atlas::MeshColorAtlas a = atlas::pack_atlas(colors);
        const std::string path = dir + "/" + c.name + ".glb";
        const exchange::ExportResult r = exchange::export_glb(path, c.cage, colors, nullptr, a);
        check_glb(path, a, 1, r);
        // On the cage polygons with one grid cell per lattice cell every vertex is a lattice
        // point: the embedded texture at its TEXCOORD_0 (glTF: v = 0 at the top row) holds
        // the color there, 0.25 + 0.5 (position - box min) / box size.
        const tinygltf::Model m = load_glb(path);
        const tinygltf::Primitive& p = m.meshes[0].primitives[0];
        const std::vector<float> xyz = accessor_floats(m, p.attributes.at("POSITION"), 3);
        const std::vector<float> uv = accessor_floats(m, p.attributes.at("TEXCOORD_0"), 2);
        const tinygltf::Image& image = m.images[0];
        ASSERT_EQ(image.bits, 8);
        glm::vec3 lo(1e30f), hi(-1e30f);
        for (const glm::vec3& q : c.cage.positions) {
            lo = glm::min(lo, q);
            hi = glm::max(hi, q);
        }
        float worst = 0.0f;
        for (size_t i = 0; i < uv.size() / 2; ++i) {
            const size_t x = size_t(uv[2 * i] * float(image.width));
            const size_t y = size_t(uv[2 * i + 1] * float(image.height));
            const unsigned char* texel =
                &image.image[(y * size_t(image.width) + x) * size_t(image.component)];
            for (int k = 0; k < 3; ++k) {
                const float want =
                    0.25f + 0.5f * (xyz[3 * i + size_t(k)] - lo[k]) / (hi[k] - lo[k]);
                worst = std::max(worst, std::fabs(float(texel[k]) / 255.0f - want));
            }
        }
        EXPECT_LE(worst, 1.5f / 255.0f) << c.name;
    }
}

}  // namespace
}  // namespace meshcolors::testing
