// libFuzzer target for the OBJ parser: any bytes must give a cage or a meshcolors::Error,
// never a crash, a hang or unbounded memory. A parsed cage also goes through
// Cage::topology(), which must reject what it cannot build, again only by Error.
//
// Seed corpus: tests/fuzz/corpus/obj/.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    meshcolors::Cage cage;
    // Warnings are bounded whatever the input: the first kMaxObjWarnings, then one count.
    size_t warnings = 0;
    meshcolors::io::CageReadOptions options;
    options.warn = [&warnings](const std::string&) { ++warnings; };
    try {
        cage = meshcolors::io::parse_obj(reinterpret_cast<const char*>(data), size, "fuzz.obj",
                                         options);
    } catch (const meshcolors::Error&) {
        if (warnings > meshcolors::io::kMaxObjWarnings) std::abort();
        return 0;
    }
    if (warnings > meshcolors::io::kMaxObjWarnings + 1) std::abort();
    if (cage.face_sizes.empty()) std::abort();  // a cage without faces is an error
    // What the parser promises for every cage it returns.
    size_t corners = 0;
    for (const uint32_t n : cage.face_sizes) {
        if (n < 3) std::abort();
        corners += n;
    }
    if (corners != cage.face_vertices.size()) std::abort();
    if (cage.has_uvs() && cage.uv_indices.size() != corners) std::abort();
    for (const uint32_t v : cage.face_vertices) {
        if (v >= cage.num_vertices()) std::abort();
    }
    for (const uint32_t t : cage.uv_indices) {
        if (t >= cage.uvs.size()) std::abort();
    }
    try {
        (void)cage.topology();
    } catch (const meshcolors::Error&) {
    }
    return 0;
}
