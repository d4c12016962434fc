// `meshcolors crackcheck`: does a displacement map open cracks in the displaced limit
// surface? The geometric test on every edge and the image test on several views
// (include/meshcolors/rt/crack_check.hpp). Exit status 0: watertight; 1: cracks; 2: error.

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

constexpr int kExitCracks = 1;

void note(bool quiet, const std::string& text) {
    if (!quiet) std::fputs(("crackcheck: " + text + "\n").c_str(), stderr);
}

std::string fixed(double x) {
    char s[64];
    std::snprintf(s, sizeof s, "%.6g", x);
    return s;
}

int run_crackcheck(const Args& args) {
    const std::string& cage_path = args.single_positional("CAGE");
    const bool quiet = args.has("quiet");
    const bool json = args.has("json");
    if (args.has("displacement") == args.has("displacement-texture"))
        throw UsageError(
            "crackcheck: give exactly one of --displacement FILE and --displacement-texture TEX");
    const double scale = parse_double("--scale", args.required("scale"));
    rt::EdgeCrackOptions eo;
    eo.samples_per_edge = parse_uint32("--samples", args.value_or("samples", "16"), 1, 4096);
    eo.worst_edges = parse_uint32("--worst", args.value_or("worst", "10"), 0, 100000);
    rt::ImageCrackOptions io;
    io.views = parse_uint32("--views", args.value_or("views", "4"), 0, 1024);
    io.size = parse_uint32("--size", args.value_or("size", "256"), 1, 8192);
    io.tessellation_level =
        parse_uint32("--tessellation", args.value_or("tessellation", "16"), 1, 256);
    const double gap_tolerance =
        parse_double("--gap-tolerance", args.value_or("gap-tolerance", "1e-7"));
    const std::string* image_path = args.value("image");
    io.overlays = image_path != nullptr;

    if (image_path) check_output_file("--image", *image_path);

    const LoadedCage cage = load_cage(cage_path, args);
    const SchemeChoice choice = rt_scheme(args, cage, args.value("displacement"));
    const Scheme scheme = *choice.scheme;
    const LimitSurface surface = build_surface(cage, scheme, args);
    const std::string map_path = args.has("displacement") ? args.required("displacement")
                                                          : args.required("displacement-texture");
    // The file's header, not its name, says what it is.
    if (args.has("displacement-texture") && is_mesh_colors_file(map_path))
        throw UsageError("crackcheck: --displacement-texture takes an image, and " + map_path +
                         " holds mesh colors; use --displacement");
    if (args.has("displacement") && !is_mesh_colors_file(map_path)) {
        if (!std::ifstream(map_path)) throw Error(ErrorCode::io, "cannot read " + map_path);
        throw UsageError("crackcheck: --displacement takes mesh colors, and " + map_path +
                         " is not a .mcol file (no MCOLORS header); use --displacement-texture "
                         "for images");
    }
    const auto map = load_displacement(map_path, cage, surface, scheme);

    note(quiet, choice.describe());
    note(quiet, "checking " + std::to_string(cage.topology->num_edges()) + " edges at " +
                    std::to_string(eo.samples_per_edge + 1) + " points");
    const rt::EdgeCrackReport edges = rt::check_edges(cage.cage, surface, *map, scale, eo);

    const Topology& t = *cage.topology;
    bool closed = t.is_closed();
    for (uint32_t f = 0; f < t.num_faces() && closed; ++f) closed = !surface.is_hole(f);
    rt::ImageCrackReport images;
    std::string image_test = "done";
    if (!closed) {
        image_test = "skipped: the cage is open (boundary edges or holes)";
        note(quiet, "image test " + image_test);
    } else if (io.views == 0) {
        image_test = "skipped: --views 0";
    } else {
        note(quiet, "ray-tracing " + std::to_string(io.views) + " views at " +
                        std::to_string(io.size) + "x" + std::to_string(io.size));
        images = rt::check_images(cage.cage, surface, map, scale, io);
    }
    // The map is continuous when both faces of every edge read the same value; then a gap
    // can only come from the limit normal jumping across an infinitely sharp crease.
    const bool sharp_normals = edges.max_normal_angle_degrees > 1e-4;
    const bool watertight = images.crack_pixels == 0 && edges.max_displacement_mismatch == 0.0 &&
                            (edges.max_gap_relative <= gap_tolerance || sharp_normals);

    if (image_path && !images.overlays.empty()) {
        // The views side by side.
        Image out;
        out.width = images.size * uint32_t(images.overlays.size());
        out.height = images.size;
        out.channels = 4;
        out.pixels.assign(size_t(out.width) * out.height * 4, 0.0f);
        for (size_t v = 0; v < images.overlays.size(); ++v)
            for (uint32_t y = 0; y < images.size; ++y)
                for (uint32_t x = 0; x < images.size; ++x)
                    for (uint32_t c = 0; c < 4; ++c)
                        out.at(uint32_t(v) * images.size + x, y, c) =
                            images.overlays[v][(size_t(y) * images.size + x) * 4 + c];
        write_image(*image_path, out, pixel_format_for(*image_path));
        note(quiet, "wrote " + *image_path);
    }

    if (json) {
        JsonWriter w;
        w.begin_object();
        w.field("cage", cage_path);
        w.field("scheme", to_string(scheme));
        w.field("scheme_source", choice.source);
        w.field("displacement", to_string(map->kind()));
        w.field("displacement_file", map_path);
        w.field("scale", scale);
        w.field("edges_checked", edges.edges_checked);
        w.field("points_checked", edges.points_checked);
        w.field("max_gap", edges.max_gap);
        w.field("max_gap_relative", edges.max_gap_relative);
        w.field("max_displacement_mismatch", edges.max_displacement_mismatch);
        w.field("max_normal_angle_degrees", edges.max_normal_angle_degrees);
        w.field("mismatched_edges", edges.mismatched_edges);
        w.field("uv_seam_edges", edges.uv_seam_edges);
        w.field("bbox_diagonal", edges.bbox_diagonal);
        w.key("worst_edges").begin_array();
        for (const rt::EdgeCrack& e : edges.worst_edges) {
            w.begin_object();
            w.field("edge", e.edge);
            w.field("v0", e.v0);
            w.field("v1", e.v1);
            w.field("gap", e.gap);
            w.field("displacement_mismatch", e.displacement_mismatch);
            w.field("uv_seam", e.uv_seam);
            w.end_object();
        }
        w.end_array();
        w.field("image_test", image_test);
        w.field("crack_pixels", images.crack_pixels);
        w.field("back_face_pixels", images.back_face_pixels);
        w.field("hole_pixels", images.hole_pixels);
        w.field("pixels_on_surface", images.pixels_on_surface);
        w.field("image_size", images.size);
        w.key("views").begin_array();
        for (const rt::ViewCracks& v : images.views) {
            w.begin_object();
            w.field("azimuth", v.view.azimuth_degrees);
            w.field("elevation", v.view.elevation_degrees);
            w.field("crack_pixels", v.crack_pixels);
            w.field("pixels_on_surface", v.pixels_on_surface);
            w.end_object();
        }
        w.end_array();
        w.field("gap_tolerance", gap_tolerance);
        w.field("watertight", watertight);
        w.end_object();
        print(w.str());
    } else {
        std::string text;
        text += "edges checked:             " + std::to_string(edges.edges_checked) + "\n";
        text += "max gap:                   " + fixed(edges.max_gap) + " (" +
                fixed(edges.max_gap_relative) + " of the bbox diagonal)\n";
        if (sharp_normals)
            text += "max normal angle:          " + fixed(edges.max_normal_angle_degrees) +
                    " degrees (sharp creases: the normal, not the map, opens the gap)\n";
        text += "max displacement mismatch: " + fixed(edges.max_displacement_mismatch) + " on " +
                std::to_string(edges.mismatched_edges) + " edges (" +
                std::to_string(edges.uv_seam_edges) + " UV seam edges)\n";
        if (image_test == "done")
            text += "crack pixels:              " + std::to_string(images.crack_pixels) + " of " +
                    std::to_string(images.pixels_on_surface) + " on the surface (" +
                    std::to_string(images.views.size()) + " views)\n";
        else
            text += "image test:                " + image_test + "\n";
        for (const rt::EdgeCrack& e : edges.worst_edges)
            text += "  edge " + std::to_string(e.edge) + " (" + std::to_string(e.v0) + "-" +
                    std::to_string(e.v1) + "): gap " + fixed(e.gap) + ", mismatch " +
                    fixed(e.displacement_mismatch) + (e.uv_seam ? ", UV seam" : "") + "\n";
        text += watertight ? "watertight\n" : "CRACKS FOUND\n";
        print(text);
    }
    return watertight ? 0 : kExitCracks;
}

}  // namespace

Command crackcheck_command() {
    CommandSpec spec;
    spec.name = "crackcheck";
    spec.usage = "CAGE (--displacement FILE | --displacement-texture TEX) --scale S [options]";
    spec.summary = "test a displacement map for cracks";
    spec.description =
        "Displace the limit surface of CAGE along its normal by scale times the map and look "
        "for cracks: (a) every edge is sampled from each of its faces independently and the "
        "largest gap and displacement mismatch are reported; (b) the closed displaced model "
        "is ray-traced from several views and the pixels that see through it are counted. "
        "Exit status 0: watertight; 1: cracks found; 2: error.";
    spec.options = {
        {"displacement", "FILE", "1-channel mesh colors (.mcol, channel 0) made for CAGE"},
        {"displacement-texture", "TEX", "a displacement image (channel 0) through the UVs"},
        {"scale", "S", "world units per displacement unit"},
        scheme_option(),
        {"views", "N", "views of the image test (default 4; 0: skip it)"},
        {"size", "N", "image test resolution, N x N (default 256)"},
        {"samples", "K", "intervals per edge of the geometric test (default 16)"},
        {"tessellation", "L", "segments per cage edge in the image test (default 16)"},
        {"worst", "N", "how many of the worst edges to list (default 10)"},
        {"gap-tolerance", "T",
         "largest gap, relative to the bbox diagonal, still called watertight (default 1e-7; "
         "double-precision limit evaluation differs by ~1e-13 between faces; gaps across "
         "infinitely sharp creases, where the normal jumps, are not held against the map)"},
        {"image", "OUT", "write the views side by side with crack pixels marked"},
        {"json", "", "print a JSON report"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        "Without --scheme the scheme follows the cage's file name (catmark_*, loop_*,\n"
        "bilinear_*), else the face division of the --displacement file (see render).\n\n"
        "Watertight: no crack pixels, the same displacement value from every face of every\n"
        "edge, and no gap beyond --gap-tolerance except where the limit normal jumps.\n"
        "The image test needs a closed cage; on open cages it is skipped. Crack pixels in\n"
        "--image: red where a ray meets the surface from behind, yellow where it passes\n"
        "through it. See docs/crack-test.md.\n\n"
        "Example:\n"
        "  meshcolors new data/spot/cow.obj --scheme loop --resolution 8 --fill noise \\\n"
        "      --channels 1 --type f32 --out cow_d.mcol\n"
        "  meshcolors crackcheck data/spot/cow.obj --scheme loop --displacement cow_d.mcol \\\n"
        "      --scale 0.02 --json\n";
    return {spec, run_crackcheck};
}

}  // namespace meshcolors::cli
