// What every export shares: the format by extension, the level-0 texture coordinate, the
// 8-bit check, level images and progress.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "asset_parts.hpp"
#include "meshcolors/core/error.hpp"

namespace meshcolors::exchange {

const char* to_string(AssetFormat format) noexcept {
    switch (format) {
        case AssetFormat::obj:
            return "obj";
        case AssetFormat::glb:
            return "glb";
        case AssetFormat::usda:
            return "usda";
        case AssetFormat::usdc:
            return "usdc";
        case AssetFormat::usd:
            return "usd";
    }
    return "?";
}

AssetFormat asset_format(const std::string& path) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    std::string ext;
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
        ext = path.substr(dot);
        std::transform(ext.begin(), ext.end(), ext.begin(),
                       [](unsigned char c) { return char(std::tolower(c)); });
    }
    if (ext == ".obj") return AssetFormat::obj;
    if (ext == ".glb") return AssetFormat::glb;
    if (ext == ".usda") return AssetFormat::usda;
    if (ext == ".usdc") return AssetFormat::usdc;
    if (ext == ".usd") return AssetFormat::usd;
    throw Error(ErrorCode::unsupported,
                path + ": unknown asset extension '" + ext +
                    "' (known: .obj with .mtl and .png, .glb, .usda, .usdc, .usd)");
}

glm::vec2 level0_uv(const atlas::MeshColorAtlas& atlas, const FacePoint& p) {
    const atlas::TexCoord4 t = atlas.coordinate(p);
    // UDIM: page p is the unit square offset by (p mod 10, p / 10), tile 1001 + p.
    const glm::vec2 tile(float(t.page % 10), float(t.page / 10));
    return (t.ts + t.td) / glm::vec2(float(atlas.width(0)), float(atlas.height(0))) + tile;
}

void check_eight_bit(const MeshColors& colors, const atlas::MeshColorAtlas& atlas) {
    if (atlas.channels == 0 || atlas.channels > 4)
        throw Error(ErrorCode::invalid_argument,
                    "export: " + std::to_string(atlas.channels) +
                        " channels; PNG textures hold 1 to 4 (gray, gray + alpha, RGB, RGBA)");
    const ColorBuffer& buffer = colors.colors();
    const uint32_t C = colors.channels();
    std::vector<float> value(C);
    for (uint64_t i = 0; i < buffer.count(); ++i) {
        buffer.get_color(i, value.data());
        for (uint32_t c = 0; c < C; ++c) {
            if (std::isfinite(value[c]) && value[c] >= 0.0f && value[c] <= 1.0f) continue;
            const ColorSite site = colors.layout().locate(i);
            const char* kind = site.kind == SiteKind::vertex ? "vertex"
                               : site.kind == SiteKind::edge ? "edge"
                                                             : "face";
            throw Error(ErrorCode::invalid_argument,
                        "export: color " + std::to_string(i) + " (" + kind + " " +
                            std::to_string(site.element) + ") channel " + std::to_string(c) +
                            " is " + std::to_string(value[c]) +
                            ", outside [0, 1]: an 8-bit PNG texture would clip it");
        }
    }
    for (size_t l = 0; l < atlas.levels.size(); ++l) {
        const atlas::AtlasLevel& L = atlas.levels[l];
        for (size_t k = 0; k < L.texels.size(); ++k) {
            const float v = L.texels[k];
            if (v >= 0.0f && v <= 1.0f) continue;
            const size_t texel = k / atlas.channels;
            const size_t page_texels = size_t(L.width) * L.height;
            const size_t in_page = texel % page_texels;
            const std::string page =
                atlas.pages > 1 ? " page " + std::to_string(texel / page_texels) : std::string();
            throw Error(ErrorCode::invalid_argument,
                        "export: level " + std::to_string(l) + page + " texel (" +
                            std::to_string(in_page % L.width) + ", " +
                            std::to_string(in_page / L.width) + ") is " + std::to_string(v) +
                            ", outside [0, 1]: pack the atlas with TexelRange::unit for an "
                            "8-bit texture");
        }
    }
}

bool is_usd(AssetFormat format) noexcept {
    return format == AssetFormat::usda || format == AssetFormat::usdc || format == AssetFormat::usd;
}

AssetFormat writable_format(const std::string& path) {
    const AssetFormat format = asset_format(path);
    if (is_usd(format))
        throw Error(ErrorCode::unsupported,
                    path +
                        ": USD is written by the meshcolors Python package with usd-core (the "
                        "pxr module): meshcolors.usd.export, or `meshcolors export` with both "
                        "installed (docs/usd.md)");
    return format;
}

ExportResult export_asset(const std::string& path, const Cage& cage, const MeshColors& colors,
                          const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas& atlas,
                          const ExportOptions& options) {
    if (writable_format(path) == AssetFormat::glb)
        return export_glb(path, cage, colors, surface, atlas, options);
    return export_obj(path, cage, colors, atlas, options);
}

namespace detail {

io::Image level_image(const atlas::MeshColorAtlas& atlas, uint32_t level, uint32_t page) {
    io::Image image;
    image.width = atlas.width(level);
    image.height = atlas.height(level);
    image.channels = atlas.channels;
    image.pixels = atlas::level_top_down(atlas, level, page);
    return image;
}

std::string tile_file_name(const std::string& stem, const atlas::MeshColorAtlas& atlas,
                           uint32_t page) {
    if (atlas.pages <= 1) return stem + ".png";
    return stem + "." + std::to_string(atlas::udim_tile(page)) + ".png";
}

uint32_t exported_levels(const atlas::MeshColorAtlas& atlas, const ExportOptions& options) {
    return options.all_levels ? uint32_t(atlas.levels.size()) : 1u;
}

void report(const ExportOptions& options, uint64_t done, uint64_t total) {
    if (options.progress && !options.progress(done, total))
        throw Error(ErrorCode::cancelled, "export cancelled");
}

void check_inputs(const Cage& cage, const MeshColors& colors, const atlas::MeshColorAtlas& atlas) {
    const Topology& t = colors.topology();
    if (t.num_vertices() != cage.num_vertices() || t.num_faces() != cage.num_faces())
        throw Error(ErrorCode::invalid_argument,
                    "export: the mesh colors are on " + std::to_string(t.num_vertices()) +
                        " vertices and " + std::to_string(t.num_faces()) + " faces, " + cage.name +
                        " has " + std::to_string(cage.num_vertices()) + " and " +
                        std::to_string(cage.num_faces()));
    if (atlas.face_block.size() != t.num_faces() || atlas.levels.empty())
        throw Error(ErrorCode::invalid_argument,
                    "export: the atlas has " + std::to_string(atlas.face_block.size()) +
                        " faces, the mesh colors " + std::to_string(t.num_faces()));
    check_eight_bit(colors, atlas);
}

}  // namespace detail

}  // namespace meshcolors::exchange
