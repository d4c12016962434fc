#include "meshcolors/core/mipmap.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/memory.hpp"
#include "parallel.hpp"
#include "transfer.hpp"

namespace meshcolors {

namespace {

bool is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

// One weighted fine color gathered into a vertex or edge color of the coarse level.
struct SharedContribution {
    uint64_t target;  // coarse color
    uint64_t fine;    // fine color
    double weight;
};

constexpr uint64_t kFaceGrain = 256;       // faces per chunk of the gather
constexpr size_t kRoundChunks = 64;        // chunks whose records are held at once
constexpr size_t kBuckets = 64;            // target ranges of the shared colors, summed in parallel
constexpr uint64_t kColorGrain = 1 << 14;  // colors per chunk of the per-color loops

}  // namespace

ColorLayout downsample_layout(const ColorLayout& fine) {
    std::vector<uint32_t> face_res(fine.face_resolutions()), edge_res(fine.edge_resolutions());
    for (auto& r : face_res) r = std::max(1u, r / 2);
    for (auto& r : edge_res) r = std::max(1u, r / 2);
    return ColorLayout::build(fine.shared_topology(), face_res, edge_res, fine.positioning(),
                              fine.division());
}

MeshColors downsample(const MeshColors& fine) {
    const ColorLayout& fl = fine.layout();
    const Topology& t = fl.topology();
    bool any_above_one = false;
    for (uint32_t f = 0; f < t.num_faces(); ++f) {
        if (!is_pow2(fl.face_resolution(f)))
            throw Error(ErrorCode::invalid_argument,
                        "face " + std::to_string(f) + " has resolution " +
                            std::to_string(fl.face_resolution(f)) +
                            ": mip-maps need powers of two");
        any_above_one |= fl.face_resolution(f) > 1;
    }
    for (uint32_t e = 0; e < t.num_edges(); ++e) {
        if (!is_pow2(fl.edge_resolution(e)))
            throw Error(ErrorCode::invalid_argument,
                        "edge " + std::to_string(e) + " has resolution " +
                            std::to_string(fl.edge_resolution(e)) +
                            ": mip-maps need powers of two");
        any_above_one |= fl.edge_resolution(e) > 1;
    }
    if (!any_above_one)
        throw Error(ErrorCode::invalid_argument,
                    "every resolution is already 1: there is no coarser mip level");

    ColorLayout cl = downsample_layout(fl);

    // Boundary rules: boundary edge colors gather only from boundary colors (a 1D filter
    // along the boundary); boundary vertices keep their color, because the boundary may
    // turn at them and a one-sided filter would move them inwards.
    const uint32_t V = t.num_vertices();
    std::vector<uint8_t> vertex_boundary(V, 0), vertex_corner(V, 0);
    for (uint32_t v = 0; v < V; ++v) {
        vertex_boundary[v] = t.is_boundary_vertex(v);
        vertex_corner[v] = vertex_boundary[v];
    }
    auto coarse_on_boundary = [&](uint64_t index) {
        if (index < V) return bool(vertex_boundary[index]);
        const ColorSite s = cl.locate(index);
        return s.kind == SiteKind::edge && t.is_boundary_edge(s.element);
    };
    // Only vertex and edge coarse colors ("shared", the first indices) can be on the
    // boundary, and only they gather from several faces: the per-color arrays below cover
    // them alone, a face's interior coarse colors are summed per face (docs/design.md).
    const uint64_t shared = cl.num_vertex_colors() + cl.num_edge_colors();
    std::vector<uint8_t> coarse_boundary(shared);
    detail::parallel_chunks(shared, kColorGrain, 0, [&](uint64_t b, uint64_t e) {
        for (uint64_t i = b; i < e; ++i) coarse_boundary[i] = coarse_on_boundary(i);
    });

    const uint32_t C = fine.channels();
    const ColorBuffer& fb = fine.colors();
    std::vector<double> num(size_t(shared) * C, 0.0), den(shared, 0.0);
    MeshColors coarse(std::move(cl), C, fine.type());
    const ColorLayout& layout = coarse.layout();
    ColorBuffer& cb = coarse.colors();
    // The color of coarse color p from its sums (num: C values), as the serial loop did.
    auto finish = [&](uint64_t p, const double* p_num, double p_den, float* value) {
        const bool keep = p < V && (vertex_corner[p] || t.vertex_faces(uint32_t(p)).empty());
        if (keep) {
            fb.get_color(p, value);
        } else if (p_den > 1e-12) {
            for (uint32_t c = 0; c < C; ++c) value[c] = float(p_num[c] / p_den);
        } else {
            // Nothing gathered (cannot happen for manifold cages): sample the fine level.
            const FacePoint site = layout.site_point(layout.locate(p));
            evaluate(fine, Span<const FacePoint>(&site, 1), Filter::linear, value);
        }
        cb.set_color(p, value);
    };

    // The gather runs on TBB and adds exactly what the serial loop over faces added, in the
    // same order, so the result is the same bytes for any thread count (and as the serial
    // loop's). A face's interior coarse colors gather only from that face: each face sums
    // them in a small buffer of its own and writes them as soon as it is done. Vertex and
    // edge coarse colors gather from several faces: each chunk records its contributions to
    // them in order, split by target range, and the ranges are then summed in parallel,
    // each in chunk order = face order.
    std::vector<std::vector<SharedContribution>> records(size_t(kRoundChunks) * kBuckets);
    auto bucket_of = [&](uint64_t p) { return size_t(p * kBuckets / shared); };
    const uint64_t round_faces = uint64_t(kFaceGrain) * kRoundChunks;
    for (uint64_t first = 0; first < t.num_faces(); first += round_faces) {
        const uint64_t last = std::min<uint64_t>(t.num_faces(), first + round_faces);
        detail::parallel_chunks(last - first, kFaceGrain, 0, [&](uint64_t b, uint64_t e) {
            std::vector<SharedContribution>* mine = &records[size_t(b / kFaceGrain) * kBuckets];
            std::vector<double> face_num, face_den;
            float value[kMaxChannels];
            for (uint64_t f = first + b; f < first + e; ++f) {
                const uint64_t begin = layout.face_color_offset(uint32_t(f));
                const uint64_t count = layout.face_color_count(uint32_t(f));
                face_num.assign(size_t(count) * C, 0.0);
                face_den.assign(size_t(count), 0.0);
                detail::for_each_face_color(
                    fl, layout, uint32_t(f),
                    [&](uint64_t q, detail::FineKind kind, uint32_t element, float m,
                        const ColorWeights& w) {
                        const bool q_boundary =
                            (kind == detail::FineKind::vertex && vertex_boundary[element]) ||
                            (kind == detail::FineKind::edge && t.is_boundary_edge(element));
                        bool have_value = false;
                        for (uint32_t k = 0; k < w.count; ++k) {
                            const uint64_t p = w.index[k];
                            const double weight = double(m) * double(w.weight[k]);
                            if (p < shared) {
                                if (coarse_boundary[p] && !q_boundary) continue;
                                mine[bucket_of(p)].push_back({p, q, weight});
                                continue;
                            }
                            if (!have_value) fb.get_color(q, value);
                            have_value = true;
                            if (p < begin || p - begin >= count)
                                throw Error(ErrorCode::internal,
                                            "downsample: face " + std::to_string(f) +
                                                " gathers into coarse color " + std::to_string(p) +
                                                " of another face");
                            const size_t i = size_t(p - begin);
                            face_den[i] += weight;
                            for (uint32_t c = 0; c < C; ++c)
                                face_num[i * C + c] += weight * double(value[c]);
                        }
                    });
                for (uint64_t i = 0; i < count; ++i)
                    finish(begin + i, face_num.data() + i * C, face_den[size_t(i)], value);
            }
        });
        detail::parallel_chunks(kBuckets, 1, 0, [&](uint64_t b, uint64_t) {
            float value[kMaxChannels];
            for (size_t chunk = 0; chunk < kRoundChunks; ++chunk) {
                std::vector<SharedContribution>& list = records[chunk * kBuckets + b];
                for (const SharedContribution& r : list) {
                    fb.get_color(r.fine, value);
                    den[r.target] += r.weight;
                    for (uint32_t c = 0; c < C; ++c)
                        num[r.target * C + c] += r.weight * double(value[c]);
                }
                // Freed, not cleared: the next rounds' faces add to other target ranges,
                // so a kept capacity would add up over the rounds to every record at once.
                std::vector<SharedContribution>().swap(list);
            }
        });
    }
    std::vector<std::vector<SharedContribution>>().swap(records);

    detail::parallel_chunks(shared, kColorGrain, 0, [&](uint64_t b, uint64_t e) {
        float value[kMaxChannels];
        for (uint64_t p = b; p < e; ++p) finish(p, num.data() + p * C, den[p], value);
    });
    return coarse;
}

namespace {

bool is_coarsest(const ColorLayout& l) {
    const std::vector<uint32_t> face_res = l.face_resolutions(), edge_res = l.edge_resolutions();
    return std::all_of(face_res.begin(), face_res.end(), [](uint32_t r) { return r == 1; }) &&
           std::all_of(edge_res.begin(), edge_res.end(), [](uint32_t r) { return r == 1; });
}

// The levels below `base`, appended to `levels` (the one loop of both chains); `progress`
// in colors of the finer levels downsampled.
void append_coarser_levels(const MeshColors& base, std::vector<MeshColors>& levels,
                           const ProgressFunction& progress = {}) {
    uint64_t total = 0, done = 0;
    if (progress) {
        // The layouts alone (no colors) to count what the levels will downsample.
        ColorLayout l = base.layout();
        while (!is_coarsest(l)) {
            total += l.num_colors();
            l = downsample_layout(l);
        }
        if (!progress(0, total)) throw Error(ErrorCode::cancelled, "mip chain cancelled");
    }
    for (const MeshColors* last = &base; !is_coarsest(last->layout()); last = &levels.back()) {
        const uint64_t fine = last->num_colors();
        levels.push_back(downsample(*last));
        done += fine;
        if (progress && !progress(done, total))
            throw Error(ErrorCode::cancelled, "mip chain cancelled");
    }
}

}  // namespace

std::vector<MeshColors> build_mip_chain(const MeshColors& base) {
    std::vector<MeshColors> chain;
    chain.push_back(base);
    append_coarser_levels(chain.front(), chain);
    return chain;
}

uint64_t downsample_working_bytes(const MeshColors& fine) {
    const ColorLayout& l = fine.layout();
    return uint64_t(8) * (fine.channels() + 1) * (l.num_vertex_colors() + l.num_edge_colors() / 2);
}

uint64_t mip_chain_bytes(const MeshColors& base) {
    return base.colors().size_bytes() / 3 + downsample_working_bytes(base);
}

MipChain::MipChain(std::shared_ptr<const MeshColors> base, const ProgressFunction& progress)
    : base_(std::move(base)) {
    if (!base_) throw Error(ErrorCode::invalid_argument, "mip chain: no mesh colors");
    check_memory("the mip chain of " + std::to_string(base_->num_colors()) + " colors",
                 mip_chain_bytes(*base_));
    append_coarser_levels(*base_, coarser_, progress);
}

uint64_t MipChain::coarser_bytes() const {
    uint64_t bytes = 0;
    for (const MeshColors& l : coarser_) bytes += l.colors().size_bytes();
    return bytes;
}

}  // namespace meshcolors
