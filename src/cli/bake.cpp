// `meshcolors bake`: a UV-mapped texture into mesh colors on the cage (through the cage's
// own UVs, or the limit UVs of a subdivision surface), written to a .mcol file.

#include "meshcolors/bake/bake.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <optional>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "progress.hpp"

namespace meshcolors::cli {
namespace {

/// Strict whole number in [min, max] (64-bit), like parse_uint32.
uint64_t parse_uint64(const std::string& what, const std::string& text, uint64_t min,
                      uint64_t max) {
    uint64_t value = 0;
    bool ok = !text.empty() && text.size() <= 20;
    for (char c : text) {
        if (c < '0' || c > '9') ok = false;
        if (!ok) break;
        const uint64_t digit = uint64_t(c - '0');
        if (value > (UINT64_MAX - digit) / 10) {
            ok = false;
            break;
        }
        value = value * 10 + digit;
    }
    if (!ok || value < min || value > max) {
        throw UsageError(what + ": expected a whole number from " + std::to_string(min) + " to " +
                         std::to_string(max) + ", got '" + text + "'");
    }
    return value;
}

float parse_filter_width(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !(value > 0.0) || value > 1e6) {
        throw UsageError("--filter-width: expected a number greater than 0, got '" + text + "'");
    }
    return float(value);
}

/// Every default layout stays below this many colors unless --max-colors raises it.
constexpr uint64_t kDefaultMaxColors = uint64_t(1) << 24;

std::string density_text(double density) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", density);
    return text;
}

int run_bake(const Args& args) {
    const auto start = std::chrono::steady_clock::now();
    const std::string& cage_path = args.single_positional("CAGE");
    // Check every option value before reading anything.
    const std::string& texture = args.required("texture");
    const std::string& out_path = args.required("out");
    SchemeChoice choice = choose_scheme(args, cage_path);  // --scheme checked before reading
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;
    if (args.has("resolution") && args.has("match-texels")) {
        throw UsageError("bake: --resolution and --match-texels cannot be combined");
    }
    const bool match = !args.has("resolution");
    if (!match && (args.has("max-resolution") || args.has("budget"))) {
        throw UsageError(
            "bake: --max-resolution and --budget apply to --match-texels, not to --resolution");
    }
    const uint32_t resolution = match ? 0 : parse_resolution(args.required("resolution"));
    bake::ResolutionOptions resolution_options;
    resolution_options.max_resolution =
        parse_uint32("--max-resolution", args.value_or("max-resolution", "256"), 1, kMaxResolution);
    resolution_options.budget_colors =
        parse_uint64("--budget", args.value_or("budget", "0"), 0, kMaxColors);
    const uint64_t max_colors =
        parse_uint64("--max-colors", args.value_or("max-colors", std::to_string(kDefaultMaxColors)),
                     1, kMaxColors);
    bake::BakeOptions options;
    options.type = parse_choice<ColorType>(
        "--type", args.value_or("type", "u8"),
        {{"u8", ColorType::u8}, {"f16", ColorType::f16}, {"f32", ColorType::f32}});
    options.channels = parse_uint32("--channels", args.value_or("channels", "0"), 0, kMaxChannels);
    options.filter_width = parse_filter_width(args.value_or("filter-width", "1"));
    options.wrap = parse_wrap(args);
    const Positioning positioning = parse_positioning(args.value_or("positioning", "quad"));
    const bool quiet = args.has("quiet");

    check_output_file("--out", out_path);
    // The texture opens before any work.
    const bake::TextureInfo info = bake::texture_info(texture);

    const LoadedCage loaded = load_cage(cage_path, args);
    choice = choose_scheme(args, loaded);  // a NURBS cage has its exact surface
    const FaceDivision division = division_for(scheme);
    std::optional<subdiv::LimitSurface> surface;
    if (scheme) surface.emplace(build_surface(loaded, *scheme, args));
    const bake::UvMap uvs = surface ? bake::UvMap::from_surface(loaded.cage, *surface)
                                    : bake::UvMap::from_cage(loaded.cage, division);

    const ColorLayout layout =
        match ? ColorLayout::build(
                    loaded.topology,
                    bake::match_texel_density(loaded.cage, *loaded.topology, division, info.width,
                                              info.height, resolution_options),
                    {}, positioning, division)
              : ColorLayout::uniform(loaded.topology, resolution, positioning, division);

    // What texel matching saw, said before the work: the density it came out as, and UVs
    // that make it meaningless (faces with no UV area, faces overlapping in UV space).
    const bake::UvCoverage coverage = bake::uv_coverage(loaded.cage);
    const double covered_texels = coverage.total_area * double(info.width) * double(info.height);
    const double density =
        covered_texels > 0.0 ? double(layout.num_colors()) / covered_texels : 0.0;
    if (coverage.degenerate_faces > 0)
        warn(args, cage_path + ": " + std::to_string(coverage.degenerate_faces) + " of " +
                       std::to_string(loaded.cage.num_faces()) +
                       " faces have no UV area (first: face " +
                       std::to_string(coverage.first_degenerate_face) + ")" +
                       (match ? ": texel matching gives them resolution 1" : ""));
    if (coverage.total_area > 1.0 + 1e-3) {
        char area[32];
        std::snprintf(area, sizeof area, "%.3g", coverage.total_area);
        warn(args, cage_path + ": the faces' UV areas add up to " + area +
                       " times the texture: the UVs overlap" +
                       (match ? ", so texel matching counts the shared texels once per face "
                                "(--resolution R picks resolutions instead)"
                              : ""));
    }
    if (layout.num_colors() > max_colors) {
        const std::vector<uint32_t> res = layout.face_resolutions();
        throw Error(ErrorCode::invalid_argument,
                    "bake: the layout needs " + std::to_string(layout.num_colors()) +
                        " colors (resolution up to " +
                        std::to_string(*std::max_element(res.begin(), res.end())) +
                        "), more than --max-colors " + std::to_string(max_colors) +
                        ": raise --max-colors, or lower it with --budget, --max-resolution or "
                        "--resolution");
    }

    check_memory("bake: " + std::to_string(layout.num_colors()) + " colors",
                 layout.num_colors() * (options.channels ? options.channels : info.channels) *
                     bytes_per_channel(options.type));
    MeshColors colors;
    {
        ProgressLine progress("bake", quiet);
        options.progress = progress.callback();
        colors = bake::bake_texture(layout, uvs, texture, options);
    }
    save_mesh_colors(out_path, colors, args);  // atomic: no partial file on failure
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const auto& res = layout.face_resolutions();
    const uint32_t res_min = res.empty() ? 0 : *std::min_element(res.begin(), res.end());
    const uint32_t res_max = res.empty() ? 0 : *std::max_element(res.begin(), res.end());
    if (args.has("json")) {
        JsonWriter w;
        w.begin_object();
        w.field("cage", loaded.cage.name);
        w.field("texture", texture);
        w.field("out", out_path);
        w.field("scheme", choice.name());
        w.field("scheme_source", choice.source);
        w.field("faces", layout.topology().num_faces());
        w.field("colors", layout.num_colors());
        w.field("channels", colors.channels());
        w.field("type", to_string(colors.type()));
        w.field("bytes", uint64_t(colors.colors().size_bytes()));
        w.field("resolution_min", res_min).field("resolution_max", res_max);
        w.field("power_of_two", layout.is_power_of_two());
        w.field("texture_width", info.width).field("texture_height", info.height);
        w.field("texture_channels", info.channels);
        w.field("texture_texels", info.texels());
        w.field("texture_bytes", info.bytes);
        w.field("wrap", to_string(options.wrap));
        w.field("uv_area", coverage.total_area);
        w.field("covered_texels", covered_texels);
        w.field("colors_per_texel", density);
        w.field("degenerate_uv_faces", coverage.degenerate_faces);
        w.field("seconds", seconds);
        w.end_object();
        print(w.str());
    } else if (!quiet) {
        print("wrote " + out_path + ": " + std::to_string(colors.num_colors()) + " colors x " +
              std::to_string(colors.channels()) + " " + to_string(colors.type()) + " channels (" +
              std::to_string(colors.colors().size_bytes()) + " bytes), resolution " +
              std::to_string(res_min) +
              (res_min == res_max ? "" : " to " + std::to_string(res_max)) + ", from " + texture +
              " (" + std::to_string(info.width) + "x" + std::to_string(info.height) + ", " +
              std::to_string(info.bytes) + " bytes), " + density_text(density) +
              " colors per covered texel" +
              (scheme ? std::string(" through the ") + to_string(*scheme) + " limit UVs" : "") +
              "; " + choice.describe() + "\n");
    }
    return 0;
}

}  // namespace

Command bake_command() {
    CommandSpec spec;
    spec.name = "bake";
    spec.usage = "CAGE --texture TEX --out FILE [options]";
    spec.summary = "bake a UV-mapped texture into mesh colors";
    spec.description =
        "Bake the texture TEX, mapped by CAGE's UVs, into mesh colors on CAGE and write them "
        "to FILE (.mcol). Every color takes a filtered texture lookup whose footprint is one "
        "lattice step of its face; vertex and edge colors on UV seams average the lookups of "
        "all their faces. Resolutions follow the texture's texel density (--match-texels, "
        "the default) or are uniform (--resolution). With --scheme the limit surface's UVs "
        "map the texture, and the colors use that scheme's face division. FILE is written "
        "atomically.";
    spec.options = {
        {"texture", "TEX", "the texture image (any format OpenImageIO reads)"},
        {"out", "FILE", "the .mcol file to write"},
        scheme_option(),
        resolution_option(),
        {"match-texels", "",
         "per-face powers of two with about as many colors as texels (default)"},
        {"max-resolution", "R", "largest resolution --match-texels picks (default 256)"},
        {"budget", "N", "with --match-texels: at most N colors (largest faces halved first)"},
        {"max-colors", "N",
         "refuse layouts of more than N colors (default " + std::to_string(kDefaultMaxColors) +
             "); --budget fits under a limit instead"},
        {"type", "T", "stored type: u8 (default), f16 or f32"},
        {"channels", "N", "channels to bake (default: the texture's, at most 4)"},
        {"filter-width", "W", "filter footprint in lattice steps (default 1)"},
        wrap_option(),
        positioning_option(),
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        {"json", "", "print a JSON report instead of a line of text"},
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Progress goes to stderr (one updating line on a terminal), unless --quiet.\n\n"
        "Example:\n"
        "  meshcolors bake data/spot/cow.obj --texture data/spot/cow_texture.png --out cow.mcol\n";
    return {spec, run_bake};
}

}  // namespace meshcolors::cli
