// `meshcolors unbake`: mesh colors rasterized back into a UV-mapped texture.

#include "meshcolors/bake/unbake.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cctype>
#include <optional>

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/io/image.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "progress.hpp"

namespace meshcolors::cli {
namespace {

constexpr uint32_t kMaxImageSize = 16384;

/// --size: "N" (N x N) or "WxH".
std::pair<uint32_t, uint32_t> parse_size(const std::string& text) {
    const size_t x = text.find('x');
    if (x == std::string::npos) {
        const uint32_t n = parse_uint32("--size", text, 1, kMaxImageSize);
        return {n, n};
    }
    return {parse_uint32("--size (width)", text.substr(0, x), 1, kMaxImageSize),
            parse_uint32("--size (height)", text.substr(x + 1), 1, kMaxImageSize)};
}

int run_unbake(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    // Check every option value before reading anything.
    const std::string& cage_path = args.required("cage");
    const std::string& out_path = args.required("out");
    bake::UnbakeOptions options;
    std::tie(options.width, options.height) = parse_size(args.required("size"));
    options.gutter = parse_uint32("--gutter", args.value_or("gutter", "4"), 0, 1024);
    options.filter =
        parse_choice<Filter>("--filter", args.value_or("filter", "linear"),
                             {{"nearest", Filter::nearest}, {"linear", Filter::linear}});
    SchemeChoice choice = choose_scheme(args, cage_path);  // --scheme checked before reading
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;
    const bool quiet = args.has("quiet");
    const std::string* compare_path = args.value("compare");
    const std::string* diff_path = args.value("diff");
    if (diff_path && !compare_path) throw UsageError("unbake: --diff needs --compare TEX");
    check_output_file("--out", out_path);
    if (diff_path) check_output_file("--diff", *diff_path);
    // Every input opens and parses before any work or any write.
    std::optional<io::Image> reference_image;
    if (compare_path) {
        reference_image = io::read_image(*compare_path);
        const io::Image& r = *reference_image;
        if (r.width != options.width || r.height != options.height)
            throw Error(ErrorCode::invalid_argument,
                        "--compare: " + *compare_path + " is " + std::to_string(r.width) + "x" +
                            std::to_string(r.height) + ", the unbaked texture " +
                            std::to_string(options.width) + "x" + std::to_string(options.height));
    }

    const LoadedCage loaded = load_cage(cage_path, args);
    choice = choose_scheme(args, loaded);  // a NURBS cage has its exact surface
    const MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    const FaceDivision division = colors.layout().division();
    if (scheme) check_scheme_fits(colors_path, colors.layout(), scheme, true);
    std::optional<subdiv::LimitSurface> surface;
    if (scheme) surface.emplace(build_surface(loaded, *scheme, args));
    const bake::UvMap uvs = surface ? bake::UvMap::from_surface(loaded.cage, *surface)
                                    : bake::UvMap::from_cage(loaded.cage, division);

    bake::UnbakeResult result;
    {
        ProgressLine progress("unbake", quiet);
        options.progress = progress.callback();
        result = bake::unbake(colors, uvs, options);
    }
    write_output_image(args, out_path, result.image);
    std::string comparison;
    if (compare_path) {
        // PSNR against the reference on the texels the faces cover (the gutter and the
        // empty space between charts are not the mesh colors' business), and a difference
        // image |unbaked - reference| x 4 over the covered texels.
        const io::Image& reference = *reference_image;
        const double db = bake::psnr(result.image, reference, result.covered);
        char text[64];
        std::snprintf(text, sizeof text, "%.2f", db);
        comparison = text;
        if (diff_path) {
            io::Image diff;
            diff.width = reference.width;
            diff.height = reference.height;
            diff.channels = std::min(3u, std::min(reference.channels, result.image.channels));
            diff.pixels.assign(size_t(diff.width) * diff.height * diff.channels, 0.0f);
            for (uint32_t y = 0; y < diff.height; ++y)
                for (uint32_t x = 0; x < diff.width; ++x) {
                    if (!result.covered[size_t(y) * diff.width + x]) continue;
                    for (uint32_t c = 0; c < diff.channels; ++c)
                        diff.at(x, y, c) = std::min(
                            1.0f, 4.0f * std::abs(result.image.at(x, y, c) - reference.at(x, y, c)));
                }
            write_output_image(args, *diff_path, diff);
        }
        if (args.has("json"))
            print("{\"psnr_db\": " + comparison + ", \"covered_texels\": " +
                  std::to_string(result.covered_texels) + ", \"scheme\": \"" + choice.name() +
                  "\", \"scheme_source\": \"" + choice.source + "\"}\n");
    }
    if (!quiet && !args.has("json")) {
        const uint64_t texels = uint64_t(options.width) * options.height;
        char percent[32];
        std::snprintf(percent, sizeof percent, "%.1f%%",
                      100.0 * double(result.covered_texels) / double(texels));
        print("wrote " + out_path + ": " + std::to_string(options.width) + "x" +
              std::to_string(options.height) + ", " + std::to_string(result.image.channels) +
              " channels, " + std::to_string(result.covered_texels) + " of " +
              std::to_string(texels) + " texels covered (" + percent + "), gutter " +
              std::to_string(options.gutter) +
              (comparison.empty() ? std::string()
                                  : ", PSNR " + comparison + " dB against " + *compare_path +
                                        " on the covered texels") +
              "; " + choice.describe() + "\n");
    }
    return 0;
}

}  // namespace

Command unbake_command() {
    CommandSpec spec;
    spec.name = "unbake";
    spec.usage = "FILE --cage CAGE --size N|WxH --out TEX [options]";
    spec.summary = "rasterize mesh colors into a UV-mapped texture";
    spec.description =
        "Rasterize the mesh colors in FILE (.mcol, made for CAGE) into a texture through "
        "CAGE's UVs (or the limit UVs of --scheme, which must divide faces as FILE does): "
        "every texel a face covers takes the mesh colors at the face point that maps to it; "
        "--gutter texels around every chart are filled from their neighbours. TEX is written "
        "atomically, as float for .exr and .hdr and as 8-bit otherwise.";
    spec.options = {
        {"cage", "CAGE", "the cage FILE was made for (with UVs)"},
        {"size", "N|WxH",
         "texture size, e.g. 1024 or 2048x1024 (at most " + std::to_string(kMaxImageSize) + ")"},
        {"out", "TEX", "the image to write"},
        {"gutter", "N", "texels of gutter dilation around charts (default 4)"},
        scheme_option(),
        {"filter", "F", "linear (default) or nearest interpolation of the mesh colors"},
        {"compare", "TEX", "report the PSNR against TEX (same size) on the texels the faces cover"},
        {"diff", "OUT", "with --compare: write |unbaked - TEX| x 4 on the covered texels"},
        {"json", "", "with --compare: print {\"psnr_db\", \"covered_texels\"} as JSON"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Example:\n"
        "  meshcolors unbake cow.mcol --cage data/spot/cow.obj --size 1024 --out cow.png\n";
    return {spec, run_unbake};
}

}  // namespace meshcolors::cli
