// `meshcolors pack`: packs mesh colors into a mesh color texture atlas (one image per mip
// level and page) and writes its statistics. The placement comes first (place_atlas); then
// each level's mesh colors are filtered and its pages filled and written one at a time, so
// that no more than one page of texels is held at once.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/atlas/atlas_file.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/mipmap.hpp"
#include "meshcolors/io/image.hpp"
#include "progress.hpp"
#include "render_gl.hpp"
#include "rt_inputs.hpp"

namespace meshcolors::cli {
namespace {

std::string atlas_json(const atlas::MeshColorAtlas& atlas, atlas::LevelFormat format) {
    JsonWriter json;
    json.begin_object();
    json.field("width", atlas.levels.empty() ? 0u : atlas.levels[0].width);
    json.field("height", atlas.levels.empty() ? 0u : atlas.levels[0].height);
    if (atlas.pages > 1) json.field("pages", atlas.pages);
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
        if (atlas.pages > 1) {
            json.key("files").begin_array();
            for (uint32_t p = 0; p < atlas.pages; ++p)
                json.value(atlas::level_file_name(uint32_t(l), format, p, atlas.pages));
            json.end_array();
        } else {
            json.field("file", atlas::level_file_name(uint32_t(l), format));
        }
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
    // Pages only where one would be higher than most GPUs' largest texture; an atlas that
    // fits is packed as without pages (max_height >= max_width).
    options.max_height = kCommonMaxTextureSize;
    if (const std::string* width = args.value("max-width")) {
        options.max_width = parse_uint32("--max-width", *width, 2, 65536);
    }
    if (const std::string* page = args.value("page-size")) {
        // Square pages of N x N texels at level 0 (--max-width narrows them).
        options.max_height = parse_uint32("--page-size", *page, 2, 65536);
        if (!args.has("max-width")) options.max_width = options.max_height;
    } else {
        options.max_height = std::max(options.max_height, options.max_width);
    }
    if (args.has("no-share")) options.share_edges = false;

    check_output_directory("--out", out_dir);

    const LoadedCage loaded = load_cage(cage_path, args);
    const MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    const std::string scheme = drawing_scheme(args, loaded, colors_path, colors);
    // The texel format follows the data: float and half colors go to float OpenEXR levels
    // (8-bit PNG would clip and quantise them), 8-bit colors to PNG unless --float.
    const bool as_float = args.has("float") || colors.type() != ColorType::u8;
    // Memory: the placement (a few kB per face), then one page of float texels and the
    // coarser levels' mesh colors (a third of the colors) at a time.
    const uint32_t faces = colors.topology().num_faces();
    check_memory("pack: placing the blocks of " + std::to_string(faces) + " faces",
                 uint64_t(faces) * 3072);
    const atlas::LevelFormat format = as_float ? atlas::LevelFormat::f32 : atlas::LevelFormat::u8;
    const atlas::MeshColorAtlas atlas = atlas::place_atlas(colors, options);
    // The coarser levels and, while a level is filtered, its working sums: what a mip
    // chain of the colors holds beside them (core/mipmap.hpp).
    check_memory("pack: a page of " + std::to_string(atlas.page_values(0) / atlas.channels) +
                     " texels and the coarser levels",
                 atlas.page_values(0) * sizeof(float) + mip_chain_bytes(colors));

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
    atlas::AtlasDescription description =
        atlas::describe_atlas(atlas, colors, options, format, topology_options(args));
    description.scheme = scheme;
    {
        // Level by level (each from the level above's mesh colors), page by page.
        ProgressLine progress("pack", args.has("quiet"));
        const ProgressFunction report = progress.callback();
        uint64_t total = 0, done = 0;
        for (const atlas::AtlasLevelStats& s : atlas.stats) total += s.texels;
        MeshColors coarser;
        std::vector<float> page;
        for (uint32_t l = 0; l < atlas.levels.size(); ++l) {
            if (l > 0) coarser = downsample(l == 1 ? colors : coarser);
            const MeshColors& level = l == 0 ? colors : coarser;
            for (uint32_t p = 0; p < atlas.pages; ++p) {
                if (!report(done, total)) throw Error(ErrorCode::cancelled, "packing cancelled");
                atlas::fill_atlas_page(level, atlas, l, p, page, options.range);
                atlas::write_atlas_page(out_dir, description, l, p, std::move(page), files);
                done += atlas.page_values(l) / atlas.channels;
            }
        }
        report(done, total);
    }
    atlas::write_atlas_index(out_dir, loaded.cage, description, files);
    const std::string json = atlas_json(atlas, format);
    write_file_atomically(files.add((std::filesystem::path(out_dir) / "atlas.json").string()),
                          json.data(), json.size());
    files.commit();
    created.keep = true;
    if (args.has("json")) {
        print(json);
    } else if (!args.has("quiet")) {
        const atlas::AtlasLevelStats& s = atlas.stats.at(0);
        char line[256];
        const std::string pages =
            atlas.pages > 1 ? " x " + std::to_string(atlas.pages) + " pages" : std::string();
        std::snprintf(line, sizeof line,
                      "wrote %s: %u %s levels, level 0 %ux%u%s, %llu unique colors, waste "
                      "%.1f%%\n",
                      out_dir.c_str(), uint32_t(atlas.levels.size()),
                      as_float ? "float OpenEXR" : "8-bit PNG", s.width, s.height, pages.c_str(),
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
        "waste, per level too. With --page-size N an atlas larger than N x N texels packs "
        "into several pages (a GPU texture array; UDIM tiles on export), "
        "DIR/level<N>.<1001 + page>.png, written one page at a time. The "
        "files are written as one set: all of them or, on any error, none. Resolutions must "
        "be powers of two.";
    spec.options = {
        {"cage", "CAGE", "the cage the colors belong to (.obj, .ply, .off)"},
        {"out", "DIR", "directory for the level images and atlas.json (created if missing)"},
        {"max-width", "W", "largest level-0 width in texels (default 4096; with --page-size: N)"},
        {"page-size", "N",
         "pages of at most N x N level-0 texels (default: pages of max-width x 16384, "
         "GL_MAX_TEXTURE_SIZE of most GPUs, where one would be higher)"},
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
