// match_texel_density: per-face resolutions that give each face about as many colors as
// the texture has texels on it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include "cage_uvs.hpp"
#include "meshcolors/bake/bake.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/resample.hpp"

namespace meshcolors::bake {

namespace {

uint64_t count_colors(const std::shared_ptr<const Topology>& topology,
                      const std::vector<uint32_t>& resolutions, FaceDivision division) {
    try {
        return ColorLayout::build(topology, resolutions, {}, Positioning::quad, division)
            .num_colors();
    } catch (const Error&) {
        return UINT64_MAX;  // more than kMaxColors: over any budget
    }
}

}  // namespace

UvCoverage uv_coverage(const Cage& cage) {
    detail::check_cage_uvs(cage);
    const std::vector<uint32_t> offsets = detail::corner_offsets(cage);
    UvCoverage coverage;
    for (uint32_t f = 0; f < cage.num_faces(); ++f) {
        const double area = std::abs(detail::uv_polygon_area(cage, offsets[f], cage.face_sizes[f]));
        coverage.total_area += area;
        // Below a millionth of a texel of a 16384^2 texture: no texels at all.
        if (area < 1e-15) {
            if (coverage.degenerate_faces == 0) coverage.first_degenerate_face = f;
            ++coverage.degenerate_faces;
        }
    }
    return coverage;
}

namespace {

/// Checks shared by match_texel_density and resolutions_for_texture.
void check_texture_inputs(const Cage& cage, const Topology& topology, uint32_t width,
                          uint32_t height, const ResolutionOptions& options) {
    const std::string prefix = detail::cage_prefix(cage);
    detail::check_cage_uvs(cage);
    if (topology.num_faces() != cage.num_faces())
        throw Error(ErrorCode::invalid_argument,
                    prefix + "the topology has " + std::to_string(topology.num_faces()) +
                        " faces but the cage has " + std::to_string(cage.num_faces()));
    if (width == 0 || height == 0)
        throw Error(ErrorCode::invalid_argument, "texture size " + std::to_string(width) + "x" +
                                                     std::to_string(height) + " is empty");
    if (options.max_resolution < 1)
        throw Error(ErrorCode::invalid_argument, "max_resolution must be at least 1");
}

/// The resolution giving face f about as many colors as the texels its UV polygon covers.
uint32_t texel_resolution(const Cage& cage, const std::vector<uint32_t>& offsets, uint32_t f,
                          FaceDivision division, double texels_per_uv, uint32_t max_r) {
    const uint32_t n = cage.face_sizes[f];
    const double texels = std::abs(detail::uv_polygon_area(cage, offsets[f], n)) * texels_per_uv;
    return resolution_for_color_count(n, division, texels, max_r);
}

}  // namespace

std::vector<uint32_t> resolutions_for_texture(const Cage& cage, const Topology& topology,
                                              FaceDivision division, Span<const uint32_t> faces,
                                              uint32_t width, uint32_t height,
                                              const ResolutionOptions& options) {
    check_texture_inputs(cage, topology, width, height, options);
    for (uint32_t f : faces)
        if (f >= cage.num_faces())
            throw Error(ErrorCode::invalid_argument,
                        detail::cage_prefix(cage) + "face " + std::to_string(f) +
                            " is out of range (the cage has " + std::to_string(cage.num_faces()) +
                            " faces)");
    const std::vector<uint32_t> offsets = detail::corner_offsets(cage);
    const double texels_per_uv = double(width) * double(height);
    std::vector<uint32_t> res(faces.size());
    for (size_t i = 0; i < faces.size(); ++i)
        res[i] = texel_resolution(cage, offsets, faces[i], division, texels_per_uv,
                                  options.max_resolution);
    return res;
}

std::vector<uint32_t> match_texel_density(const Cage& cage, const Topology& topology,
                                          FaceDivision division, uint32_t width, uint32_t height,
                                          const ResolutionOptions& options) {
    check_texture_inputs(cage, topology, width, height, options);
    const std::vector<uint32_t> offsets = detail::corner_offsets(cage);
    const double texels_per_uv = double(width) * double(height);
    std::vector<uint32_t> res(cage.num_faces(), 1);
    for (uint32_t f = 0; f < cage.num_faces(); ++f)
        res[f] =
            texel_resolution(cage, offsets, f, division, texels_per_uv, options.max_resolution);
    if (options.budget_colors == 0) return res;

    // A non-owning handle: the layouts below live only inside this function.
    const std::shared_ptr<const Topology> shared(&topology, [](const Topology*) {});
    const std::vector<uint32_t> ones(cage.num_faces(), 1);
    const uint64_t minimum = count_colors(shared, ones, division);
    if (minimum > options.budget_colors)
        throw Error(ErrorCode::invalid_argument,
                    "a budget of " + std::to_string(options.budget_colors) +
                        " colors is too small: resolution 1 on every face needs " +
                        std::to_string(minimum) + " colors");
    // Halve the largest resolutions (all faces at the maximum together) until it fits.
    while (count_colors(shared, res, division) > options.budget_colors) {
        const uint32_t largest = *std::max_element(res.begin(), res.end());
        for (uint32_t& r : res)
            if (r == largest) r = std::max<uint32_t>(1, r / 2);
    }
    return res;
}

}  // namespace meshcolors::bake
