#pragma once
/// \file bake.hpp
/// Texture to mesh colors: every color takes a filtered lookup of a UV-mapped 2D texture
/// (OpenImageIO's TextureSystem, with a footprint matching the color's lattice spacing on
/// the face, so coarse colors do not alias).
///
/// Seams: a vertex or edge color on a UV seam is looked up once in every face around it
/// that is not a hole, each through that face's own UVs, and the lookups are averaged
/// with equal weights. Away from seams all lookups agree, so this changes nothing there.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "meshcolors/bake/uv_map.hpp"
#include "meshcolors/core/color_buffer.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/core/wrap.hpp"

namespace meshcolors::bake {

/// Facts about a texture file, from its header.
struct TextureInfo {
    uint32_t width = 0, height = 0, channels = 0;
    uint64_t texels() const { return uint64_t(width) * height; }
    /// Bytes of the texture as stored in memory at its file's sample size.
    uint64_t bytes = 0;
};
/// Throws Error(io) naming the file if it cannot be read.
TextureInfo texture_info(const std::string& path);

struct BakeOptions {
    ColorType type = ColorType::u8;  ///< storage of the baked colors
    /// Channels to bake; 0 = all channels of the texture (1 for displacement maps).
    uint32_t channels = 0;
    /// Multiplies the filter footprint (1 = one lattice step; larger blurs more).
    float filter_width = 1.0f;
    /// What the texture reads outside [0, 1]^2 (core wrap.hpp), for UVs beyond the square
    /// and for filter footprints that cross its border.
    WrapMode wrap = WrapMode::repeat;
    ProgressFunction progress;  ///< optional
};

/// Bakes `texture` into new mesh colors on `layout` (whose division must be the UV map's).
/// Throws Error(io) for an unreadable texture.
MeshColors bake_texture(const ColorLayout& layout, const UvMap& uvs, const std::string& texture,
                        const BakeOptions& options = {});

/// How to pick per-face resolutions from a texture.
struct ResolutionOptions {
    /// Largest face resolution allowed.
    uint32_t max_resolution = 256;
    /// Upper limit on the total number of colors (0 = none): resolutions are halved,
    /// largest first, until the layout fits.
    uint64_t budget_colors = 0;
};

/// How a cage's UVs cover the texture: what texel matching sees, for reports and warnings.
struct UvCoverage {
    /// Sum over faces of the UV polygon's area, in units of the whole texture: 1 when the
    /// faces tile the texture once, more when their UVs overlap.
    double total_area = 0.0;
    /// Faces whose UV polygon has (near) zero area: texel matching gives them resolution 1.
    uint32_t degenerate_faces = 0;
    uint32_t first_degenerate_face = 0;  ///< valid when degenerate_faces > 0
};
/// The UV coverage of a cage with UVs (Error(invalid_argument) without).
UvCoverage uv_coverage(const Cage& cage);

/// Per-face power-of-two resolutions matching the texture's texel density on each face:
/// a face covering A texels of the texture (its UV area times width * height) gets about
/// as many colors, R ~ sqrt(A) for quads (sqrt(2A) for triangles, sqrt(A / N) per
/// sub-face of a divided face). Throws if even resolution 1 exceeds the budget.
std::vector<uint32_t> match_texel_density(const Cage& cage, const Topology& topology,
                                          FaceDivision division, uint32_t width, uint32_t height,
                                          const ResolutionOptions& options = {});

/// match_texel_density's rule for a selection (local resolution from a texture's detail):
/// one resolution per listed face, each from the texels its UV polygon covers
/// (options.max_resolution applies; budget_colors does not: a selection has no budget of
/// its own). Feed the result to set_face_resolutions (core/resample.hpp). Throws
/// invalid_argument naming a face out of range, and as match_texel_density does.
std::vector<uint32_t> resolutions_for_texture(const Cage& cage, const Topology& topology,
                                              FaceDivision division, Span<const uint32_t> faces,
                                              uint32_t width, uint32_t height,
                                              const ResolutionOptions& options = {});

}  // namespace meshcolors::bake
