// What meshcolors.usd (python/meshcolors/usd.py, docs/usd.md) needs from the library and the
// rest of the module does not bind: a cage's topology fingerprint, mesh colors rebuilt from
// the arrays a USD layer stores (non-default edge resolutions included), and the check that
// mesh colors fit a scheme (divisions_agree, as the CLI's check_scheme_fits). Private names
// (_usd_*): the public API is meshcolors.usd.

#include <nanobind/stl/string.h>

#include <cstring>
#include <string>

#include "convert.hpp"
#include "meshcolors/subdiv/scheme.hpp"

namespace meshcolors::python {
namespace {

using namespace nb::literals;

FaceDivision division_argument(const std::string& name, const std::string& where) {
    if (name == "quads") return FaceDivision::quads;
    if (name == "natural") return FaceDivision::natural;
    throw nb::value_error((where + ": division '" + name + "' is not quads or natural").c_str());
}

// Mesh colors on `cage` with the given face and edge resolutions; colors: an (N, C) array of
// the layout's count (its dtype sets the color type), or None for zeros of `channels` and
// `dtype`. Errors name `where` (the USD file and prim).
PyMeshColors mesh_colors_from_arrays(const PyCage& cage, nb::handle face_resolutions,
                                     nb::handle edge_resolutions, const std::string& positioning,
                                     const std::string& division, nb::handle colors,
                                     const std::string& where, uint32_t channels,
                                     nb::handle dtype) {
    const auto& topology = cage.data->topology;
    const std::string limit = "resolutions lie in [1, " + std::to_string(kMaxResolution) + "]";
    const Array<uint32_t> faces =
        index_array(face_resolutions, "face resolutions", uint64_t(kMaxResolution) + 1, limit);
    const Array<uint32_t> edges =
        index_array(edge_resolutions, "edge resolutions", uint64_t(kMaxResolution) + 1, limit);
    check_shape(nb::cast(faces), "face resolutions", {int64_t(topology->num_faces())});
    check_shape(nb::cast(edges), "edge resolutions", {int64_t(topology->num_edges())});
    ColorLayout layout;
    try {
        layout = ColorLayout::build(topology, Span<const uint32_t>(faces.data(), faces.shape(0)),
                                    Span<const uint32_t>(edges.data(), edges.shape(0)),
                                    positioning_argument(positioning),
                                    division_argument(division, where));
    } catch (const Error& e) {
        throw nb::value_error((where + ": " + e.what()).c_str());
    }
    if (colors.is_none()) {
        return PyMeshColors{cage.data, MeshColors(std::move(layout), channels, color_type(dtype))};
    }
    nb::object array = nb::module_::import_("numpy").attr("ascontiguousarray")(colors);
    const ColorType type = color_type(array.attr("dtype"));
    const auto shape = nb::cast<nb::tuple>(array.attr("shape"));
    if (shape.size() != 2 || nb::cast<uint64_t>(shape[0]) != layout.num_colors()) {
        throw nb::value_error((where + ": the resolutions give " +
                               std::to_string(layout.num_colors()) + " colors, the colors array " +
                               "has shape " + nb::cast<std::string>(nb::str(shape)))
                                  .c_str());
    }
    const uint32_t C = nb::cast<uint32_t>(shape[1]);
    if (C < 1 || C > kMaxChannels) {
        throw nb::value_error((where + ": " + std::to_string(C) + " channels, outside [1, " +
                               std::to_string(kMaxChannels) + "]")
                                  .c_str());
    }
    MeshColors result(std::move(layout), C, type);
    // Copied straight from the array's buffer (contiguous above): no bytes object between.
    Py_buffer view;
    if (PyObject_GetBuffer(array.ptr(), &view, PyBUF_C_CONTIGUOUS) != 0) throw nb::python_error();
    ColorBuffer& buffer = result.colors();
    const size_t size = size_t(view.len);
    if (size == buffer.size_bytes()) std::memcpy(buffer.data(), view.buf, size);
    PyBuffer_Release(&view);
    if (size != buffer.size_bytes()) {
        throw nb::value_error((where + ": the colors hold " + std::to_string(size) +
                               " bytes, the layout needs " + std::to_string(buffer.size_bytes()))
                                  .c_str());
    }
    return PyMeshColors{cage.data, std::move(result)};
}

// Raises ValueError when mesh colors of `colors`' layout do not fit `scheme` ('catmark',
// 'loop', 'bilinear'; None: the cage's own polygons, natural division): their face division
// is not the scheme's and the two are not one lattice on this cage (divisions_agree: a cage
// with a triangle). The CLI's rule and wording (src/cli/shared_options.cpp,
// check_scheme_fits), with the fix in the package's terms.
void check_scheme_fits(const PyMeshColors& colors, nb::handle scheme_arg,
                       const std::string& where) {
    const std::optional<subdiv::Scheme> scheme = scheme_argument(scheme_arg, colors.cage->cage);
    const ColorLayout& layout = colors.colors.layout();
    const FaceDivision division = layout.division();
    const FaceDivision wanted = scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
    if (divisions_agree(layout.topology(), division, wanted)) return;
    const std::string name = scheme ? subdiv::to_string(*scheme) : "none";
    const std::string fits = division == FaceDivision::natural
                                 ? "scheme None (the cage's own polygons) or scheme 'loop' "
                                   "(triangle cages)"
                                 : "scheme 'catmark' or scheme 'bilinear'";
    throw nb::value_error((where + " divides faces as '" + to_string(division) + "' but the " +
                           (scheme ? name + " surface" : std::string("cage's own polygons")) +
                           " need" + (scheme ? "s" : "") + " '" + to_string(wanted) + "': use " +
                           fits + ", or make them again with scheme '" + name + "'")
                              .c_str());
}

}  // namespace

void bind_usd_support(nb::module_& m) {
    m.def(
        "_usd_fingerprint", [](const PyCage& cage) { return cage.data->topology->fingerprint(); },
        "cage"_a,
        "Topology::fingerprint() of the cage (meshcolors.usd stores it with mesh colors).");
    m.def("_usd_mesh_colors", &mesh_colors_from_arrays, "cage"_a, "face_resolutions"_a,
          "edge_resolutions"_a, "positioning"_a, "division"_a, "colors"_a = nb::none(),
          "where"_a = "", "channels"_a = 3, "dtype"_a = "f32",
          "MeshColors from a layout's arrays (ColorLayout::build with explicit edge "
          "resolutions) and the colors, copied bit for bit (meshcolors.usd.read_colors).");
    m.def("_usd_check_scheme_fits", &check_scheme_fits, "colors"_a, "scheme"_a.none(), "where"_a,
          "Raises ValueError naming `where` when the colors' face division does not fit "
          "`scheme` (None: the cage's polygons) on their cage, as `meshcolors export` "
          "refuses them (divisions_agree: natural and quads agree on a cage without "
          "triangles).");
}

}  // namespace meshcolors::python
