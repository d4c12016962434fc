// `meshcolors transfer`: mesh colors from an old cage onto a new (re-modelled) cage, through
// the closest point of the old surface (meshcolors::transfer).

#include "meshcolors/transfer/transfer.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "progress.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

int run_transfer(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    // Every option value is checked before anything is read.
    const std::string& old_path = args.required("cage");
    const std::string& new_path = args.required("to");
    const std::string& out_path = args.required("out");
    transfer::TransferOptions options;
    if (const std::string* d = args.value("max-distance")) {
        options.max_distance = parse_double("--max-distance", *d);
        if (!(options.max_distance > 0.0))
            throw UsageError("--max-distance: " + *d + " is not a positive distance");
    }
    std::optional<uint32_t> resolution;
    if (const std::string* r = args.value("resolution")) resolution = parse_resolution(*r);
    const SchemeChoice choice = choose_scheme(args, old_path);
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;
    const bool quiet = args.has("quiet");
    check_output_file("--out", out_path);

    // Inputs: both cages and FILE, before any work.
    const LoadedCage old_cage = load_cage(old_path, args);
    const LoadedCage new_cage = load_cage(new_path, args);
    const MeshColors old_colors = load_mesh_colors(colors_path, old_cage.topology, args);
    const ColorLayout& old_layout = old_colors.layout();
    check_scheme_fits(colors_path, old_layout, scheme, true);
    std::optional<subdiv::LimitSurface> old_surface, new_surface;
    if (scheme) {
        old_surface.emplace(build_surface(old_cage, *scheme, args));
        new_surface.emplace(build_surface(new_cage, *scheme, args));
    }
    // The new layout: --resolution, else FILE's largest face resolution (no detail lost).
    const std::vector<uint32_t> old_res = old_layout.face_resolutions();
    const uint32_t R = resolution ? *resolution : *std::max_element(old_res.begin(), old_res.end());
    const ColorLayout new_layout =
        ColorLayout::uniform(new_surface ? new_surface->topology() : new_cage.topology, R,
                             old_layout.positioning(), division_for(scheme));

    transfer::TransferResult result;
    {
        ProgressLine progress("transfer", quiet);
        options.progress = progress.callback();
        result = transfer::transfer_colors(
            old_colors, old_cage.cage, old_surface ? &*old_surface : nullptr, new_layout,
            new_cage.cage, new_surface ? &*new_surface : nullptr, options);
    }
    save_mesh_colors(out_path, result.colors, args);  // atomic: no partial file on failure
    const transfer::TransferReport& r = result.report;

    if (args.has("json")) {
        JsonWriter json;
        json.begin_object()
            .field("colors", r.colors)
            .field("matched", r.matched)
            .field("unmatched", r.unmatched)
            .field("max_distance", r.max_distance)
            .field("largest_distance", r.largest_distance)
            .field("mean_distance", r.mean_distance)
            .field("resolution", R)
            .field("scheme", choice.name())
            .field("scheme_source", choice.source);
        json.key("unmatched_faces").begin_array();
        for (size_t i = 0; i < r.unmatched_faces.size(); ++i)
            json.begin_object()
                .field("face", r.unmatched_faces[i])
                .field("colors", r.unmatched_face_colors[i])
                .end_object();
        json.end_array().end_object();
        print(json.str() + "\n");
    } else if (!quiet) {
        std::string faces;
        for (size_t i = 0; i < r.unmatched_faces.size() && i < 10; ++i)
            faces += (i ? ", " : "") + std::to_string(r.unmatched_faces[i]);
        if (r.unmatched_faces.size() > 10) faces += ", ...";
        print("wrote " + out_path + ": " + std::to_string(r.colors) + " colors at resolution " +
              std::to_string(R) + ", " + std::to_string(r.matched) + " matched (largest distance " +
              format_number(r.largest_distance) + ", limit " + format_number(r.max_distance) +
              "), " + std::to_string(r.unmatched) + " unmatched" +
              (r.unmatched
                   ? " on " + std::to_string(r.unmatched_faces.size()) + " faces (" + faces + ")"
                   : std::string()) +
              "; " + choice.describe() + "\n");
    }
    return 0;
}

}  // namespace

Command transfer_command() {
    CommandSpec spec;
    spec.name = "transfer";
    spec.usage = "FILE --cage OLD --to NEW --out FILE2 [options]";
    spec.summary = "move mesh colors onto a re-modelled cage";
    spec.description =
        "Transfer the mesh colors in FILE (.mcol, made for the cage OLD) onto the cage NEW "
        "(e.g. OLD re-modelled in a DCC): every color of NEW, at its position on NEW's "
        "surface (the limit surface with a scheme, the cage polygons without), takes the "
        "colors of OLD's surface at its closest point there, if that point is within the "
        "maximum distance; colors farther away are unmatched: they are set to 0 and "
        "reported with their faces. FILE2 is written atomically.";
    spec.options = {
        {"cage", "OLD", "the cage FILE was made for"},
        {"to", "NEW", "the new cage"},
        {"out", "FILE2", "the .mcol file to write, for NEW"},
        {"resolution", "R",
         "resolution of every face of NEW (default: the largest face resolution of FILE)"},
        {"max-distance", "D",
         "largest distance (cage units) to OLD's surface that still matches (default: 1% of "
         "OLD's bounding-box diagonal)"},
        scheme_option(),
        {"json", "", "print the counts, distances and unmatched faces as JSON"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details = scheme_rule_help() + "\n" +
                   "Example:\n"
                   "  meshcolors transfer cow.mcol --cage data/spot/cow.obj --to cow_edited.obj "
                   "--out cow_edited.mcol\n";
    return {spec, run_transfer};
}

}  // namespace meshcolors::cli
