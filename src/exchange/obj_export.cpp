// OBJ + MTL + PNG: the cage with one `vt` per face corner on the level-0 atlas.
//
// The OBJ is built as a Cage (positions, faces, face-varying UVs, tags) and written by the io
// layer's format_obj, so numbers round-trip exactly; mtllib / usemtl go in front.

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "asset_parts.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::exchange {
namespace {

// Corner c (0..3) of a quad or sub-face, and corner c (0..2) of a triangle, in (u, v).
FacePoint corner_point(FaceShape shape, uint32_t face, uint32_t sub, uint32_t c) {
    if (shape == FaceShape::triangle) return {face, 0, c == 1 ? 1.0f : 0.0f, c == 2 ? 1.0f : 0.0f};
    return {face, sub, (c == 1 || c == 2) ? 1.0f : 0.0f, c >= 2 ? 1.0f : 0.0f};
}

// The exported cage: the input's vertices, then one per divided edge's midpoint and one
// per divided face's centroid; the faces in cage order, a divided face as its sub-faces.
struct ObjMesh {
    Cage cage;
    std::vector<uint32_t> first_face;  // first OBJ face of each cage face
    std::vector<uint32_t> midpoint;    // vertex of each edge's midpoint, or kInvalidIndex
    std::vector<glm::vec2> td;         // t_delta of each OBJ face (level-independent)
};

// OpenSubdiv tags on the exported cage: a crease on a divided edge becomes two creases
// (vertex, midpoint) and (midpoint, vertex) of the same sharpness; a hole on a divided face
// becomes a hole on each sub-face; every other tag is kept verbatim.
std::vector<CageTag> remap_tags(const Cage& cage, const Topology& t, const ObjMesh& mesh) {
    std::vector<CageTag> tags;
    for (const CageTag& tag : cage.tags) {
        CageTag out = tag;
        if (tag.name == "crease" && tag.ints.size() % 2 == 0) {
            const bool per_edge = tag.floats.size() == tag.ints.size() / 2 && tag.floats.size() > 1;
            out.ints.clear();
            if (per_edge) out.floats.clear();
            for (size_t k = 0; k + 1 < tag.ints.size(); k += 2) {
                const int64_t a = tag.ints[k], b = tag.ints[k + 1];
                uint32_t e = kInvalidIndex;
                if (a >= 0 && b >= 0 && a < t.num_vertices() && b < t.num_vertices())
                    e = t.find_edge(uint32_t(a), uint32_t(b));
                const uint32_t m = e == kInvalidIndex ? kInvalidIndex : mesh.midpoint[e];
                if (m == kInvalidIndex) {
                    out.ints.insert(out.ints.end(), {a, b});
                    if (per_edge) out.floats.push_back(tag.floats[k / 2]);
                } else {
                    out.ints.insert(out.ints.end(), {a, int64_t(m), int64_t(m), b});
                    if (per_edge) out.floats.insert(out.floats.end(), 2, tag.floats[k / 2]);
                }
            }
        } else if (tag.name == "hole") {
            out.ints.clear();
            for (const int64_t f : tag.ints) {
                if (f < 0 || f >= int64_t(t.num_faces())) {
                    out.ints.push_back(f);  // kept as given: the cage's own error to report
                    continue;
                }
                const uint32_t end = uint32_t(f) + 1 < t.num_faces()
                                         ? mesh.first_face[size_t(f) + 1]
                                         : uint32_t(mesh.cage.face_sizes.size());
                for (uint32_t g = mesh.first_face[size_t(f)]; g < end; ++g) out.ints.push_back(g);
            }
        }
        tags.push_back(std::move(out));
    }
    return tags;
}

ObjMesh build_obj_mesh(const Cage& cage, const MeshColors& colors,
                       const atlas::MeshColorAtlas& atlas, const ExportOptions& options,
                       uint64_t total_steps) {
    const ColorLayout& layout = colors.layout();
    const Topology& t = layout.topology();
    const uint32_t F = t.num_faces();
    ObjMesh mesh;
    Cage& out = mesh.cage;
    std::atomic<bool> cancelled{false};
    out.name = cage.name;
    out.positions = cage.positions;
    mesh.midpoint.assign(t.num_edges(), kInvalidIndex);
    mesh.first_face.resize(F);
    for (uint32_t f = 0; f < F; ++f) {
        if (layout.face_shape(f) != FaceShape::divided) continue;
        for (uint32_t k = 0; k < t.face_size(f); ++k) {
            const uint32_t e = t.face_edge(f, k);
            if (mesh.midpoint[e] != kInvalidIndex) continue;
            mesh.midpoint[e] = uint32_t(out.positions.size());
            out.positions.push_back(cage_position(cage, layout, FacePoint{f, k, 1.0f, 0.0f}));
        }
    }
    // Pass 1 (serial, cheap): faces, their vertices and where their corners start.
    std::vector<uint32_t> first_corner(F);
    for (uint32_t f = 0; f < F; ++f) {
        mesh.first_face[f] = uint32_t(out.face_sizes.size());
        first_corner[f] = uint32_t(out.face_vertices.size());
        const uint32_t n = t.face_size(f);
        if (layout.face_shape(f) != FaceShape::divided) {
            out.face_sizes.push_back(n);
            for (uint32_t c = 0; c < n; ++c) out.face_vertices.push_back(t.face_vertex(f, c));
            continue;
        }
        const uint32_t centroid = uint32_t(out.positions.size());
        out.positions.push_back(cage_position(cage, layout, FacePoint{f, 0, 1.0f, 1.0f}));
        for (uint32_t k = 0; k < n; ++k) {
            // Sub-face k: vertex k, midpoint of edge k, centroid, midpoint of edge k - 1
            // (layout.hpp), its (u, v) corners (0,0), (1,0), (1,1), (0,1).
            out.face_sizes.push_back(4);
            out.face_vertices.insert(out.face_vertices.end(),
                                     {t.face_vertex(f, k), mesh.midpoint[t.face_edge(f, k)],
                                      centroid, mesh.midpoint[t.face_edge(f, (k + n - 1) % n)]});
        }
    }
    // Pass 2 (parallel over faces, each writing its own corners): the texture coordinates.
    const size_t corners = out.face_vertices.size();
    out.uvs.resize(corners);
    out.uv_indices.resize(corners);
    mesh.td.resize(out.face_sizes.size());
    uint64_t done = 0;  // under report_mutex: reports are serial and increasing
    std::mutex report_mutex;
    tbb::parallel_for(tbb::blocked_range<uint32_t>(0, F, 1024), [&](const auto& range) {
        for (uint32_t f = range.begin(); f != range.end(); ++f) {
            const FaceShape shape = layout.face_shape(f);
            const uint32_t subs = shape == FaceShape::divided ? t.face_size(f) : 1;
            const uint32_t n = shape == FaceShape::divided ? 4 : t.face_size(f);
            uint32_t corner = first_corner[f];
            for (uint32_t s = 0; s < subs; ++s) {
                for (uint32_t c = 0; c < n; ++c, ++corner) {
                    out.uv_indices[corner] = corner;
                    out.uvs[corner] = level0_uv(atlas, corner_point(shape, f, s, c));
                }
                mesh.td[mesh.first_face[f] + s] = atlas.coordinate(corner_point(shape, f, s, 0)).td;
            }
        }
        std::lock_guard<std::mutex> lock(report_mutex);
        done += range.size();
        if (options.progress && !options.progress(done, total_steps)) cancelled = true;
    });
    if (cancelled) throw Error(ErrorCode::cancelled, "export cancelled");
    out.tags = remap_tags(cage, t, mesh);
    return mesh;
}

std::string mtl_text(const std::string& texture, uint32_t pages) {
    const std::string tiles = pages > 1 ? "# UDIM tiles 1001 to " +
                                              std::to_string(atlas::udim_tile(pages - 1)) +
                                              " (tile 1001 + u + 10 v of the texture coordinates)\n"
                                        : std::string();
    return "# meshcolors export: the level-0 mesh color texture, sampled bilinearly\n" + tiles +
           "newmtl meshcolors\n"
           "Ka 0 0 0\n"
           "Kd 1 1 1\n"
           "Ks 0 0 0\n"
           "illum 1\n"
           "map_Kd " +
           texture + "\n";
}

// The levels sidecar (docs/atlas.md, "Exporting"): each level's image and size, and each
// OBJ face's t_delta in texels. With several pages, each level's file has the <UDIM>
// token and "pages" says how many tiles (1001 on) each level has.
std::string levels_json(const atlas::MeshColorAtlas& atlas, const std::vector<std::string>& files,
                        const std::vector<glm::vec2>& td) {
    std::string s = "{\n  \"format\": \"meshcolors-levels\",\n  \"version\": 1,\n";
    if (atlas.pages > 1) s += "  \"pages\": " + std::to_string(atlas.pages) + ",\n";
    s += "  \"levels\": [";
    for (uint32_t l = 0; l < files.size(); ++l) {
        s += l ? ",\n    " : "\n    ";
        s += "{\"level\": " + std::to_string(l) + ", \"file\": \"" + files[l] +
             "\", \"width\": " + std::to_string(atlas.width(l)) +
             ", \"height\": " + std::to_string(atlas.height(l)) + "}";
    }
    s += "\n  ],\n  \"faces\": " + std::to_string(td.size()) + ",\n  \"td\": [";
    for (size_t f = 0; f < td.size(); ++f) {
        if (f) s += f % 8 ? ", " : ",\n    ";
        // t_delta is a whole number of texels plus the half-texel offset: exact in decimal.
        s += std::to_string(uint32_t(td[f].x)) + ".5, " + std::to_string(uint32_t(td[f].y)) + ".5";
    }
    s += "]\n}\n";
    return s;
}

}  // namespace

ExportResult export_obj(const std::string& path, const Cage& cage, const MeshColors& colors,
                        const atlas::MeshColorAtlas& atlas, const ExportOptions& options) {
    if (asset_format(path) != AssetFormat::obj)
        throw Error(ErrorCode::invalid_argument, path + ": export_obj writes .obj files");
    detail::check_inputs(cage, colors, atlas);
    const uint32_t levels = detail::exported_levels(atlas, options);
    const uint64_t total = uint64_t(colors.topology().num_faces()) + uint64_t(levels) * atlas.pages;
    const ObjMesh mesh = build_obj_mesh(cage, colors, atlas, options, total);

    const std::filesystem::path obj_path(path);
    const std::string stem = obj_path.stem().string();
    auto beside = [&](const std::string& name) { return (obj_path.parent_path() / name).string(); };
    // File names relative to the OBJ: one per level (with the <UDIM> token for pages), and
    // one per level and page.
    std::vector<std::string> images;
    std::vector<std::vector<std::string>> tiles(levels);
    for (uint32_t l = 0; l < levels; ++l) {
        const std::string level_stem =
            stem + (l == 0 ? std::string() : "_level" + std::to_string(l));
        images.push_back(atlas.pages > 1 ? level_stem + ".<UDIM>.png" : level_stem + ".png");
        for (uint32_t p = 0; p < atlas.pages; ++p)
            tiles[l].push_back(detail::tile_file_name(level_stem, atlas, p));
    }

    ExportResult result;
    result.format = AssetFormat::obj;
    result.vertices = mesh.cage.positions.size();
    result.faces = mesh.cage.face_sizes.size();
    result.texcoords = mesh.cage.uvs.size();
    result.levels = levels;
    result.width = atlas.width(0);
    result.height = atlas.height(0);
    result.pages = atlas.pages;

    AtomicFileSet files;
    std::string obj = "# meshcolors export: the cage with its mesh color texture (" +
                      std::to_string(result.faces) + " faces, one vt per face corner)\n";
    obj += "mtllib " + stem + ".mtl\nusemtl meshcolors\n";
    obj += io::format_obj(mesh.cage);
    write_file_atomically(files.add(path), obj.data(), obj.size());
    result.files.push_back(path);
    const std::string mtl = mtl_text(images[0], atlas.pages);
    write_file_atomically(files.add(beside(stem + ".mtl")), mtl.data(), mtl.size());
    result.files.push_back(beside(stem + ".mtl"));
    for (uint32_t l = 0; l < levels; ++l) {
        for (uint32_t p = 0; p < atlas.pages; ++p) {
            detail::report(options, colors.topology().num_faces() + uint64_t(l) * atlas.pages + p,
                           total);
            io::write_image(beside(tiles[l][p]), detail::level_image(atlas, l, p),
                            io::PixelFormat::u8, &files);
            result.files.push_back(beside(tiles[l][p]));
        }
    }
    if (options.all_levels) {
        const std::string json = levels_json(atlas, images, mesh.td);
        write_file_atomically(files.add(beside(stem + ".levels.json")), json.data(), json.size());
        result.files.push_back(beside(stem + ".levels.json"));
    }
    detail::report(options, total, total);
    files.commit();
    return result;
}

}  // namespace meshcolors::exchange
