// `meshcolors export`: mesh colors as a standard asset (OBJ + MTL + PNG, glTF binary) whose
// ordinary texture mapping shows the mesh colors in other tools (the exchange layer).

#include "meshcolors/exchange/export.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "progress.hpp"
#include "render_gl.hpp"
#include "usd_tool.hpp"

namespace meshcolors::cli {
namespace {

// USD: the exchange layer's OBJ asset with every level in a temporary directory, authored
// as USD by the Python package (`python -m meshcolors.usd from-asset`, docs/usd.md), which
// writes the layer and its PNGs beside it as one set.
exchange::ExportResult export_usd(const std::string& python, const std::string& out,
                                  const Cage& cage, const MeshColors& colors,
                                  const SchemeChoice& choice, const atlas::MeshColorAtlas& atlas,
                                  exchange::ExportOptions options, bool quiet) {
    const bool all_levels = options.all_levels;
    exchange::ExportResult result;
    TemporaryDirectory dir(out);
    {
        ProgressLine progress("export", quiet);
        options.progress = progress.callback();
        options.all_levels = true;  // the levels table carries t_delta
        result = exchange::export_obj(dir.path() + "/asset.obj", cage, colors, atlas, options);
    }
    run_usd_tool(python,
                 {"from-asset", dir.path() + "/asset.obj", "--out", out, "--scheme", choice.name(),
                  "--levels", all_levels ? "all" : "0", "--name", cage.name});
    result.format = exchange::asset_format(out);
    result.levels = all_levels ? result.levels : 1;
    result.files = {out};
    const std::filesystem::path layer(out);
    for (uint32_t l = 0; l < result.levels; ++l) {
        // One image per level, or its UDIM tiles (as the Python package names them).
        const std::string stem =
            layer.stem().string() + (l ? "_level" + std::to_string(l) : std::string());
        for (uint32_t p = 0; p < atlas.pages; ++p) {
            const std::string tile =
                atlas.pages > 1 ? "." + std::to_string(atlas::udim_tile(p)) : std::string();
            result.files.push_back((layer.parent_path() / (stem + tile + ".png")).string());
        }
    }
    return result;
}

int run_export(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    const std::string& cage_path = args.required("cage");
    const std::string& out = args.required("out");
    // The format first: an unknown extension, or USD without the Python package, fails
    // before any work.
    const exchange::AssetFormat format = exchange::asset_format(out);
    const bool usd = exchange::is_usd(format);
    const std::string python = usd ? usd_python() : std::string();
    if (!usd) exchange::writable_format(out);
    exchange::ExportOptions options;
    options.all_levels =
        parse_choice<bool>("--levels", args.value_or("levels", "0"), {{"0", false}, {"all", true}});
    if (const std::string* k = args.value("subdivisions")) {
        options.subdivisions = parse_uint32("--subdivisions", *k, 1, 16);
    }
    check_output_file("--out", out);

    (void)choose_scheme(args, cage_path);  // --scheme checked before reading
    const LoadedCage loaded = load_cage(cage_path, args);
    const SchemeChoice choice = choose_scheme(args, loaded);  // NURBS: the exact surface
    const MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    // OBJ writes the cage's polygons, which take either division; glTF's render mesh is
    // the scheme's limit surface.
    std::optional<subdiv::LimitSurface> surface;
    if (choice.scheme) {
        check_scheme_fits(colors_path, colors.layout(), choice.scheme, true);
        if (format == exchange::AssetFormat::glb)
            surface.emplace(build_surface(loaded, *choice.scheme, args));
    }
    // 8-bit PNG textures: colors in [0, 1], interpolated texels kept there by shifting c0
    // (docs/atlas.md, "Interpolated texels").
    atlas::AtlasOptions packing;
    packing.range = atlas::TexelRange::unit;
    if (const std::string* width = args.value("max-width")) {
        packing.max_width = parse_uint32("--max-width", *width, 2, 65536);
    }
    if (const std::string* page = args.value("page-size")) {
        // UDIM tiles of N x N texels (--max-width narrows them), as `pack --page-size`.
        packing.max_height = parse_uint32("--page-size", *page, 2, 65536);
        if (!args.has("max-width")) packing.max_width = packing.max_height;
    } else {
        // Tiles only where one texture would be higher than most GPUs' and tools' largest
        // (16384); a texture that fits is exported as without tiles.
        packing.max_height = std::max(kCommonMaxTextureSize, packing.max_width);
    }
    atlas::MeshColorAtlas atlas;
    exchange::ExportResult result;
    const bool quiet = args.has("quiet") || args.has("json");
    {
        ProgressLine progress("pack", quiet);
        packing.progress = progress.callback();
        atlas = atlas::pack_atlas(colors, packing);
    }
    if (usd) {
        result = export_usd(python, out, loaded.cage, colors, choice, atlas, options, quiet);
    } else {
        ProgressLine progress("export", quiet);
        options.progress = progress.callback();
        result = exchange::export_asset(out, loaded.cage, colors, surface ? &*surface : nullptr,
                                        atlas, options);
    }

    if (args.has("json")) {
        JsonWriter json;
        json.begin_object();
        json.field("format", exchange::to_string(result.format));
        json.key("files").begin_array();
        for (const std::string& file : result.files) json.value(file);
        json.end_array();
        json.field("vertices", result.vertices);
        json.field("faces", result.faces);
        json.field("texcoords", result.texcoords);
        json.field("levels", result.levels);
        json.field("width", result.width);
        json.field("height", result.height);
        if (result.pages > 1) json.field("pages", result.pages);
        json.field("waste", atlas.stats.at(0).waste);
        json.field("scheme", choice.name());
        json.field("scheme_source", choice.source);
        json.end_object();
        print(json.str());
    } else if (!args.has("quiet")) {
        char line[512];
        std::snprintf(
            line, sizeof line,
            "%s\nwrote %s: %llu vertices, %llu %s, level-0 texture %ux%u%s, %u "
            "level%s (%zu files)\n",
            choice.describe().c_str(), out.c_str(), (unsigned long long)result.vertices,
            (unsigned long long)result.faces,
            format == exchange::AssetFormat::obj ? "faces" : "triangles", result.width,
            result.height,
            result.pages > 1 ? (" x " + std::to_string(result.pages) + " UDIM tiles").c_str() : "",
            result.levels, result.levels == 1 ? "" : "s", result.files.size());
        print(line);
    }
    return 0;
}

}  // namespace

Command export_command() {
    CommandSpec spec;
    spec.name = "export";
    spec.usage = "FILE --cage CAGE --out OUT.obj|OUT.glb|OUT.usda|OUT.usdc|OUT.usd [options]";
    spec.summary = "export mesh colors as an OBJ, glTF or USD asset with a texture";
    spec.description =
        "Pack the mesh colors of FILE (.mcol, on CAGE) into a mesh color texture and write an "
        "asset whose ordinary UV texture shows them in any renderer (docs/atlas.md, "
        "\"Exporting\"). OUT.obj: the cage's faces in its order (divided faces as their quad "
        "sub-faces) with one vt per face corner, OpenSubdiv tags kept, OUT.mtl and the level-0 "
        "texture OUT.png, written as one set. OUT.glb: glTF 2.0 binary, the tessellated limit "
        "surface (the cage's polygons with --scheme none), TEXCOORD_0 on the texture, the PNG "
        "embedded. --levels all adds every mip level for shaders: OUT_level<N>.png and "
        "OUT.levels.json (t_delta per OBJ face), or in the .glb TEXCOORD_1 = t_delta and the "
        "level images. With --page-size N a texture larger than N x N texels becomes UDIM "
        "tiles (tile 1001 + u + 10 v, UVs offset into their tile; OUT.mtl names "
        "OUT.<UDIM>.png). OUT.usda, OUT.usdc, OUT.usd: the OBJ's mesh as a UsdGeomMesh "
        "(primvars:st "
        "faceVarying, faceVaryingLinearInterpolation \"all\", t_delta as "
        "primvars:meshcolors:tdelta) with a UsdPreviewSurface + UsdUVTexture material and "
        "OUT.png (OUT_level<N>.png with --levels all) beside it, written by the Python package "
        "(python -m meshcolors.usd, pxr from usd-core; the interpreter is $MESHCOLORS_PYTHON "
        "or python3): without it, exit 2 saying what to install (docs/usd.md). Colors must lie "
        "in [0, 1] (8-bit textures).";
    spec.options = {
        {"cage", "CAGE", "the cage the colors belong to (.obj, .ply, .off)"},
        {"out", "OUT",
         "the asset: .obj (with .mtl and .png beside it), .glb, or .usda/.usdc/.usd "
         "(with .png beside it)"},
        {"levels", "all|0", "export every mip level for shaders (all) or level 0 (0, default)"},
        scheme_option(),
        {"subdivisions", "K", "glTF: render-mesh cells per lattice cell, 1 to 16 (default 1)"},
        {"max-width", "W", "largest texture width in texels (default 4096; with --page-size: N)"},
        {"page-size", "N",
         "UDIM tiles of at most N x N texels: OUT.1001.png, OUT.1002.png, ... (.obj; a .glb "
         "gets a primitive and texture per tile; default: tiles of max-width x 16384 where "
         "one texture would be higher)"},
        {"json", "", "print what was written as JSON"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details = scheme_rule_help() +
                   "\nExample:\n"
                   "  meshcolors export cow.mcol --cage data/spot/cow.obj --out cow.obj\n"
                   "  meshcolors export cow.mcol --cage data/spot/cow.obj --out cow.glb --levels "
                   "all\n"
                   "  meshcolors export cow.mcol --cage data/spot/cow.obj --out cow.usda\n";
    return {spec, run_export};
}

}  // namespace meshcolors::cli
