// `meshcolors render`: an image of a cage's limit surface colored by mesh colors or by a 2D
// texture, optionally displaced. The backend is an extension point: each backend is one
// function taking the loaded RenderJob (Embree here; `--backend gl` joins the table).

#include "meshcolors/rt/render.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/texture_filter.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/rt/scene.hpp"
#include "meshcolors/rt/texture.hpp"
#include "progress.hpp"
#include "render_gl.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

/// Everything a backend needs, loaded and checked.
struct RenderJob {
    LoadedCage cage;
    std::unique_ptr<subdiv::LimitSurface> surface;
    std::shared_ptr<const MeshColors> colors;                 // --colors (or null)
    std::shared_ptr<const rt::Texture> texture;               // --texture (or null)
    std::shared_ptr<const rt::DisplacementMap> displacement;  // --displacement (or null)
    std::shared_ptr<const atlas::AtlasDirectory> atlas;       // --atlas (or null)
    double scale = 1.0;
    uint32_t width = 512, height = 512;
    rt::View view;
    TextureFilter filter = TextureFilter::bilinear;
    uint32_t anisotropy = 1;  // --filter anisotropic[:N]: trilinear with N samples (gl)
    uint32_t tessellation = 16;
    uint32_t cells = 0;  // --cells (gl): render-mesh cells per face side at most; 0: budget
    std::string out_path;
    std::string id_pass_path;  // empty: none
    bool quiet = false;
};

/// What a backend made.
struct RenderOutput {
    io::Image image;  // RGBA
    std::optional<io::Image> id_pass;
    double seconds = 0.0;
    uint64_t rays = 0;
};

RenderOutput render_embree(const RenderJob& job) {
    rt::SceneOptions so;
    so.tessellation_level = job.tessellation;
    so.displacement = job.displacement;
    so.displacement_scale = job.scale;
    std::optional<ProgressLine> building(std::in_place, "render: scene", job.quiet);
    so.progress = building->callback();
    const rt::Scene scene = rt::Scene::build(job.cage.cage, *job.surface, so);
    building.reset();
    std::optional<ProgressLine> levels(std::in_place, "render: mip levels", job.quiet);
    const rt::ColorSource source =
        job.colors ? rt::ColorSource::from_mesh_colors(job.colors, reads_mip_levels(job.filter),
                                                       levels->callback())
                   : rt::ColorSource::from_texture(job.texture, *job.surface);
    levels.reset();
    rt::RenderOptions ro;
    ro.width = job.width;
    ro.height = job.height;
    ro.view = job.view;
    ro.filter = job.filter;
    ro.id_pass = !job.id_pass_path.empty();
    ProgressLine progress("render", job.quiet);
    ro.progress = progress.callback();
    const rt::RenderResult r = rt::render(scene, source, ro);
    RenderOutput out;
    out.image.width = r.width;
    out.image.height = r.height;
    out.image.channels = 4;
    out.image.pixels = r.rgba;
    if (ro.id_pass) {
        // Face and sub-face as floats: exact below 2^24.
        io::Image id;
        id.width = r.width;
        id.height = r.height;
        id.channels = 5;
        id.pixels.resize(size_t(r.width) * r.height * 5);
        for (size_t i = 0; i < size_t(r.width) * r.height; ++i) {
            const bool hit = r.id.hit[i] != 0;
            id.pixels[5 * i + 0] = hit ? float(r.id.face[i]) : -1.0f;
            id.pixels[5 * i + 1] = float(r.id.sub[i]);
            id.pixels[5 * i + 2] = r.id.u[i];
            id.pixels[5 * i + 3] = r.id.v[i];
            id.pixels[5 * i + 4] = hit ? 1.0f : 0.0f;
        }
        out.id_pass = std::move(id);
    }
    out.seconds = r.seconds;
    out.rays = r.rays;
    return out;
}

/// OpenGL through headless EGL (render_gl.cpp): the same view, lighting and ID format.
RenderOutput render_gl_backend(const RenderJob& job) {
    GlRenderInput in;
    in.cage = &job.cage.cage;
    in.surface = job.surface.get();
    in.colors = job.colors.get();
    if (job.atlas) {
        in.atlas = &job.atlas->description.atlas;
        in.atlas_layout = &job.atlas->layout;
        in.float_texels = job.atlas->description.format == atlas::LevelFormat::f32;
    }
    if (job.texture) {
        const rt::TextureImage& level0 = job.texture->level(0);
        in.texture_width = level0.width;
        in.texture_height = level0.height;
        in.texture_channels = level0.channels;
        in.texture_pixels = level0.pixels.data();
        in.texture_wrap = job.texture->wrap();
    }
    if (job.displacement) throw UsageError("render: --backend gl has no --displacement");
    in.width = job.width;
    in.height = job.height;
    in.azimuth = job.view.azimuth_degrees;
    in.elevation = job.view.elevation_degrees;
    in.distance = job.view.distance;
    in.filter = job.filter;
    in.anisotropy = job.anisotropy;
    in.id_pass = !job.id_pass_path.empty();
    in.max_cells = job.cells;
    ProgressLine progress("render: tessellation", job.quiet);
    in.progress = progress.callback();
    ProgressLine atlas_progress("render: atlas pages", job.quiet);
    in.atlas_progress = atlas_progress.callback();
    ProgressLine levels_progress("render: mip levels", job.quiet);
    in.levels_progress = levels_progress.callback();
    GlRenderOutput gl = render_gl(in);
    RenderOutput out;
    out.image = std::move(gl.image);
    out.id_pass = std::move(gl.id_pass);
    out.seconds = gl.seconds;
    return out;
}

using Backend = RenderOutput (*)(const RenderJob&);

Backend backend_named(const std::string& name) {
    // New backends (gl) add a row here.
    return parse_choice<Backend>("--backend", name,
                                 {{"embree", render_embree}, {"gl", render_gl_backend}});
}

/// `render --atlas DIR`: the packed atlas, its cage and its scheme, all from DIR
/// (atlas/atlas_file.hpp); nothing else may name what to draw.
void load_atlas_job(const Args& args, RenderJob& job) {
    if (!args.positionals().empty())
        throw UsageError("render: --atlas DIR holds its cage; give no CAGE (got '" +
                         args.positionals()[0] + "')");
    for (const char* option : {"colors", "texture", "displacement", "scheme"})
        if (args.has(option))
            throw UsageError(std::string("render: --atlas DIR draws what DIR holds; --") + option +
                             " does not apply");
    if (args.value_or("backend", "gl") != "gl")
        throw UsageError(
            "render: --atlas needs --backend gl (a mesh color texture is a GPU "
            "texture)");
    auto loaded = std::make_shared<atlas::AtlasDirectory>(
        atlas::read_atlas_directory(args.required("atlas")));
    job.cage.cage = loaded->cage;
    job.cage.topology = loaded->topology;
    const std::string& scheme = loaded->description.scheme;
    if (scheme != "none") {
        subdiv::SurfaceOptions options;
        try {
            options.scheme = subdiv::parse_scheme(scheme);
        } catch (const Error&) {
            throw Error(ErrorCode::corrupt_file,
                        args.required("atlas") + "/atlas.mca: unknown scheme '" + scheme + "'");
        }
        options.topology.allow_non_manifold_edges = loaded->description.allow_non_manifold_edges;
        options.topology.allow_inconsistent_orientation =
            loaded->description.allow_inconsistent_orientation;
        job.surface = std::make_unique<subdiv::LimitSurface>(
            subdiv::LimitSurface::build(loaded->cage, options));
        if (!divisions_agree(loaded->layout.topology(), job.surface->division(),
                             loaded->layout.division()))
            throw Error(ErrorCode::corrupt_file,
                        args.required("atlas") + "/atlas.mca: scheme " + scheme +
                            " divides faces " + to_string(job.surface->division()) +
                            ", the atlas " + to_string(loaded->layout.division()));
    }
    job.atlas = std::move(loaded);
}

/// `render CAGE (--colors FILE | --texture TEX)`: the cage, its limit surface and what
/// colors it; `drawn` gets the scheme chosen and why. `polygons`: the backend draws the
/// cage's own polygons with --scheme none (gl: its render mesh needs no limit surface).
void load_cage_job(const Args& args, RenderJob& job, std::string& drawn, bool polygons) {
    const std::string& cage_path = args.single_positional("CAGE");
    job.cage = load_cage(cage_path, args);
    if (polygons && args.value_or("scheme", "") == "none") {
        drawn = "scheme: none (the --scheme option: the cage's own polygons)";
        if (const std::string* path = args.value("colors")) {
            job.colors = std::make_shared<const MeshColors>(
                load_mesh_colors(*path, job.cage.topology, args));
            check_scheme_fits(*path, job.colors->layout(), std::nullopt, true);
        } else if (const std::string* texture = args.value("texture")) {
            job.texture = std::make_shared<const rt::Texture>(
                to_texture(io::read_image(*texture), parse_wrap(args)));
        }
        if (args.has("displacement"))
            throw UsageError("render: --backend gl has no --displacement");
        return;
    }
    const std::string* mcol =
        args.value("colors") ? args.value("colors") : args.value("displacement");
    const SchemeChoice choice = rt_scheme(args, job.cage, mcol);
    drawn = choice.describe();
    const subdiv::Scheme scheme = *choice.scheme;
    job.surface = std::make_unique<subdiv::LimitSurface>(build_surface(job.cage, scheme, args));
    if (const std::string* path = args.value("colors")) {
        job.colors =
            std::make_shared<const MeshColors>(load_mesh_colors(*path, job.cage.topology, args));
        check_division(*path, *job.colors, scheme);
    } else {
        job.texture = std::make_shared<const rt::Texture>(
            to_texture(io::read_image(args.required("texture")), parse_wrap(args)));
    }
    if (const std::string* path = args.value("displacement"))
        job.displacement = load_displacement(
            *path, job.cage, *job.surface, scheme, parse_displacement_channel(args),
            parse_wrap(args), [&job](const std::string& text) {
                if (!job.quiet) std::fputs(("render: " + text + "\n").c_str(), stderr);
            });
}

int run_render(const Args& args) {
    const bool from_atlas = args.has("atlas");
    const Backend backend = backend_named(args.value_or("backend", from_atlas ? "gl" : "embree"));
    RenderJob job;
    job.out_path = args.required("out");
    job.quiet = args.has("quiet");
    if (!from_atlas && args.has("colors") == args.has("texture"))
        throw UsageError(
            "render: give exactly one of --colors FILE, --texture TEX and --atlas DIR");
    const auto size = parse_size("--size", args.value_or("size", "512x512"));
    job.width = size.first;
    job.height = size.second;
    if (const std::string* v = args.value("view")) job.view = parse_view(*v);
    const std::string filter = args.value_or("filter", "bilinear");
    if (const std::optional<TextureFilter> f = parse_texture_filter(filter)) {
        job.filter = *f;
    } else if (filter == "anisotropic" || filter.rfind("anisotropic:", 0) == 0) {
        // Trilinear samples along the footprint's major axis (gl::RenderOptions::anisotropy).
        job.filter = TextureFilter::trilinear;
        job.anisotropy = filter == "anisotropic"
                             ? 8
                             : parse_uint32("--filter anisotropic:N", filter.substr(12), 2, 16);
    } else {
        throw UsageError("--filter: unknown value '" + filter +
                         "' (expected one of: nearest, bilinear, trilinear, anisotropic[:N])");
    }
    if (job.anisotropy > 1 && backend != render_gl_backend)
        throw UsageError("--filter " + filter + ": only --backend gl filters anisotropically");
    job.tessellation = parse_uint32("--tessellation", args.value_or("tessellation", "16"), 1, 256);
    if (const std::string* v = args.value("cells")) {
        if (backend != render_gl_backend)
            throw UsageError("render: --cells needs --backend gl (the render mesh's cells)");
        job.cells = parse_uint32("--cells", *v, 1, 1u << 16);
    }
    if (const std::string* v = args.value("id-pass")) job.id_pass_path = *v;
    if (args.has("scale") && !args.has("displacement"))
        throw UsageError("render: --scale needs --displacement");
    if (args.has("scale")) job.scale = parse_double("--scale", args.required("scale"));
    if (args.has("channel") && !args.has("displacement"))
        throw UsageError("render: --channel needs --displacement");

    check_output_file("--out", job.out_path);
    if (!job.id_pass_path.empty()) check_output_file("--id-pass", job.id_pass_path);

    std::string drawn;  // what the summary line says the image shows
    if (from_atlas) {
        load_atlas_job(args, job);
        drawn = "the atlas " + args.required("atlas") +
                ", scheme: " + job.atlas->description.scheme + " (recorded in the atlas)";
    } else {
        load_cage_job(args, job, drawn, backend == render_gl_backend);
    }

    const RenderOutput out = backend(job);
    // The image and its ID pass are one set: both are renamed into place, or neither.
    AtomicFileSet files;
    write_output_image(args, job.out_path, out.image, &files);
    if (out.id_pass) io::write_image(job.id_pass_path, *out.id_pass, io::PixelFormat::f32, &files);
    files.commit();
    if (!job.quiet) {
        char line[256];
        std::snprintf(line, sizeof line, "render: wrote %s (%ux%u, %.3f s, %.2f Mrays/s); ",
                      job.out_path.c_str(), job.width, job.height, out.seconds,
                      out.seconds > 0.0 ? double(out.rays) / out.seconds * 1e-6 : 0.0);
        std::fputs((line + drawn + "\n").c_str(), stderr);
    }
    return 0;
}

}  // namespace

Command render_command() {
    CommandSpec spec;
    spec.name = "render";
    spec.usage = "(CAGE (--colors FILE | --texture TEX) | --atlas DIR) --out IMG [options]";
    spec.summary = "render a limit surface with mesh colors or a texture";
    spec.description =
        "Render the limit surface of CAGE colored by the mesh colors in FILE (.mcol) or by "
        "the 2D texture TEX through the cage's UVs, optionally displaced along the limit "
        "normal, and write the image to IMG (PNG: 8-bit; EXR: float). The view follows "
        "include/meshcolors/rt/camera.hpp: 40 degree vertical field of view, looking at the "
        "centre of the cage's bounding box.";
    spec.options = {
        {"colors", "FILE", "mesh colors (.mcol) made for CAGE with the same --scheme"},
        {"texture", "TEX", "a 2D texture image, sampled through the cage's UVs"},
        {"atlas", "DIR",
         "a mesh color texture written by `pack --out DIR`, drawn as it is (gl backend, no "
         "CAGE: DIR holds the cage, the scheme and the texel format)"},
        {"out", "IMG", "the image to write (.png, .exr, ...)"},
        {"backend", "B",
         "embree (default): ray-traced reference; gl: OpenGL 4.5 through headless EGL "
         "(mesh color textures, or the 2D texture with hardware mip-maps)"},
        {"size", "WxH", "image size in pixels (default 512x512)"},
        {"view", "AZ,EL[,DIST]",
         "azimuth and elevation in degrees, distance in bounding radii (default 30,20 and "
         "a distance that frames the model)"},
        {"filter", "F",
         "nearest, bilinear (default), trilinear (mip-maps) or anisotropic[:N] (--backend gl: "
         "N trilinear samples along the pixel footprint, 2 to 16, default 8)"},
        scheme_option(),
        {"displacement", "FILE|TEX",
         "displace along the limit normal by mesh colors (.mcol) or a texture (through the "
         "UVs), channel --channel"},
        displacement_channel_option(),
        wrap_option(),
        {"scale", "S", "world units per displacement unit (default 1)"},
        {"tessellation", "L", "segments per cage edge, 1 to 256 (default 16; made even)"},
        {"cells", "N",
         "--backend gl: at most N render-mesh cells along each face side, 1 to 65536 (default: "
         "2 per lattice cell, fewer where the mesh would exceed 8,388,608 vertices); the "
         "texels drawn stay the same, the surface's shape gets coarser"},
        {"id-pass", "OUT.exr",
         "also write per-pixel face, sub-face, u, v and hit mask (5 float channels; face -1 "
         "where the ray misses)"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        "Without --scheme the scheme follows the cage's file name (catmark_*, loop_*,\n"
        "bilinear_*). Else, as render needs a limit surface, the face division of the .mcol\n"
        "given (--colors, else --displacement) picks it: quads: catmark; natural on an\n"
        "all-triangle cage: loop; otherwise loop on triangle cages, catmark on the rest.\n"
        "The summary line says which scheme was chosen and why. --backend gl also draws the\n"
        "cage's own polygons: --scheme none (colors of the natural division).\n"
        "Colors are linear and not "
        "premultiplied; the background\n"
        "is transparent. Lighting: a headlight, Lambert, plus ambient.\n\n"
        "Example:\n"
        "  meshcolors new data/opensubdiv-shapes/catmark_torus.obj --scheme catmark \\\n"
        "      --resolution 16 --fill checker --out torus.mcol\n"
        "  meshcolors render data/opensubdiv-shapes/catmark_torus.obj --colors torus.mcol \\\n"
        "      --out torus.png --size 640x480 --view 30,35\n";
    return {spec, run_render};
}

}  // namespace meshcolors::cli
