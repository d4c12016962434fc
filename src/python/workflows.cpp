// The long workflows of the Python module: bake and unbake (bake layer), pack (atlas),
// export (exchange), crackcheck and Embree renders (rt), OpenGL renders (gl). Each releases
// the GIL, reports progress to an optional Python callback and stops on KeyboardInterrupt
// (convert.hpp, LongCall).

#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "convert.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/bake/bake.hpp"
#include "meshcolors/bake/unbake.hpp"
#include "meshcolors/bake/uv_map.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/exchange/export.hpp"
#include "meshcolors/gl/renderer.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "meshcolors/rt/displacement.hpp"
#include "meshcolors/rt/render.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/rt/texture.hpp"
#include "surface.hpp"

namespace meshcolors::python {
namespace {

using namespace nb::literals;

/// The Python `Atlas`: a packed mesh color texture and the colors it was packed from.
struct PyAtlas {
    std::shared_ptr<const atlas::MeshColorAtlas> atlas;
    PyMeshColors colors;
};

const atlas::AtlasLevel& checked_level(const PyAtlas& a, uint32_t level) {
    if (level >= a.atlas->levels.size()) {
        throw nb::index_error(("level " + std::to_string(level) + " is out of range (" +
                               std::to_string(a.atlas->levels.size()) + " levels)")
                                  .c_str());
    }
    return a.atlas->levels[level];
}

void check_page(const PyAtlas& a, uint32_t page) {
    if (page >= a.atlas->pages) {
        throw nb::index_error(("page " + std::to_string(page) + " is out of range (" +
                               std::to_string(a.atlas->pages) + " pages)")
                                  .c_str());
    }
}

/// The face points of an Atlas method's (face, u, v, sub) arguments, validated.
std::vector<FacePoint> atlas_points(const PyAtlas& a, nb::handle face, nb::handle u, nb::handle v,
                                    nb::handle sub) {
    const ColorLayout& layout = a.colors.colors.layout();
    std::vector<FacePoint> points = face_points(layout.topology().num_faces(), face, u, v, sub);
    for (size_t i = 0; i < points.size(); ++i) validate_point(layout, points[i], i);
    return points;
}

/// write_image's `format` argument.
io::PixelFormat pixel_format(const std::string& format) {
    if (format == "f32") return io::PixelFormat::f32;
    if (format != "u8")
        throw nb::value_error(("format: '" + format + "' is not 'u8' or 'f32'").c_str());
    return io::PixelFormat::u8;
}

/// The surface mesh colors live on: `scheme` as scheme_argument says, checked against the
/// colors' face division (divisions_agree: either division on a cage without triangles).
/// None: the cage's polygons (natural division, or either without triangles).
std::optional<PySurface> surface_for_colors(const PyMeshColors& colors, nb::handle scheme_arg,
                                            bool polygons_allowed) {
    const PyCage cage{colors.cage};
    std::optional<subdiv::Scheme> scheme = scheme_argument(scheme_arg, cage.cage());
    const FaceDivision division = colors.colors.layout().division();
    const bool automatic =
        nb::isinstance<nb::str>(scheme_arg) && nb::cast<std::string>(scheme_arg) == "auto";
    if (!scheme && (automatic || !polygons_allowed)) {
        // The rt commands' rule: the scheme whose face division the colors have.
        if (division == FaceDivision::quads) {
            scheme = subdiv::Scheme::catmark;
        } else if (!polygons_allowed || !automatic) {
            const auto& sizes = cage.cage().face_sizes;
            const bool triangles =
                std::all_of(sizes.begin(), sizes.end(), [](uint32_t n) { return n == 3; });
            scheme = triangles ? subdiv::Scheme::loop : subdiv::Scheme::catmark;
        }
    }
    const FaceDivision wanted = scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
    if (!divisions_agree(colors.colors.layout().topology(), wanted, division)) {
        throw nb::value_error(
            (std::string("the mesh colors divide faces as '") + to_string(division) + "' but the " +
             (scheme ? std::string(subdiv::to_string(*scheme)) + " surface needs '"
                     : std::string("cage's own polygons need '")) +
             to_string(wanted) + "': pass the scheme they were made for")
                .c_str());
    }
    if (!scheme) return std::nullopt;
    return surface_for(cage, *scheme);
}

WrapMode wrap_argument(const std::string& name) {
    if (const auto mode = parse_wrap_mode(name)) return *mode;
    throw nb::value_error(("wrap: '" + name + "' is not 'repeat', 'clamp' or 'mirror'").c_str());
}

TextureFilter texture_filter_argument(const std::string& name) {
    if (const auto filter = parse_texture_filter(name)) return *filter;
    throw nb::value_error(
        ("filter: '" + name + "' is not 'nearest', 'bilinear' or 'trilinear'").c_str());
}

/// A (H, W) or (H, W, C) real array as a float image, rows top-down.
rt::TextureImage texture_image(nb::handle image, const char* name) {
    const Array<float> a = float_array(image, name);
    if (a.ndim() != 2 && a.ndim() != 3) {
        throw nb::value_error((std::string(name) + " must have shape (H, W) or (H, W, C)").c_str());
    }
    rt::TextureImage t;
    t.height = uint32_t(a.shape(0));
    t.width = uint32_t(a.shape(1));
    t.channels = a.ndim() == 3 ? uint32_t(a.shape(2)) : 1u;
    t.pixels.assign(a.data(), a.data() + size_t(t.width) * t.height * t.channels);
    return t;
}

/// A float image (rows top-down) as a new (H, W, C) numpy array.
nb::ndarray<nb::numpy, float> image_array(uint32_t width, uint32_t height, uint32_t channels,
                                          const std::vector<float>& pixels) {
    auto out = new_array<float>({height, width, channels});
    std::copy(pixels.begin(), pixels.end(), out.data());
    return out;
}

PyMeshColors bake(const PyCage& cage, const std::filesystem::path& texture, nb::handle resolution,
                  nb::handle scheme_arg, uint32_t max_resolution, uint64_t budget, nb::handle dtype,
                  uint32_t channels, float filter_width, const std::string& wrap,
                  const std::string& positioning_text, nb::handle progress) {
    bake::BakeOptions options;
    options.type = color_type(dtype);
    options.channels = channels;
    if (!(filter_width > 0.0f) || !std::isfinite(filter_width)) {
        throw nb::value_error("filter_width: expected a number greater than 0");
    }
    options.filter_width = filter_width;
    options.wrap = wrap_argument(wrap);
    const Positioning positioning = positioning_argument(positioning_text);
    const std::optional<subdiv::Scheme> scheme = scheme_argument(scheme_arg, cage.cage());
    const FaceDivision division = scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
    const auto& topology = cage.data->topology;
    std::optional<PySurface> surface;
    if (scheme) surface = surface_for(cage, *scheme);
    const bake::TextureInfo info = bake::texture_info(texture.string());
    ColorLayout layout;
    if (resolution.is_none()) {
        bake::ResolutionOptions ro;
        ro.max_resolution = max_resolution;
        ro.budget_colors = budget;
        layout = ColorLayout::build(topology,
                                    bake::match_texel_density(cage.cage(), *topology, division,
                                                              info.width, info.height, ro),
                                    {}, positioning, division);
    } else {
        layout =
            ColorLayout::uniform(topology, resolution_argument(resolution), positioning, division);
    }
    LongCall call(progress);
    MeshColors colors = call.run([&](ProgressFunction report) {
        const bake::UvMap uvs = surface ? bake::UvMap::from_surface(cage.cage(), *surface->surface)
                                        : bake::UvMap::from_cage(cage.cage(), division);
        options.progress = std::move(report);
        return bake::bake_texture(layout, uvs, texture.string(), options);
    });
    return PyMeshColors{cage.data, std::move(colors)};
}

nb::tuple unbake(const PyMeshColors& colors, uint32_t width, uint32_t height, uint32_t gutter,
                 const std::string& filter, nb::handle scheme_arg, nb::handle progress) {
    bake::UnbakeOptions options;
    options.width = width;
    options.height = height;
    options.gutter = gutter;
    if (filter == "linear") {
        options.filter = Filter::linear;
    } else if (filter == "nearest") {
        options.filter = Filter::nearest;
    } else {
        throw nb::value_error(("filter: '" + filter + "' is not 'linear' or 'nearest'").c_str());
    }
    const std::optional<PySurface> surface = surface_for_colors(colors, scheme_arg, true);
    LongCall call(progress);
    bake::UnbakeResult result = call.run([&](ProgressFunction report) {
        const bake::UvMap uvs =
            surface ? bake::UvMap::from_surface(colors.cage->cage, *surface->surface)
                    : bake::UvMap::from_cage(colors.cage->cage, FaceDivision::natural);
        options.progress = std::move(report);
        return bake::unbake(colors.colors, uvs, options);
    });
    auto image = image_array(result.image.width, result.image.height, result.image.channels,
                             result.image.pixels);
    auto covered = new_array<bool>({result.image.height, result.image.width});
    std::transform(result.covered.begin(), result.covered.end(), covered.data(),
                   [](uint8_t c) { return c != 0; });
    return nb::make_tuple(image, covered);
}

PyAtlas pack(const PyMeshColors& colors, uint32_t max_width, bool share_edges, uint32_t max_rows,
             uint32_t levels, const std::string& range, uint32_t max_height, uint32_t page_size,
             nb::handle progress) {
    atlas::AtlasOptions options;
    options.max_width = max_width;
    options.max_height = max_height;
    if (page_size != 0) {
        // Square pages, as `meshcolors pack --page-size N`.
        if (max_height != 0)
            throw nb::value_error("page_size: give page_size or max_height, not both");
        options.max_width = std::min(max_width, page_size);
        options.max_height = page_size;
    }
    options.share_edges = share_edges;
    options.max_rows = max_rows;
    options.levels = levels;
    if (range == "automatic") {
        options.range = atlas::TexelRange::automatic;
    } else if (range == "unit") {
        options.range = atlas::TexelRange::unit;
    } else if (range == "unbounded") {
        options.range = atlas::TexelRange::unbounded;
    } else {
        throw nb::value_error(
            ("range: '" + range + "' is not 'automatic', 'unit' or 'unbounded'").c_str());
    }
    LongCall call(progress);
    auto packed = call.run([&](ProgressFunction report) {
        options.progress = std::move(report);
        return std::make_shared<const atlas::MeshColorAtlas>(
            atlas::pack_atlas(colors.colors, options));
    });
    return PyAtlas{std::move(packed), colors};
}

nb::dict export_asset(const PyMeshColors& colors, const std::filesystem::path& path,
                      nb::handle atlas_arg, nb::handle scheme_arg, bool all_levels,
                      uint32_t subdivisions, nb::handle progress) {
    const std::string out = path.string();
    exchange::writable_format(out);  // before any work: USD needs the usd module
    const std::optional<PySurface> surface = surface_for_colors(colors, scheme_arg, true);
    std::shared_ptr<const atlas::MeshColorAtlas> packed;
    if (!atlas_arg.is_none()) {
        packed = nb::cast<const PyAtlas&>(atlas_arg).atlas;
    }
    exchange::ExportOptions options;
    options.all_levels = all_levels;
    options.subdivisions = subdivisions;
    LongCall call(progress);
    const exchange::ExportResult result = call.run([&](ProgressFunction report) {
        if (!packed) {
            atlas::AtlasOptions ao;
            ao.range = atlas::TexelRange::unit;
            packed =
                std::make_shared<const atlas::MeshColorAtlas>(atlas::pack_atlas(colors.colors, ao));
        }
        options.progress = std::move(report);
        return exchange::export_asset(out, colors.cage->cage, colors.colors,
                                      surface ? surface->surface.get() : nullptr, *packed, options);
    });
    nb::dict d;
    d["format"] = exchange::to_string(result.format);
    d["files"] = result.files;
    d["vertices"] = result.vertices;
    d["faces"] = result.faces;
    d["texcoords"] = result.texcoords;
    d["levels"] = result.levels;
    d["width"] = result.width;
    d["height"] = result.height;
    return d;
}

View view_argument(nb::handle view) {
    View v;
    if (view.is_none()) return v;
    const std::vector<double> values = nb::cast<std::vector<double>>(view);
    if (values.size() < 2 || values.size() > 3 || !std::isfinite(values[0]) ||
        !std::isfinite(values[1]) || (values.size() == 3 && !std::isfinite(values[2]))) {
        throw nb::value_error(
            "view: expected (azimuth, elevation) or (azimuth, elevation, "
            "distance) in degrees, degrees and bounding radii");
    }
    v.azimuth_degrees = values[0];
    v.elevation_degrees = values[1];
    if (values.size() == 3) v.distance = values[2];
    return v;
}

std::shared_ptr<const rt::DisplacementMap> displacement_map(nb::handle displacement,
                                                            const PySurface& surface,
                                                            uint32_t channel,
                                                            const std::string& wrap) {
    if (nb::isinstance<PyMeshColors>(displacement)) {
        const PyMeshColors& d = nb::cast<const PyMeshColors&>(displacement);
        if (d.colors.layout().shared_topology() != surface.surface->topology() &&
            d.colors.topology().fingerprint() != surface.surface->topology()->fingerprint()) {
            throw nb::value_error("displacement: mesh colors of another cage");
        }
        return std::make_shared<const rt::DisplacementMap>(rt::DisplacementMap::from_mesh_colors(
            std::make_shared<const MeshColors>(d.colors), Filter::linear, channel));
    }
    auto texture = std::make_shared<const rt::Texture>(texture_image(displacement, "displacement"),
                                                       wrap_argument(wrap));
    return std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_texture(std::move(texture), *surface.surface, channel));
}

nb::dict crackcheck(const PyCage& cage, nb::handle displacement, double scale,
                    nb::handle scheme_arg, uint32_t channel, const std::string& wrap,
                    uint32_t samples, uint32_t worst, uint32_t views, uint32_t size,
                    uint32_t tessellation, double gap_tolerance, bool overlays,
                    nb::handle progress) {
    if (!std::isfinite(scale)) throw nb::value_error("scale: expected a finite number");
    PySurface surface;
    if (nb::isinstance<PyMeshColors>(displacement)) {
        const PyMeshColors& d = nb::cast<const PyMeshColors&>(displacement);
        surface = *surface_for_colors(PyMeshColors{cage.data, d.colors}, scheme_arg, false);
    } else {
        std::optional<subdiv::Scheme> scheme = scheme_argument(scheme_arg, cage.cage());
        surface = surface_for(cage, scheme ? *scheme : subdiv::Scheme::catmark);
    }
    const auto map = displacement_map(displacement, surface, channel, wrap);
    rt::EdgeCrackOptions eo;
    eo.samples_per_edge = samples;
    eo.worst_edges = worst;
    rt::ImageCrackOptions io;
    io.views = views;
    io.size = size;
    io.tessellation_level = tessellation;
    io.overlays = overlays;
    const Topology& t = *cage.data->topology;
    bool closed = t.is_closed();
    for (uint32_t f = 0; f < t.num_faces() && closed; ++f) closed = !surface.surface->is_hole(f);

    LongCall call(progress);
    rt::EdgeCrackReport edges;
    rt::ImageCrackReport images;
    call.run([&](ProgressFunction report) {
        eo.progress = report;
        edges = rt::check_edges(cage.cage(), *surface.surface, *map, scale, eo);
        if (closed && views > 0) {
            io.progress = report;
            images = rt::check_images(cage.cage(), *surface.surface, map, scale, io);
        }
        return 0;
    });
    const rt::CrackVerdict verdict = rt::crack_verdict(edges, images, gap_tolerance);
    const double orientation = closed ? rt::cage_orientation(cage.cage()) : 1.0;

    nb::dict d;
    d["scheme"] = subdiv::to_string(surface.surface->scheme());
    d["displacement"] = rt::to_string(map->kind());
    d["scale"] = scale;
    d["orientation"] = !closed ? "open" : orientation > 0.0 ? "right-handed" : "left-handed";
    d["displacement_direction"] =
        rt::to_string(rt::displacement_direction(*map, scale, orientation));
    d["edges_checked"] = edges.edges_checked;
    d["points_checked"] = edges.points_checked;
    d["max_gap"] = edges.max_gap;
    d["max_gap_relative"] = edges.max_gap_relative;
    d["max_displacement_mismatch"] = edges.max_displacement_mismatch;
    d["max_normal_angle_degrees"] = edges.max_normal_angle_degrees;
    d["max_smooth_gap"] = edges.max_smooth_gap;
    d["max_smooth_gap_relative"] = edges.max_smooth_gap_relative;
    d["sharp_edges"] = edges.sharp_edges;
    d["sharp_edge_ids"] = edges.sharp_edge_ids;
    d["mismatched_edges"] = edges.mismatched_edges;
    d["uv_seam_edges"] = edges.uv_seam_edges;
    d["bbox_diagonal"] = edges.bbox_diagonal;
    nb::list worst_list;
    for (const rt::EdgeCrack& e : edges.worst_edges) {
        nb::dict w;
        w["edge"] = e.edge;
        w["v0"] = e.v0;
        w["v1"] = e.v1;
        w["gap"] = e.gap;
        w["displacement_mismatch"] = e.displacement_mismatch;
        w["normal_angle_degrees"] = e.normal_angle_degrees;
        w["uv_seam"] = e.uv_seam;
        w["sharp"] = e.sharp;
        worst_list.append(w);
    }
    d["worst_edges"] = worst_list;
    d["image_test"] = !closed      ? "skipped: the cage is open (boundary edges or holes)"
                      : views == 0 ? "skipped: views=0"
                                   : "done";
    d["crack_pixels"] = images.crack_pixels;
    d["back_face_pixels"] = images.back_face_pixels;
    d["hole_pixels"] = images.hole_pixels;
    d["self_intersection_pixels"] = images.self_intersection_pixels;
    d["pixels_on_surface"] = images.pixels_on_surface;
    d["image_size"] = images.size;
    nb::list view_list;
    for (const rt::ViewCracks& v : images.views) {
        nb::dict w;
        w["azimuth"] = v.view.azimuth_degrees;
        w["elevation"] = v.view.elevation_degrees;
        w["crack_pixels"] = v.crack_pixels;
        w["back_face_pixels"] = v.back_face_pixels;
        w["hole_pixels"] = v.hole_pixels;
        w["self_intersection_pixels"] = v.self_intersection_pixels;
        w["pixels_on_surface"] = v.pixels_on_surface;
        view_list.append(w);
    }
    d["views"] = view_list;
    d["gap_tolerance"] = gap_tolerance;
    d["watertight"] = !verdict.cracks;
    d["self_intersections"] = verdict.self_intersections;
    if (overlays) {
        nb::list images_list;
        for (const auto& o : images.overlays) images_list.append(image_array(size, size, 4, o));
        d["overlays"] = images_list;
    }
    return d;
}

nb::ndarray<nb::numpy, float> render(const PyMeshColors& colors, const std::string& backend,
                                     nb::handle scheme_arg, uint32_t width, uint32_t height,
                                     nb::handle view, const std::string& filter, bool lit,
                                     uint32_t tessellation, uint32_t subdivisions,
                                     nb::handle displacement, double scale, nb::handle progress) {
    const View v = view_argument(view);
    const TextureFilter f = texture_filter_argument(filter);
    if (backend == "embree") {
        const PySurface surface = *surface_for_colors(colors, scheme_arg, false);
        rt::SceneOptions so;
        so.tessellation_level = tessellation;
        if (!displacement.is_none()) {
            so.displacement = displacement_map(displacement, surface, 0, "repeat");
            so.displacement_scale = scale;
        }
        rt::RenderOptions ro;
        ro.width = width;
        ro.height = height;
        ro.view = v;
        ro.filter = f;
        if (!lit) ro.lighting = rt::Lighting{1.0f, 0.0f};
        LongCall call(progress);
        const rt::RenderResult r = call.run([&](ProgressFunction report) {
            const rt::Scene scene = rt::Scene::build(colors.cage->cage, *surface.surface, so);
            const rt::ColorSource source = rt::ColorSource::from_mesh_colors(
                std::make_shared<const MeshColors>(colors.colors));
            ro.progress = std::move(report);
            return rt::render(scene, source, ro);
        });
        return image_array(r.width, r.height, 4, r.rgba);
    }
    if (backend != "gl") {
        throw nb::value_error(("backend: '" + backend + "' is not 'embree' or 'gl'").c_str());
    }
    if (!displacement.is_none()) {
        throw nb::value_error("displacement: only the 'embree' backend displaces");
    }
    const std::optional<PySurface> surface = surface_for_colors(colors, scheme_arg, true);
    gl::RenderOptions options;
    options.width = width;
    options.height = height;
    options.view = v;
    options.filter = f;
    options.shading = lit ? gl::Shading::headlight : gl::Shading::unlit;
    options.texture = gl::TextureKind::mesh_colors;
    gl::TessellationOptions to;
    to.subdivisions = subdivisions;
    LongCall call(progress);
    gl::RenderResult result = call.run([&](ProgressFunction) {
        gl::Renderer renderer;  // a context of its own, current on this thread
        const atlas::MeshColorAtlas packed = atlas::pack_atlas(colors.colors);
        const gl::RenderMesh mesh =
            gl::tessellate(colors.cage->cage, colors.colors.layout(),
                           surface ? surface->surface.get() : nullptr, &packed, to);
        // The texel format follows the data, as `meshcolors render --backend gl` does.
        renderer.set_atlas(packed, colors.colors.type() == ColorType::u8
                                       ? gl::TexelFormat::rgba8
                                       : gl::TexelFormat::rgba32f);
        renderer.set_mesh(mesh);
        return renderer.render(options);
    });
    return image_array(result.color.width, result.color.height, 4, result.color.pixels);
}

}  // namespace

void bind_workflows(nb::module_& m) {
    nb::class_<PyAtlas>(
        m, "Atlas",
        "A mesh color texture (atlas/atlas.hpp; Yuksel, HPG 2017): mesh colors copied into "
        "ordinary 2D textures, one per mip level, so that a GPU's own bilinear filtering "
        "reproduces mesh color interpolation, with 4D texture coordinates (level-l texel "
        "coordinate = ts / 2^l + td) that serve every level.")
        .def_prop_ro("num_levels", [](const PyAtlas& a) { return a.atlas->levels.size(); })
        .def_prop_ro("channels", [](const PyAtlas& a) { return a.atlas->channels; })
        .def_prop_ro("strips", [](const PyAtlas& a) { return a.atlas->strips; })
        .def_prop_ro(
            "num_pages", [](const PyAtlas& a) { return a.atlas->pages; },
            "Pages of every level (1 unless packed with max_height or page_size).")
        .def_prop_ro(
            "tiles",
            [](const PyAtlas& a) {
                std::vector<uint32_t> out;
                for (uint32_t p = 0; p < a.atlas->pages; ++p) out.push_back(atlas::udim_tile(p));
                return out;
            },
            nb::sig("def tiles(self) -> list[int]"),
            "The UDIM tile of each page: 1001, 1002, ... (tile 1001 + u + 10 v).")
        .def(
            "width", [](const PyAtlas& a, uint32_t level) { return checked_level(a, level).width; },
            "level"_a = 0, "Width in texels of every page of level `level`.")
        .def(
            "height",
            [](const PyAtlas& a, uint32_t level) { return checked_level(a, level).height; },
            "level"_a = 0, "Height in texels of every page of level `level`.")
        .def(
            "page",
            [](nb::handle self, uint32_t level, uint32_t page) {
                const PyAtlas& a = nb::cast<const PyAtlas&>(self);
                const atlas::AtlasLevel& l = checked_level(a, level);
                check_page(a, page);
                return view<const float>(a.atlas->page_texels(level, page),
                                         {l.height, l.width, a.atlas->channels}, self);
            },
            "level"_a, "page"_a,
            nb::sig("def page(self, level: int, page: int) -> numpy.ndarray[numpy.float32]"),
            "Page `page` of level `level` as a read-only (height, width, channels) float32 "
            "view, rows bottom-up (one layer of a texture array).")
        .def(
            "pages",
            [](nb::handle self, uint32_t level) {
                const PyAtlas& a = nb::cast<const PyAtlas&>(self);
                const atlas::AtlasLevel& l = checked_level(a, level);
                return view<const float>(
                    l.texels.data(), {a.atlas->pages, l.height, l.width, a.atlas->channels}, self);
            },
            "level"_a, nb::sig("def pages(self, level: int) -> numpy.ndarray[numpy.float32]"),
            "Every page of level `level` as a read-only (pages, height, width, channels) "
            "float32 view, rows bottom-up: what a GL texture array's layers hold.")
        .def(
            "page_image",
            [](const PyAtlas& a, uint32_t level, uint32_t page) {
                const atlas::AtlasLevel& l = checked_level(a, level);
                check_page(a, page);
                return image_array(l.width, l.height, a.atlas->channels,
                                   atlas::level_top_down(*a.atlas, level, page));
            },
            "level"_a, "page"_a,
            nb::sig("def page_image(self, level: int, page: int) -> numpy.ndarray[numpy.float32]"),
            "Page `page` of level `level` as an image (a new array, rows top-down).")
        .def(
            "pages_at",
            [](const PyAtlas& a, nb::handle face, nb::handle u, nb::handle v, nb::handle sub) {
                const std::vector<FacePoint> points = atlas_points(a, face, u, v, sub);
                auto out = new_array<uint32_t>({points.size()});
                for (size_t i = 0; i < points.size(); ++i)
                    out.data()[i] = a.atlas->coordinate(points[i]).page;
                return out;
            },
            "face"_a, "u"_a, "v"_a, "sub"_a = nb::none(),
            nb::sig("def pages_at(self, face: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike, "
                    "v: numpy.typing.ArrayLike, sub: numpy.typing.ArrayLike | None = None) -> "
                    "numpy.ndarray[numpy.uint32]"),
            "(N,) uint32: the page each face point's 4D coordinate names (its block's page, "
            "the texture array layer; UDIM tile 1001 + page).")
        .def(
            "write_pages",
            [](const PyAtlas& a, const std::string& path, uint32_t level,
               const std::string& format) {
                const atlas::AtlasLevel& l = checked_level(a, level);
                const size_t token = path.find("<UDIM>");
                if (token == std::string::npos)
                    throw nb::value_error(
                        ("path: '" + path + "' has no <UDIM> token for the tile number").c_str());
                const io::PixelFormat pf = pixel_format(format);
                std::vector<std::string> files;
                nb::gil_scoped_release release;
                AtomicFileSet set;  // every page or none
                for (uint32_t p = 0; p < a.atlas->pages; ++p) {
                    std::string name = path;
                    name.replace(token, 6, std::to_string(atlas::udim_tile(p)));
                    io::Image image;
                    image.width = l.width;
                    image.height = l.height;
                    image.channels = a.atlas->channels;
                    image.pixels = atlas::level_top_down(*a.atlas, level, p);
                    io::write_image(name, image, pf, &set);
                    files.push_back(name);
                }
                set.commit();
                return files;
            },
            "path"_a, "level"_a = 0, "format"_a = "u8",
            nb::sig("def write_pages(self, path: str, level: int = 0, format: str = 'u8') -> "
                    "list[str]"),
            "Writes every page of level `level` as an image, path's <UDIM> token replaced by "
            "the page's tile (out/hero.<UDIM>.png -> out/hero.1001.png, ...), all or none; "
            "format 'u8' or 'f32' as write_image. Returns the files written.")
        .def(
            "level",
            [](nb::handle self, uint32_t level) {
                const PyAtlas& a = nb::cast<const PyAtlas&>(self);
                if (level >= a.atlas->levels.size()) {
                    throw nb::index_error(("level " + std::to_string(level) + " is out of range (" +
                                           std::to_string(a.atlas->levels.size()) + " levels)")
                                              .c_str());
                }
                if (a.atlas->pages > 1) {
                    throw nb::value_error(("the atlas has " + std::to_string(a.atlas->pages) +
                                           " pages: use page(level, page) or pages(level)")
                                              .c_str());
                }
                const atlas::AtlasLevel& l = a.atlas->levels[level];
                return view<const float>(l.texels.data(), {l.height, l.width, a.atlas->channels},
                                         self);
            },
            "level"_a, nb::sig("def level(self, level: int) -> numpy.ndarray[numpy.float32]"),
            "Level `level`'s texels as a read-only (height, width, channels) float32 view, "
            "rows bottom-up as OpenGL expects (row 0 is t = 0).")
        .def(
            "level_image",
            [](const PyAtlas& a, uint32_t level) {
                if (level >= a.atlas->levels.size()) {
                    throw nb::index_error(
                        ("level " + std::to_string(level) + " is out of range").c_str());
                }
                return image_array(a.atlas->width(level), a.atlas->height(level), a.atlas->channels,
                                   atlas::level_top_down(*a.atlas, level));
            },
            "level"_a, nb::sig("def level_image(self, level: int) -> numpy.ndarray[numpy.float32]"),
            "Level `level` as an image (a new array, rows top-down, for image files).")
        .def_prop_ro(
            "stats",
            [](const PyAtlas& a) {
                nb::list out;
                for (const atlas::AtlasLevelStats& s : a.atlas->stats) {
                    nb::dict d;
                    d["width"] = s.width;
                    d["height"] = s.height;
                    d["texels"] = s.texels;
                    d["unique_colors"] = s.unique_colors;
                    d["waste"] = s.waste;
                    out.append(d);
                }
                return out;
            },
            nb::sig("def stats(self) -> list[dict]"),
            "Per level: width, height, texels, unique_colors and waste (1 - unique colors / "
            "texels).")
        .def(
            "coordinates",
            [](const PyAtlas& a, nb::handle face, nb::handle u, nb::handle v, nb::handle sub) {
                const std::vector<FacePoint> points = atlas_points(a, face, u, v, sub);
                auto out = new_array<float>({points.size(), 4});
                for (size_t i = 0; i < points.size(); ++i) {
                    const atlas::TexCoord4 t = a.atlas->coordinate(points[i]);
                    float* o = out.data() + 4 * i;
                    o[0] = t.ts.x;
                    o[1] = t.ts.y;
                    o[2] = t.td.x;
                    o[3] = t.td.y;
                }
                return out;
            },
            "face"_a, "u"_a, "v"_a, "sub"_a = nb::none(),
            nb::sig(
                "def coordinates(self, face: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike, "
                "v: numpy.typing.ArrayLike, sub: numpy.typing.ArrayLike | None = None) -> "
                "numpy.ndarray[numpy.float32]"),
            "(N, 4) float32 4D texture coordinates (ts.x, ts.y, td.x, td.y) of face points.")
        .def(
            "sample",
            [](const PyAtlas& a, nb::handle face, nb::handle u, nb::handle v, uint32_t level,
               nb::handle sub) {
                const std::vector<FacePoint> points = atlas_points(a, face, u, v, sub);
                auto out = new_array<float>({points.size(), a.atlas->channels});
                for (size_t i = 0; i < points.size(); ++i) {
                    atlas::sample_atlas(*a.atlas, points[i], level,
                                        out.data() + i * a.atlas->channels);
                }
                return out;
            },
            "face"_a, "u"_a, "v"_a, "level"_a = 0, "sub"_a = nb::none(),
            nb::sig("def sample(self, face: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike, "
                    "v: numpy.typing.ArrayLike, level: int = 0, "
                    "sub: numpy.typing.ArrayLike | None = None) -> numpy.ndarray[numpy.float32]"),
            "What a GPU's bilinear filter returns at level `level` for face points, emulated in "
            "software: (N, channels) float32.");

    m.def(
        "read_image",
        [](const std::filesystem::path& path) {
            io::Image image;
            {
                nb::gil_scoped_release release;
                image = io::read_image(path.string());
            }
            return image_array(image.width, image.height, image.channels, image.pixels);
        },
        "path"_a,
        nb::sig("def read_image(path: str | os.PathLike) -> numpy.ndarray[numpy.float32]"),
        "Reads any image OpenImageIO knows (io/image.hpp) as a (height, width, channels) "
        "float32 array, rows top-down, samples as stored. Raises OSError naming the file.");
    m.def(
        "write_image",
        [](const std::filesystem::path& path, nb::handle pixels, const std::string& format) {
            const rt::TextureImage t = texture_image(pixels, "image");
            io::Image image;
            image.width = t.width;
            image.height = t.height;
            image.channels = t.channels;
            image.pixels = t.pixels;
            const io::PixelFormat pf = pixel_format(format);
            nb::gil_scoped_release release;
            io::write_image(path.string(), image, pf);
        },
        "path"_a, "image"_a, "format"_a = "u8",
        nb::sig("def write_image(path: str | os.PathLike, image: numpy.typing.ArrayLike, "
                "format: str = 'u8') -> None"),
        "Writes an (H, W) or (H, W, C) image atomically, the format following the extension "
        "(io/image.hpp); format 'u8' (8-bit samples) or 'f32' (float: EXR, TIFF).");
    m.def(
        "bake", &bake, "cage"_a, "texture"_a, "resolution"_a = nb::none(), nb::kw_only(),
        "scheme"_a = "auto", "max_resolution"_a = 256, "budget"_a = 0, "dtype"_a = "u8",
        "channels"_a = 0, "filter_width"_a = 1.0f, "wrap"_a = "repeat", "positioning"_a = "quad",
        "progress"_a = nb::none(),
        nb::sig("def bake(cage: Cage, texture: str | os.PathLike, resolution: int | None = None, "
                "*, scheme: str | None = 'auto', max_resolution: int = 256, budget: int = 0, "
                "dtype: str | numpy.dtype | type = 'u8', channels: int = 0, "
                "filter_width: float = 1.0, wrap: str = 'repeat', positioning: str = 'quad', "
                "progress: typing.Callable[[int, int], bool | None] | None = None) -> MeshColors"),
        "Bakes a UV-mapped texture into mesh colors (bake/bake.hpp), as `meshcolors bake`: "
        "every color takes a filtered lookup of the texture (OpenImageIO's TextureSystem, "
        "with a footprint matching the color's lattice spacing). UVs are the cage's own "
        "(scheme None/'none') or the limit UVs of the scheme's surface. resolution None "
        "matches the texture's texel density per face (max_resolution, budget colors); an "
        "int sets every face. channels 0: all the texture's. Raises OSError for an "
        "unreadable texture.");
    m.def("unbake", &unbake, "colors"_a, nb::kw_only(), "width"_a = 1024, "height"_a = 1024,
          "gutter"_a = 4, "filter"_a = "linear", "scheme"_a = "auto", "progress"_a = nb::none(),
          nb::sig("def unbake(colors: MeshColors, *, width: int = 1024, height: int = 1024, "
                  "gutter: int = 4, filter: str = 'linear', scheme: str | None = 'auto', "
                  "progress: typing.Callable[[int, int], bool | None] | None = None) -> "
                  "tuple[numpy.ndarray, numpy.ndarray]"),
          "Mesh colors to a 2D texture through the cage's UVs (bake/unbake.hpp): returns the "
          "(height, width, channels) float32 image, rows top-down, and the (height, width) "
          "bool mask of texels a face covers. Uncovered texels next to covered ones are "
          "filled by `gutter` texels of dilation.");
    m.def(
        "pack", &pack, "colors"_a, nb::kw_only(), "max_width"_a = 4096, "share_edges"_a = true,
        "max_rows"_a = 0, "levels"_a = 0, "range"_a = "automatic", "max_height"_a = 0,
        "page_size"_a = 0, "progress"_a = nb::none(),
        nb::sig("def pack(colors: MeshColors, *, max_width: int = 4096, share_edges: bool = True, "
                "max_rows: int = 0, levels: int = 0, range: str = 'automatic', "
                "max_height: int = 0, page_size: int = 0, "
                "progress: typing.Callable[[int, int], bool | None] | None = None) -> Atlas"),
        "Packs mesh colors (power-of-two resolutions) into a mesh color texture with its mip "
        "levels (atlas/atlas.hpp), as `meshcolors pack`. levels 0: every level; range "
        "'unit' keeps interpolated texels in [0, 1] (8-bit textures), 'unbounded' does not, "
        "'automatic' picks unit for u8 colors. max_height > 0: pages of at most max_width x "
        "max_height texels (a texture array, UDIM tiles 1001, 1002, ...; docs/atlas.md, "
        "\"Pages\"); page_size N: square pages of N x N (max_width N unless smaller), as "
        "`meshcolors pack --page-size N`.");
    m.def("export", &export_asset, "colors"_a, "path"_a, nb::kw_only(), "atlas"_a = nb::none(),
          "scheme"_a = "auto", "all_levels"_a = false, "subdivisions"_a = 1,
          "progress"_a = nb::none(),
          nb::sig("def export(colors: MeshColors, path: str | os.PathLike, *, "
                  "atlas: Atlas | None = None, scheme: str | None = 'auto', "
                  "all_levels: bool = False, subdivisions: int = 1, "
                  "progress: typing.Callable[[int, int], bool | None] | None = None) -> dict"),
          "Writes mesh colors as a standard textured asset (exchange/export.hpp), as "
          "`meshcolors export`: .obj (+ .mtl + .png) or .glb (glTF binary), every file or "
          "none. The atlas is packed with range 'unit' unless given. Returns what was "
          "written: format, files, vertices, faces, texcoords, levels, width, height.");
    m.def("crackcheck", &crackcheck, "cage"_a, "displacement"_a, "scale"_a, nb::kw_only(),
          "scheme"_a = "auto", "channel"_a = 0, "wrap"_a = "repeat", "samples"_a = 16,
          "worst"_a = 10, "views"_a = 4, "size"_a = 256, "tessellation"_a = 16,
          "gap_tolerance"_a = 1e-7, "overlays"_a = false, "progress"_a = nb::none(),
          nb::sig("def crackcheck(cage: Cage, displacement: MeshColors | numpy.typing.ArrayLike, "
                  "scale: float, *, scheme: str | None = 'auto', channel: int = 0, "
                  "wrap: str = 'repeat', samples: int = 16, worst: int = 10, views: int = 4, "
                  "size: int = 256, tessellation: int = 16, gap_tolerance: float = 1e-7, "
                  "overlays: bool = False, "
                  "progress: typing.Callable[[int, int], bool | None] | None = None) -> dict"),
          "The displacement crack test (rt/crack_check.hpp), as `meshcolors crackcheck "
          "--json`: the limit surface displaced along its normal by scale times the map "
          "(mesh colors, or an (H, W[, C]) texture image through the cage's limit UVs), "
          "checked (a) on every edge from each of its faces and (b) in ray-traced images of "
          "`views` views (closed cages only). Returns the report as a dict with the CLI's "
          "keys; 'watertight' and 'self_intersections' are its verdict (overlays: RGBA "
          "images, crack pixels red and yellow, self-intersections magenta).");
    m.def("render", &render, "colors"_a, nb::kw_only(), "backend"_a = "embree", "scheme"_a = "auto",
          "width"_a = 512, "height"_a = 512, "view"_a = nb::none(), "filter"_a = "bilinear",
          "lit"_a = true, "tessellation"_a = 16, "subdivisions"_a = 2,
          "displacement"_a = nb::none(), "scale"_a = 1.0, "progress"_a = nb::none(),
          nb::sig("def render(colors: MeshColors, *, backend: str = 'embree', "
                  "scheme: str | None = 'auto', width: int = 512, height: int = 512, "
                  "view: tuple[float, float] | tuple[float, float, float] | None = None, "
                  "filter: str = 'bilinear', lit: bool = True, tessellation: int = 16, "
                  "subdivisions: int = 2, displacement: MeshColors | None = None, "
                  "scale: float = 1.0, "
                  "progress: typing.Callable[[int, int], bool | None] | None = None) -> "
                  "numpy.ndarray[numpy.float32]"),
          "Renders the colored surface into a (height, width, 4) float32 RGBA image, rows "
          "top-down, transparent background: backend 'embree' ray-traces the exact limit "
          "surface (optionally displaced by scale times `displacement`), 'gl' draws the mesh "
          "color texture through headless OpenGL (EGL; the cage polygons with scheme None). "
          "view: (azimuth, elevation[, distance]) in degrees and bounding radii (default "
          "(30, 20), framing the model). filter: 'nearest', 'bilinear' or 'trilinear'. "
          "Raises RuntimeError when no OpenGL 4.5 context can be made.");
}

}  // namespace meshcolors::python
