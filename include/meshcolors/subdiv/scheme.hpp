#pragma once
/// \file scheme.hpp
/// Subdivision schemes and how their rules come from a cage's OpenSubdiv tags.

#include <cstdint>
#include <string>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/layout.hpp"

namespace meshcolors::subdiv {

enum class Scheme : uint8_t {
    catmark = 0,   ///< Catmull-Clark (quads; other faces divided into quads)
    loop = 1,      ///< Loop (triangles only)
    bilinear = 2,  ///< bilinear (the cage's own polygons, divided into quads)
};
const char* to_string(Scheme s) noexcept;
/// "catmark" (or "catmull-clark"), "loop", "bilinear"; throws invalid_argument otherwise.
Scheme parse_scheme(const std::string& name);
/// The scheme a data-set file name implies ("catmark_cube.obj" -> catmark), or throws.
Scheme scheme_from_file_name(const std::string& path);
/// How a scheme divides faces at its first level, i.e. the face division of the color
/// layouts on its limit surface.
FaceDivision face_division(Scheme s) noexcept;

/// Boundary rule for vertex data (OpenSubdiv's Sdc::Options::VtxBoundaryInterpolation).
enum class BoundaryRule : uint8_t { none = 0, edge_only = 1, edge_and_corner = 2 };
/// Face-varying (UV) interpolation (Sdc::Options::FVarLinearInterpolation).
enum class UvRule : uint8_t {
    smooth = 0,          ///< FVAR_LINEAR_NONE
    corners_only = 1,    ///< FVAR_LINEAR_CORNERS_ONLY
    corners_plus1 = 2,   ///< FVAR_LINEAR_CORNERS_PLUS1 (OpenSubdiv's default)
    corners_plus2 = 3,   ///< FVAR_LINEAR_CORNERS_PLUS2
    boundaries = 4,      ///< FVAR_LINEAR_BOUNDARIES
    all = 5,             ///< FVAR_LINEAR_ALL (UVs interpolated linearly)
};

/// Everything the cage's tags say about subdivision, validated against the cage.
struct SubdivisionRules {
    BoundaryRule boundary = BoundaryRule::edge_only;  ///< the regression shapes' default
    UvRule uvs = UvRule::corners_plus1;
    bool chaikin_creases = false;   ///< creasemethod "chaikin"
    bool smooth_triangles = false;  ///< smoothtriangles "smooth" (Catmull-Clark only)
    struct Crease {
        uint32_t v0, v1;
        float sharpness;
    };
    std::vector<Crease> creases;
    struct Corner {
        uint32_t vertex;
        float sharpness;
    };
    std::vector<Corner> corners;
    std::vector<uint32_t> holes;  ///< faces
};

/// Reads crease, corner, hole, interpolateboundary, facevaryinginterpolateboundary,
/// creasemethod and smoothtriangles tags. Throws Error naming the cage and tag for a tag
/// that names a missing edge, vertex or face, has the wrong argument counts, or is not
/// supported (hierarchical edits: vertexedit, edgeedit, faceedit).
SubdivisionRules rules_from_tags(const Cage& cage, const Topology& topology, Scheme scheme);

}  // namespace meshcolors::subdiv
