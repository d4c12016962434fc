// bake_texture: texture lookups through OpenImageIO's TextureSystem at every color's face
// point(s), with a filter footprint of one lattice step.

#include "meshcolors/bake/bake.hpp"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cage_uvs.hpp"
#include "meshcolors/core/error.hpp"

namespace meshcolors::bake {

namespace {

/// OpenImageIO's message on one line, or `fallback` when it left none.
std::string one_line(std::string message, const char* fallback) {
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
    for (char& c : message)
        if (c == '\n') c = ' ';
    return message.empty() ? std::string(fallback) : message;
}

/// A private TextureSystem (its own ImageCache): no state shared with other callers, and
/// a texture rewritten between two bakes is read afresh.
struct TextureSystemDeleter {
    void operator()(OIIO::TextureSystem* ts) const { OIIO::TextureSystem::destroy(ts, true); }
};
using TextureSystemPtr = std::unique_ptr<OIIO::TextureSystem, TextureSystemDeleter>;

/// One OpenImageIO Perthread per worker thread, created on first use and destroyed before
/// the TextureSystem (declare it after the TextureSystemPtr): the cache's tiles held by
/// per-thread micro-caches are then released while the cache is still whole. (Leaving
/// them to get_perthread_info()'s thread-specific storage tripped OpenImageIO 2.4's
/// "m_mem_used >= 0" assertion on teardown now and then.)
class PerthreadPool {
  public:
    explicit PerthreadPool(OIIO::TextureSystem& ts) : ts_(ts), infos_(nullptr) {}
    ~PerthreadPool() {
        for (OIIO::TextureSystem::Perthread* info : infos_)
            if (info) ts_.destroy_thread_info(info);
    }
    PerthreadPool(const PerthreadPool&) = delete;
    PerthreadPool& operator=(const PerthreadPool&) = delete;
    /// The calling thread's Perthread.
    OIIO::TextureSystem::Perthread* local() {
        OIIO::TextureSystem::Perthread*& info = infos_.local();
        if (!info) info = ts_.create_thread_info();
        return info;
    }

  private:
    OIIO::TextureSystem& ts_;
    tbb::enumerable_thread_specific<OIIO::TextureSystem::Perthread*> infos_;
};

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

/// What every lookup of one bake shares.
struct Lookup {
    OIIO::TextureSystem& ts;
    OIIO::TextureSystem::TextureHandle* handle;
    OIIO::TextureOptBatch options;  // the per-lane fields: no blur, unit widths
    int channels;
};

/// Looks up points [0, n) of `chunk` (UVs sampled) in batches of Tex::BatchWidth lanes into
/// chunk.values (point-major). The footprint of point p is filter_width / L of its face's
/// lattice, in (u, v). Returns false when OpenImageIO fails.
bool look_up(const Lookup& lookup, OIIO::TextureSystem::Perthread* thread,
             const ColorLayout& layout, float filter_width, ChunkPoints& chunk) {
    constexpr int W = OIIO::Tex::BatchWidth;
    const size_t n = chunk.points.size();
    const int nch = lookup.channels;
    chunk.values.resize(n * size_t(nch));
    alignas(OIIO::Tex::BatchAlign) float s[W], t[W], dsdx[W], dtdx[W], dsdy[W], dtdy[W];
    alignas(OIIO::Tex::BatchAlign) float result[kMaxChannels * W];
    OIIO::TextureOptBatch options = lookup.options;
    for (size_t b = 0; b < n; b += W) {
        const int lanes = int(std::min<size_t>(W, n - b));
        for (int k = 0; k < lanes; ++k) {
            const UvSample& u = chunk.samples[b + size_t(k)];
            const float h =
                filter_width / float(layout.lattice_resolution(chunk.points[b + size_t(k)].face));
            s[k] = float(u.uv.x);
            t[k] = float(1.0 - u.uv.y);  // OpenImageIO's t runs down the image
            dsdx[k] = float(u.duv_du.x) * h;
            dtdx[k] = float(-u.duv_du.y) * h;
            dsdy[k] = float(u.duv_dv.x) * h;
            dtdy[k] = float(-u.duv_dv.y) * h;
        }
        const OIIO::Tex::RunMask mask =
            lanes == W ? OIIO::Tex::RunMaskOn : (OIIO::Tex::RunMask(1) << lanes) - 1;
        if (!lookup.ts.texture(lookup.handle, thread, options, mask, s, t, dsdx, dtdx, dsdy, dtdy,
                               nch, result))
            return false;
        for (int k = 0; k < lanes; ++k)  // SOA lanes back to point-major values
            for (int c = 0; c < nch; ++c)
                chunk.values[(b + size_t(k)) * size_t(nch) + size_t(c)] = result[c * W + k];
    }
    return true;
}

}  // namespace

namespace detail {

void check_same_cage(const ColorLayout& layout, const UvMap& uvs) {
    const Topology& t = layout.topology();
    if (uvs.division() != layout.division())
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
    auto input = OIIO::ImageInput::open(path);
    // A file that opens but is no image is bad input (exit 2), a file that cannot be
    // opened an I/O failure (exit 4).
    if (!input)
        throw Error(
            std::ifstream(path) ? ErrorCode::unsupported : ErrorCode::io,
            "cannot read texture " + path + ": " + one_line(OIIO::geterror(), "unknown error"));
    const OIIO::ImageSpec& spec = input->spec();
    TextureInfo info;
    info.width = uint32_t(std::max(spec.width, 0));
    info.height = uint32_t(std::max(spec.height, 0));
    info.channels = uint32_t(std::max(spec.nchannels, 0));
    info.bytes = uint64_t(spec.image_bytes(true));
    input->close();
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

    TextureSystemPtr ts(OIIO::TextureSystem::create(false));
    // Plain PNGs have no mip-maps: let the cache build them; keep untiled files as one
    // tile (formats such as PNG cannot read tiles at random).
    ts->attribute("automip", 1);
    ts->attribute("autotile", 0);
    ts->attribute("max_memory_MB", 2048.0f);
    const OIIO::ustring name(texture);
    OIIO::TextureSystem::TextureHandle* handle = ts->get_texture_handle(name);
    if (!handle || !ts->good(handle))
        throw Error(ErrorCode::io, "cannot read texture " + texture + ": " +
                                       one_line(ts->geterror(), "unknown error"));

    PerthreadPool threads(*ts);

    Lookup lookup{*ts, handle, {}, int(channels)};
    // OpenImageIO's names: periodic = repeat, clamp = clamp to the border texels (not
    // "black", which reads zero outside), mirror = mirror.
    lookup.options.swrap = lookup.options.twrap =
        options.wrap == WrapMode::clamp    ? OIIO::Tex::Wrap::Clamp
        : options.wrap == WrapMode::mirror ? OIIO::Tex::Wrap::Mirror
                                           : OIIO::Tex::Wrap::Periodic;
    lookup.options.firstchannel = 0;
    for (int k = 0; k < OIIO::Tex::BatchWidth; ++k) {
        lookup.options.sblur[k] = lookup.options.tblur[k] = lookup.options.rblur[k] = 0.0f;
        lookup.options.swidth[k] = lookup.options.twidth[k] = lookup.options.rwidth[k] = 1.0f;
    }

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
                OIIO::TextureSystem::Perthread* thread = threads.local();
                ChunkPoints& chunk = scratch.local();
                float sum[kMaxChannels];
                for (uint64_t k = range.begin(); k != range.end() && !failed; ++k) {
                    const uint64_t begin = first + k * kChunkColors;
                    const uint64_t end = std::min(last, begin + kChunkColors);
                    gather_points(layout, uvs, begin, end, chunk);
                    chunk.samples.resize(chunk.points.size());
                    uvs.sample(chunk.points, chunk.samples.data());
                    if (!look_up(lookup, thread, layout, options.filter_width, chunk)) {
                        if (!failed.exchange(true)) {
                            std::lock_guard<std::mutex> lock(error_mutex);
                            error = one_line(ts->geterror(), "texture lookup failed");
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
