#pragma once
/// \file mipmap.hpp
/// Mip-maps of mesh colors, filtered on the mesh itself (docs/design.md section 7).
///
/// Level l+1 halves every face and edge resolution of level l (down to 1: vertex colors,
/// plus one centroid color per N-gon). A coarse color is the normalised weighted sum of
/// the fine colors around it, each weighted by the coarse level's own interpolation
/// weight of that color at the fine color's position (the transpose of interpolation), so
/// vertex and edge colors gather from every face around them and every distinct fine
/// color counts once. On the boundary, boundary edge colors gather only from boundary
/// colors (a 1D filter along the boundary) and boundary vertices keep their color (the
/// boundary may turn there), so a function linear on a flat, regularly divided cage stays
/// linear on every level. Constants stay constant on every cage.

#include <cstddef>
#include <memory>
#include <vector>

#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"

namespace meshcolors {

/// The next coarser level of `fine`. Throws invalid_argument naming the face or edge whose
/// resolution is not a power of two, or if every resolution is already 1.
MeshColors downsample(const MeshColors& fine);

/// The layout of downsample(colors on `fine`): every face and edge resolution halved, down
/// to 1 (no colors needed: e.g. an atlas's level sizes before its texels). No checks.
ColorLayout downsample_layout(const ColorLayout& fine);

/// Memory that downsample(fine) takes beyond `fine` and its result: the sums of the
/// coarse vertex and edge colors (C + 1 doubles each, about half the fine level's edge
/// colors; docs/design.md, "Ordered reductions").
uint64_t downsample_working_bytes(const MeshColors& fine);

/// What MipChain(base) holds at its peak beyond `base`: the coarser levels (a third of
/// its colors at most) and the working memory of the first downsample.
uint64_t mip_chain_bytes(const MeshColors& base);

/// Level 0 (a copy of `base`) and every coarser level down to resolution 1 everywhere.
std::vector<MeshColors> build_mip_chain(const MeshColors& base);

/// The levels of build_mip_chain without the copy of level 0: `base` itself is level 0
/// (shared, not copied), the coarser levels are owned. What a renderer holds beside
/// colors it has loaded already: a third of them more, not a third more and a copy (a
/// billion u8 RGB colors: 1.1 GB, not 4.3 GB). Level l is the same colors, byte for byte,
/// as build_mip_chain(*base)[l].
class MipChain {
  public:
    MipChain() = default;
    /// Every coarser level of `base` (down to resolution 1 everywhere; none if every
    /// resolution is 1 already). Checks its memory first (core/memory.hpp:
    /// mip_chain_bytes). `progress` counts the colors of the finer levels downsampled (of
    /// all that will be), after each level. Throws as downsample does: invalid_argument for
    /// a null `base` or a resolution that is not a power of two; Error(cancelled) when
    /// `progress` returns false.
    explicit MipChain(std::shared_ptr<const MeshColors> base,
                      const ProgressFunction& progress = {});

    /// Levels, level 0 included (0 for a default-constructed chain).
    size_t size() const { return base_ ? 1 + coarser_.size() : 0; }
    /// Level `level` (< size(); level 0 is *base()). No checks.
    const MeshColors& level(size_t level) const {
        return level == 0 ? *base_ : coarser_[level - 1];
    }
    const MeshColors& operator[](size_t l) const { return level(l); }
    const std::shared_ptr<const MeshColors>& base() const { return base_; }
    /// Bytes of the coarser levels' colors (what the chain adds to level 0).
    uint64_t coarser_bytes() const;

  private:
    std::shared_ptr<const MeshColors> base_;
    std::vector<MeshColors> coarser_;  // levels 1, 2, ...
};

}  // namespace meshcolors
