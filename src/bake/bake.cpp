// bake_texture: texture lookups through OpenImageIO's TextureSystem at every color's face
// point(s), with a filter footprint of one lattice step.

#include "meshcolors/bake/bake.hpp"

#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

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

/// Colors per batch: the points and UV samples of one batch are held in memory, and
/// progress is reported (and cancellation checked) between batches.
constexpr uint64_t kBatchColors = uint64_t(1) << 16;

/// Where one batch looks up the texture: the points of color i are
/// points[first[i] .. first[i + 1]).
struct BatchPoints {
    std::vector<uint32_t> first;
    std::vector<FacePoint> points;
};

void gather_points(const ColorLayout& layout, const UvMap& uvs, uint64_t begin, uint64_t end,
                   BatchPoints& out) {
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

    OIIO::TextureOpt base;
    // OpenImageIO's names: periodic = repeat, clamp = clamp to the border texels (not
    // "black", which reads zero outside), mirror = mirror.
    base.swrap = base.twrap = options.wrap == WrapMode::clamp    ? OIIO::TextureOpt::WrapClamp
                              : options.wrap == WrapMode::mirror ? OIIO::TextureOpt::WrapMirror
                                                                 : OIIO::TextureOpt::WrapPeriodic;
    base.firstchannel = 0;

    const uint64_t total = layout.num_colors();
    BatchPoints batch;
    std::vector<UvSample> samples;
    std::atomic<bool> failed{false};
    std::mutex error_mutex;
    std::string error;
    for (uint64_t begin = 0; begin < total; begin += kBatchColors) {
        const uint64_t end = std::min(total, begin + kBatchColors);
        gather_points(layout, uvs, begin, end, batch);
        samples.resize(batch.points.size());
        uvs.sample(batch.points, samples.data());
        tbb::parallel_for(
            tbb::blocked_range<uint64_t>(begin, end, 256),
            [&](const tbb::blocked_range<uint64_t>& range) {
                OIIO::TextureSystem::Perthread* thread = threads.local();
                OIIO::TextureOpt opt = base;
                float sum[kMaxChannels], value[kMaxChannels];
                const int nch = int(channels);
                for (uint64_t i = range.begin(); i != range.end(); ++i) {
                    const uint32_t p0 = batch.first[i - begin], p1 = batch.first[i - begin + 1];
                    std::fill(sum, sum + channels, 0.0f);
                    for (uint32_t p = p0; p < p1; ++p) {
                        const UvSample& s = samples[p];
                        const float h = options.filter_width /
                                        float(layout.lattice_resolution(batch.points[p].face));
                        const bool ok =
                            ts->texture(handle, thread, opt, float(s.uv.x), float(1.0 - s.uv.y),
                                        float(s.duv_du.x) * h, float(-s.duv_du.y) * h,
                                        float(s.duv_dv.x) * h, float(-s.duv_dv.y) * h, nch, value);
                        if (!ok) {
                            if (!failed.exchange(true)) {
                                std::lock_guard<std::mutex> lock(error_mutex);
                                error = one_line(ts->geterror(), "texture lookup failed");
                            }
                            return;
                        }
                        for (uint32_t c = 0; c < channels; ++c) sum[c] += value[c];
                    }
                    if (p1 > p0) {
                        const float w = 1.0f / float(p1 - p0);
                        for (uint32_t c = 0; c < channels; ++c) sum[c] *= w;
                    }
                    colors.colors().set_color(i, sum);  // distinct colors: no data race
                }
            });
        if (failed) throw Error(ErrorCode::io, "cannot read texture " + texture + ": " + error);
        if (options.progress && !options.progress(end, total))
            throw Error(ErrorCode::cancelled, "bake cancelled");
    }
    return colors;
}

}  // namespace meshcolors::bake
