#include "meshcolors/core/point_index.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "meshcolors/core/error.hpp"
#include "parallel.hpp"

namespace meshcolors {
namespace {

constexpr uint64_t kGrain = 1 << 16;  // points per parallel chunk
constexpr float kInf = std::numeric_limits<float>::infinity();

bool finite(const glm::vec3& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}

/// Index of the first non-finite position, or kNoPoint (the same for any thread count).
uint64_t first_non_finite(Span<const glm::vec3> positions, uint32_t threads) {
    std::atomic<uint64_t> first{kNoPoint};
    detail::parallel_chunks(positions.size(), kGrain, threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t i = b; i < e; ++i) {
            if (finite(positions[i])) continue;
            uint64_t seen = first.load();
            while (i < seen && !first.compare_exchange_weak(seen, i)) {
            }
            return;
        }
    });
    return first.load();
}

[[noreturn]] void throw_non_finite(const char* what, uint64_t i, const glm::vec3& p) {
    throw Error(ErrorCode::invalid_argument, std::string(what) + ": point " + std::to_string(i) +
                                                 " is not finite (" + std::to_string(p.x) + ", " +
                                                 std::to_string(p.y) + ", " + std::to_string(p.z) +
                                                 ")");
}

/// floor(k * n / 2^d): the first record of node k of level d (exact in 64 bits, since
/// k <= 2^d <= 2 n and n < 2^32).
uint64_t level_begin(uint64_t n, uint32_t d, uint64_t k) { return (k * n) >> d; }

}  // namespace

uint64_t PointIndex::leaf_begin(uint64_t leaf) const {
    return level_begin(records_.size(), depth_, leaf);
}

uint64_t PointIndex::leaf_of(uint64_t record) const {
    // The largest leaf k with floor(k n / 2^D) <= record: k n < (record + 1) 2^D.
    const uint64_t n = records_.size();
    const uint64_t k = (((record + 1) << depth_) + n - 1) / n - 1;
    return k;
}

size_t PointIndex::memory_bytes() const {
    return records_.capacity() * sizeof(Record) + boxes_.capacity() * sizeof(Box) +
           extra_.capacity() * sizeof(Record) + slots_.capacity() * sizeof(uint32_t);
}

PointIndex PointIndex::build(Span<const glm::vec3> positions, const PointIndexOptions& options) {
    if (options.leaf_size < 2 || options.leaf_size > 1024) {
        throw Error(ErrorCode::invalid_argument, "point index: leaf size " +
                                                     std::to_string(options.leaf_size) +
                                                     " is outside [2, 1024]");
    }
    if (positions.size() > kMaxIndexPoints) {
        throw Error(ErrorCode::unsupported, "point index: " + std::to_string(positions.size()) +
                                                " points are more than " +
                                                std::to_string(kMaxIndexPoints));
    }
    const uint64_t bad = first_non_finite(positions, options.threads);
    if (bad != kNoPoint) throw_non_finite("point index", bad, positions[bad]);

    PointIndex index;
    index.size_ = positions.size();
    index.tree_live_ = positions.size();
    index.leaf_size_ = options.leaf_size;
    index.threads_ = options.threads;
    index.records_.resize(positions.size());
    Record* records = index.records_.data();
    detail::parallel_chunks(positions.size(), kGrain, options.threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t i = b; i < e; ++i) {
            const glm::vec3& p = positions[i];
            records[i] = {p.x, p.y, p.z, uint32_t(i)};
        }
    });
    index.build_tree(options);
    index.set_slots(options.threads);
    return index;
}

void PointIndex::build_tree(const PointIndexOptions& options) {
    const uint64_t n = records_.size();
    depth_ = 0;
    while (((n + (uint64_t(1) << depth_) - 1) >> depth_) > leaf_size_) ++depth_;
    const Box empty{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    boxes_.assign(size_t(2) << depth_, empty);

    const uint32_t levels = depth_ + 1;
    for (uint32_t d = 0; d < depth_; ++d) {
        const uint64_t nodes = uint64_t(1) << d;
        detail::parallel_chunks(nodes, 1, options.threads, [&](uint64_t b, uint64_t e) {
            for (uint64_t k = b; k < e; ++k) {
                const uint64_t first = level_begin(n, d, k);
                const uint64_t last = level_begin(n, d, k + 1);
                const Box box = box_of(first, last);
                boxes_[nodes + k] = box;
                int axis = 0;
                for (int a = 1; a < 3; ++a) {
                    if (box.hi[a] - box.lo[a] > box.hi[axis] - box.lo[axis]) axis = a;
                }
                // A strict total order (coordinate, then index): the two halves are the same
                // sets whatever the algorithm, and nth_element's arrangement of them depends
                // only on this node's input, so the tree is the same for any thread count.
                auto less = [axis](const Record& x, const Record& y) {
                    const float px = axis == 0 ? x.x : axis == 1 ? x.y : x.z;
                    const float py = axis == 0 ? y.x : axis == 1 ? y.y : y.z;
                    return px < py || (px == py && x.id < y.id);
                };
                const uint64_t mid = level_begin(n, d + 1, 2 * k + 1);
                std::nth_element(records_.begin() + first, records_.begin() + mid,
                                 records_.begin() + last, less);
            }
        });
        if (options.progress && !options.progress(d + 1, levels)) {
            throw Error(ErrorCode::cancelled, "point index: cancelled");
        }
    }
    const uint64_t leaves = uint64_t(1) << depth_;
    detail::parallel_chunks(leaves, 256, options.threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t k = b; k < e; ++k) {
            refit_leaf(k);
        }
    });
    if (options.progress && !options.progress(levels, levels)) {
        throw Error(ErrorCode::cancelled, "point index: cancelled");
    }
}

void PointIndex::set_slots(uint32_t threads) {
    slots_.assign(size_, 0);
    uint32_t* slots = slots_.data();
    const Record* records = records_.data();
    detail::parallel_chunks(records_.size(), kGrain, threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t r = b; r < e; ++r) {
            if (records[r].id != kDead) slots[records[r].id] = uint32_t(r);
        }
    });
    for (size_t k = 0; k < extra_.size(); ++k) {
        slots_[extra_[k].id] = uint32_t(records_.size() + k);
    }
}

PointIndex::Box PointIndex::box_of(uint64_t first, uint64_t last) const {
    Box box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};  // empty: every distance infinite
    for (uint64_t r = first; r < last; ++r) {
        const Record& rec = records_[r];
        if (rec.id == kDead) continue;
        const float p[3] = {rec.x, rec.y, rec.z};
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::min(box.lo[a], p[a]);
            box.hi[a] = std::max(box.hi[a], p[a]);
        }
    }
    return box;
}

void PointIndex::refit_leaf(uint64_t leaf) {
    boxes_[(uint64_t(1) << depth_) + leaf] = box_of(leaf_begin(leaf), leaf_begin(leaf + 1));
}

namespace {

void unite(const float* alo, const float* ahi, const float* blo, const float* bhi, float* lo,
           float* hi) {
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(alo[a], blo[a]);
        hi[a] = std::max(ahi[a], bhi[a]);
    }
}

}  // namespace

void PointIndex::refit_all(uint32_t threads) {
    const uint64_t leaves = uint64_t(1) << depth_;
    detail::parallel_chunks(leaves, 256, threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t k = b; k < e; ++k) refit_leaf(k);
    });
    for (uint32_t d = depth_; d-- > 0;) {
        const uint64_t nodes = uint64_t(1) << d;
        detail::parallel_chunks(nodes, 1024, threads, [&](uint64_t b, uint64_t e) {
            for (uint64_t k = b; k < e; ++k) {
                Box& box = boxes_[nodes + k];
                const Box& l = boxes_[2 * (nodes + k)];
                const Box& r = boxes_[2 * (nodes + k) + 1];
                unite(l.lo, l.hi, r.lo, r.hi, box.lo, box.hi);
            }
        });
    }
}

void PointIndex::refit_paths(std::vector<uint64_t> leaves) {
    std::sort(leaves.begin(), leaves.end());
    leaves.erase(std::unique(leaves.begin(), leaves.end()), leaves.end());
    std::vector<uint64_t> nodes;
    nodes.reserve(leaves.size());
    for (uint64_t leaf : leaves) {
        refit_leaf(leaf);
        nodes.push_back((uint64_t(1) << depth_) + leaf);
    }
    while (!nodes.empty() && nodes[0] > 1) {
        for (uint64_t& node : nodes) node /= 2;
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        for (uint64_t node : nodes) {
            const Box& l = boxes_[2 * node];
            const Box& r = boxes_[2 * node + 1];
            unite(l.lo, l.hi, r.lo, r.hi, boxes_[node].lo, boxes_[node].hi);
        }
    }
}

namespace {

/// Squared distance from c to the box, in double; infinite for an empty box. Never more
/// than distance_squared(p, c) for a point p in the box (rounding is monotonic), so the
/// pruning loses no point that within_radius accepts.
double box_distance_squared(const float* lo, const float* hi, const glm::vec3& c) {
    const double p[3] = {c.x, c.y, c.z};
    double sum = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double below = double(lo[a]) - p[a];
        const double above = p[a] - double(hi[a]);
        const double d = std::max(0.0, std::max(below, above));
        sum += d * d;
    }
    return sum;
}

}  // namespace

template <typename Visit>
bool PointIndex::visit_within(const glm::vec3& centre, double r2, const Visit& visit) const {
    auto test = [&](const Record& rec) {
        if (rec.id == kDead) return false;
        const double d2 = distance_squared(glm::vec3(rec.x, rec.y, rec.z), centre);
        return d2 <= r2 && visit(rec.id, d2);
    };
    for (const Record& rec : extra_) {
        if (test(rec)) return true;
    }
    if (records_.empty()) return false;
    const uint64_t first_leaf = uint64_t(1) << depth_;
    uint64_t stack[80];  // depth_ < 64, and a descent holds at most one sibling per level
    int top = 0;
    stack[top++] = 1;
    while (top > 0) {
        const uint64_t node = stack[--top];
        const Box& box = boxes_[node];
        if (box_distance_squared(box.lo, box.hi, centre) > r2) continue;
        if (node >= first_leaf) {
            const uint64_t leaf = node - first_leaf;
            for (uint64_t r = leaf_begin(leaf), end = leaf_begin(leaf + 1); r < end; ++r) {
                if (test(records_[r])) return true;
            }
        } else {
            stack[top++] = 2 * node + 1;
            stack[top++] = 2 * node;
        }
    }
    return false;
}

void PointIndex::query(const glm::vec3& centre, float radius, std::vector<PointHit>& out) const {
    out.clear();
    if (!(radius >= 0.0f) || !finite(centre)) return;
    visit_within(centre, double(radius) * double(radius), [&](uint32_t id, double d2) {
        out.push_back({id, std::sqrt(d2)});
        return false;
    });
    std::sort(out.begin(), out.end(),
              [](const PointHit& a, const PointHit& b) { return a.index < b.index; });
}

std::vector<PointHit> PointIndex::query(const glm::vec3& centre, float radius) const {
    std::vector<PointHit> out;
    query(centre, radius, out);
    return out;
}

bool PointIndex::any_within(const glm::vec3& centre, float radius) const {
    if (!(radius >= 0.0f) || !finite(centre)) return false;
    return visit_within(centre, double(radius) * double(radius),
                        [](uint32_t, double) { return true; });
}

glm::vec3 PointIndex::position(uint64_t i) const {
    if (i >= size_) {
        throw Error(ErrorCode::invalid_argument, "point index: point " + std::to_string(i) +
                                                     " is out of range (" + std::to_string(size_) +
                                                     " points)");
    }
    const uint64_t slot = slots_[i];
    const Record& rec = slot < records_.size() ? records_[slot] : extra_[slot - records_.size()];
    return {rec.x, rec.y, rec.z};
}

void PointIndex::move(Span<const uint64_t> indices, Span<const glm::vec3> positions) {
    if (indices.size() != positions.size()) {
        throw Error(ErrorCode::invalid_argument,
                    "point index: move got " + std::to_string(indices.size()) + " indices and " +
                        std::to_string(positions.size()) + " positions");
    }
    for (size_t k = 0; k < indices.size(); ++k) {
        if (indices[k] >= size_) {
            throw Error(ErrorCode::invalid_argument,
                        "point index: move: point " + std::to_string(indices[k]) +
                            " is out of range (" + std::to_string(size_) + " points)");
        }
        if (!finite(positions[k])) throw_non_finite("point index: move", indices[k], positions[k]);
    }
    std::vector<uint64_t> leaves;
    leaves.reserve(indices.size());
    for (size_t k = 0; k < indices.size(); ++k) {
        const uint64_t slot = slots_[indices[k]];
        Record& rec = slot < records_.size() ? records_[slot] : extra_[slot - records_.size()];
        rec.x = positions[k].x;
        rec.y = positions[k].y;
        rec.z = positions[k].z;
        if (slot < records_.size()) leaves.push_back(leaf_of(slot));
    }
    refit_paths(std::move(leaves));
}

void PointIndex::remap(Span<const uint64_t> new_of_old, Span<const glm::vec3> positions) {
    if (new_of_old.size() != size_) {
        throw Error(ErrorCode::invalid_argument,
                    "point index: remap: the map has " + std::to_string(new_of_old.size()) +
                        " entries for " + std::to_string(size_) + " points");
    }
    const uint64_t m = positions.size();
    if (m > kMaxIndexPoints) {
        throw Error(ErrorCode::unsupported, "point index: " + std::to_string(m) +
                                                " points are more than " +
                                                std::to_string(kMaxIndexPoints));
    }
    std::vector<uint8_t> seen(m, 0);
    for (uint64_t i = 0; i < new_of_old.size(); ++i) {
        const uint64_t j = new_of_old[i];
        if (j == kNoPoint) continue;
        if (j >= m) {
            throw Error(ErrorCode::invalid_argument, "point index: remap: old point " +
                                                         std::to_string(i) + " maps to " +
                                                         std::to_string(j) + ", out of range (" +
                                                         std::to_string(m) + " new points)");
        }
        if (seen[j]) {
            throw Error(ErrorCode::invalid_argument, "point index: remap: new point " +
                                                         std::to_string(j) +
                                                         " is the image of two old points");
        }
        seen[j] = 1;
    }
    const uint64_t bad = first_non_finite(positions, threads_);
    if (bad != kNoPoint) throw_non_finite("point index: remap", bad, positions[bad]);

    // Renumber and move the tree's points; count the survivors.
    std::atomic<uint64_t> live{0};
    Record* records = records_.data();
    detail::parallel_chunks(records_.size(), kGrain, threads_, [&](uint64_t b, uint64_t e) {
        uint64_t count = 0;
        for (uint64_t r = b; r < e; ++r) {
            Record& rec = records[r];
            if (rec.id == kDead) continue;
            const uint64_t j = new_of_old[rec.id];
            if (j == kNoPoint) {
                rec.id = kDead;
                continue;
            }
            rec = {positions[j].x, positions[j].y, positions[j].z, uint32_t(j)};
            ++count;
        }
        live += count;
    });
    tree_live_ = live.load();
    std::vector<Record> extra;
    for (const Record& rec : extra_) {
        const uint64_t j = new_of_old[rec.id];
        if (j != kNoPoint)
            extra.push_back({positions[j].x, positions[j].y, positions[j].z, uint32_t(j)});
    }
    for (uint64_t j = 0; j < m; ++j) {
        if (!seen[j])
            extra.push_back({positions[j].x, positions[j].y, positions[j].z, uint32_t(j)});
    }
    std::sort(extra.begin(), extra.end(),
              [](const Record& a, const Record& b) { return a.id < b.id; });
    extra_ = std::move(extra);
    size_ = m;

    const bool too_many_pending = extra_.size() > std::max<uint64_t>(4096, m / 16);
    const bool too_many_dead = tree_live_ < records_.size() / 2;
    if (too_many_pending || too_many_dead || records_.size() + extra_.size() > kMaxIndexPoints) {
        PointIndexOptions options;
        options.leaf_size = leaf_size_;
        options.threads = threads_;
        *this = build(positions, options);
        return;
    }
    refit_all(threads_);
    set_slots(threads_);
}

}  // namespace meshcolors

// ---- BlockPointIndex -------------------------------------------------------------------

namespace meshcolors {
namespace {

constexpr uint64_t kBlocksPerLeaf = 4;
constexpr uint64_t kBlocksPerChunk = 64;     // blocks per parallel chunk of build()
constexpr uint64_t kParallelPoints = 16384;  // a query computes fewer positions serially

/// Spreads the low 21 bits of x to every third bit.
uint64_t spread3(uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
}

}  // namespace

uint64_t BlockPointIndex::leaf_begin(uint64_t leaf) const {
    return level_begin(order_.size(), depth_, leaf);
}

size_t BlockPointIndex::memory_bytes() const {
    return begins_.capacity() * sizeof(uint64_t) + block_boxes_.capacity() * sizeof(Box) +
           order_.capacity() * sizeof(uint32_t) + boxes_.capacity() * sizeof(Box);
}

size_t BlockPointIndex::memory_estimate(uint64_t count, uint32_t block_size) {
    const uint64_t blocks = count / std::max<uint32_t>(block_size, 1) + 4;
    // begins, boxes, order, Morton keys while sorting, tree nodes (<= blocks / 2 leaves).
    return size_t(blocks * (8 + 24 + 4 + 16) + blocks * 24 + 4096);
}

BlockPointIndex BlockPointIndex::build(uint64_t count, PositionRange positions,
                                       const BlockPointIndexOptions& options) {
    if (options.block_size < 16 || options.block_size > 65536) {
        throw Error(ErrorCode::invalid_argument, "block point index: block size " +
                                                     std::to_string(options.block_size) +
                                                     " is outside [16, 65536]");
    }
    if (!positions) {
        throw Error(ErrorCode::invalid_argument, "block point index: no position function");
    }
    for (uint64_t b : options.breaks) {
        if (b > count) {
            throw Error(ErrorCode::invalid_argument, "block point index: break " +
                                                         std::to_string(b) + " is beyond its " +
                                                         std::to_string(count) + " points");
        }
    }
    BlockPointIndex index;
    index.size_ = count;
    index.positions_ = std::move(positions);
    // Block starts: every block_size points from each break (and from 0).
    std::vector<uint64_t> breaks = options.breaks;
    breaks.push_back(0);
    breaks.push_back(count);
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
    for (size_t k = 0; k + 1 < breaks.size(); ++k) {
        for (uint64_t b = breaks[k]; b < breaks[k + 1]; b += options.block_size)
            index.begins_.push_back(b);
    }
    const uint64_t blocks = index.begins_.size();
    if (blocks > 0xffffffffu) {
        throw Error(ErrorCode::unsupported, "block point index: " + std::to_string(blocks) +
                                                " blocks are too many; use larger blocks");
    }
    index.begins_.push_back(count);
    index.block_boxes_.resize(blocks);

    // Box every block; the first non-finite point (lowest index) is reported.
    std::atomic<uint64_t> bad{kNoPoint};
    std::vector<glm::vec3> bad_position(1);
    std::mutex bad_mutex;
    std::atomic<uint64_t> boxed{0};
    std::atomic<bool> cancelled{false};
    const ProgressFunction& progress = options.progress;
    std::mutex progress_mutex;
    detail::parallel_chunks(blocks, kBlocksPerChunk, options.threads, [&](uint64_t b, uint64_t e) {
        if (cancelled.load()) return;
        std::vector<glm::vec3> p;
        for (uint64_t k = b; k < e; ++k) {
            const uint64_t first = index.begins_[k], last = index.begins_[k + 1];
            p.resize(last - first);
            index.positions_(first, last, p.data());
            Box box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
            for (uint64_t i = 0; i < p.size(); ++i) {
                if (!finite(p[i])) {
                    std::lock_guard<std::mutex> lock(bad_mutex);
                    if (first + i < bad.load()) {
                        bad.store(first + i);
                        bad_position[0] = p[i];
                    }
                    break;
                }
                for (int a = 0; a < 3; ++a) {
                    box.lo[a] = std::min(box.lo[a], p[i][a]);
                    box.hi[a] = std::max(box.hi[a], p[i][a]);
                }
            }
            index.block_boxes_[k] = box;
        }
        const uint64_t done = boxed.fetch_add(index.begins_[e] - index.begins_[b]) +
                              (index.begins_[e] - index.begins_[b]);
        if (progress) {
            std::lock_guard<std::mutex> lock(progress_mutex);
            if (!cancelled.load() && !progress(done, count)) cancelled.store(true);
        }
    });
    if (cancelled.load()) throw Error(ErrorCode::cancelled, "block point index: cancelled");
    if (bad.load() != kNoPoint) throw_non_finite("block point index", bad.load(), bad_position[0]);

    // Morton order of the box centres over the bounds of all boxes.
    Box all{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}};
    for (const Box& box : index.block_boxes_) {
        for (int a = 0; a < 3; ++a) {
            all.lo[a] = std::min(all.lo[a], box.lo[a]);
            all.hi[a] = std::max(all.hi[a], box.hi[a]);
        }
    }
    std::vector<std::pair<uint64_t, uint32_t>> keys(blocks);
    detail::parallel_chunks(blocks, kGrain, options.threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t k = b; k < e; ++k) {
            const Box& box = index.block_boxes_[k];
            uint64_t code = 0;
            for (int a = 0; a < 3; ++a) {
                const double extent = double(all.hi[a]) - double(all.lo[a]);
                const double centre = 0.5 * (double(box.lo[a]) + double(box.hi[a]));
                const double t = extent > 0.0 ? (centre - double(all.lo[a])) / extent : 0.0;
                const uint64_t q = uint64_t(std::min(std::max(t, 0.0), 1.0) * 2097151.0);
                code |= spread3(q) << a;
            }
            keys[k] = {code, uint32_t(k)};
        }
    });
    std::sort(keys.begin(), keys.end());
    index.order_.resize(blocks);
    for (uint64_t k = 0; k < blocks; ++k) index.order_[k] = keys[k].second;
    std::vector<std::pair<uint64_t, uint32_t>>().swap(keys);

    // The tree: leaves of at most kBlocksPerLeaf blocks, each node the union of its children.
    while ((uint64_t(1) << index.depth_) * kBlocksPerLeaf < blocks) ++index.depth_;
    const uint64_t leaves = uint64_t(1) << index.depth_;
    index.boxes_.assign(2 * leaves, Box{{kInf, kInf, kInf}, {-kInf, -kInf, -kInf}});
    detail::parallel_chunks(leaves, 1024, options.threads, [&](uint64_t b, uint64_t e) {
        for (uint64_t leaf = b; leaf < e; ++leaf) {
            Box& box = index.boxes_[leaves + leaf];
            for (uint64_t r = index.leaf_begin(leaf), end = index.leaf_begin(leaf + 1); r < end;
                 ++r) {
                const Box& block = index.block_boxes_[index.order_[r]];
                for (int a = 0; a < 3; ++a) {
                    box.lo[a] = std::min(box.lo[a], block.lo[a]);
                    box.hi[a] = std::max(box.hi[a], block.hi[a]);
                }
            }
        }
    });
    for (uint64_t node = leaves - 1; node >= 1; --node) {
        Box& box = index.boxes_[node];
        for (int a = 0; a < 3; ++a) {
            box.lo[a] = std::min(index.boxes_[2 * node].lo[a], index.boxes_[2 * node + 1].lo[a]);
            box.hi[a] = std::max(index.boxes_[2 * node].hi[a], index.boxes_[2 * node + 1].hi[a]);
        }
    }
    return index;
}

void BlockPointIndex::blocks_within(const glm::vec3& centre, double r2,
                                    std::vector<uint64_t>& out) const {
    out.clear();
    if (order_.empty()) return;
    const uint64_t first_leaf = uint64_t(1) << depth_;
    std::vector<uint64_t> stack{1};
    while (!stack.empty()) {
        const uint64_t node = stack.back();
        stack.pop_back();
        const Box& box = boxes_[node];
        if (box_distance_squared(box.lo, box.hi, centre) > r2) continue;
        if (node < first_leaf) {
            stack.push_back(2 * node + 1);
            stack.push_back(2 * node);
            continue;
        }
        const uint64_t leaf = node - first_leaf;
        for (uint64_t r = leaf_begin(leaf), end = leaf_begin(leaf + 1); r < end; ++r) {
            const Box& block = block_boxes_[order_[r]];
            if (box_distance_squared(block.lo, block.hi, centre) <= r2) out.push_back(order_[r]);
        }
    }
    std::sort(out.begin(), out.end());
}

void BlockPointIndex::query(const glm::vec3& centre, float radius, std::vector<PointHit>& out,
                            Cache* cache) const {
    out.clear();
    if (!(radius >= 0.0f) || !finite(centre)) return;
    const double r2 = double(radius) * double(radius);
    std::vector<uint64_t> found;
    blocks_within(centre, r2, found);
    // Positions of the blocks not in the cache (in parallel when there are many), into one
    // buffer; then every block's points tested in block order: increasing indices, and the
    // same hits for any thread count.
    std::vector<const glm::vec3*> held(found.size(), nullptr);
    std::vector<uint64_t> offset(found.size() + 1, 0);
    for (size_t k = 0; k < found.size(); ++k) {
        if (cache) {
            const auto it = cache->blocks.find(found[k]);
            if (it != cache->blocks.end()) held[k] = it->second.data();
        }
        const uint64_t n = held[k] ? 0 : block_begin(found[k] + 1) - block_begin(found[k]);
        offset[k + 1] = offset[k] + n;
    }
    std::vector<glm::vec3> computed(offset.back());
    auto compute = [&](uint64_t b, uint64_t e) {
        for (uint64_t k = b; k < e; ++k) {
            if (held[k]) continue;
            positions_(block_begin(found[k]), block_begin(found[k] + 1),
                       computed.data() + offset[k]);
        }
    };
    if (offset.back() >= kParallelPoints) {
        detail::parallel_chunks(found.size(), 4, 0, compute);
    } else {
        compute(0, found.size());
    }
    for (size_t k = 0; k < found.size(); ++k) {
        const glm::vec3* p = held[k] ? held[k] : computed.data() + offset[k];
        const uint64_t first = block_begin(found[k]), count = block_begin(found[k] + 1) - first;
        for (uint64_t i = 0; i < count; ++i) {
            const double d2 = distance_squared(p[i], centre);
            if (d2 <= r2) out.push_back({first + i, std::sqrt(d2)});
        }
    }
    if (!cache) return;
    for (size_t k = 0; k < found.size(); ++k) {
        if (held[k]) continue;
        const size_t bytes = (offset[k + 1] - offset[k]) * sizeof(glm::vec3);
        if (cache->bytes + bytes > cache->max_bytes) break;
        cache->bytes += bytes;
        cache->blocks.emplace(found[k], std::vector<glm::vec3>(computed.data() + offset[k],
                                                               computed.data() + offset[k + 1]));
    }
}

bool BlockPointIndex::any_within(const glm::vec3& centre, float radius, Cache* cache) const {
    std::vector<PointHit> hits;
    query(centre, radius, hits, cache);
    return !hits.empty();
}

}  // namespace meshcolors
