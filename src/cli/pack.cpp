// `meshcolors pack`: packs mesh colors into a mesh color texture atlas (one image per mip
// level) and writes its statistics.

#include <cstdio>
#include <filesystem>
#include <string>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/io/image.hpp"
#include "progress.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

std::string atlas_json(const atlas::MeshColorAtlas& atlas, const std::string& extension) {
    JsonWriter json;
    json.begin_object();
    json.field("width", atlas.levels.empty() ? 0u : atlas.levels[0].width);
    json.field("height", atlas.levels.empty() ? 0u : atlas.levels[0].height);
    json.field("channels", atlas.channels);
    json.field("levels", uint32_t(atlas.levels.size()));
    json.field("blocks", uint32_t(atlas.blocks.size()));
    const atlas::AtlasLevelStats none;
    const atlas::AtlasLevelStats& base = atlas.stats.empty() ? none : atlas.stats[0];
    json.field("texels", base.texels);
    json.field("unique_colors", base.unique_colors);
    json.field("waste", base.waste);
    json.key("per_level").begin_array();
    for (size_t l = 0; l < atlas.stats.size(); ++l) {
        const atlas::AtlasLevelStats& s = atlas.stats[l];
        json.begin_object();
        json.field("level", uint32_t(l));
        json.field("file", "level" + std::to_string(l) + extension);
        json.field("width", s.width);
        json.field("height", s.height);
        json.field("texels", s.texels);
        json.field("unique_colors", s.unique_colors);
        json.field("waste", s.waste);
        json.end_object();
    }
    json.end_array();
    json.end_object();
    return json.str();
}

/// The scheme `render --atlas` draws the atlas with: --scheme when given ("none": the cage's
/// polygons), else the one `render CAGE --colors FILE` would choose (rt_scheme), or none
/// when the colors' face division fits no limit surface that rule offers.
std::string drawing_scheme(const Args& args, const LoadedCage& loaded,
                           const std::string& colors_path, const MeshColors& colors) {
    const SchemeChoice asked = choose_scheme(args, loaded);
    if (args.has("scheme") && !asked.scheme) return "none";
    const SchemeChoice choice = rt_scheme(args, loaded, &colors_path);
    try {
        check_division(colors_path, colors, *choice.scheme);
    } catch (const Error&) {
        if (args.has("scheme")) throw;
        warn(args, "pack: " + colors_path + "'s face division fits no limit surface of " +
                       choice.describe() + "; render --atlas draws the cage's polygons (--scheme)");
        return "none";
    }
    return choice.name();
}

int run_pack(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    const std::string& cage_path = args.required("cage");
    const std::string& out_dir = args.required("out");
    atlas::AtlasOptions options;
    if (const std::string* width = args.value("max-width")) {
        options.max_width = parse_uint32("--max-width", *width, 2, 65536);
    }
    if (args.has("no-share")) options.share_edges = false;

    check_output_directory("--out", out_dir);

    const LoadedCage loaded = load_cage(cage_path, args);
    const MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    const std::string scheme = drawing_scheme(args, loaded, colors_path, colors);
    // The texel format follows the data: float and half colors go to float OpenEXR levels
    // (8-bit PNG would clip and quantise them), 8-bit colors to PNG unless --float.
    const bool as_float = args.has("float") || colors.type() != ColorType::u8;
    const std::string extension =
        atlas::level_extension(as_float ? atlas::LevelFormat::f32 : atlas::LevelFormat::u8);
    // At least every color as float texels, and a third more for the coarser levels.
    check_memory("pack: an atlas of " + std::to_string(colors.num_colors()) + " colors",
                 colors.num_colors() * colors.channels() * sizeof(float) * 4 / 3);
    atlas::MeshColorAtlas atlas;
    {
        ProgressLine progress("pack", args.has("quiet"));
        options.progress = progress.callback();
        atlas = atlas::pack_atlas(colors, options);
    }

    // Every file of the set goes to a temporary name and is renamed only once all were
    // written; a directory this command created is removed again on failure.
    const bool existed = std::filesystem::exists(out_dir);
    std::error_code error;
    std::filesystem::create_directories(out_dir, error);
    if (error) {
        throw Error(ErrorCode::io, out_dir + ": cannot create the directory: " + error.message());
    }
    struct RemoveIfEmpty {
        std::string dir;
        bool keep;
        ~RemoveIfEmpty() {
            std::error_code ignored;
            if (!keep) std::filesystem::remove(dir, ignored);  // only removes an empty one
        }
    } created{out_dir, existed};
    AtomicFileSet files;
    // The atlas directory (atlas/atlas_file.hpp): level images, cage.obj and atlas.mca, so
    // that `render --atlas DIR` draws it without the .mcol.
    atlas::AtlasDescription description = atlas::describe_atlas(
        atlas, colors, options, as_float ? atlas::LevelFormat::f32 : atlas::LevelFormat::u8,
        topology_options(args));
    description.scheme = scheme;
    atlas::write_atlas_directory(out_dir, loaded.cage, description, files);
    const std::string json = atlas_json(atlas, extension);
    write_file_atomically(files.add((std::filesystem::path(out_dir) / "atlas.json").string()),
                          json.data(), json.size());
    files.commit();
    created.keep = true;
    if (args.has("json")) {
        print(json);
    } else if (!args.has("quiet")) {
        const atlas::AtlasLevelStats& s = atlas.stats.at(0);
        char line[256];
        std::snprintf(line, sizeof line,
                      "wrote %s: %u %s levels, level 0 %ux%u, %llu unique colors, waste %.1f%%\n",
                      out_dir.c_str(), uint32_t(atlas.levels.size()),
                      as_float ? "float OpenEXR" : "8-bit PNG", s.width, s.height,
                      (unsigned long long)s.unique_colors, 100.0 * s.waste);
        print(line);
    }
    return 0;
}

}  // namespace

Command pack_command() {
    CommandSpec spec;
    spec.name = "pack";
    spec.usage = "FILE --cage CAGE --out DIR [options]";
    spec.summary = "pack mesh colors into a mesh color texture";
    spec.description =
        "Pack the mesh colors of FILE (.mcol, on CAGE) into a mesh color texture atlas "
        "(Yuksel, HPG 2017): one image per mip level, DIR/level<N>.png (8-bit colors) or "
        "DIR/level<N>.exr (f16 and f32 colors, which 8-bit would clip, or --float), "
        "DIR/atlas.mca (block table, 4D corner coordinates, layout, scheme, texel format: "
        "docs/atlas.md, \"On disk\") with DIR/cage.obj, so that `render --atlas DIR` draws "
        "it without FILE, and DIR/atlas.json with its size, texels, unique colors and "
        "waste, per level too. The "
        "files are written as one set: all of them or, on any error, none. Resolutions must "
        "be powers of two.";
    spec.options = {
        {"cage", "CAGE", "the cage the colors belong to (.obj, .ply, .off)"},
        {"out", "DIR", "directory for the level images and atlas.json (created if missing)"},
        {"max-width", "W", "largest level-0 width in texels (default 4096)"},
        {"no-share", "", "give every face its own block (no shared edge texels)"},
        scheme_option(),
        {"float", "", "write float OpenEXR levels for 8-bit colors too (float colors always are)"},
        {"json", "", "print atlas.json to stdout"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        "Example:\n"
        "  meshcolors pack cow.mcol --cage data/spot/cow.obj --out cow-atlas --json\n";
    return {spec, run_pack};
}

}  // namespace meshcolors::cli
