#pragma once
/// \file file_format.hpp
/// The .mcol binary file of mesh colors (specification: docs/file-format.md): versioned,
/// little-endian, CRC-32 checked, carrying the topology fingerprint of its cage.

#include <cstdint>
#include <string>
#include <vector>

#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/core/progress.hpp"

namespace meshcolors {

/// What a file's header says, readable without the cage.
struct MeshColorsFileInfo {
    uint32_t version = 0;
    uint64_t topology_fingerprint = 0;
    uint32_t num_vertices = 0;
    uint32_t num_edges = 0;
    uint32_t num_faces = 0;
    uint64_t num_colors = 0;
    uint32_t channels = 0;
    ColorType type = ColorType::f32;
    Positioning positioning = Positioning::quad;
    FaceDivision division = FaceDivision::natural;
};

/// Serialises to bytes (what write_mesh_colors writes).
std::vector<uint8_t> encode_mesh_colors(const MeshColors& colors);
/// Parses bytes; `name` is used in error messages. Throws Error(corrupt_file) for
/// truncated, corrupted or forged data (never allocating more than the data can hold),
/// and when the fingerprint or element counts differ from `topology`'s.
MeshColors decode_mesh_colors(const uint8_t* data, size_t size,
                              std::shared_ptr<const Topology> topology,
                              const std::string& name = "<memory>");
/// Header only (validated, checksum included).
MeshColorsFileInfo decode_mesh_colors_info(const uint8_t* data, size_t size,
                                           const std::string& name = "<memory>");

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320; equal to zlib's crc32) of
/// `size` bytes: the checksum of .mcol files and of other binary files of the project.
uint32_t crc32(const uint8_t* data, size_t size);
/// The whole contents of a file. Throws Error(io) naming `path` when it cannot be opened
/// or read.
std::vector<uint8_t> read_whole_file(const std::string& path);

/// Writes atomically (temporary file + rename). Throws Error(io). `progress` counts the
/// color bytes written (false cancels: Error(cancelled), no file left).
void write_mesh_colors(const std::string& path, const MeshColors& colors,
                       const ProgressFunction& progress = {});
/// Reads and checks against `topology`. Throws Error(io) or Error(corrupt_file), and
/// Error(unsupported) before allocating colors that cannot fit in the memory this process
/// may use (core/memory.hpp). `progress` counts the color bytes read.
MeshColors read_mesh_colors(const std::string& path, std::shared_ptr<const Topology> topology,
                            const ProgressFunction& progress = {});
MeshColorsFileInfo read_mesh_colors_info(const std::string& path);

}  // namespace meshcolors
