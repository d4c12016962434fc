#include "meshcolors/core/paint.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "meshcolors/core/error.hpp"

namespace meshcolors {

const char* to_string(Falloff f) noexcept {
    switch (f) {
        case Falloff::constant:
            return "constant";
        case Falloff::smooth:
            return "smooth";
    }
    return "unknown";
}

const char* to_string(BlendMode b) noexcept {
    switch (b) {
        case BlendMode::replace:
            return "replace";
        case BlendMode::add:
            return "add";
        case BlendMode::multiply:
            return "multiply";
        case BlendMode::max:
            return "max";
    }
    return "unknown";
}

float brush_weight(const Brush& brush, double distance) noexcept {
    if (!(distance <= double(brush.radius))) return 0.0f;
    double falloff = 1.0;
    if (brush.falloff == Falloff::smooth) {
        const double s = std::max(0.0, distance / double(brush.radius));
        falloff = 1.0 - s * s * (3.0 - 2.0 * s);
    }
    return float(double(brush.opacity) * falloff);
}

float blend_value(BlendMode blend, float old, float value, float weight) noexcept {
    float target = value;
    switch (blend) {
        case BlendMode::replace:
            target = value;
            break;
        case BlendMode::add:
            target = old + value;
            break;
        case BlendMode::multiply:
            target = old * value;
            break;
        case BlendMode::max:
            target = std::max(old, value);
            break;
    }
    return (1.0f - weight) * old + weight * target;
}

namespace {

[[noreturn]] void bad_brush(const std::string& message) {
    throw Error(ErrorCode::invalid_argument, "paint: " + message);
}

bool finite(const glm::vec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

template <typename Index>
void check_brush(const MeshColors& colors, const Index& index, const Brush& brush) {
    if (!(std::isfinite(brush.radius) && brush.radius > 0.0f)) {
        bad_brush("radius " + std::to_string(brush.radius) + " is not a positive finite number");
    }
    if (!(brush.opacity >= 0.0f && brush.opacity <= 1.0f)) {
        bad_brush("opacity " + std::to_string(brush.opacity) + " is outside [0, 1]");
    }
    if (brush.value.size() != colors.channels()) {
        bad_brush("the brush has " + std::to_string(brush.value.size()) + " values for colors of " +
                  std::to_string(colors.channels()) + " channels");
    }
    for (size_t c = 0; c < brush.value.size(); ++c) {
        if (!std::isfinite(brush.value[c])) {
            bad_brush("value " + std::to_string(c + 1) + " is not finite");
        }
    }
    if (index.size() != colors.num_colors()) {
        bad_brush("the point index has " + std::to_string(index.size()) + " points for " +
                  std::to_string(colors.num_colors()) + " colors");
    }
}

void check_centre(const glm::vec3& centre) {
    if (!finite(centre)) {
        bad_brush("centre (" + std::to_string(centre.x) + ", " + std::to_string(centre.y) + ", " +
                  std::to_string(centre.z) + ") is not finite");
    }
}

/// The undo record of `sorted` (increasing) colors, as they are now.
UndoRecord save(const MeshColors& colors, std::vector<uint64_t> sorted) {
    UndoRecord record;
    record.num_colors = colors.num_colors();
    record.channels = colors.channels();
    record.type = colors.type();
    const size_t bpc = colors.colors().bytes_per_color();
    record.bytes.resize(sorted.size() * bpc);
    const uint8_t* data = colors.colors().data();
    for (size_t k = 0; k < sorted.size(); ++k) {
        std::memcpy(record.bytes.data() + k * bpc, data + sorted[k] * bpc, bpc);
    }
    record.colors = std::move(sorted);
    return record;
}

void apply(MeshColors& colors, const Brush& brush, const std::vector<PointHit>& hits) {
    ColorBuffer& buffer = colors.colors();
    const uint32_t channels = buffer.channels();
    for (const PointHit& hit : hits) {
        const float w = brush_weight(brush, hit.distance);
        for (uint32_t c = 0; c < channels; ++c) {
            buffer.set(hit.index, c,
                       blend_value(brush.blend, buffer.get(hit.index, c), brush.value[c], w));
        }
    }
}

void sort_unique(std::vector<uint32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// Owners and faces to redraw of change.colors.
void find_elements(const ColorLayout& layout, PaintChange& change) {
    for (uint64_t i : change.colors) {
        const ColorSite site = layout.locate(i);
        switch (site.kind) {
            case SiteKind::vertex:
                change.vertices.push_back(site.element);
                break;
            case SiteKind::edge:
                change.edges.push_back(site.element);
                break;
            case SiteKind::face:
                change.faces.push_back(site.element);
                break;
        }
    }
    sort_unique(change.vertices);
    sort_unique(change.edges);
    sort_unique(change.faces);
    const Topology& topology = layout.topology();
    change.redraw_faces = change.faces;
    for (uint32_t v : change.vertices) {
        for (const FaceCorner& fc : topology.vertex_faces(v))
            change.redraw_faces.push_back(fc.face);
    }
    for (uint32_t e : change.edges) {
        for (const FaceCorner& fc : topology.edge_faces(e)) change.redraw_faces.push_back(fc.face);
    }
    sort_unique(change.redraw_faces);
}

std::vector<uint64_t> indices_of(const std::vector<PointHit>& hits) {
    std::vector<uint64_t> out(hits.size());
    for (size_t k = 0; k < hits.size(); ++k) out[k] = hits[k].index;
    return out;
}

/// The queries of one stamp or stroke: a PointIndex, or a BlockPointIndex with a cache of
/// the block positions it computed (a stroke's stamps overlap, and it queries them twice).
struct Points {
    const PointIndex& index;
    void query(const glm::vec3& c, float r, std::vector<PointHit>& out) { index.query(c, r, out); }
    uint64_t size() const { return index.size(); }
};
struct Blocks {
    const BlockPointIndex& index;
    BlockPointIndex::Cache cache;
    void query(const glm::vec3& c, float r, std::vector<PointHit>& out) {
        index.query(c, r, out, &cache);
    }
    uint64_t size() const { return index.size(); }
};

template <typename Index>
PaintChange stamp_with(MeshColors& colors, Index&& index, const glm::vec3& centre,
                       const Brush& brush) {
    check_brush(colors, index, brush);
    check_centre(centre);
    std::vector<PointHit> hits;
    index.query(centre, brush.radius, hits);
    PaintChange change;
    change.stamps = 1;
    change.colors = indices_of(hits);
    change.undo = save(colors, change.colors);
    apply(colors, brush, hits);
    find_elements(colors.layout(), change);
    return change;
}

template <typename Index>
PaintChange stroke_with(MeshColors& colors, Index&& index, Span<const glm::vec3> polyline,
                        float spacing, const Brush& brush) {
    check_brush(colors, index, brush);
    const std::vector<glm::vec3> centres = stroke_centres(polyline, brush.radius, spacing);
    // Two passes over the stamps (queries are cheap; storing every stamp's hits is not):
    // the colors the stroke reaches, saved for undo; then the stamps, in order.
    std::vector<PointHit> hits;
    std::vector<uint64_t> reached;
    size_t unique_size = 0;
    auto compact = [&] {
        std::sort(reached.begin(), reached.end());
        reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
        unique_size = reached.size();
    };
    for (const glm::vec3& centre : centres) {
        index.query(centre, brush.radius, hits);
        for (const PointHit& hit : hits) reached.push_back(hit.index);
        if (reached.size() > (size_t(1) << 22) && reached.size() > 2 * unique_size) compact();
    }
    compact();
    PaintChange change;
    change.stamps = centres.size();
    change.colors = reached;
    change.undo = save(colors, std::move(reached));
    for (const glm::vec3& centre : centres) {
        index.query(centre, brush.radius, hits);
        apply(colors, brush, hits);
    }
    find_elements(colors.layout(), change);
    return change;
}

}  // namespace

std::vector<glm::vec3> stroke_centres(Span<const glm::vec3> polyline, float radius, float spacing) {
    if (polyline.empty()) bad_brush("a stroke needs at least one point");
    for (size_t k = 0; k < polyline.size(); ++k) {
        if (!finite(polyline[k]))
            bad_brush("stroke point " + std::to_string(k + 1) + " is not finite");
    }
    if (!(std::isfinite(radius) && radius > 0.0f)) {
        bad_brush("radius " + std::to_string(radius) + " is not a positive finite number");
    }
    if (!(std::isfinite(spacing) && spacing > 0.0f)) {
        bad_brush("spacing " + std::to_string(spacing) + " is not a positive finite number");
    }
    const double step = double(spacing) * double(radius);
    constexpr uint64_t kMaxStamps = 10000000;
    double length = 0.0;
    for (size_t k = 1; k < polyline.size(); ++k) {
        length += std::sqrt(distance_squared(polyline[k], polyline[k - 1]));
    }
    if (length / step > double(kMaxStamps)) {
        bad_brush("a stroke of length " + std::to_string(length) + " at spacing " +
                  std::to_string(step) + " needs more than " + std::to_string(kMaxStamps) +
                  " stamps");
    }
    // Walk the segments; the k-th stamp sits at arc length k * step (no accumulated sum of
    // steps, so the spacing does not drift along long strokes).
    std::vector<glm::vec3> centres{polyline[0]};
    double start = 0.0;  // arc length at the current segment's first point
    uint64_t k = 1;
    for (size_t s = 1; s < polyline.size(); ++s) {
        const glm::dvec3 a(polyline[s - 1]), b(polyline[s]);
        const double segment = std::sqrt(distance_squared(polyline[s], polyline[s - 1]));
        while (segment > 0.0 && double(k) * step <= start + segment) {
            const double t = (double(k) * step - start) / segment;
            centres.push_back(glm::vec3(a + (b - a) * t));
            ++k;
        }
        start += segment;
    }
    if (polyline.size() > 1 && length - double(k - 1) * step > 1e-6 * step) {
        centres.push_back(polyline[polyline.size() - 1]);
    }
    return centres;
}

PaintChange stamp(MeshColors& colors, const PointIndex& index, const glm::vec3& centre,
                  const Brush& brush) {
    return stamp_with(colors, Points{index}, centre, brush);
}

PaintChange stamp(MeshColors& colors, const BlockPointIndex& index, const glm::vec3& centre,
                  const Brush& brush) {
    return stamp_with(colors, Blocks{index, {}}, centre, brush);
}

PaintChange stroke(MeshColors& colors, const PointIndex& index, Span<const glm::vec3> polyline,
                   float spacing, const Brush& brush) {
    return stroke_with(colors, Points{index}, polyline, spacing, brush);
}

PaintChange stroke(MeshColors& colors, const BlockPointIndex& index, Span<const glm::vec3> polyline,
                   float spacing, const Brush& brush) {
    return stroke_with(colors, Blocks{index, {}}, polyline, spacing, brush);
}

void undo(MeshColors& colors, const UndoRecord& record) {
    const size_t bpc = colors.colors().bytes_per_color();
    if (record.num_colors != colors.num_colors() || record.channels != colors.channels() ||
        record.type != colors.type()) {
        throw Error(
            ErrorCode::invalid_argument,
            "undo: the record was taken from " + std::to_string(record.num_colors) + " colors of " +
                std::to_string(record.channels) + " " + to_string(record.type) +
                " channels, not from these " + std::to_string(colors.num_colors()) + " colors of " +
                std::to_string(colors.channels()) + " " + to_string(colors.type()) + " channels");
    }
    if (record.bytes.size() != record.colors.size() * bpc) {
        throw Error(ErrorCode::invalid_argument,
                    "undo: the record holds " + std::to_string(record.bytes.size()) +
                        " bytes for " + std::to_string(record.colors.size()) + " colors");
    }
    for (uint64_t i : record.colors) {
        if (i >= colors.num_colors()) {
            throw Error(ErrorCode::invalid_argument,
                        "undo: color " + std::to_string(i) + " is out of range (" +
                            std::to_string(colors.num_colors()) + " colors)");
        }
    }
    uint8_t* data = colors.colors().data();
    for (size_t k = 0; k < record.colors.size(); ++k) {
        std::memcpy(data + record.colors[k] * bpc, record.bytes.data() + k * bpc, bpc);
    }
}

}  // namespace meshcolors
