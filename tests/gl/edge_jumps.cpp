// Color jumps across face borders and UV seams, measured in a render and its ID pass.

#include "edge_jumps.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <unordered_set>
#include <vector>

#include "meshcolors/core/error.hpp"

namespace meshcolors::gl {
namespace {

uint64_t pair_key(uint32_t a, uint32_t b) {
    if (a > b) std::swap(a, b);
    return (uint64_t(a) << 32) | b;
}

}  // namespace

EdgeJumpStats measure_edge_jumps(const RenderImage& color, const RenderImage& id,
                                 const Topology& topology, PixelPairKind kind,
                                 const std::function<bool(uint32_t, uint32_t)>& is_seam) {
    if (color.width != id.width || color.height != id.height || color.channels < 3 ||
        id.channels < 2 ||
        color.pixels.size() != size_t(color.width) * color.height * color.channels ||
        id.pixels.size() != size_t(id.width) * id.height * id.channels) {
        throw Error(ErrorCode::invalid_argument,
                    "measure_edge_jumps: color and ID images must have the same size, with at "
                    "least 3 and 2 channels");
    }
    std::unordered_set<uint64_t> neighbours;
    for (uint32_t e = 0; e < topology.num_edges(); ++e) {
        const auto faces = topology.edge_faces(e);
        for (size_t i = 0; i < faces.size(); ++i) {
            for (size_t j = i + 1; j < faces.size(); ++j) {
                neighbours.insert(pair_key(faces[i].face, faces[j].face));
            }
        }
    }
    const uint32_t w = color.width, h = color.height;
    // (face + 1, sub) of a pixel; face 0 = background.
    auto face_of = [&](uint32_t x, uint32_t y) { return uint32_t(id.at(x, y, 0)); };
    auto sub_of = [&](uint32_t x, uint32_t y) { return uint32_t(id.at(x, y, 1)); };
    auto same = [&](uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1) {
        return face_of(x0, y0) == face_of(x1, y1) && sub_of(x0, y0) == sub_of(x1, y1);
    };

    std::vector<double> jumps;
    for (int direction = 0; direction < 2; ++direction) {
        const uint32_t dx = direction == 0 ? 1 : 0, dy = 1 - dx;
        for (uint32_t y = dy; y + 2 * dy < h; ++y) {
            for (uint32_t x = dx; x + 2 * dx < w; ++x) {
                // a' a | b b' along the direction.
                const uint32_t ax = x, ay = y, bx = x + dx, by = y + dy;
                const uint32_t apx = x - dx, apy = y - dy, bpx = bx + dx, bpy = by + dy;
                if (face_of(ax, ay) == 0 || face_of(bx, by) == 0) continue;
                if (!same(apx, apy, ax, ay) || !same(bpx, bpy, bx, by)) continue;
                const bool one_element = same(ax, ay, bx, by);
                if (kind == PixelPairKind::same_face) {
                    if (!one_element) continue;
                } else {
                    if (one_element) continue;
                    const uint32_t fa = face_of(ax, ay) - 1, fb = face_of(bx, by) - 1;
                    bool seam = false;
                    if (fa != fb) {
                        if (neighbours.count(pair_key(fa, fb)) == 0) continue;
                        seam = is_seam && is_seam(fa, fb);
                    }
                    if (seam != (kind == PixelPairKind::seam)) continue;
                }
                double jump = 0.0;
                for (uint32_t c = 0; c < 3; ++c) {
                    const double a = color.at(ax, ay, c), b = color.at(bx, by, c);
                    const double ap = color.at(apx, apy, c), bp = color.at(bpx, bpy, c);
                    jump = std::max(jump, std::fabs((b - a) - 0.5 * ((a - ap) + (bp - b))));
                }
                jumps.push_back(jump);
            }
        }
    }
    EdgeJumpStats stats;
    stats.pairs = jumps.size();
    if (jumps.empty()) return stats;
    double sum = 0.0;
    for (double j : jumps) sum += j;
    stats.mean = sum / double(jumps.size());
    std::sort(jumps.begin(), jumps.end());
    stats.max = jumps.back();
    stats.p99 = jumps[std::min(jumps.size() - 1, size_t(0.99 * double(jumps.size())))];
    return stats;
}

std::function<bool(uint32_t, uint32_t)> uv_seam_classifier(const Cage& cage,
                                                           const Topology& topology) {
    auto seams = std::make_shared<std::unordered_set<uint64_t>>();
    if (cage.has_uvs()) {
        for (uint32_t e = 0; e < topology.num_edges(); ++e) {
            const auto faces = topology.edge_faces(e);
            if (faces.size() < 2) continue;
            const auto ends = topology.edge_vertices(e);
            // The UV index each face gives vertex v.
            auto uv_at = [&](const FaceCorner& fc, uint32_t v) {
                const uint32_t n = topology.face_size(fc.face);
                for (uint32_t k = 0; k < n; ++k) {
                    if (topology.face_vertex(fc.face, k) == v) {
                        return cage.uv_indices[topology.face_offset(fc.face) + k];
                    }
                }
                return kInvalidIndex;
            };
            for (size_t i = 1; i < faces.size(); ++i) {
                if (uv_at(faces[0], ends[0]) != uv_at(faces[i], ends[0]) ||
                    uv_at(faces[0], ends[1]) != uv_at(faces[i], ends[1])) {
                    seams->insert(pair_key(faces[0].face, faces[i].face));
                }
            }
        }
    }
    return [seams](uint32_t a, uint32_t b) { return seams->count(pair_key(a, b)) != 0; };
}

}  // namespace meshcolors::gl
