#include "meshcolors/core/layout.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "meshcolors/core/error.hpp"

namespace meshcolors {

namespace {

constexpr uint64_t kLocateBlock = 64;

[[noreturn]] void fail(const std::string& message) {
    throw Error(ErrorCode::invalid_argument, message);
}

void check_modes(Positioning positioning, FaceDivision division) {
    if (positioning != Positioning::quad && positioning != Positioning::triangle_pair)
        fail("unknown positioning " + std::to_string(int(positioning)));
    if (division != FaceDivision::natural && division != FaceDivision::quads)
        fail("unknown face division " + std::to_string(int(division)));
}

bool is_pow2(uint32_t x) { return x && !(x & (x - 1)); }

// Interior colors of a face of `n` corners at resolution r.
uint64_t face_interior_count(FaceShape shape, uint32_t n, uint32_t r) {
    const uint64_t R = r;
    if (shape == FaceShape::triangle) return R >= 2 ? (R - 1) * (R - 2) / 2 : 0;
    if (shape == FaceShape::quad) return (R - 1) * (R - 1);
    const uint64_t S = (R + 1) / 2;
    return 1 + n * (S - 1) + n * (S - 1) * (S - 1);
}

// Triangle interior row offset: colors in rows 1 .. r (0-based r = j - 1) before row j.
uint64_t tri_row_offset(uint64_t R, uint64_t r) { return r * (R - 1) - r * (r + 1) / 2; }

}  // namespace

float canonical_edge_parameter(float t) noexcept {
    if (!(t > 0.0f)) return 0.0f;  // NaN and t <= 0
    if (t >= 1.0f) return 1.0f;
    // t * 2^24 and the division are exact (powers of two); rint rounds ties to even, and
    // the grid is symmetric about 1/2 with 2^24 even, so snapping commutes with 1 - t.
    return std::rint(t * 16777216.0f) * kEdgeParameterStep;
}

float canonical_edge_parameter(uint64_t num, uint64_t den) noexcept {
    if (den == 0 || num == 0) return 0.0f;
    if (num >= den) return 1.0f;
    // One rounding to the grid from the exact rational: q = round(num * 2^24 / den), ties
    // to even, in integers (num * 2^24 fits: num < den <= 2^39 in every use; fall back to
    // long double beyond).
    if (den <= (uint64_t(1) << 39)) {
        const uint64_t scaled = num << 24;
        uint64_t q = scaled / den;
        const uint64_t r = scaled - q * den;
        if (2 * r > den || (2 * r == den && (q & 1))) ++q;
        return float(q) * kEdgeParameterStep;
    }
    return canonical_edge_parameter(float((long double)num / (long double)den));
}

const char* to_string(Positioning p) noexcept {
    return p == Positioning::quad ? "quad" : "triangle-pair";
}

const char* to_string(FaceDivision d) noexcept {
    return d == FaceDivision::natural ? "natural" : "quads";
}

ColorLayout ColorLayout::uniform(std::shared_ptr<const Topology> topology, uint32_t resolution,
                                 Positioning positioning, FaceDivision division) {
    if (!topology) fail("color layout without a topology");
    if (resolution < 1 || resolution > kMaxResolution)
        fail("resolution " + std::to_string(resolution) + " is outside [1, " +
             std::to_string(kMaxResolution) + "]");
    const Topology& t = *topology;
    if (t.uniform_face_size() == 0 || (t.num_degenerate_edges() > 0 && resolution > 1)) {
        const std::vector<uint32_t> res(t.num_faces(), resolution);
        return build(std::move(topology), res, {}, positioning, division);
    }
    check_modes(positioning, division);
    ColorLayout l;
    l.division_ = division;
    l.topology_ = std::move(topology);
    l.positioning_ = positioning;
    l.uniform_res_ = resolution;
    l.finish();
    return l;
}

ColorLayout ColorLayout::build(std::shared_ptr<const Topology> topology,
                               Span<const uint32_t> face_resolutions,
                               Span<const uint32_t> edge_resolutions, Positioning positioning,
                               FaceDivision division) {
    if (!topology) fail("color layout without a topology");
    const Topology& t = *topology;
    if (face_resolutions.size() != t.num_faces())
        fail(std::to_string(face_resolutions.size()) + " face resolutions for " +
             std::to_string(t.num_faces()) + " faces");
    if (!edge_resolutions.empty() && edge_resolutions.size() != t.num_edges())
        fail(std::to_string(edge_resolutions.size()) + " edge resolutions for " +
             std::to_string(t.num_edges()) + " edges");
    check_modes(positioning, division);
    ColorLayout l;
    l.division_ = division;
    l.topology_ = std::move(topology);
    l.positioning_ = positioning;
    l.face_res_.assign(face_resolutions.begin(), face_resolutions.end());
    for (uint32_t f = 0; f < l.face_res_.size(); ++f)
        if (l.face_res_[f] < 1 || l.face_res_[f] > kMaxResolution)
            fail("face " + std::to_string(f) + " has resolution " + std::to_string(l.face_res_[f]) +
                 ", outside [1, " + std::to_string(kMaxResolution) + "]");
    if (edge_resolutions.empty()) {
        l.edge_res_.assign(t.num_edges(), 1);
        for (uint32_t e = 0; e < t.num_edges(); ++e)
            for (const FaceCorner& fc : t.edge_faces(e))
                l.edge_res_[e] = std::max(l.edge_res_[e], l.edge_demand(fc.face));
    } else {
        l.edge_res_.assign(edge_resolutions.begin(), edge_resolutions.end());
        for (uint32_t e = 0; e < l.edge_res_.size(); ++e)
            if (l.edge_res_[e] < 1 || l.edge_res_[e] > kMaxResolution)
                fail("edge " + std::to_string(e) + " has resolution " +
                     std::to_string(l.edge_res_[e]) + ", outside [1, " +
                     std::to_string(kMaxResolution) + "]");
    }
    // A degenerate edge is one point: no colors of its own, whatever was asked.
    for (uint32_t e = 0; e < t.num_edges(); ++e)
        if (t.is_degenerate_edge(e)) l.edge_res_[e] = 1;
    // One resolution everywhere on faces of one size: the implicit (uniform) layout.
    if (t.uniform_face_size() != 0 && t.num_faces() > 0) {
        const uint32_t r = l.face_res_[0];
        const auto same = [r](uint32_t x) { return x == r; };
        if (std::all_of(l.face_res_.begin(), l.face_res_.end(), same) &&
            std::all_of(l.edge_res_.begin(), l.edge_res_.end(), same)) {
            l.uniform_res_ = r;
            std::vector<uint32_t>().swap(l.face_res_);  // `= {}` would keep the capacity
            std::vector<uint32_t>().swap(l.edge_res_);
        }
    }
    l.finish();
    return l;
}

void ColorLayout::finish() {
    const Topology& t = *topology_;
    const uint32_t E = t.num_edges(), F = t.num_faces();
    const uint64_t V = t.num_vertices();
    nonempty_elements_.clear();
    locate_block_.clear();
    if (uniform_res_) {
        const uint64_t R = uniform_res_;
        uniform_face_count_ = F ? face_interior_count(face_shape(0), t.face_size(0), uniform_res_) : 0;
        face_colors_begin_ = V + E * (R - 1);
        num_colors_ = face_colors_begin_ + F * uniform_face_count_;
        if (uniform_face_count_ && num_colors_ > kMaxColors) {
            const uint64_t room = kMaxColors > face_colors_begin_ ? kMaxColors - face_colors_begin_ : 0;
            fail("the layout needs more than " + std::to_string(kMaxColors) +
                 " colors (reached at face " + std::to_string(room / uniform_face_count_) + ")");
        }
        return;
    }
    edge_offsets_.resize(size_t(E) + 1);
    face_offsets_.resize(size_t(F) + 1);
    uint64_t next = V;
    for (uint32_t e = 0; e < E; ++e) {
        edge_offsets_[e] = next;
        next += edge_res_[e] - 1;
    }
    edge_offsets_[E] = next;
    face_colors_begin_ = next;
    for (uint32_t f = 0; f < F; ++f) {
        face_offsets_[f] = next;
        next += face_interior_count(face_shape(f), t.face_size(f), face_res_[f]);
        if (next > kMaxColors)
            fail("the layout needs more than " + std::to_string(kMaxColors) +
                 " colors (reached at face " + std::to_string(f) + ")");
    }
    face_offsets_[F] = next;
    num_colors_ = next;

    const uint64_t first = V;
    const uint64_t blocks = (next - first + kLocateBlock - 1) / kLocateBlock;
    locate_block_.reserve(blocks + 1);
    size_t nonempty = 0;
    for (uint32_t e = 0; e < E; ++e) nonempty += edge_res_[e] > 1;
    for (uint32_t f = 0; f < F; ++f) nonempty += face_offsets_[f + 1] > face_offsets_[f];
    nonempty_elements_.reserve(nonempty);
    auto add = [&](uint32_t element, uint64_t begin, uint64_t end) {
        if (begin == end) return;
        const uint32_t pos = uint32_t(nonempty_elements_.size());
        nonempty_elements_.push_back(element);
        // Every block whose first index falls in [begin, end) starts in this element.
        while (first + locate_block_.size() * kLocateBlock < end) locate_block_.push_back(pos);
    };
    for (uint32_t e = 0; e < E; ++e) add(e, edge_offsets_[e], edge_offsets_[e + 1]);
    for (uint32_t f = 0; f < F; ++f) add(E + f, face_offsets_[f], face_offsets_[f + 1]);
}

std::vector<uint32_t> ColorLayout::face_resolutions() const {
    if (!uniform_res_) return face_res_;
    return std::vector<uint32_t>(topology_->num_faces(), uniform_res_);
}

std::vector<uint32_t> ColorLayout::edge_resolutions() const {
    if (!uniform_res_) return edge_res_;
    return std::vector<uint32_t>(topology_->num_edges(), uniform_res_);
}

size_t ColorLayout::memory_bytes() const {
    return face_res_.capacity() * sizeof(uint32_t) + edge_res_.capacity() * sizeof(uint32_t) +
           edge_offsets_.capacity() * sizeof(uint64_t) + face_offsets_.capacity() * sizeof(uint64_t) +
           nonempty_elements_.capacity() * sizeof(uint32_t) +
           locate_block_.capacity() * sizeof(uint32_t);
}

uint32_t ColorLayout::lattice_resolution(uint32_t f) const {
    const uint32_t r = face_resolution(f);
    return face_shape(f) != FaceShape::divided ? r : (r + 1) / 2;
}

uint32_t ColorLayout::num_subfaces(uint32_t f) const {
    return face_shape(f) != FaceShape::divided ? 1 : topology_->face_size(f);
}

bool ColorLayout::is_power_of_two() const {
    if (uniform_res_) return is_pow2(uniform_res_);
    return std::all_of(face_res_.begin(), face_res_.end(), is_pow2) &&
           std::all_of(edge_res_.begin(), edge_res_.end(), is_pow2);
}

uint64_t ColorLayout::face_color_index(uint32_t f, uint32_t sub, uint32_t i, uint32_t j) const {
    const uint32_t n = topology_->face_size(f);
    const uint64_t base = face_color_offset(f);
    const uint64_t R = face_resolution(f);
    const FaceShape shape = face_shape(f);
    if (shape == FaceShape::quad) return base + uint64_t(j - 1) * (R - 1) + (i - 1);
    if (shape == FaceShape::triangle) return base + tri_row_offset(R, j - 1) + (i - 1);
    const uint64_t S = (R + 1) / 2;
    if (i == S && j == S) return base;                                      // centroid
    if (i == S) return base + 1 + sub * (S - 1) + (j - 1);                  // spoke sub
    if (j == S) return base + 1 + ((sub + n - 1) % n) * (S - 1) + (i - 1);  // spoke sub-1
    return base + 1 + n * (S - 1) + sub * (S - 1) * (S - 1) + (j - 1) * (S - 1) + (i - 1);
}

LatticeValue ColorLayout::lattice_value(uint32_t f, uint32_t sub, uint32_t i, uint32_t j) const {
    const Topology& t = *topology_;
    const uint32_t n = t.face_size(f);
    const uint32_t R = face_resolution(f);
    uint32_t k = 0;             // face edge index
    uint64_t num = 0, den = 1;  // face-direction parameter along edge k
    bool on_edge = false;
    const FaceShape shape = face_shape(f);
    if (shape == FaceShape::quad) {
        if ((i == 0 || i == R) && (j == 0 || j == R)) {
            const uint32_t corner = j == 0 ? (i == 0 ? 0 : 1) : (i == R ? 2 : 3);
            return {true, t.face_vertex(f, corner), 0, 0, 1};
        }
        on_edge = true;
        den = R;
        if (j == 0) {
            k = 0;
            num = i;
        } else if (i == R) {
            k = 1;
            num = j;
        } else if (j == R) {
            k = 2;
            num = R - i;
        } else if (i == 0) {
            k = 3;
            num = R - j;
        } else
            on_edge = false;
    } else if (shape == FaceShape::triangle) {
        if (i == 0 && j == 0) return {true, t.face_vertex(f, 0), 0, 0, 1};
        if (i == R) return {true, t.face_vertex(f, 1), 0, 0, 1};
        if (j == R) return {true, t.face_vertex(f, 2), 0, 0, 1};
        on_edge = true;
        den = R;
        if (j == 0) {
            k = 0;
            num = i;
        } else if (i + j == R) {
            k = 1;
            num = j;
        } else if (i == 0) {
            k = 2;
            num = R - j;
        } else
            on_edge = false;
    } else {
        const uint32_t S = (R + 1) / 2;
        if (i == 0 && j == 0) return {true, t.face_vertex(f, sub), 0, 0, 1};
        on_edge = true;
        den = 2 * uint64_t(S);
        if (j == 0) {
            k = sub;
            num = i;
        } else if (i == 0) {
            k = (sub + n - 1) % n;
            num = 2 * uint64_t(S) - j;
        } else
            on_edge = false;
    }
    if (!on_edge) return {true, face_color_index(f, sub, i, j), 0, 0, 1};
    const uint32_t e = t.face_edge(f, k);
    if (t.is_degenerate_edge(e)) return {true, t.edge_vertices(e)[0], 0, 0, 1};
    if (t.face_edge_reversed(f, k)) num = den - num;
    const uint64_t Re = edge_resolution(e);
    const uint64_t scaled = num * Re;
    if (scaled % den == 0) {
        const uint64_t q = scaled / den;
        const auto ev = t.edge_vertices(e);
        if (q == 0) return {true, ev[0], 0, 0, 1};
        if (q == Re) return {true, ev[1], 0, 0, 1};
        return {true, edge_color_offset(e) + q - 1, 0, 0, 1};
    }
    return {false, 0, e, num, den};
}

ColorSite ColorLayout::locate(uint64_t index) const {
    const Topology& t = *topology_;
    const uint64_t V = t.num_vertices();
    if (index < V) return {SiteKind::vertex, uint32_t(index), 0, 0, 0};
    if (uniform_res_) {
        if (index < face_colors_begin_) {
            const uint64_t per = uniform_res_ - 1;
            return {SiteKind::edge, uint32_t((index - V) / per), 0, uint32_t((index - V) % per + 1), 0};
        }
        const uint64_t k = index - face_colors_begin_;
        return face_site(uint32_t(k / uniform_face_count_), k % uniform_face_count_);
    }
    const uint64_t block = (index - V) / kLocateBlock;
    const uint32_t E = t.num_edges();
    auto start = [&](uint32_t element) {
        return element < E ? edge_offsets_[element] : face_offsets_[element - E];
    };
    // The element holding `index` is the last non-empty element starting at or before it;
    // it lies between this block's first element and the next block's.
    uint32_t lo = locate_block_[block];
    uint32_t hi = block + 1 < locate_block_.size() ? locate_block_[block + 1] + 1
                                                   : uint32_t(nonempty_elements_.size());
    while (hi - lo > 1) {
        const uint32_t mid = lo + (hi - lo) / 2;
        if (start(nonempty_elements_[mid]) <= index)
            lo = mid;
        else
            hi = mid;
    }
    const uint32_t element = nonempty_elements_[lo];
    if (element < E) {
        return {SiteKind::edge, element, 0, uint32_t(index - edge_offsets_[element] + 1), 0};
    }
    const uint32_t f = element - E;
    return face_site(f, index - face_offsets_[f]);
}

ColorSite ColorLayout::face_site(uint32_t f, uint64_t local) const {
    const Topology& t = *topology_;
    const uint32_t n = t.face_size(f);
    const uint64_t R = face_resolution(f);
    const FaceShape shape = face_shape(f);
    if (shape == FaceShape::quad) {
        return {SiteKind::face, f, 0, uint32_t(local % (R - 1) + 1), uint32_t(local / (R - 1) + 1)};
    }
    if (shape == FaceShape::triangle) {
        // Largest row r (0-based) with tri_row_offset(R, r) <= local.
        const double b = double(2 * R - 3);
        int64_t r = int64_t((b - std::sqrt(std::max(0.0, b * b - 8.0 * double(local)))) / 2.0);
        r = std::max<int64_t>(0, r);
        while (r > 0 && tri_row_offset(R, uint64_t(r)) > local) --r;
        while (tri_row_offset(R, uint64_t(r) + 1) <= local && uint64_t(r) + 1 < R - 2) ++r;
        const uint64_t i = local - tri_row_offset(R, uint64_t(r)) + 1;
        return {SiteKind::face, f, 0, uint32_t(i), uint32_t(r + 1)};
    }
    const uint64_t S = (R + 1) / 2;
    if (local == 0) return {SiteKind::face, f, 0, uint32_t(S), uint32_t(S)};
    if (local - 1 < n * (S - 1)) {
        const uint64_t k = (local - 1) / (S - 1), m = (local - 1) % (S - 1) + 1;
        return {SiteKind::face, f, uint32_t(k), uint32_t(S), uint32_t(m)};
    }
    const uint64_t rest = local - 1 - n * (S - 1);
    const uint64_t per = (S - 1) * (S - 1);
    const uint64_t k = rest / per, q = rest % per;
    return {SiteKind::face, f, uint32_t(k), uint32_t(q % (S - 1) + 1), uint32_t(q / (S - 1) + 1)};
}

uint64_t ColorLayout::index_of(const ColorSite& s) const {
    const Topology& t = *topology_;
    auto bad = [&]() -> uint64_t {
        fail("no color at site (kind " + std::to_string(int(s.kind)) + ", element " +
             std::to_string(s.element) + ", sub " + std::to_string(s.sub) + ", " +
             std::to_string(s.i) + ", " + std::to_string(s.j) + ")");
    };
    switch (s.kind) {
        case SiteKind::vertex:
            if (s.element >= t.num_vertices() || s.sub || s.i || s.j) return bad();
            return s.element;
        case SiteKind::edge:
            if (s.element >= t.num_edges() || s.sub || s.j || s.i < 1 ||
                s.i >= edge_resolution(s.element))
                return bad();
            return edge_color_offset(s.element) + s.i - 1;
        case SiteKind::face: {
            if (s.element >= t.num_faces()) return bad();
            const uint32_t f = s.element, n = t.face_size(f), R = face_resolution(f);
            if (face_shape(f) == FaceShape::quad) {
                if (s.sub || s.i < 1 || s.j < 1 || s.i >= R || s.j >= R) return bad();
            } else if (face_shape(f) == FaceShape::triangle) {
                if (s.sub || s.i < 1 || s.j < 1 || s.i + s.j >= R) return bad();
            } else {
                const uint32_t S = (R + 1) / 2;
                if (s.sub >= n || s.i < 1 || s.j < 1 || s.i > S || s.j > S) return bad();
                // Canonical names only: spokes as (S, m) of their own sub-face, the centroid
                // as (S, S) of sub-face 0.
                if (s.j == S && s.i < S) return bad();
                if (s.i == S && s.j == S && s.sub != 0) return bad();
            }
            return face_color_index(f, s.sub, s.i, s.j);
        }
    }
    return bad();
}

FacePoint ColorLayout::corner_point(uint32_t f, uint32_t c) const {
    const FaceShape shape = face_shape(f);
    if (shape == FaceShape::quad) {
        static const float uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        return {f, 0, uv[c][0], uv[c][1]};
    }
    if (shape == FaceShape::triangle) {
        static const float uv[3][2] = {{0, 0}, {1, 0}, {0, 1}};
        return {f, 0, uv[c][0], uv[c][1]};
    }
    return {f, c, 0.0f, 0.0f};
}

FacePoint ColorLayout::edge_point(uint32_t f, uint32_t k, uint64_t num, uint64_t den) const {
    return edge_point(f, k, canonical_edge_parameter(num, den));
}

FacePoint ColorLayout::edge_point(uint32_t f, uint32_t k, float t) const {
    const Topology& topo = *topology_;
    const uint32_t n = topo.face_size(f);
    // sp: the face-direction parameter, sm = 1 - sp; both exact on the canonical grid.
    const float tc = canonical_edge_parameter(t);
    const float sp = topo.face_edge_reversed(f, k) ? 1.0f - tc : tc;
    const float sm = 1.0f - sp;
    const FaceShape shape = face_shape(f);
    if (shape == FaceShape::quad) {
        switch (k) {
            case 0:
                return {f, 0, sp, 0.0f};
            case 1:
                return {f, 0, 1.0f, sp};
            case 2:
                return {f, 0, sm, 1.0f};
            default:
                return {f, 0, 0.0f, sm};
        }
    }
    if (shape == FaceShape::triangle) {
        switch (k) {
            case 0:
                return {f, 0, sp, 0.0f};
            case 1:
                return {f, 0, sm, sp};
            default:
                return {f, 0, 0.0f, sm};
        }
    }
    // Divided face: first half on sub-face k (u = 2s), second half on sub-face k+1
    // (v = 2(1-s)); doubling is exact.
    if (sp <= 0.5f) return {f, k, 2.0f * sp, 0.0f};
    return {f, (k + 1) % n, 0.0f, 2.0f * sm};
}

FacePoint ColorLayout::face_point(const EdgePoint& p, uint32_t which) const {
    const FaceCorner fc = topology_->edge_faces(p.edge)[which];
    return edge_point(fc.face, fc.corner, p.t);
}

FacePoint ColorLayout::site_point(const ColorSite& s) const {
    const Topology& t = *topology_;
    switch (s.kind) {
        case SiteKind::vertex: {
            const auto faces = t.vertex_faces(s.element);
            if (faces.empty()) return {kInvalidIndex, 0, 0.0f, 0.0f};
            return corner_point(faces[0].face, faces[0].corner);
        }
        case SiteKind::edge: {
            const FaceCorner fc = t.edge_faces(s.element)[0];
            return edge_point(fc.face, fc.corner, s.i, edge_resolution(s.element));
        }
        case SiteKind::face: {
            const float L = float(lattice_resolution(s.element));
            return {s.element, s.sub, float(s.i) / L, float(s.j) / L};
        }
    }
    return {};
}

}  // namespace meshcolors
