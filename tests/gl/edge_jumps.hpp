#pragma once
/// \file edge_jumps.hpp
/// How much a render's color jumps across face borders and UV seams: the measurement
/// behind the seam comparison of mesh color textures and 2D textures (docs/rendering.md).
/// Test-only code (tests/gl/seams_test.cpp), so it is not part of the installed gl layer.

#include <cstdint>
#include <functional>

#include "meshcolors/core/cage.hpp"
#include "meshcolors/core/topology.hpp"
#include "meshcolors/gl/renderer.hpp"

namespace meshcolors::gl {

/// Color jumps between neighbouring pixels, from a color image and its ID image.
struct EdgeJumpStats {
    uint64_t pairs = 0;  ///< pixel pairs measured
    double mean = 0.0;   ///< mean of the largest channel difference per pair
    double p99 = 0.0;    ///< 99th percentile of it
    double max = 0.0;    ///< largest
};

/// Which pairs of neighbouring pixels a measurement takes.
enum class PixelPairKind : uint8_t {
    same_face = 0,  ///< both pixels on one face (sub-face): the texture's own gradient
    edge = 1,       ///< faces that share an edge the classifier calls ordinary
    seam = 2,       ///< faces that share an edge the classifier calls a seam
};

/// Measures the jump in color across face borders: for every pair of horizontally or
/// vertically adjacent covered pixels a, b (ID image: face + 1 in channel 0) whose faces
/// differ, the "excess jump" |(b - a) - ((a - a') + (b' - b)) / 2| (max over RGB), where
/// a' and b' continue the line on each side within a's and b's faces: a linear gradient
/// gives 0, a step gives its height. `is_seam(face_a, face_b)` says whether two faces
/// meet along a seam (e.g. different UVs on their shared edge); pairs of faces that share
/// no edge are skipped. Same-face pairs use the same formula across the pixel boundary.
/// Lighting must be off (Shading::unlit) for the numbers to mean texture jumps.
EdgeJumpStats measure_edge_jumps(const RenderImage& color, const RenderImage& id,
                                 const Topology& topology, PixelPairKind kind,
                                 const std::function<bool(uint32_t, uint32_t)>& is_seam);

/// A seam classifier for measure_edge_jumps: true when faces a and b share an edge whose
/// two ends have different UV indices on the two sides (a UV seam of `cage`). False for
/// every pair when the cage has no UVs.
std::function<bool(uint32_t, uint32_t)> uv_seam_classifier(const Cage& cage,
                                                           const Topology& topology);

}  // namespace meshcolors::gl
