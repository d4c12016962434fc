// meshcolors.MeshColors and meshcolors.Layout: mesh colors on a cage (core/mesh_colors.hpp,
// core/layout.hpp), their colors as a zero-copy numpy view, the .mcol file, evaluation.

#include <nanobind/stl/filesystem.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <chrono>
#include <filesystem>

#include "convert.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"
#include "surface.hpp"

namespace meshcolors::python {
namespace {

using namespace nb::literals;

const char* positioning_name(Positioning p) {
    return p == Positioning::triangle_pair ? "triangle-pair" : "quad";
}

/// The Python `Layout`: a copy of the color layout (cheap: it shares the topology).
struct PyLayout {
    ColorLayout layout;
};

Filter filter_argument(const std::string& name) {
    if (name == "linear") return Filter::linear;
    if (name == "nearest") return Filter::nearest;
    throw nb::value_error(("filter: '" + name + "' is not 'linear' or 'nearest'").c_str());
}

nb::ndarray<nb::numpy, float> evaluate(const PyMeshColors& self, nb::handle face, nb::handle u,
                                       nb::handle v, nb::handle sub, const std::string& filter) {
    const Filter f = filter_argument(filter);
    const ColorLayout& layout = self.colors.layout();
    const FacePointArrays arrays(layout.topology().num_faces(), face, u, v, sub);
    const size_t n = arrays.size();
    const uint32_t channels = self.colors.channels();
    auto out = new_array<float>({n, channels}, false);
    {
        // Batches of up to kBatch points, each one meshcolors::evaluate call in the default
        // BatchOrder::automatic, as the C++ call on the same points (the same bytes whatever
        // the order). kBatch is the chunk BatchOrder::by_face
        // groups at a time: the packed copy stays 16 MiB at most, the output array is the
        // only allocation of the call's size.
        nb::gil_scoped_release release;
        constexpr size_t kBatch = size_t(1) << 20;
        std::vector<FacePoint> batch(std::min(n, kBatch));
        for (size_t begin = 0; begin < n; begin += kBatch) {
            const size_t count = std::min(kBatch, n - begin);
            arrays.pack(begin, count, batch.data());
            try {
                meshcolors::evaluate(self.colors, Span<const FacePoint>(batch.data(), count), f,
                                     out.data() + begin * channels);
            } catch (const Error&) {
                // The same check again, naming the point by its index in the whole call.
                for (size_t i = 0; i < count; ++i) validate_point(layout, batch[i], begin + i);
                throw;
            }
        }
    }
    return out;
}

PyMeshColors new_colors(const PyCage& cage, nb::handle resolution, nb::handle fill_with,
                        nb::handle scheme_arg, uint32_t channels, nb::handle dtype,
                        const std::string& positioning_text) {
    const ColorType type = color_type(dtype);
    const Positioning positioning = positioning_argument(positioning_text);
    const std::optional<subdiv::Scheme> scheme = scheme_argument(scheme_arg, cage.cage());
    if (channels < 1 || channels > kMaxChannels) {
        throw nb::value_error(("channels: " + std::to_string(channels) + " is outside [1, " +
                               std::to_string(kMaxChannels) + "]")
                                  .c_str());
    }
    const FaceDivision division = scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
    const auto& topology = cage.data->topology;
    ColorLayout layout;
    if (nb::isinstance<nb::int_>(resolution)) {
        layout =
            ColorLayout::uniform(topology, resolution_argument(resolution), positioning, division);
    } else {
        const Array<uint32_t> r =
            index_array(resolution, "resolution", uint64_t(kMaxResolution) + 1,
                        "resolutions lie in [1, " + std::to_string(kMaxResolution) + "]");
        check_shape(nb::cast(r), "resolution", {int64_t(topology->num_faces())});
        layout = ColorLayout::build(topology, Span<const uint32_t>(r.data(), r.shape(0)), {},
                                    positioning, division);
    }
    PyMeshColors result{cage.data, MeshColors(std::move(layout), channels, type)};
    if (fill_with.is_none()) return result;

    // Where each color sits in 3D: on the limit surface with a scheme, else on the cage.
    std::optional<subdiv::LimitSurface> surface;
    auto build_surface = [&] {
        if (!scheme) return;
        subdiv::SurfaceOptions options;
        options.scheme = *scheme;
        options.topology = cage.data->options;
        surface.emplace(subdiv::LimitSurface::build(cage.cage(), options));
    };
    if (nb::isinstance<nb::str>(fill_with)) {
        // As `meshcolors new`: positions computed and consumed chunk by chunk, in place (no
        // array of 12 bytes per color), the same bytes as filling from all positions.
        const FillFunction function =
            builtin_fill(nb::cast<std::string>(fill_with), cage.cage(), channels);
        nb::gil_scoped_release release;
        build_surface();
        if (surface)
            surface->fill(result.colors, function);
        else
            fill_on_cage(result.colors, cage.cage(), function);
        return result;
    }
    std::vector<glm::vec3> positions;
    {
        nb::gil_scoped_release release;
        build_surface();
        positions = surface ? surface->color_positions(result.colors.layout())
                            : color_positions(cage.cage(), result.colors.layout());
    }
    if (!PyCallable_Check(fill_with.ptr())) {
        throw nb::type_error(
            "fill: expected a built-in fill's name, a callable "
            "fill(positions) -> (N, channels) array, or None");
    }
    // A Python function of all positions at once: (N, 3) float32 in, (N, channels) out.
    auto p = new_array<float>({positions.size(), 3});
    std::copy_n(reinterpret_cast<const float*>(positions.data()), 3 * positions.size(), p.data());
    nb::object values = nb::borrow(fill_with)(nb::cast(p));
    const Array<float> v = float_array(values, "fill(positions)");
    check_shape(nb::cast(v), "fill(positions)", {int64_t(positions.size()), int64_t(channels)});
    for (uint64_t i = 0; i < positions.size(); ++i) {
        result.colors.colors().set_color(i, v.data() + i * channels);
    }
    return result;
}

nb::object colors_view(nb::handle self) {
    PyMeshColors& mc = nb::cast<PyMeshColors&>(self);
    ColorBuffer& buf = mc.colors.colors();
    const size_t shape[2] = {size_t(buf.count()), buf.channels()};
    nb::dlpack::dtype dtype;
    switch (buf.type()) {
        case ColorType::u8:
            dtype = nb::dtype<uint8_t>();
            break;
        case ColorType::f16:
            dtype = {uint8_t(nb::dlpack::dtype_code::Float), 16, 1};
            break;
        default:
            dtype = nb::dtype<float>();
            break;
    }
    return nb::cast(nb::ndarray<nb::numpy>(buf.data(), 2, shape, self, nullptr, dtype));
}

template <typename T>
nb::ndarray<nb::numpy, const T> read_only(nb::handle owner, const std::vector<T>& v) {
    return view<const T>(v.data(), {v.size()}, owner);
}

/// A read-only numpy array owning `v` (for values the layout computes, not stores).
/// (An object, so that a property's reference_internal policy does not apply to it.)
template <typename T>
nb::object read_only(std::vector<T>&& v) {
    auto* held = new std::vector<T>(std::move(v));
    nb::capsule owner(held, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
    nb::object array = nb::cast(
        nb::ndarray<nb::numpy, const T>(held->data(), {held->size()}, owner), nb::rv_policy::move);
    array.attr("setflags")(nb::arg("write") = false);
    return array;
}

nb::dict locate(const PyLayout& self, nb::handle index) {
    const ColorLayout& layout = self.layout;
    const uint64_t total = layout.num_colors();
    nb::object indices = index.is_none() ? nb::module_::import_("numpy").attr("arange")(total)
                                         : nb::module_::import_("numpy").attr("atleast_1d")(index);
    const Array<uint32_t> ix =
        index_array(indices, "index", total, "the layout has " + std::to_string(total) + " colors");
    check_shape(nb::cast(ix), "index", {-1});
    const size_t n = ix.shape(0);
    auto kind = new_array<uint8_t>({n});
    auto element = new_array<uint32_t>({n});
    auto sub = new_array<uint32_t>({n});
    auto i = new_array<uint32_t>({n});
    auto j = new_array<uint32_t>({n});
    {
        nb::gil_scoped_release release;
        for (size_t k = 0; k < n; ++k) {
            const ColorSite site = layout.locate(ix.data()[k]);
            kind.data()[k] = uint8_t(site.kind);
            element.data()[k] = site.element;
            sub.data()[k] = site.sub;
            i.data()[k] = site.i;
            j.data()[k] = site.j;
        }
    }
    nb::dict d;
    d["kind"] = kind;
    d["element"] = element;
    d["sub"] = sub;
    d["i"] = i;
    d["j"] = j;
    return d;
}

nb::ndarray<nb::numpy, uint64_t> index_of(const PyLayout& self, nb::handle kind, nb::handle element,
                                          nb::handle sub, nb::handle i, nb::handle j) {
    std::vector<nb::object> a =
        broadcast_1d({{"kind", kind}, {"element", element}, {"sub", sub}, {"i", i}, {"j", j}});
    const uint64_t big = uint64_t(1) << 32;
    const Array<uint32_t> k = index_array(a[0], "kind", 3, "0 vertex, 1 edge, 2 face");
    const Array<uint32_t> e = index_array(a[1], "element", big, "at most 2^32 - 1");
    const Array<uint32_t> s = index_array(a[2], "sub", big, "at most 2^32 - 1");
    const Array<uint32_t> ii = index_array(a[3], "i", big, "at most 2^32 - 1");
    const Array<uint32_t> jj = index_array(a[4], "j", big, "at most 2^32 - 1");
    const size_t n = k.shape(0);
    auto out = new_array<uint64_t>({n});
    for (size_t m = 0; m < n; ++m) {
        const ColorSite site{SiteKind(k.data()[m]), e.data()[m], s.data()[m], ii.data()[m],
                             jj.data()[m]};
        try {
            out.data()[m] = self.layout.index_of(site);
        } catch (const Error& error) {
            throw Error(error.code(), "site " + std::to_string(m) + ": " + error.what());
        }
    }
    return out;
}

nb::dict site_points(const PyLayout& self, nb::handle index) {
    nb::dict sites = locate(self, index);
    const auto kind = nb::cast<Array<uint8_t>>(sites["kind"]);
    const auto element = nb::cast<Array<uint32_t>>(sites["element"]);
    const auto sub = nb::cast<Array<uint32_t>>(sites["sub"]);
    const auto i = nb::cast<Array<uint32_t>>(sites["i"]);
    const auto j = nb::cast<Array<uint32_t>>(sites["j"]);
    const size_t n = kind.shape(0);
    auto face = new_array<uint32_t>({n});
    auto fsub = new_array<uint32_t>({n});
    auto u = new_array<float>({n});
    auto v = new_array<float>({n});
    {
        nb::gil_scoped_release release;
        for (size_t k = 0; k < n; ++k) {
            const ColorSite site{SiteKind(kind.data()[k]), element.data()[k], sub.data()[k],
                                 i.data()[k], j.data()[k]};
            const FacePoint p = self.layout.site_point(site);
            face.data()[k] = p.face;
            fsub.data()[k] = p.sub;
            u.data()[k] = p.u;
            v.data()[k] = p.v;
        }
    }
    nb::dict d;
    d["face"] = face;
    d["sub"] = fsub;
    d["u"] = u;
    d["v"] = v;
    return d;
}

}  // namespace

/// The face points of broadcast (face, sub, u, v) arrays, range-checked.
FacePointArrays::FacePointArrays(uint32_t faces, nb::handle face_arg, nb::handle u_arg,
                                 nb::handle v_arg, nb::handle sub_arg) {
    std::vector<nb::object> a =
        sub_arg.is_none()
            ? broadcast_1d({{"face", face_arg}, {"u", u_arg}, {"v", v_arg}})
            : broadcast_1d({{"face", face_arg}, {"u", u_arg}, {"v", v_arg}, {"sub", sub_arg}});
    face = index_array(a[0], "face", faces, "the cage has " + std::to_string(faces) + " faces");
    u = float_array(a[1], "u");
    v = float_array(a[2], "v");
    if (!sub_arg.is_none()) sub = index_array(a[3], "sub", uint64_t(1) << 32, "at most 2^32 - 1");
}

void FacePointArrays::pack(size_t begin, size_t count, FacePoint* out) const {
    const uint32_t* f = face.data() + begin;
    const float* uu = u.data() + begin;
    const float* vv = v.data() + begin;
    const uint32_t* s = sub.is_valid() ? sub.data() + begin : nullptr;
    for (size_t i = 0; i < count; ++i) out[i] = FacePoint{f[i], s ? s[i] : 0u, uu[i], vv[i]};
}

std::vector<FacePoint> face_points(uint32_t faces, nb::handle face, nb::handle u, nb::handle v,
                                   nb::handle sub) {
    const FacePointArrays arrays(faces, face, u, v, sub);
    std::vector<FacePoint> points(arrays.size());
    nb::gil_scoped_release release;
    arrays.pack(0, points.size(), points.data());
    return points;
}

nb::class_<PyMeshColors> bind_mesh_colors(nb::module_& m) {
    auto layout = nb::class_<PyLayout>(
        m, "Layout",
        "Where the colors of a cage are and how they are numbered (core/layout.hpp). Every "
        "face f has a resolution R_f >= 1 and every edge e a resolution R_e (by default the "
        "largest its faces ask for). Colors sit on a lattice: one per vertex; R_e - 1 on "
        "each edge, stored from its lower to its higher vertex; inside each face (R-1)^2 for "
        "a quad, (R-1)(R-2)/2 for a triangle, and for a face divided into N quad sub-faces "
        "one centroid color, S-1 per spoke and (S-1)^2 per sub-face, S = ceil(R/2).\n\n"
        "Numbering: vertex colors first (index = vertex), then edge colors edge after edge, "
        "then face colors face after face. Index <-> site is O(1) both ways. Site kinds: "
        "Layout.VERTEX (0), Layout.EDGE (1), Layout.FACE (2); a site is (kind, element, sub, "
        "i, j): vertex: element = vertex; edge: element = edge, i = lattice step from its "
        "lower vertex (1 .. R_e-1); face: element = face, (i, j) the lattice point of the "
        "face or of sub-face `sub`.");
    layout.attr("VERTEX") = int(SiteKind::vertex);
    layout.attr("EDGE") = int(SiteKind::edge);
    layout.attr("FACE") = int(SiteKind::face);
    layout.def_prop_ro("num_colors", [](const PyLayout& l) { return l.layout.num_colors(); })
        .def_prop_ro("num_vertex_colors",
                     [](const PyLayout& l) { return l.layout.num_vertex_colors(); })
        .def_prop_ro("num_edge_colors",
                     [](const PyLayout& l) { return l.layout.num_edge_colors(); })
        .def_prop_ro("num_face_colors",
                     [](const PyLayout& l) { return l.layout.num_face_colors(); })
        .def_prop_ro("num_vertices",
                     [](const PyLayout& l) { return l.layout.topology().num_vertices(); })
        .def_prop_ro("num_edges", [](const PyLayout& l) { return l.layout.topology().num_edges(); })
        .def_prop_ro("num_faces", [](const PyLayout& l) { return l.layout.topology().num_faces(); })
        .def_prop_ro(
            "positioning",
            [](const PyLayout& l) { return positioning_name(l.layout.positioning()); },
            "'quad' (bilinear per lattice cell) or 'triangle-pair' (the quad split "
            "along its 0-2 diagonal, linear in each half-cell).")
        .def_prop_ro(
            "division", [](const PyLayout& l) { return to_string(l.layout.division()); },
            "'natural' (triangles and quads kept, N >= 5 divided) or 'quads' "
            "(Catmull-Clark and bilinear: every non-quad divided).")
        .def_prop_ro(
            "is_power_of_two", [](const PyLayout& l) { return l.layout.is_power_of_two(); },
            "True when every face and edge resolution is a power of two.")
        .def_prop_ro(
            "face_resolutions",
            [](nb::handle self) {
                return read_only(nb::cast<PyLayout&>(self).layout.face_resolutions());
            },
            nb::sig("def face_resolutions(self) -> numpy.ndarray[numpy.uint32]"),
            "(F,) uint32 resolution of each face (read-only).")
        .def_prop_ro(
            "edge_resolutions",
            [](nb::handle self) {
                return read_only(nb::cast<PyLayout&>(self).layout.edge_resolutions());
            },
            nb::sig("def edge_resolutions(self) -> numpy.ndarray[numpy.uint32]"),
            "(E,) uint32 resolution of each edge (read-only).")
        .def_prop_ro(
            "face_color_offsets",
            [](const PyLayout& l) {
                const uint32_t faces = l.layout.topology().num_faces();
                auto out = new_array<uint64_t>({size_t(faces) + 1});
                for (uint32_t f = 0; f < faces; ++f) out.data()[f] = l.layout.face_color_offset(f);
                out.data()[faces] = l.layout.num_colors();
                return nb::cast(out);
            },
            nb::sig("def face_color_offsets(self) -> numpy.ndarray[numpy.uint64]"),
            "(F + 1,) uint64: face f's interior colors are indices [offsets[f], offsets[f+1]).")
        .def_prop_ro(
            "edge_color_offsets",
            [](const PyLayout& l) {
                const uint32_t edges = l.layout.topology().num_edges();
                auto out = new_array<uint64_t>({size_t(edges) + 1});
                for (uint32_t e = 0; e < edges; ++e) out.data()[e] = l.layout.edge_color_offset(e);
                out.data()[edges] = l.layout.num_vertex_colors() + l.layout.num_edge_colors();
                return nb::cast(out);
            },
            nb::sig("def edge_color_offsets(self) -> numpy.ndarray[numpy.uint64]"),
            "(E + 1,) uint64: edge e's colors are indices [offsets[e], offsets[e+1]), from "
            "its lower vertex.")
        .def(
            "num_subfaces",
            [](const PyLayout& l, uint32_t face) {
                if (face >= l.layout.topology().num_faces()) {
                    throw nb::index_error(
                        ("face " + std::to_string(face) + " is out of range").c_str());
                }
                return l.layout.num_subfaces(face);
            },
            "face"_a, "Number of sub-faces: N for a divided face, 1 otherwise.")
        .def("locate", &locate, "index"_a = nb::none(),
             nb::sig("def locate(self, index: numpy.typing.ArrayLike | None = None) -> dict[str, "
                     "numpy.ndarray]"),
             "Sites of colors `index` (all colors when None): a dict of arrays 'kind' "
             "(uint8), 'element', 'sub', 'i', 'j' (uint32). O(1) per color.")
        .def("index_of", &index_of, "kind"_a, "element"_a, "sub"_a = 0, "i"_a = 0, "j"_a = 0,
             nb::sig("def index_of(self, kind: numpy.typing.ArrayLike, element: "
                     "numpy.typing.ArrayLike, sub: numpy.typing.ArrayLike = 0, "
                     "i: numpy.typing.ArrayLike = 0, j: numpy.typing.ArrayLike = 0) -> "
                     "numpy.ndarray[numpy.uint64]"),
             "Indices of the colors at the given sites (arrays broadcast together); "
             "ValueError naming the site where there is no color.")
        .def("site_points", &site_points, "index"_a = nb::none(),
             nb::sig(
                 "def site_points(self, index: numpy.typing.ArrayLike | None = None) -> dict[str, "
                 "numpy.ndarray]"),
             "A face point where each color lies: a dict of arrays 'face', 'sub' (uint32), "
             "'u', 'v' (float32). Shared colors use their lowest-index face, so "
             "evaluate(**site_points()) reads every stored color back.")
        .def("__repr__", [](const PyLayout& l) {
            return "<meshcolors.Layout: " + std::to_string(l.layout.num_colors()) + " colors, " +
                   positioning_name(l.layout.positioning()) + " positioning, " +
                   to_string(l.layout.division()) + " division>";
        });

    nb::class_<PyMeshColors> colors(
        m, "MeshColors",
        "Mesh colors: a color layout on a cage together with the colors it stores "
        "(core/mesh_colors.hpp). `colors` is a writable (num_colors, channels) numpy view of "
        "the storage itself (uint8, float16 or float32; u8 stands for [0, 1] as 0..255).");
    colors
        .def_static("new", &new_colors, "cage"_a, nb::kw_only(), "resolution"_a,
                    "fill"_a = nb::none(), "scheme"_a = "auto", "channels"_a = 3, "dtype"_a = "u8",
                    "positioning"_a = "quad",
                    nb::sig("def new(cage: Cage, *, resolution: int | numpy.typing.ArrayLike, "
                            "fill: str | typing.Callable[[numpy.ndarray], numpy.typing.ArrayLike] "
                            "| None = None, "
                            "scheme: str | None = 'auto', channels: int = 3, "
                            "dtype: str | numpy.dtype | type = 'u8', "
                            "positioning: str = 'quad') -> MeshColors"),
                    "Mesh colors on `cage` with every face at `resolution` (an int, or one "
                    "resolution per face), like `meshcolors new`. fill: None (zeros), a "
                    "built-in fill ('checker', 'noise', 'position', 'constant:V', 'linear') "
                    "over the cage's bounding box, or a function of the (N, 3) float32 color "
                    "positions returning (N, channels) values. Positions lie on the limit "
                    "surface under `scheme` ('catmark', 'loop', 'bilinear'), on the cage's "
                    "polygons for None or 'none'; 'auto' follows the cage's file name as the "
                    "CLI does (catmark_*, loop_*, bilinear_*). The scheme also sets the face "
                    "division. dtype: 'u8', 'f16', 'f32' or the numpy type.")
        .def_static(
            "load",
            [](const std::filesystem::path& path, const PyCage& cage) {
                nb::gil_scoped_release release;
                return PyMeshColors{cage.data,
                                    read_mesh_colors(path.string(), cage.data->topology)};
            },
            "path"_a, "cage"_a,
            nb::sig("def load(path: str | os.PathLike, cage: Cage) -> MeshColors"),
            "Reads a .mcol file made for `cage` (docs/file-format.md). Raises OSError when it "
            "cannot be read, ValueError for a truncated, corrupted or forged file, or one "
            "made for another cage (its topology fingerprint differs).")
        .def(
            "save",
            [](const PyMeshColors& self, const std::filesystem::path& path) {
                nb::gil_scoped_release release;
                write_mesh_colors(path.string(), self.colors);
            },
            "path"_a, nb::sig("def save(self, path: str | os.PathLike) -> None"),
            "Writes the .mcol file atomically (temporary file + rename): no partial file on "
            "failure. Raises OSError.")
        .def_prop_ro(
            "cage", [](const PyMeshColors& self) { return PyCage{self.cage}; },
            "The cage these colors were made for.")
        .def_prop_ro("layout",
                     [](const PyMeshColors& self) { return PyLayout{self.colors.layout()}; })
        .def_prop_ro("channels", [](const PyMeshColors& self) { return self.colors.channels(); })
        .def_prop_ro("num_colors",
                     [](const PyMeshColors& self) { return self.colors.num_colors(); })
        .def_prop_ro(
            "dtype",
            [](const PyMeshColors& self) {
                return nb::module_::import_("numpy").attr("dtype")(
                    numpy_dtype_name(self.colors.type()));
            },
            nb::sig("def dtype(self) -> numpy.dtype"), "numpy dtype of `colors`.")
        .def_prop_ro("colors", &colors_view, nb::sig("def colors(self) -> numpy.ndarray"),
                     "(num_colors, channels) writable numpy view of the stored colors (no "
                     "copy; it keeps this object alive). Color i is at layout.locate(i).")
        .def("evaluate", &evaluate, "face"_a, "u"_a, "v"_a, "sub"_a = nb::none(),
             "filter"_a = "linear",
             nb::sig("def evaluate(self, face: numpy.typing.ArrayLike, u: numpy.typing.ArrayLike, "
                     "v: numpy.typing.ArrayLike, "
                     "sub: numpy.typing.ArrayLike | None = None, filter: str = 'linear') -> "
                     "numpy.ndarray[numpy.float32]"),
             "Evaluates the mesh colors at face points (core/evaluate.hpp): face, u, v (and "
             "sub, the sub-face of a divided face) broadcast together into N points; returns "
             "(N, channels) float32, the same values bit for bit as `meshcolors sample`. "
             "filter: 'linear' (bilinear per quad cell, linear per triangle cell) or "
             "'nearest'. At every point of a shared edge both faces give bit-identical "
             "results. u and v are rounded to float32 as the CLI does. Raises TypeError for "
             "non-integer faces or non-numeric u, v; ValueError naming the first bad point "
             "for a face or sub-face out of range, NaN, u or v outside [0, 1] or u + v > 1 "
             "on a triangle. Runs without the GIL.")
        .def("__repr__", [](const PyMeshColors& self) {
            return "<meshcolors.MeshColors: " + std::to_string(self.colors.num_colors()) +
                   " colors x " + std::to_string(self.colors.channels()) + " " +
                   numpy_dtype_name(self.colors.type()) + " on '" + self.cage->cage.name + "'>";
        });

    // For bench/python/evaluate_overhead.py: the C++ call alone (points already packed as
    // FacePoint, output preallocated), timed in C++, to set beside MeshColors.evaluate.
    nb::module_ timing = m.def_submodule("_timing", "Benchmark support (not API).");
    timing.def(
        "evaluate_seconds",
        [](const PyMeshColors& self, nb::handle face, nb::handle u, nb::handle v,
           const std::string& filter, uint32_t repeats) {
            const Filter f = filter_argument(filter);
            const std::vector<FacePoint> points =
                face_points(self.colors.layout().topology().num_faces(), face, u, v, nb::none());
            std::vector<float> out(points.size() * self.colors.channels());
            std::vector<double> seconds;
            nb::gil_scoped_release release;
            for (uint32_t r = 0; r < repeats; ++r) {
                const auto start = std::chrono::steady_clock::now();
                meshcolors::evaluate(self.colors, points, f, out.data());
                seconds.push_back(
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                        .count());
            }
            nb::gil_scoped_acquire acquire;
            return seconds;
        },
        "colors"_a, "face"_a, "u"_a, "v"_a, "filter"_a = "linear", "repeats"_a = 5);
    // For the tests: the C++ call on the whole batch at once in a given BatchOrder
    // ('automatic', 'as-given', 'by-face'), to compare MeshColors.evaluate with bit for bit.
    timing.def(
        "evaluate_values",
        [](const PyMeshColors& self, nb::handle face, nb::handle u, nb::handle v, nb::handle sub,
           const std::string& filter, const std::string& order_name) {
            const Filter f = filter_argument(filter);
            BatchOrder order = BatchOrder::automatic;
            if (order_name == "as-given") order = BatchOrder::as_given;
            if (order_name == "by-face") order = BatchOrder::by_face;
            if (order_name != to_string(order))
                throw nb::value_error(("order: '" + order_name +
                                       "' is not 'automatic', "
                                       "'as-given' or 'by-face'")
                                          .c_str());
            const std::vector<FacePoint> points =
                face_points(self.colors.layout().topology().num_faces(), face, u, v, sub);
            auto out = new_array<float>({points.size(), size_t(self.colors.channels())}, false);
            {
                nb::gil_scoped_release release;
                meshcolors::evaluate(self.colors, points, f, out.data(), 0, order);
            }
            return out;
        },
        "colors"_a, "face"_a, "u"_a, "v"_a, "sub"_a = nb::none(), "filter"_a = "linear",
        "order"_a = "automatic");
    return colors;
}

}  // namespace meshcolors::python
