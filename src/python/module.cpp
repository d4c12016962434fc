// The Python module meshcolors._meshcolors (docs/python.md; docs/design.md section 18).
// The package meshcolors (python/meshcolors/__init__.py) re-exports it.

#include <tbb/global_control.h>

#include <memory>

#include "convert.hpp"
#include "surface.hpp"

namespace meshcolors::python {

NB_MODULE(_meshcolors, m) {
    m.doc() =
        "Mesh colors and mesh color textures for subdivision and polygon surfaces: the "
        "meshcolors C++ library for Python (numpy in and out). See docs/python.md.";
    m.attr("__version__") = MESHCOLORS_VERSION;
    register_errors(m);
    bind_cage(m);
    nb::class_<PyMeshColors> colors = bind_mesh_colors(m);
    bind_surface(m);
    bind_workflows(m);
    bind_edit(m, colors);
    bind_usd_support(m);  // private helpers of meshcolors.usd (usd_support.cpp)

    // How many threads the library's TBB loops may use in this process (a batch worker
    // that shares its machine's cores with other workers, a DCC host that keeps cores for
    // itself). Results do not depend on it: every loop is bit-identical for any count.
    m.def(
        "set_max_threads",
        [](int threads) {
            static std::unique_ptr<tbb::global_control> limit;
            if (threads < 0) throw nb::value_error("set_max_threads: threads must be >= 0");
            limit.reset();
            if (threads > 0)
                limit = std::make_unique<tbb::global_control>(
                    tbb::global_control::max_allowed_parallelism, size_t(threads));
        },
        nb::arg("threads"),
        "Limits the threads of the library's parallel loops in this process to `threads` "
        "(0: no limit, TBB's default of one per core). Results are the same for any count.");
    m.def(
        "max_threads",
        [] {
            return tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
        },
        "The number of threads the library's parallel loops may use now.");
}

}  // namespace meshcolors::python
