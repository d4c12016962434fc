// Editing from Python: topology edits that keep the colors (core/edit.hpp), local resolution
// (core/resample.hpp) and painting with brush stamps and strokes (core/paint.hpp).

#include "meshcolors/core/edit.hpp"

#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>

#include "convert.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/paint.hpp"
#include "meshcolors/core/point_index.hpp"
#include "meshcolors/core/resample.hpp"
#include "surface.hpp"

namespace meshcolors::python {
namespace {

using namespace nb::literals;

/// The Python `PaintIndex`: a spatial index over the colors' 3D positions, one of the two
/// kinds (core/point_index.hpp): `blocks` (BlockPointIndex, the default: positions computed
/// for the blocks a brush reaches, from the surface and layout its position function keeps
/// alive) or `points` (PointIndex: every position held, about 21.5 bytes a color). The same
/// hits.
struct PyPaintIndex {
    std::shared_ptr<const BlockPointIndex> blocks;
    std::shared_ptr<const PointIndex> points;
    uint64_t num_colors = 0;

    size_t memory_bytes() const { return blocks ? blocks->memory_bytes() : points->memory_bytes(); }
    /// f(index) with the index of whichever kind this one is.
    template <typename F>
    decltype(auto) with(F&& f) const {
        return blocks ? f(*blocks) : f(*points);
    }
};

/// The Python `Undo`: the bytes a stamp or stroke overwrote.
struct PyUndo {
    UndoRecord record;
};

template <typename T>
nb::ndarray<nb::numpy, T> copy_array(const std::vector<T>& v) {
    auto out = new_array<T>({v.size()});
    std::copy(v.begin(), v.end(), out.data());
    return out;
}

/// An edit's result as a dict: the new colors (whose .cage is the new cage), the cage, and
/// the map from old to new elements.
nb::dict edit_result(const PyMeshColors& old, EditResult result) {
    auto data = std::make_shared<CageData>();
    data->cage = std::move(result.cage);
    data->topology = result.colors.layout().shared_topology();
    data->options = old.cage->options;
    nb::dict d;
    d["cage"] = PyCage{data};
    d["colors"] = PyMeshColors{data, std::move(result.colors)};
    d["vertices"] = copy_array(result.map.vertices);
    d["edges"] = result.map.edges;
    d["faces"] = result.map.faces;
    d["colors_copied"] = result.colors_copied;
    d["colors_resampled"] = result.colors_resampled;
    return d;
}

std::vector<uint32_t> face_list(const PyMeshColors& colors, nb::handle faces) {
    const uint32_t n = colors.colors.topology().num_faces();
    const Array<uint32_t> f =
        index_array(nb::module_::import_("numpy").attr("atleast_1d")(faces), "faces", n,
                    "the cage has " + std::to_string(n) + " faces");
    check_shape(nb::cast(f), "faces", {-1});
    return std::vector<uint32_t>(f.data(), f.data() + f.shape(0));
}

uint32_t edge_argument(const PyMeshColors& colors, int64_t edge) {
    const uint32_t n = colors.colors.topology().num_edges();
    if (edge < 0 || edge >= int64_t(n)) {
        throw nb::value_error(("edge " + std::to_string(edge) + " is out of range (the cage has " +
                               std::to_string(n) + " edges)")
                                  .c_str());
    }
    return uint32_t(edge);
}

FaceSplit split_argument(const std::string& how) {
    if (how == "u") return FaceSplit::u;
    if (how == "v") return FaceSplit::v;
    if (how == "quads") return FaceSplit::quads;
    if (how == "triangles") return FaceSplit::triangles;
    throw nb::value_error(("how: '" + how + "' is not 'u', 'v', 'quads' or 'triangles'").c_str());
}

Brush brush_argument(const PyMeshColors& colors, float radius, nb::handle value,
                     const std::string& falloff, float opacity, const std::string& blend) {
    Brush brush;
    brush.radius = radius;
    brush.opacity = opacity;
    if (falloff == "smooth") {
        brush.falloff = Falloff::smooth;
    } else if (falloff == "constant") {
        brush.falloff = Falloff::constant;
    } else {
        throw nb::value_error(("falloff: '" + falloff + "' is not 'smooth' or 'constant'").c_str());
    }
    if (blend == "replace") {
        brush.blend = BlendMode::replace;
    } else if (blend == "add") {
        brush.blend = BlendMode::add;
    } else if (blend == "multiply") {
        brush.blend = BlendMode::multiply;
    } else if (blend == "max") {
        brush.blend = BlendMode::max;
    } else {
        throw nb::value_error(
            ("blend: '" + blend + "' is not 'replace', 'add', 'multiply' or 'max'").c_str());
    }
    const Array<float> v =
        float_array(nb::module_::import_("numpy").attr("atleast_1d")(value), "value");
    check_shape(nb::cast(v), "value", {int64_t(colors.colors.channels())});
    brush.value.assign(v.data(), v.data() + v.shape(0));
    return brush;
}

glm::vec3 point_argument(nb::handle point, const char* name) {
    const Array<float> p = float_array(point, name);
    check_shape(nb::cast(p), name, {3});
    return glm::vec3(p.data()[0], p.data()[1], p.data()[2]);
}

nb::tuple paint_result(PaintChange change) {
    nb::dict d;
    d["colors"] = copy_array(change.colors);
    d["vertices"] = copy_array(change.vertices);
    d["edges"] = copy_array(change.edges);
    d["faces"] = copy_array(change.faces);
    d["redraw_faces"] = copy_array(change.redraw_faces);
    d["stamps"] = change.stamps;
    return nb::make_tuple(d, PyUndo{std::move(change.undo)});
}

void check_index(const PyMeshColors& colors, const PyPaintIndex& index) {
    if (index.num_colors != colors.colors.num_colors()) {
        throw nb::value_error(("index: made for " + std::to_string(index.num_colors) +
                               " colors, these mesh colors have " +
                               std::to_string(colors.colors.num_colors()))
                                  .c_str());
    }
}

}  // namespace

void bind_edit(nb::module_& m, nb::class_<PyMeshColors>& cls) {
    nb::class_<PyPaintIndex>(m, "PaintIndex",
                             "A spatial index (core/point_index.hpp) over the 3D positions of "
                             "every color of some mesh colors: what a brush searches.")
        .def_prop_ro("num_colors", [](const PyPaintIndex& i) { return i.num_colors; })
        .def_prop_ro(
            "kind", [](const PyPaintIndex& i) { return i.blocks ? "block" : "points"; },
            "'block' (BlockPointIndex) or 'points' (PointIndex): MeshColors.paint_index's kind.")
        .def_prop_ro("memory_bytes", &PyPaintIndex::memory_bytes,
                     "Bytes the index holds (not the positions a block index computes per "
                     "query).");
    nb::class_<PyUndo>(m, "Undo",
                       "The stored bytes a stamp or stroke overwrote (core/paint.hpp "
                       "UndoRecord): MeshColors.undo restores them bit for bit.")
        .def_prop_ro("num_colors", [](const PyUndo& u) { return u.record.colors.size(); });

    cls.def(
           "paint_index",
           [](const PyMeshColors& self, nb::handle scheme, const std::string& kind) {
               if (kind != "block" && kind != "points")
                   throw nb::value_error(
                       ("kind: '" + kind + "' is not 'block' or 'points'").c_str());
               const PyCage cage{self.cage};
               const std::optional<subdiv::Scheme> s = scheme_argument(scheme, cage.cage());
               std::optional<PySurface> surface;
               if (s) surface = surface_for(cage, *s);
               const ColorLayout& layout = self.colors.layout();
               PyPaintIndex index;
               index.num_colors = self.colors.num_colors();
               nb::gil_scoped_release release;
               if (kind == "points") {
                   const std::vector<glm::vec3> positions =
                       surface ? surface->surface->color_positions(layout)
                               : color_positions(self.cage->cage, layout);
                   index.points = std::make_shared<const PointIndex>(PointIndex::build(positions));
                   return index;
               }
               // As `meshcolors paint` builds it: blocks of 256 colors that never span vertex,
               // edge and face colors; the positions' function keeps the surface (or cage)
               // and a copy of the layout alive for the index's lifetime.
               PositionRange positions;
               if (surface) {
                   positions = [surface = *surface, layout](uint64_t b, uint64_t e,
                                                            glm::vec3* out) {
                       surface.surface->color_positions(layout, b, e, out);
                   };
               } else {
                   positions = [cage = self.cage, layout](uint64_t b, uint64_t e, glm::vec3* out) {
                       color_positions(cage->cage, layout, b, e, out);
                   };
               }
               BlockPointIndexOptions options;
               options.breaks = {layout.num_vertex_colors(),
                                 layout.num_vertex_colors() + layout.num_edge_colors()};
               index.blocks = std::make_shared<const BlockPointIndex>(
                   BlockPointIndex::build(self.colors.num_colors(), std::move(positions), options));
               return index;
           },
           "scheme"_a = "auto", "kind"_a = "block",
           nb::sig("def paint_index(self, scheme: str | None = 'auto', kind: str = 'block') -> "
                   "PaintIndex"),
           "The index brushes search: every color at its position on the limit surface under "
           "`scheme`, on the cage's polygons with None / 'none' ('auto': the cage's file name "
           "prefix, as `meshcolors paint`). kind 'block' (default, as `meshcolors paint`): "
           "boxes over blocks of 256 consecutive colors whose positions are computed when a "
           "brush reaches them (about 0.2 bytes a color); 'points': every position held in a "
           "tree (about 21.5 bytes a color, and 12 more while it is built). Both reach the "
           "same colors and leave the same bytes.")
        .def(
            "stamp",
            [](PyMeshColors& self, const PyPaintIndex& index, nb::handle centre, float radius,
               nb::handle value, const std::string& falloff, float opacity,
               const std::string& blend) {
                check_index(self, index);
                const Brush brush = brush_argument(self, radius, value, falloff, opacity, blend);
                const glm::vec3 c = point_argument(centre, "centre");
                nb::gil_scoped_release release;
                PaintChange change = index.with(
                    [&](const auto& i) { return meshcolors::stamp(self.colors, i, c, brush); });
                nb::gil_scoped_acquire acquire;
                return paint_result(std::move(change));
            },
            "index"_a, "centre"_a, nb::kw_only(), "radius"_a, "value"_a, "falloff"_a = "smooth",
            "opacity"_a = 1.0f, "blend"_a = "replace",
            nb::sig("def stamp(self, index: PaintIndex, centre: numpy.typing.ArrayLike, *, "
                    "radius: float, value: numpy.typing.ArrayLike, falloff: str = 'smooth', "
                    "opacity: float = 1.0, blend: str = 'replace') -> tuple[dict, Undo]"),
            "Applies one brush stamp in place (core/paint.hpp): every color within `radius` "
            "of `centre` becomes (1 - w) old + w blend(old, value), w = opacity * "
            "falloff(d / radius) (smooth: 1 - s^2 (3 - 2s); constant: 1), blend 'replace', "
            "'add', 'multiply' or 'max'; value has one entry per channel, in the colors' "
            "float domain (u8: [0, 1]). Every other color keeps its bytes. Returns what it "
            "reached (dict of arrays 'colors', 'vertices', 'edges', 'faces', 'redraw_faces', "
            "and 'stamps') and the Undo record.")
        .def(
            "stroke",
            [](PyMeshColors& self, const PyPaintIndex& index, nb::handle polyline, float radius,
               float spacing, nb::handle value, const std::string& falloff, float opacity,
               const std::string& blend) {
                check_index(self, index);
                const Brush brush = brush_argument(self, radius, value, falloff, opacity, blend);
                const Array<float> p = float_array(polyline, "polyline");
                check_shape(nb::cast(p), "polyline", {-1, 3});
                std::vector<glm::vec3> points(p.shape(0));
                for (size_t i = 0; i < points.size(); ++i) {
                    points[i] =
                        glm::vec3(p.data()[3 * i], p.data()[3 * i + 1], p.data()[3 * i + 2]);
                }
                nb::gil_scoped_release release;
                PaintChange change = index.with([&](const auto& i) {
                    return meshcolors::stroke(self.colors, i, points, spacing, brush);
                });
                nb::gil_scoped_acquire acquire;
                return paint_result(std::move(change));
            },
            "index"_a, "polyline"_a, nb::kw_only(), "radius"_a, "spacing"_a = 0.25f, "value"_a,
            "falloff"_a = "smooth", "opacity"_a = 1.0f, "blend"_a = "replace",
            nb::sig("def stroke(self, index: PaintIndex, polyline: numpy.typing.ArrayLike, *, "
                    "radius: float, spacing: float = 0.25, value: numpy.typing.ArrayLike, "
                    "falloff: str = 'smooth', opacity: float = 1.0, blend: str = 'replace') -> "
                    "tuple[dict, Undo]"),
            "Stamps the brush along a (K, 3) polyline every spacing * radius of arc length "
            "(and at its end), each stamp blending with what the ones before left; one "
            "change and one Undo for the whole stroke.")
        .def(
            "undo",
            [](PyMeshColors& self, const PyUndo& undo) {
                meshcolors::undo(self.colors, undo.record);
            },
            "record"_a, nb::sig("def undo(self, record: Undo) -> None"),
            "Restores the bytes a stamp or stroke overwrote (undo several in reverse order).")
        .def(
            "set_resolution",
            [](const PyMeshColors& self, nb::handle faces, nb::handle resolution) {
                const std::vector<uint32_t> f = face_list(self, faces);
                const Array<uint32_t> r =
                    index_array(nb::module_::import_("numpy").attr("atleast_1d")(resolution),
                                "resolution", uint64_t(kMaxResolution) + 1,
                                "resolutions lie in [1, " + std::to_string(kMaxResolution) + "]");
                std::vector<uint32_t> rs(r.data(), r.data() + r.shape(0));
                nb::gil_scoped_release release;
                MeshColors out = set_face_resolutions(self.colors, f, rs);
                nb::gil_scoped_acquire acquire;
                return PyMeshColors{self.cage, std::move(out)};
            },
            "faces"_a, "resolution"_a,
            nb::sig("def set_resolution(self, faces: numpy.typing.ArrayLike, "
                    "resolution: numpy.typing.ArrayLike) -> MeshColors"),
            "New mesh colors where each listed face has the given resolution (one for all, or "
            "one per face), resampling only the elements whose resolution changes "
            "(core/resample.hpp): every other stored color is copied bit for bit.")
        .def(
            "split_edge",
            [](const PyMeshColors& self, int64_t edge, float t) {
                return edit_result(
                    self, split_edge(self.cage->cage, self.colors, edge_argument(self, edge), t));
            },
            "edge"_a, "t"_a = 0.5f,
            "Inserts a vertex on `edge` at canonical parameter t (from its lower vertex, 0 < t "
            "< 1). Returns a dict: 'colors' (new MeshColors, whose .cage is the new cage), "
            "'cage', the map old -> new ('vertices' array, 'edges' and 'faces' lists of "
            "lists) and 'colors_copied' / 'colors_resampled' counts. Untouched colors keep "
            "their values bit for bit; touched ones are resampled from the old surface "
            "(core/edit.hpp).")
        .def(
            "split_faces",
            [](const PyMeshColors& self, nb::handle faces, const std::string& how) {
                const FaceSplit split = split_argument(how);
                return edit_result(
                    self, split_face(self.cage->cage, self.colors, face_list(self, faces), split));
            },
            "faces"_a, "how"_a = "quads",
            "Splits the faces as `how` says: 'u' / 'v' (a quad into two through the midpoints "
            "of edges 0 and 2 / 1 and 3), 'quads' (one quad per corner around the centroid), "
            "'triangles' (a fan from corner 0). Returns as split_edge.")
        .def(
            "subdivide_faces",
            [](const PyMeshColors& self, nb::handle faces) {
                return edit_result(
                    self, subdivide_faces(self.cage->cage, self.colors, face_list(self, faces)));
            },
            "faces"_a,
            "Subdivides the faces one level the way their lattice is divided (children at "
            "ceil(R/2)). Returns as split_edge.")
        .def(
            "collapse_edge",
            [](const PyMeshColors& self, int64_t edge) {
                return edit_result(
                    self, collapse_edge(self.cage->cage, self.colors, edge_argument(self, edge)));
            },
            "edge"_a, "Collapses `edge` into one vertex at its midpoint. Returns as split_edge.")
        .def(
            "delete_faces",
            [](const PyMeshColors& self, nb::handle faces) {
                return edit_result(
                    self, delete_faces(self.cage->cage, self.colors, face_list(self, faces)));
            },
            "faces"_a,
            "Removes the faces and the vertices no remaining face uses; remaining colors are "
            "kept bit for bit. Returns as split_edge.")
        .def(
            "merge_triangles",
            [](const PyMeshColors& self, int64_t edge) {
                return edit_result(
                    self, merge_triangles(self.cage->cage, self.colors, edge_argument(self, edge)));
            },
            "edge"_a,
            "Merges the two triangles on `edge` into one quad whose 0-2 diagonal is the edge. "
            "Returns as split_edge.");
}

}  // namespace meshcolors::python
