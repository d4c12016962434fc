// `meshcolors crackcheck`: does a displacement map open cracks in the displaced limit
// surface? The geometric test on every edge and the image test on several views
// (include/meshcolors/rt/crack_check.hpp). Exit status 0: watertight; 1: cracks; 3: no
// cracks but self-intersections, with --fail-on-self-intersection; 2: invalid input.

#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/rt/crack_check.hpp"
#include "meshcolors/rt/scene.hpp"
#include "progress.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

constexpr int kExitCracks = 1;
constexpr int kExitSelfIntersections = 3;

void note(bool quiet, const std::string& text) {
    if (!quiet) std::fputs(("crackcheck: " + text + "\n").c_str(), stderr);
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
    const bool fail_on_folds = args.has("fail-on-self-intersection");
    const uint32_t channel = parse_displacement_channel(args);

    if (image_path) check_output_file("--image", *image_path);

    const LoadedCage cage = load_cage(cage_path, args);
    const SchemeChoice choice = rt_scheme(args, cage, args.value("displacement"));
    const subdiv::Scheme scheme = *choice.scheme;
    const subdiv::LimitSurface surface = build_surface(cage, scheme, args);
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
    const auto map = load_displacement(map_path, cage, surface, scheme, channel, parse_wrap(args),
                                       [quiet](const std::string& text) { note(quiet, text); });
    const Topology& t = *cage.topology;
    bool closed = t.is_closed();
    for (uint32_t f = 0; f < t.num_faces() && closed; ++f) closed = !surface.is_hole(f);
    // Only a closed cage has an outside; on an open one the direction is told relative to
    // the limit normal (as if right-handed), and no handedness is claimed.
    const double orientation = closed ? rt::cage_orientation(cage.cage) : 1.0;
    const char* handedness = !closed ? "open" : orientation > 0.0 ? "right-handed" : "left-handed";
    const rt::DisplacementDirection direction =
        rt::displacement_direction(*map, scale, orientation);
    const std::string direction_name =
        closed || direction == rt::DisplacementDirection::none ||
                direction == rt::DisplacementDirection::both
            ? rt::to_string(direction)
        : direction == rt::DisplacementDirection::outward ? "along the normal"
                                                          : "against the normal";
    std::string orientation_warning;
    if (orientation < 0.0) {
        orientation_warning =
            cage_path +
            " is left-handed (its faces wind clockwise seen from outside): its limit normals "
            "point inwards, so a positive --scale displaces inwards";
        note(quiet, "warning: " + orientation_warning);
    }

    note(quiet, choice.describe());
    note(quiet, "checking " + std::to_string(cage.topology->num_edges()) + " edges at " +
                    std::to_string(eo.samples_per_edge + 1) + " points");
    rt::EdgeCrackReport edges;
    {
        ProgressLine progress("crackcheck: edges", quiet);
        eo.progress = progress.callback();
        edges = rt::check_edges(cage.cage, surface, *map, scale, eo);
    }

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
        ProgressLine building("crackcheck: scenes", quiet);
        io.build_progress = building.callback();
        ProgressLine progress("crackcheck: images", quiet);
        io.progress = progress.callback();
        images = rt::check_images(cage.cage, surface, map, scale, io);
    }
    // The map is continuous when both faces of every edge read the same value; then a gap
    // can only come from the limit normal jumping across an infinitely sharp crease, and
    // only those edges (listed in the report) are exempt from the gap criterion.
    const bool sharp_normals = edges.sharp_edges > 0;
    const rt::CrackVerdict verdict = rt::crack_verdict(edges, images, gap_tolerance);
    const bool cracks = verdict.cracks;
    const bool folds = verdict.self_intersections;
    const bool watertight = !cracks;
    const int status = cracks ? kExitCracks : folds && fail_on_folds ? kExitSelfIntersections : 0;

    if (image_path && !images.overlays.empty()) {
        // The views side by side.
        io::Image out;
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
        write_output_image(args, *image_path, out);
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
        w.field("displacement_channel", channel);
        w.field("wrap", to_string(parse_wrap(args)));
        w.field("orientation", handedness);
        w.field("displacement_direction", direction_name);
        w.key("warnings").begin_array();
        if (!orientation_warning.empty()) w.value(orientation_warning);
        w.end_array();
        w.field("edges_checked", edges.edges_checked);
        w.field("points_checked", edges.points_checked);
        w.field("max_gap", edges.max_gap);
        w.field("max_gap_relative", edges.max_gap_relative);
        w.field("max_displacement_mismatch", edges.max_displacement_mismatch);
        w.field("max_normal_angle_degrees", edges.max_normal_angle_degrees);
        w.field("max_smooth_gap", edges.max_smooth_gap);
        w.field("max_smooth_gap_relative", edges.max_smooth_gap_relative);
        w.field("sharp_edges", edges.sharp_edges);
        w.key("sharp_edge_ids").begin_array();
        for (const uint32_t e : edges.sharp_edge_ids) w.value(e);
        w.end_array();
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
            w.field("normal_angle_degrees", e.normal_angle_degrees);
            w.field("uv_seam", e.uv_seam);
            w.field("sharp", e.sharp);
            w.end_object();
        }
        w.end_array();
        w.field("image_test", image_test);
        w.field("crack_pixels", images.crack_pixels);
        w.field("back_face_pixels", images.back_face_pixels);
        w.field("hole_pixels", images.hole_pixels);
        w.field("self_intersection_pixels", images.self_intersection_pixels);
        w.field("pixels_on_surface", images.pixels_on_surface);
        w.field("image_size", images.size);
        w.key("views").begin_array();
        for (const rt::ViewCracks& v : images.views) {
            w.begin_object();
            w.field("azimuth", v.view.azimuth_degrees);
            w.field("elevation", v.view.elevation_degrees);
            w.field("crack_pixels", v.crack_pixels);
            w.field("back_face_pixels", v.back_face_pixels);
            w.field("hole_pixels", v.hole_pixels);
            w.field("self_intersection_pixels", v.self_intersection_pixels);
            w.field("pixels_on_surface", v.pixels_on_surface);
            w.end_object();
        }
        w.end_array();
        w.field("gap_tolerance", gap_tolerance);
        w.field("watertight", watertight);
        w.field("self_intersections", folds);
        w.field("exit_status", int64_t(status));
        w.end_object();
        print(w.str());
    } else {
        std::string text;
        text += "displacement:              " + direction_name + " (the cage is " + handedness +
                ")\n";
        text += "edges checked:             " + std::to_string(edges.edges_checked) + "\n";
        text += "max gap:                   " + format_number(edges.max_gap) + " (" +
                format_number(edges.max_gap_relative) + " of the bbox diagonal)\n";
        if (sharp_normals) {
            text += "max gap on smooth edges:   " + format_number(edges.max_smooth_gap) + " (" +
                    format_number(edges.max_smooth_gap_relative) + " of the bbox diagonal)\n";
            text += "sharp edges:               " + std::to_string(edges.sharp_edges) +
                    " (normal angle up to " + format_number(edges.max_normal_angle_degrees) +
                    " degrees: the normal, not the map, opens their gap; exempt from the gap "
                    "criterion):";
            for (const uint32_t e : edges.sharp_edge_ids) text += " " + std::to_string(e);
            if (edges.sharp_edges > edges.sharp_edge_ids.size()) text += " ...";
            text += "\n";
        }
        text += "max displacement mismatch: " + format_number(edges.max_displacement_mismatch) +
                " on " + std::to_string(edges.mismatched_edges) + " edges (" +
                std::to_string(edges.uv_seam_edges) + " UV seam edges)\n";
        if (image_test == "done") {
            text += "crack pixels:              " + std::to_string(images.crack_pixels) + " of " +
                    std::to_string(images.pixels_on_surface) + " on the surface (" +
                    std::to_string(images.views.size()) + " views)\n";
            text += "self-intersection pixels:  " +
                    std::to_string(images.self_intersection_pixels) +
                    " (the displaced surface passes through itself; not cracks)\n";
        } else {
            text += "image test:                " + image_test + "\n";
        }
        for (const rt::EdgeCrack& e : edges.worst_edges)
            text += "  edge " + std::to_string(e.edge) + " (" + std::to_string(e.v0) + "-" +
                    std::to_string(e.v1) + "): gap " + format_number(e.gap) + ", mismatch " +
                    format_number(e.displacement_mismatch) + (e.uv_seam ? ", UV seam" : "") +
                    (e.sharp ? ", sharp" : "") + "\n";
        text += cracks ? "CRACKS FOUND\n"
                : folds ? "watertight, but the displaced surface intersects itself\n"
                        : "watertight\n";
        print(text);
    }
    return status;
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
        "Flagged pixels are told apart: a ray that got in through an opening is a crack, a "
        "ray that met the displaced surface passing through itself (a fold) is a "
        "self-intersection. Exit status 0: watertight; 1: cracks found; 3: no cracks but "
        "self-intersections, with --fail-on-self-intersection; 2: invalid input.";
    spec.options = {
        {"displacement", "FILE", "mesh colors (.mcol) made for CAGE, channel --channel"},
        {"displacement-texture", "TEX", "a displacement image through the UVs, channel --channel"},
        displacement_channel_option(),
        wrap_option(),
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
         "infinitely sharp creases, where the normal jumps, are not held against the map: "
         "per edge, and the report lists those edges)"},
        {"image", "OUT",
         "write the views side by side, crack pixels red and yellow, self-intersection pixels "
         "magenta"},
        {"fail-on-self-intersection", "",
         "exit 3 when there are no cracks but the displaced surface intersects itself"},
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
        "edge, and no gap beyond --gap-tolerance on any edge where the limit normal is\n"
        "continuous (sharp edges, where it jumps, are listed and exempt one by one).\n"
        "The image test needs a closed cage; on open cages it is skipped. In --image:\n"
        "red where a ray meets the surface from behind through an opening, yellow where\n"
        "it passes through an opening to the reference surface, magenta where the\n"
        "displaced surface passes through itself (self-intersection, not a crack).\n"
        "The report says whether the displacement goes outward or inward and warns when\n"
        "the cage is left-handed (its normals point in). See docs/crack-test.md.\n\n"
        "Example:\n"
        "  meshcolors new data/spot/cow.obj --scheme loop --resolution 8 --fill noise \\\n"
        "      --channels 1 --type f32 --out cow_d.mcol\n"
        "  meshcolors crackcheck data/spot/cow.obj --scheme loop --displacement cow_d.mcol \\\n"
        "      --scale 0.02 --json\n";
    return {spec, run_crackcheck};
}

}  // namespace meshcolors::cli
