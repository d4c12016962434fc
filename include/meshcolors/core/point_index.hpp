#pragma once
/// \file point_index.hpp
/// A spatial index over points, for radius queries: which colors lie within distance r of
/// a brush centre (core/paint.hpp). The points are the 3D positions of every color of a
/// layout, in color index order: subdiv::LimitSurface::color_positions with a scheme,
/// color_positions(cage, layout) (core/fill.hpp) on the cage's own polygons.
///
/// Structure: a balanced binary tree of axis-aligned boxes over the points (a kd-tree
/// whose nodes keep the bounding box of their points, so a query prunes by box distance
/// rather than by split planes, and points may move without a rebuild). Node n's children
/// are 2n and 2n + 1; the leaves are the 2^D nodes of the deepest level, each holding
/// between leaf_size / 2 and leaf_size points in one contiguous range. build() splits each
/// node at its median along the longest side of its box (ties broken by point index), one
/// level at a time, the nodes of a level in parallel.
///
/// Determinism: the tree depends only on the positions and leaf_size, never on the number
/// of threads; query() returns the points in increasing index order, so every result is
/// the same for any thread count and for any history of updates.
///
/// Updates (after an edit): move() files points at new positions (the boxes of their
/// leaves and of every ancestor are refitted, O(k log N) for k points); remap() follows an
/// edit that renumbers colors, adds and removes some (O(N), parallel, no sorting). Points
/// an edit adds wait in a small unsorted list that queries scan; when it grows past
/// max(4096, N / 16) points, or half the tree's points are gone, remap() rebuilds.
///
/// Memory: 16 bytes per point (position and index), 4 per point for the inverse table
/// (index -> place), and 24 bytes per tree node (about 2N / leaf_size nodes);
/// memory_bytes() counts them all. Thread safety: const members may run
/// concurrently; move() and remap() need exclusive access.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>
#include <memory>
#include <unordered_map>
#include <vector>

#include "meshcolors/core/progress.hpp"
#include "meshcolors/core/span.hpp"

namespace meshcolors {

/// "No point": a removed point in remap()'s map.
constexpr uint64_t kNoPoint = ~uint64_t(0);
/// Largest number of points an index holds (indices are stored in 32 bits).
constexpr uint64_t kMaxIndexPoints = 0xfffffffeu;

/// The one definition of "within the radius" that the index, the brush and the tests share:
/// |p - centre|^2 <= radius^2, computed in double from the float coordinates.
inline double distance_squared(const glm::vec3& p, const glm::vec3& centre) noexcept {
    const double dx = double(p.x) - double(centre.x);
    const double dy = double(p.y) - double(centre.y);
    const double dz = double(p.z) - double(centre.z);
    return dx * dx + dy * dy + dz * dz;
}
inline bool within_radius(const glm::vec3& p, const glm::vec3& centre, float radius) noexcept {
    return distance_squared(p, centre) <= double(radius) * double(radius);
}

/// Options of PointIndex::build.
struct PointIndexOptions {
    /// Most points in a leaf (2 .. 1024): smaller leaves prune closer, larger ones take
    /// less memory for nodes.
    uint32_t leaf_size = 32;
    /// Threads for build() and remap(): 0 = std::thread::hardware_concurrency().
    uint32_t threads = 0;
    /// Called after each level of the tree (done = levels built, total = levels).
    ProgressFunction progress;
};

/// One point found by a query: its index and its distance to the query centre.
struct PointHit {
    uint64_t index = 0;
    double distance = 0.0;  ///< sqrt(distance_squared(position, centre))
};

class PointIndex {
  public:
    /// Indexes `positions` (point i at positions[i]). Throws Error(invalid_argument) naming
    /// the first point with a coordinate that is not finite, and for more than
    /// kMaxIndexPoints points or a leaf_size outside [2, 1024]. O(N log N).
    static PointIndex build(Span<const glm::vec3> positions, const PointIndexOptions& options = {});

    PointIndex() = default;

    /// Number of points (indices 0 .. size() - 1).
    uint64_t size() const { return size_; }
    /// Points in the tree, and added since the last build (scanned by every query).
    uint64_t tree_points() const { return tree_live_; }
    uint64_t pending_points() const { return extra_.size(); }
    /// Depth of the tree (leaves = 2^depth).
    uint32_t depth() const { return depth_; }
    /// Bytes held (points, nodes, inverse table, pending points).
    size_t memory_bytes() const;

    /// Every point p with within_radius(p, centre, radius), into `out` (cleared first), in
    /// increasing index order. No point for a radius that is negative or NaN. Allocates only
    /// when `out` must grow; thread-safe.
    void query(const glm::vec3& centre, float radius, std::vector<PointHit>& out) const;
    std::vector<PointHit> query(const glm::vec3& centre, float radius) const;
    /// True when at least one point lies within `radius` of `centre` (stops at the first).
    bool any_within(const glm::vec3& centre, float radius) const;
    /// The position held for point i (< size()). O(1).
    glm::vec3 position(uint64_t i) const;

    /// Points indices[k] now lie at positions[k] (a geometry edit moved them). Throws
    /// Error(invalid_argument) for an index >= size(), a non-finite position or spans of
    /// different lengths, before changing anything.
    void move(Span<const uint64_t> indices, Span<const glm::vec3> positions);
    /// After an edit that renumbered the points: old point i becomes point new_of_old[i]
    /// (kNoPoint: removed), and point j of the new numbering lies at positions[j]; new
    /// points that no old one maps to are added. new_of_old.size() must be size(). Throws
    /// Error(invalid_argument) for a map entry out of range or used twice, or a non-finite
    /// position, before changing anything.
    void remap(Span<const uint64_t> new_of_old, Span<const glm::vec3> positions);

  private:
    struct Record {
        float x, y, z;
        uint32_t id;  // point index, or kDead
    };
    struct Box {
        float lo[3], hi[3];
    };
    static constexpr uint32_t kDead = 0xffffffffu;

    // Calls visit(id, distance squared) for the points within sqrt(r2) of centre (pending
    // points first, then the tree in depth-first order) until it returns true.
    template <typename Visit>
    bool visit_within(const glm::vec3& centre, double r2, const Visit& visit) const;
    uint64_t leaf_begin(uint64_t leaf) const;  // first record of leaf (0 .. 2^depth)
    uint64_t leaf_of(uint64_t record) const;   // the leaf holding a record
    void build_tree(const PointIndexOptions& options);
    Box box_of(uint64_t first, uint64_t last) const;  // of the live records in [first, last)
    void refit_leaf(uint64_t leaf);
    void refit_all(uint32_t threads);
    void refit_paths(std::vector<uint64_t> leaves);
    void set_slots(uint32_t threads);

    uint64_t size_ = 0;       // points 0 .. size_-1, each in records_ or extra_
    uint64_t tree_live_ = 0;  // records_ entries that are not dead
    uint32_t depth_ = 0;
    uint32_t leaf_size_ = 32;
    uint32_t threads_ = 0;
    std::vector<Record> records_;
    std::vector<Box> boxes_;       // 2^(depth+1) entries; [0] unused
    std::vector<Record> extra_;    // points added by remap(), in index order
    std::vector<uint32_t> slots_;  // point -> record (>= records_.size(): in extra_)
};

/// Writes the positions of points [begin, end) into out[0 .. end - begin). BlockPointIndex
/// calls it concurrently on disjoint ranges and may ask for a range more than once: it
/// must be safe to call concurrently and give the same values every time.
using PositionRange = std::function<void(uint64_t begin, uint64_t end, glm::vec3* out)>;

/// Options of BlockPointIndex::build.
struct BlockPointIndexOptions {
    /// Most consecutive points per block (16 .. 65536): smaller blocks prune closer and
    /// compute fewer positions per query, larger ones take less memory.
    uint32_t block_size = 256;
    /// Points where a block must begin (besides every block_size points), e.g. the first
    /// edge and the first face color of a layout, so that no block spans two kinds.
    std::vector<uint64_t> breaks;
    /// Threads for build(): 0 = all.
    uint32_t threads = 0;
    /// Called as blocks are boxed (done = points boxed, total = points).
    ProgressFunction progress;
};

/// A spatial index that holds no point positions: it boxes blocks of consecutive points
/// (runs of at most block_size indices) and computes the positions of the blocks a query
/// reaches on the fly, through a PositionRange. For points whose index order follows the
/// surface (the colors of a layout: a face's colors are consecutive), memory is
/// proportional to the number of blocks, not of points: what paint needs at a billion
/// colors, where PointIndex's 36 bytes per point do not fit.
///
/// Structure: the blocks, sorted by the Morton code of their box centres (ties by block),
/// under an implicit binary tree of boxes (node n's children 2n and 2n + 1; leaves of at
/// most 4 blocks). build() computes every position once, to box the blocks.
///
/// Results: query() and any_within() find exactly the points that PointIndex::build over
/// the same positions finds (within_radius, the same distances), in increasing index
/// order; the index depends only on the positions and the options, never on the number
/// of threads. Positions do not change: an edit that moves colors builds a new index.
///
/// Memory: 40 bytes per block and 24 per tree node (about half a node per block); a
/// query holds the positions of the blocks it reaches. A Cache keeps them between the
/// queries of one stroke. Thread safety: const members may run concurrently (each
/// thread with its own Cache).
class BlockPointIndex {
  public:
    /// Computed block positions kept between queries (at most max_bytes of them; blocks
    /// beyond that are computed again when asked for).
    struct Cache {
        size_t max_bytes = size_t(256) << 20;
        size_t bytes = 0;
        std::unordered_map<uint64_t, std::vector<glm::vec3>> blocks;
    };

    /// Boxes points [0, count) whose positions `positions` gives. Throws
    /// Error(invalid_argument) naming the first point with a coordinate that is not
    /// finite, and for a block_size outside [16, 65536] or a break beyond count.
    static BlockPointIndex build(uint64_t count, PositionRange positions,
                                 const BlockPointIndexOptions& options = {});

    BlockPointIndex() = default;

    uint64_t size() const { return size_; }
    uint64_t blocks() const { return order_.size(); }
    uint32_t depth() const { return depth_; }
    /// Bytes held (blocks and tree; not the positions a query computes).
    size_t memory_bytes() const;
    /// What build() needs for `count` points at `block_size` (besides what `positions`
    /// itself holds): to check the memory before building.
    static size_t memory_estimate(uint64_t count, uint32_t block_size);

    /// Every point p with within_radius(p, centre, radius), into `out` (cleared first), in
    /// increasing index order, as PointIndex::query. With a cache, block positions are
    /// taken from it and the ones computed are kept in it.
    void query(const glm::vec3& centre, float radius, std::vector<PointHit>& out,
               Cache* cache = nullptr) const;
    /// True when at least one point lies within `radius` of `centre`.
    bool any_within(const glm::vec3& centre, float radius, Cache* cache = nullptr) const;

  private:
    struct Box {
        float lo[3], hi[3];
    };
    // The blocks whose boxes lie within sqrt(r2) of centre, increasing.
    void blocks_within(const glm::vec3& centre, double r2, std::vector<uint64_t>& out) const;
    uint64_t block_begin(uint64_t block) const { return begins_[block]; }
    uint64_t leaf_begin(uint64_t leaf) const;  // first entry of order_ in a leaf

    uint64_t size_ = 0;
    uint32_t depth_ = 0;
    PositionRange positions_;
    std::vector<uint64_t> begins_;  // first point of each block, and size_ last
    std::vector<Box> block_boxes_;  // per block
    std::vector<uint32_t> order_;   // blocks in Morton order
    std::vector<Box> boxes_;        // 2^(depth+1) tree nodes; [0] unused
};

}  // namespace meshcolors
