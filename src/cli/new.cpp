// `meshcolors new`: mesh colors on a cage at a uniform resolution, filled from a built-in
// procedural function of 3D position, written to a .mcol file.

#include <algorithm>

#include "commands.hpp"
#include "meshcolors/core/color_buffer.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "progress.hpp"

namespace meshcolors::cli {
namespace {

std::string fill_names() {
    std::string names;
    for (const auto& name : builtin_fill_names()) names += (names.empty() ? "" : ", ") + name;
    return names;
}

/// Sets every color from `function` at its place in 3D: on the limit surface with a
/// scheme, on the cage polygons without one; either way the positions are computed chunk
/// by chunk into the colors (fill_from_positions): nothing beside them.
void fill_colors(MeshColors& colors, const LoadedCage& cage,
                 const std::optional<subdiv::LimitSurface>& surface, const FillFunction& function,
                 const Args& args) {
    // Progress (and interruption) only where the fill takes a while: small runs stay silent.
    constexpr uint64_t kProgressColors = uint64_t(1) << 22;
    ProgressLine progress("new: fill", args.has("quiet"));
    const ProgressFunction report =
        colors.num_colors() >= kProgressColors ? progress.callback() : ProgressFunction();
    if (!surface) return fill_on_cage(colors, cage.cage, function, report);
    surface->fill(colors, function, report);
}

int run_new(const Args& args) {
    const std::string& cage_path = args.single_positional("CAGE");
    // Check every option value before reading anything.
    const uint32_t resolution = parse_resolution(args.required("resolution"));
    const std::string& fill_name = args.required("fill");
    const std::string& out_path = args.required("out");
    const uint32_t channels =
        parse_uint32("--channels", args.value_or("channels", "3"), 1, kMaxChannels);
    const ColorType type = parse_choice<ColorType>(
        "--type", args.value_or("type", "u8"),
        {{"u8", ColorType::u8}, {"f16", ColorType::f16}, {"f32", ColorType::f32}});
    const Positioning positioning = parse_positioning(args.value_or("positioning", "quad"));
    SchemeChoice choice = choose_scheme(args, cage_path);  // --scheme checked before reading
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;

    check_output_file("--out", out_path);

    LoadedCage loaded = load_cage(cage_path, args);
    choice = choose_scheme(args, loaded);  // a NURBS cage has its exact surface
    const Cage& cage = loaded.cage;
    const FillFunction function = builtin_fill(fill_name, cage, channels);
    if (!scheme) {
        // On the cage polygons the fill reads positions and the topology only, which holds
        // its own corner array: the cage's copy goes before the colors are allocated.
        std::vector<uint32_t>().swap(loaded.cage.face_vertices);
        std::vector<uint32_t>().swap(loaded.cage.face_sizes);
    }

    ColorLayout layout =
        ColorLayout::uniform(loaded.topology, resolution, positioning, division_for(scheme));
    // The surface first: its build's scratch (OpenSubdiv's refiner) is gone before the
    // colors exist, and the memory check sees what the surface holds. The fill holds
    // nothing per color beside the colors, with a scheme too.
    std::optional<subdiv::LimitSurface> surface;
    if (scheme) surface.emplace(build_surface(loaded, *scheme, args));
    check_memory("new: " + std::to_string(layout.num_colors()) + " colors",
                 layout.num_colors() * channels * bytes_per_channel(type));
    MeshColors colors(std::move(layout), channels, type);
    fill_colors(colors, loaded, surface, function, args);
    save_mesh_colors(out_path, colors, args);  // atomic: no partial file on failure

    if (!args.has("quiet")) {
        print("wrote " + out_path + ": " + std::to_string(colors.num_colors()) + " colors x " +
              std::to_string(channels) + " " + to_string(type) + " channels (" +
              std::to_string(colors.colors().size_bytes()) + " bytes), resolution " +
              std::to_string(resolution) + ", " + positioning_name(positioning) +
              " positioning, fill " + fill_name +
              (!scheme ? std::string()
               : cage.has_nurbs()
                   ? std::string(" on the exact NURBS surface")
                   : std::string(" on the ") + to_string(*scheme) + " limit surface") +
              "; " + choice.describe() + "\n");
    }
    return 0;
}

}  // namespace

Command new_command() {
    CommandSpec spec;
    spec.name = "new";
    spec.usage = "CAGE --resolution R --fill FUNC --out FILE [options]";
    spec.summary = "create mesh colors from a procedural fill";
    spec.description =
        "Create mesh colors on CAGE with every face at resolution R, set each color from a "
        "built-in function of its position on the cage (on its limit surface with --scheme), "
        "and write them to FILE (.mcol). "
        "FILE is written atomically: on any error no file is left behind.";
    spec.options = {
        resolution_option(),
        {"fill", "FUNC", "procedural fill: " + fill_names()},
        {"out", "FILE", "the .mcol file to write"},
        {"channels", "N",
         "channels per color, 1 to " + std::to_string(kMaxChannels) + " (default 3)"},
        {"type", "T", "stored type: u8 (default), f16 or f32"},
        positioning_option(),
        scheme_option(),
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Fills: 'position' maps the bounding box to RGB, 'constant:V' sets every channel to V,\n"
        "'linear' is x + 2y + 3z scaled to the box.\n\n"
        "Example:\n"
        "  meshcolors new data/spot/cow.obj --resolution 8 --fill checker --out cow.mcol\n";
    return {spec, run_new};
}

}  // namespace meshcolors::cli
