#include "meshcolors/core/fill.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/geometric.hpp>
#include <string>

#include "corner_interpolation.hpp"
#include "meshcolors/core/error.hpp"
#include "parallel.hpp"

namespace meshcolors {

glm::vec3 cage_position(const Cage& cage, const ColorLayout& layout, const FacePoint& p) {
    const Topology& t = layout.topology();
    return detail::interpolate_corners<glm::vec3>(
        layout, p, [&](uint32_t k) { return cage.positions[t.face_vertex(p.face, k)]; });
}

namespace {

// Colors per chunk of the parallel loops below: large enough to amortise a task (a few
// hundred microseconds of work), small enough to balance two or more threads.
constexpr uint64_t kFillGrain = uint64_t(1) << 14;

void check_cage_fits(const Cage& cage, const ColorLayout& layout) {
    const Topology& t = layout.topology();
    if (cage.positions.size() != t.num_vertices())
        throw Error(ErrorCode::invalid_argument,
                    "cage has " + std::to_string(cage.positions.size()) +
                        " positions but the layout's topology has " +
                        std::to_string(t.num_vertices()) + " vertices");
}

// Cage positions of the colors [first, end) of face f into out[index - first], walking
// the face's lattice in index order (layout.hpp's numbering): one run of consecutive
// indices per lattice row, the patch corners once per sub-face, no locate per color. The
// points are site_point's (i / L, j / L) and the interpolation is cage_position's, so the
// positions are the same bits as theirs.
uint64_t face_positions(const Cage& cage, const ColorLayout& layout, uint32_t f, uint64_t first,
                        uint64_t end, glm::vec3* out) {
    const Topology& t = layout.topology();
    const uint64_t base = layout.face_color_offset(f);
    const uint64_t stop = std::min(end, base + layout.face_color_count(f));
    if (first >= stop) return first;
    const FaceShape shape = layout.face_shape(f);
    const bool triangle = shape == FaceShape::triangle;
    const uint32_t L = layout.lattice_resolution(f);
    const float Lf = float(L);
    auto corner = [&](uint32_t k) { return cage.positions[t.face_vertex(f, k)]; };
    glm::vec3 c[4];
    uint32_t corners_of = ~0u;  // sub-face whose corners c holds
    uint64_t index = base;
    // The run of `count` colors from index `index` at lattice points (i + s di, j + s dj).
    auto run = [&](uint32_t sub, uint32_t i, uint32_t j, uint32_t di, uint32_t dj, uint64_t count) {
        const uint64_t run_end = index + count;
        if (run_end > first && index < stop) {
            if (corners_of != sub) {
                detail::patch_corners(layout, f, sub, corner, c);
                corners_of = sub;
            }
            const uint64_t skip = first > index ? first - index : 0;
            i += uint32_t(skip) * di;
            j += uint32_t(skip) * dj;
            for (uint64_t k = index + skip; k < std::min(run_end, stop); ++k, i += di, j += dj)
                out[k - first] =
                    detail::interpolate_patch(triangle, c, float(i) / Lf, float(j) / Lf);
        }
        index = run_end;
    };
    if (shape != FaceShape::divided) {
        for (uint32_t j = 1; j < (triangle ? L - 1 : L) && index < stop; ++j)
            run(0, 1, j, 1, 0, triangle ? L - 1 - j : L - 1);
        return stop;
    }
    const uint32_t n = t.face_size(f);
    run(0, L, L, 0, 0, 1);                                                       // the centroid
    for (uint32_t k = 0; k < n && index < stop; ++k) run(k, L, 1, 0, 1, L - 1);  // spokes
    for (uint32_t k = 0; k < n && index < stop; ++k)
        for (uint32_t j = 1; j < L && index < stop; ++j) run(k, 1, j, 1, 0, L - 1);
    return stop;
}

// Cage positions of colors [begin, end) into out[0 .. end - begin), in index order: vertex
// colors are the cage's positions, edge colors cage_position at site_point, face colors
// walked face by face (one locate per call, to find where the range starts).
void positions_unchecked(const Cage& cage, const ColorLayout& layout, uint64_t begin, uint64_t end,
                         glm::vec3* out) {
    const Topology& t = layout.topology();
    uint64_t i = begin;
    for (; i < end && i < t.num_vertices(); ++i) out[i - begin] = cage.positions[i];
    if (i >= end) return;
    const ColorSite start = layout.locate(i);
    uint32_t f = start.element;
    if (start.kind == SiteKind::edge) {
        // cage_position at edge_point, with the patch corners fetched once per sub-face.
        glm::vec3 c[4];
        uint32_t corners_face = kInvalidIndex, corners_sub = 0;
        bool triangle = false;
        for (uint32_t e = start.element; e < t.num_edges() && i < end; ++e) {
            const uint32_t R = layout.edge_resolution(e);
            if (R <= 1) continue;
            const FaceCorner fc = t.edge_faces(e)[0];
            const uint64_t offset = layout.edge_color_offset(e);
            for (uint32_t k = uint32_t(i - offset) + 1; k < R && i < end; ++k, ++i) {
                const FacePoint p = layout.edge_point(fc.face, fc.corner, k, R);
                if (p.face != corners_face || p.sub != corners_sub) {
                    detail::patch_corners(
                        layout, p.face, p.sub,
                        [&](uint32_t n) { return cage.positions[t.face_vertex(p.face, n)]; }, c);
                    corners_face = p.face;
                    corners_sub = p.sub;
                    triangle = layout.face_shape(p.face) == FaceShape::triangle;
                }
                out[i - begin] = detail::interpolate_patch(triangle, c, p.u, p.v);
            }
        }
        f = 0;
    }
    for (; f < t.num_faces() && i < end; ++f)
        i = face_positions(cage, layout, f, i, end, out + (i - begin));
}

}  // namespace

std::vector<glm::vec3> color_positions(const Cage& cage, const ColorLayout& layout) {
    check_cage_fits(cage, layout);
    std::vector<glm::vec3> out(layout.num_colors());
    detail::parallel_chunks(out.size(), kFillGrain, 0, [&](uint64_t begin, uint64_t end) {
        positions_unchecked(cage, layout, begin, end, out.data() + begin);
    });
    return out;
}

void color_positions(const Cage& cage, const ColorLayout& layout, uint64_t begin, uint64_t end,
                     glm::vec3* out) {
    check_cage_fits(cage, layout);
    if (begin > end || end > layout.num_colors())
        throw Error(ErrorCode::invalid_argument,
                    "colors [" + std::to_string(begin) + ", " + std::to_string(end) +
                        ") are outside the layout's " + std::to_string(layout.num_colors()));
    positions_unchecked(cage, layout, begin, end, out);
}

namespace {

uint32_t hash3(int32_t x, int32_t y, int32_t z) {
    uint32_t h = uint32_t(x) * 0x8da6b343u ^ uint32_t(y) * 0xd8163841u ^ uint32_t(z) * 0xcb1ab31fu;
    h ^= h >> 16;
    h *= 0x7feb352du;
    h ^= h >> 15;
    h *= 0x846ca68bu;
    h ^= h >> 16;
    return h;
}

float lattice_noise(int32_t x, int32_t y, int32_t z) {
    return float(hash3(x, y, z) & 0xffffffu) / float(0xffffff);
}

// Smooth value noise in [0, 1].
float value_noise(const glm::vec3& p) {
    const glm::vec3 f = glm::floor(p);
    const int32_t x = int32_t(f.x), y = int32_t(f.y), z = int32_t(f.z);
    glm::vec3 t = p - f;
    t = t * t * (3.0f - 2.0f * t);
    float c[2][2][2];
    for (int dz = 0; dz < 2; ++dz)
        for (int dy = 0; dy < 2; ++dy)
            for (int dx = 0; dx < 2; ++dx) c[dz][dy][dx] = lattice_noise(x + dx, y + dy, z + dz);
    auto lerp = [](float a, float b, float s) { return a + (b - a) * s; };
    const float y0 = lerp(lerp(c[0][0][0], c[0][0][1], t.x), lerp(c[0][1][0], c[0][1][1], t.x), t.y);
    const float y1 = lerp(lerp(c[1][0][0], c[1][0][1], t.x), lerp(c[1][1][0], c[1][1][1], t.x), t.y);
    return lerp(y0, y1, t.z);
}

enum class FillKind : uint8_t { checker, noise, position, linear, constant };

/// The built-in fills. A FillFunction holding one is recognised by the fills below
/// (std::function::target), which then call fill_block once per block of positions: no
/// call through the std::function per color. One call and a block give the same floats.
struct BuiltinFill {
    FillKind kind;
    glm::vec3 box_min, extent;
    float size;
    uint32_t channels;
    float value;  // constant

    void write(float* out, float a, float b, float c) const {
        const float v[3] = {a, b, c};
        for (uint32_t k = 0; k < channels; ++k) out[k] = channels == 1 ? a : v[k % 3];
    }
    template <FillKind Kind>
    void at(const glm::vec3& p, float* out) const {
        if constexpr (Kind == FillKind::checker) {
            const glm::vec3 q = glm::floor((p - box_min) * (8.0f / size));
            const bool odd = (int64_t(q.x) + int64_t(q.y) + int64_t(q.z)) & 1;
            const float a = odd ? 0.9f : 0.1f;
            if (channels >= 3) write(out, a, odd ? 0.2f : 0.5f, odd ? 0.1f : 0.8f);
            else write(out, a, a, a);
        } else if constexpr (Kind == FillKind::noise) {
            const glm::vec3 q = (p - box_min) * (6.0f / size);
            const float n0 = 0.5f * value_noise(q) + 0.3f * value_noise(2.03f * q + 17.0f) +
                             0.2f * value_noise(4.07f * q + 31.0f);
            write(out, n0, value_noise(q + 101.0f), value_noise(q + 203.0f));
        } else if constexpr (Kind == FillKind::position) {
            const glm::vec3 q = (p - box_min) / extent;
            write(out, q.x, q.y, q.z);
        } else if constexpr (Kind == FillKind::linear) {
            const glm::vec3 q = (p - box_min) / size;
            const float a = (q.x + 2.0f * q.y + 3.0f * q.z) / 6.0f;
            write(out, a, q.x, q.y);
        } else {
            for (uint32_t k = 0; k < channels; ++k) out[k] = value;
        }
    }
    template <FillKind Kind>
    void block(const glm::vec3* p, size_t count, float* out) const {
        for (size_t i = 0; i < count; ++i) at<Kind>(p[i], out + i * channels);
    }
    /// fn(p[i], out + i * channels) for i < count.
    void fill_block(const glm::vec3* p, size_t count, float* out) const {
        switch (kind) {
            case FillKind::checker:
                return block<FillKind::checker>(p, count, out);
            case FillKind::noise:
                return block<FillKind::noise>(p, count, out);
            case FillKind::position:
                return block<FillKind::position>(p, count, out);
            case FillKind::linear:
                return block<FillKind::linear>(p, count, out);
            case FillKind::constant:
                return block<FillKind::constant>(p, count, out);
        }
    }
    void operator()(const glm::vec3& p, float* out) const { fill_block(&p, 1, out); }
};

// Sets colors [begin, end) from fn at positions[0 .. end - begin), a block of colors per
// ColorBuffer::set_colors; a built-in fill computes each block in one call.
void fill_range(ColorBuffer& buffer, const glm::vec3* positions, uint64_t begin, uint64_t end,
                const FillFunction& fn) {
    constexpr uint32_t kValues = 4096;  // floats per block (16 KB on the stack)
    float values[kValues];
    const uint32_t channels = buffer.channels();
    const uint64_t block = kValues / channels;
    const BuiltinFill* builtin = fn.target<BuiltinFill>();
    for (uint64_t i = begin; i < end; i += block) {
        const uint64_t count = std::min(block, end - i);
        const glm::vec3* p = positions + (i - begin);
        if (builtin) {
            builtin->fill_block(p, count, values);
        } else {
            for (uint64_t k = 0; k < count; ++k) fn(p[k], values + k * channels);
        }
        buffer.set_colors(i, count, values);  // distinct colors per chunk: no data race
    }
}

}  // namespace

std::vector<std::string> builtin_fill_names() {
    return {"checker", "noise", "position", "constant:V", "linear"};
}

FillFunction builtin_fill(const std::string& name, const glm::vec3& box_min,
                          const glm::vec3& box_max, uint32_t channels) {
    const glm::vec3 extent = glm::max(box_max - box_min, glm::vec3(1e-20f));
    const float size = std::max(extent.x, std::max(extent.y, extent.z));
    BuiltinFill fill{FillKind::checker, box_min, extent, size, channels, 0.0f};
    if (name == "checker") return fill;
    if (name == "noise") {
        fill.kind = FillKind::noise;
        return fill;
    }
    if (name == "position") {
        fill.kind = FillKind::position;
        return fill;
    }
    if (name == "linear") {
        fill.kind = FillKind::linear;
        return fill;
    }
    if (name.rfind("constant:", 0) == 0) {
        const std::string text = name.substr(9);
        char* end = nullptr;
        const float value = std::strtof(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(value))
            throw Error(ErrorCode::invalid_argument,
                        "fill " + name + ": '" + text + "' is not a finite number");
        fill.kind = FillKind::constant;
        fill.value = value;
        return fill;
    }
    std::string known;
    for (const auto& n : builtin_fill_names()) known += (known.empty() ? "" : ", ") + n;
    throw Error(ErrorCode::invalid_argument, "unknown fill '" + name + "' (known: " + known + ")");
}

FillFunction builtin_fill(const std::string& name, const Cage& cage, uint32_t channels) {
    glm::vec3 box_min(0.0f), box_max(0.0f);
    if (!cage.positions.empty()) box_min = box_max = cage.positions[0];
    for (const glm::vec3& p : cage.positions) {
        box_min = glm::min(box_min, p);
        box_max = glm::max(box_max, p);
    }
    return builtin_fill(name, box_min, box_max, channels);
}

void fill(MeshColors& colors, const std::vector<glm::vec3>& positions, const FillFunction& fn) {
    if (positions.size() != colors.num_colors())
        throw Error(ErrorCode::invalid_argument,
                    std::to_string(positions.size()) + " positions for " +
                        std::to_string(colors.num_colors()) + " colors");
    ColorBuffer& buffer = colors.colors();
    detail::parallel_chunks(positions.size(), kFillGrain, 0, [&](uint64_t begin, uint64_t end) {
        fill_range(buffer, positions.data() + begin, begin, end, fn);
    });
}

void fill_from_positions(MeshColors& colors, const PositionsFunction& positions,
                         const FillFunction& fn, const ProgressFunction& progress) {
    ColorBuffer& buffer = colors.colors();
    const uint64_t total = colors.num_colors();
    // Rounds of many chunks between progress reports (reported from this thread only).
    const uint64_t round = kFillGrain * 64;
    for (uint64_t first = 0; first < total; first += round) {
        const uint64_t last = std::min(total, first + round);
        detail::parallel_chunks(last - first, kFillGrain, 0, [&](uint64_t b, uint64_t e) {
            constexpr uint64_t kBlock = 1024;  // positions on the stack at a time
            glm::vec3 block[kBlock];
            for (uint64_t i = first + b; i < first + e; i += kBlock) {
                const uint64_t j = std::min(first + e, i + kBlock);
                positions(i, j, block);
                fill_range(buffer, block, i, j, fn);
            }
        });
        if (progress && !progress(last, total)) throw Error(ErrorCode::cancelled, "fill cancelled");
    }
}

void fill_on_cage(MeshColors& colors, const Cage& cage, const FillFunction& fn,
                  const ProgressFunction& progress) {
    const ColorLayout& layout = colors.layout();
    check_cage_fits(cage, layout);
    fill_from_positions(
        colors,
        [&](uint64_t begin, uint64_t end, glm::vec3* out) {
            positions_unchecked(cage, layout, begin, end, out);
        },
        fn, progress);
}

}  // namespace meshcolors
