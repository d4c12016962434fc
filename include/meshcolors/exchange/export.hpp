#pragma once
/// \file export.hpp
/// Mesh colors as standard assets (docs/atlas.md, "Exporting"): a packed mesh color
/// texture (atlas layer) and texture coordinates that make any renderer's ordinary 2D
/// texture lookup show the mesh colors, without a plugin.
///
/// The property (docs/design.md, "Exchange assets"): a face's corner texture coordinates
/// on the level-0 atlas, in the face's corner order, interpolated over the face (bilinear
/// on quads, corners 0..3 at (u, v) = (0,0), (1,0), (1,1), (0,1); barycentric on
/// triangles) and sampled with the GL bilinear rule (texel centres at (i + 1/2) / W,
/// v = 0 at the bottom row), land exactly where MeshColorAtlas::coordinate puts the face
/// point, because a block's texel position is affine in (u, v) on quads and sub-faces and
/// linear in the barycentric weights on triangles. So the lookup returns what the
/// project's own GPU path returns (atlas::sample_atlas), within 8-bit rounding; how close
/// that is to the mesh colors themselves is the atlas's exactness (docs/atlas.md).
///
/// Formats, chosen by the output's extension:
///   - .obj: the cage's vertices and faces in the cage's order (a divided face as its N
///     quad sub-faces, in sub-face order, with one new vertex per divided edge's midpoint
///     and per divided face's centroid after the cage's vertices), one `vt` per face
///     corner, OpenSubdiv `t` tags kept (creases on divided edges split at the midpoint,
///     holes on divided faces given to every sub-face); beside it an .mtl (`map_Kd`) and
///     the level-0 PNG. With all levels: the other levels' PNGs and a JSON sidecar with
///     every level's size and each OBJ face's t_delta (the second UV set).
///   - .glb: glTF 2.0 binary (tinygltf): the render mesh (the tessellated limit surface
///     with a scheme, the cage polygons without), TEXCOORD_0 on the level-0 atlas, the
///     PNG embedded; with all levels TEXCOORD_1 = t_delta and every level image embedded.
///   - .usda / .usdc / .usd: USD is written by the Python package (meshcolors.usd, pxr from
///     usd-core; docs/usd.md) from the OBJ asset above: this layer throws
///     Error(unsupported) for them, and the CLI runs the Python package.
/// Colors must lie in [0, 1] (8-bit PNG textures); the atlas must be packed with
/// TexelRange::unit (or from u8 colors), so its interpolated texels do too.
///
/// Atlases of several pages (AtlasOptions::max_height) export as UDIM tiles, as film
/// pipelines name them: page p is tile 1001 + p, the image NAME.<tile>.png (levels:
/// NAME_level<l>.<tile>.png), and a corner's texture coordinate is its page's coordinate
/// plus (p mod 10, p / 10), so that tile 1001 + u + 10 v holds it. The .mtl names the
/// texture NAME.<UDIM>.png (the token Maya, Houdini, RenderMan and Arnold read). glTF has no
/// tiles: a .glb gets one primitive, material and texture per page instead, each
/// primitive's TEXCOORD_0 on its own page's texture in [0, 1]. One page exports as before.

#include <cstdint>
#include <string>
#include <vector>

#include "meshcolors/atlas/atlas.hpp"
#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::exchange {

/// What an output file is, by its extension.
enum class AssetFormat : uint8_t { obj = 0, glb = 1, usda = 2, usdc = 3, usd = 4 };
const char* to_string(AssetFormat format) noexcept;
/// The format of `path` by its extension (.obj, .glb, .usda, .usdc, .usd; any case). Throws
/// Error(unsupported) naming the path and the known extensions for anything else.
AssetFormat asset_format(const std::string& path);

/// True for .usda, .usdc and .usd.
bool is_usd(AssetFormat format) noexcept;

/// The format of `path` when this layer can write it: as asset_format, and for USD throws
/// Error(unsupported) saying that the Python package writes it (meshcolors.usd.export, or
/// `meshcolors export` with the package and usd-core installed). Callers check it before
/// any work.
AssetFormat writable_format(const std::string& path);

/// Export options (one struct, a comment per field).
struct ExportOptions {
    /// Export every level of the atlas for shader-based renderers (level images, t_delta
    /// as a second UV set, the level sizes), not level 0 alone.
    bool all_levels = false;
    /// glTF: render-mesh grid cells per lattice cell of every block (>= 1; the
    /// tessellation's subdivisions).
    uint32_t subdivisions = 1;
    /// Asset steps done of all (faces written, then each image), core/progress.hpp;
    /// false cancels (nothing is written).
    ProgressFunction progress;
};

/// What an export wrote.
struct ExportResult {
    AssetFormat format = AssetFormat::obj;
    std::vector<std::string> files;  ///< every file written, the asset first
    uint64_t vertices = 0;           ///< OBJ `v` lines / glTF vertices
    uint64_t faces = 0;              ///< OBJ `f` lines / glTF triangles
    uint64_t texcoords = 0;          ///< OBJ `vt` lines / glTF TEXCOORD_0 values
    uint32_t levels = 0;             ///< atlas levels exported
    uint32_t width = 0, height = 0;  ///< level-0 texture size (of each page)
    uint32_t pages = 1;              ///< pages (UDIM tiles) of every level
};

/// The texture coordinate of face point p on the level-0 atlas, normalised ((ts + td) /
/// size; v = 0 at the bottom row), offset into its UDIM tile ((page mod 10, page / 10);
/// none for page 0): what every exported face corner carries.
glm::vec2 level0_uv(const atlas::MeshColorAtlas& atlas, const FacePoint& p);

/// Throws Error(invalid_argument) naming the color (index, site) and channel when a color
/// is not finite or outside [0, 1] (an 8-bit texture would clip it), or naming the level
/// and texel when the atlas holds a texel outside [0, 1] (packed with
/// TexelRange::unbounded), or when the atlas has more than 4 channels.
void check_eight_bit(const MeshColors& colors, const atlas::MeshColorAtlas& atlas);

/// Writes OBJ + MTL + PNG(s) (+ the levels sidecar) as one set (core/atomic_file.hpp):
/// all files or, on an error, none. `path` ends in .obj; the others are named after it
/// (NAME.mtl, NAME.png, NAME_level<l>.png, NAME.levels.json). `atlas` must be packed from
/// `colors`, which must be on `cage`'s topology. Throws Error (io for files).
ExportResult export_obj(const std::string& path, const Cage& cage, const MeshColors& colors,
                        const atlas::MeshColorAtlas& atlas, const ExportOptions& options = {});

/// Writes a glTF 2.0 binary (.glb), atomically. `surface` (may be null: the cage polygons)
/// must have the colors' division. Hole faces are left out.
ExportResult export_glb(const std::string& path, const Cage& cage, const MeshColors& colors,
                        const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas& atlas,
                        const ExportOptions& options = {});

/// Dispatches on writable_format(path).
ExportResult export_asset(const std::string& path, const Cage& cage, const MeshColors& colors,
                          const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas& atlas,
                          const ExportOptions& options = {});

}  // namespace meshcolors::exchange
