#pragma once
// Internal to the exchange layer: what the OBJ and glTF writers share (the level images,
// the level table, progress).

#include <cstdint>
#include <string>
#include <vector>

#include "meshcolors/exchange/export.hpp"
#include "meshcolors/io/image.hpp"

namespace meshcolors::exchange::detail {

/// Page `page` of level `level` of the atlas as an image (rows top-down, as image files
/// store them).
io::Image level_image(const atlas::MeshColorAtlas& atlas, uint32_t level, uint32_t page = 0);

/// File name of an image of `stem` at UDIM tile `page` when the atlas has several pages:
/// "<stem>.<1001 + page>.png"; "<stem>.png" for one page.
std::string tile_file_name(const std::string& stem, const atlas::MeshColorAtlas& atlas,
                           uint32_t page);

/// Levels to export: all of the atlas's, or 1.
uint32_t exported_levels(const atlas::MeshColorAtlas& atlas, const ExportOptions& options);

/// Reports `done` of `total` steps; throws Error(cancelled) when the callback says stop.
void report(const ExportOptions& options, uint64_t done, uint64_t total);

/// Throws Error(invalid_argument) when `colors` are not on `cage` (vertex and face counts)
/// or `atlas` was not packed from them (face count).
void check_inputs(const Cage& cage, const MeshColors& colors, const atlas::MeshColorAtlas& atlas);

}  // namespace meshcolors::exchange::detail
