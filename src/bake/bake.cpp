// bake_texture: texture lookups through OpenImageIO's TextureSystem (in io's OpenImageIO
// module, io/detail/image_backend.hpp) at every color's face point(s), with a filter
// footprint of one lattice step.

#include "meshcolors/bake/bake.hpp"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cage_uvs.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/detail/image_backend.hpp"

namespace meshcolors::bake {

namespace {

/// Colors per chunk: one TBB task gathers the points of a chunk, samples their UVs and looks
/// them up in batches of Tex::BatchWidth; its scratch arrays are all the bake holds beyond
/// the colors (the bake streams: nothing per color of the whole model).
constexpr uint64_t kChunkColors = 1024;
/// Colors per round: progress is reported (and cancellation checked) between rounds.
constexpr uint64_t kRoundColors = uint64_t(1) << 16;

/// Where one chunk looks up the texture: the points of color i are
/// points[first[i] .. first[i + 1]), and a worker's scratch for them.
struct ChunkPoints {
    std::vector<uint32_t> first;
    std::vector<FacePoint> points;
    std::vector<UvSample> samples;
    std::vector<float> st;      // points.size() x 6: s, t and the footprint of each lookup
    std::vector<float> values;  // points.size() x channels, the lookups
};

void gather_points(const ColorLayout& layout, const UvMap& uvs, uint64_t begin, uint64_t end,
                   ChunkPoints& out) {
    const Topology& t = layout.topology();
    out.first.clear();
    out.points.clear();
    for (uint64_t i = begin; i < end; ++i) {
        out.first.push_back(uint32_t(out.points.size()));
        const ColorSite site = layout.locate(i);
        if (site.kind == SiteKind::face) {
            out.points.push_back(layout.site_point(site));
            continue;
        }
        // Vertex and edge colors: one lookup per face around them that is not a hole
        // (the seam rule of bake.hpp); only holes around: the first face's cage UVs.
        const size_t start = out.points.size();
        if (site.kind == SiteKind::vertex) {
            for (const FaceCorner& fc : t.vertex_faces(site.element))
                if (uvs.has_face(fc.face))
                    out.points.push_back(layout.corner_point(fc.face, fc.corner));
            if (out.points.size() == start && !t.vertex_faces(site.element).empty()) {
                const FaceCorner fc = t.vertex_faces(site.element)[0];
                out.points.push_back(layout.corner_point(fc.face, fc.corner));
            }
        } else {
            const uint32_t den = layout.edge_resolution(site.element);
            for (const FaceCorner& fc : t.edge_faces(site.element))
                if (uvs.has_face(fc.face))
                    out.points.push_back(layout.edge_point(fc.face, fc.corner, site.i, den));
            if (out.points.size() == start) {
                const FaceCorner fc = t.edge_faces(site.element)[0];
                out.points.push_back(layout.edge_point(fc.face, fc.corner, site.i, den));
            }
        }
        // An unused vertex has no face: no lookup, the color stays zero.
    }
    out.first.push_back(uint32_t(out.points.size()));
}

/// Looks up points [0, n) of `chunk` (UVs sampled) into chunk.values (point-major). The
/// footprint of point p is filter_width / L of its face's lattice, in (u, v). Returns false
/// when OpenImageIO fails.
bool look_up(io::detail::Texture& texture, int channels, const ColorLayout& layout,
             float filter_width, ChunkPoints& chunk) {
    const size_t n = chunk.points.size();
    chunk.values.resize(n * size_t(channels));
    chunk.st.resize(6 * n);
    for (size_t p = 0; p < n; ++p) {
        const UvSample& u = chunk.samples[p];
        const float h = filter_width / float(layout.lattice_resolution(chunk.points[p].face));
        float* st = chunk.st.data() + 6 * p;
        st[0] = float(u.uv.x);
        st[1] = float(1.0 - u.uv.y);  // OpenImageIO's t runs down the image
        st[2] = float(u.duv_du.x) * h;
        st[3] = float(-u.duv_du.y) * h;
        st[4] = float(u.duv_dv.x) * h;
        st[5] = float(-u.duv_dv.y) * h;
    }
    return texture.look_up(n, chunk.st.data(), channels, chunk.values.data());
}

}  // namespace

namespace detail {

void check_same_cage(const ColorLayout& layout, const UvMap& uvs) {
    const Topology& t = layout.topology();
    if (!divisions_agree(t, uvs.division(), layout.division()))
        throw Error(ErrorCode::invalid_argument,
                    std::string("the color layout divides faces as '") +
                        to_string(layout.division()) + "' but the UV map as '" +
                        to_string(uvs.division()) + "'");
    bool same = t.num_faces() == uvs.num_faces();
    for (uint32_t f = 0; same && f < t.num_faces(); ++f) same = t.face_size(f) == uvs.face_size(f);
    if (!same)
        throw Error(ErrorCode::invalid_argument,
                    "the color layout and the UV map belong to different cages (" +
                        std::to_string(t.num_faces()) + " and " + std::to_string(uvs.num_faces()) +
                        " faces)");
}

}  // namespace detail

TextureInfo texture_info(const std::string& path) {
    io::detail::TextureFileInfo file;
    io::detail::check(io::detail::image_backend().texture_info(path, file));
    TextureInfo info;
    info.width = file.width;
    info.height = file.height;
    info.channels = file.channels;
    info.bytes = file.bytes;
    if (info.width == 0 || info.height == 0 || info.channels == 0)
        throw Error(ErrorCode::io, "cannot read texture " + path + ": the image is empty");
    return info;
}

MeshColors bake_texture(const ColorLayout& layout, const UvMap& uvs, const std::string& texture,
                        const BakeOptions& options) {
    detail::check_same_cage(layout, uvs);
    if (!(options.filter_width >= 0.0f) || !std::isfinite(options.filter_width))
        throw Error(ErrorCode::invalid_argument, "filter width " +
                                                     std::to_string(options.filter_width) +
                                                     " must be a finite number >= 0");
    const TextureInfo info = texture_info(texture);  // Error(io) for unreadable files
    uint32_t channels = options.channels;
    if (channels == 0) channels = std::min<uint32_t>(info.channels, 4);
    if (channels > info.channels)
        throw Error(ErrorCode::invalid_argument, std::to_string(channels) +
                                                     " channels requested but texture " + texture +
                                                     " has " + std::to_string(info.channels));
    MeshColors colors(layout, channels, options.type);

    std::unique_ptr<io::detail::Texture> lookups;
    io::detail::check(io::detail::image_backend().open_texture(texture, options.wrap, lookups));

    // Chunks of kChunkColors on TBB, each gathering, sampling and looking up its own colors:
    // every color is the same function of its own lookups whatever thread runs its chunk,
    // so the colors are the same bytes for any thread count.
    const uint64_t total = layout.num_colors();
    tbb::enumerable_thread_specific<ChunkPoints> scratch;
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::string error;
    for (uint64_t first = 0; first < total; first += kRoundColors) {
        const uint64_t last = std::min(total, first + kRoundColors);
        const uint64_t chunks = (last - first + kChunkColors - 1) / kChunkColors;
        tbb::parallel_for(
            tbb::blocked_range<uint64_t>(0, chunks, 1),
            [&](const tbb::blocked_range<uint64_t>& range) {
                ChunkPoints& chunk = scratch.local();
                float sum[kMaxChannels];
                for (uint64_t k = range.begin(); k != range.end() && !failed; ++k) {
                    const uint64_t begin = first + k * kChunkColors;
                    const uint64_t end = std::min(last, begin + kChunkColors);
                    gather_points(layout, uvs, begin, end, chunk);
                    chunk.samples.resize(chunk.points.size());
                    uvs.sample(chunk.points, chunk.samples.data());
                    if (!look_up(*lookups, int(channels), layout, options.filter_width, chunk)) {
                        if (!failed.exchange(true)) {
                            std::lock_guard<std::mutex> lock(error_mutex);
                            error = lookups->error();
                        }
                        return;
                    }
                    for (uint64_t i = begin; i < end; ++i) {
                        const uint32_t p0 = chunk.first[i - begin], p1 = chunk.first[i - begin + 1];
                        std::fill(sum, sum + channels, 0.0f);
                        for (uint32_t p = p0; p < p1; ++p)
                            for (uint32_t c = 0; c < channels; ++c)
                                sum[c] += chunk.values[size_t(p) * channels + c];
                        if (p1 > p0) {
                            const float w = 1.0f / float(p1 - p0);
                            for (uint32_t c = 0; c < channels; ++c) sum[c] *= w;
                        }
                        colors.colors().set_color(i, sum);  // distinct colors: no data race
                    }
                }
            },
            tbb::simple_partitioner());
        if (failed) throw Error(ErrorCode::io, "cannot read texture " + texture + ": " + error);
        if (options.progress && !options.progress(last, total))
            throw Error(ErrorCode::cancelled, "bake cancelled");
    }
    return colors;
}

}  // namespace meshcolors::bake
