// `meshcolors edit`: a topology edit (core edit.hpp) or a local resolution change on a
// painted cage; writes the new cage and its mesh colors as one set (both or neither).

#include "meshcolors/core/edit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/bake/bake.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/resample.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "meshcolors/subdiv/density.hpp"

namespace meshcolors::cli {
namespace {

// What an edit holds per face of the cage beside the old and the new colors: its plan, the
// new cage and topology, the old -> new map (measured on the 1M-quad torus, "Peak memory
// of `edit`" in docs/performance.md, rounded up).
constexpr uint64_t kEditBytesPerFace = 1024;

enum class Op : uint8_t {
    set_resolution,
    subdivide_faces,
    split_face,
    split_edge,
    collapse_edge,
    delete_faces,
    merge_triangles,
};

const std::vector<std::pair<std::string, Op>>& op_names() {
    static const std::vector<std::pair<std::string, Op>> names = {
        {"set-resolution", Op::set_resolution},  {"subdivide-faces", Op::subdivide_faces},
        {"split-face", Op::split_face},          {"split-edge", Op::split_edge},
        {"collapse-edge", Op::collapse_edge},    {"delete-faces", Op::delete_faces},
        {"merge-triangles", Op::merge_triangles}};
    return names;
}

bool all_digits(const std::string& s) {
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// `0-9,14,20-25` or `all`: sorted, without repeats; every index below `count`.
std::vector<uint32_t> parse_index_list(const std::string& option, const std::string& text,
                                       uint32_t count, const char* what) {
    std::vector<uint32_t> out;
    if (text == "all") {
        for (uint32_t i = 0; i < count; ++i) out.push_back(i);
        return out;
    }
    size_t start = 0;
    while (start <= text.size()) {
        const size_t comma = std::min(text.find(',', start), text.size());
        const std::string item = text.substr(start, comma - start);
        const size_t dash = item.find('-');
        const std::string lo = item.substr(0, dash);
        const std::string hi = dash == std::string::npos ? lo : item.substr(dash + 1);
        if (!all_digits(lo) || !all_digits(hi))
            throw UsageError(option + ": '" + item + "' is not an index or a range A-B (list: '" +
                             text + "')");
        const uint32_t a = parse_uint32(option, lo, 0, 0xfffffffeu);
        const uint32_t b = parse_uint32(option, hi, 0, 0xfffffffeu);
        if (b < a) throw UsageError(option + ": range '" + item + "' runs backwards");
        if (b >= count)
            throw Error(ErrorCode::invalid_argument, option + ": " + what + " " +
                                                         std::to_string(b) +
                                                         " is out of range (the cage has " +
                                                         std::to_string(count) + " " + what + "s)");
        for (uint64_t i = a; i <= b; ++i) out.push_back(uint32_t(i));
        start = comma + 1;
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

/// The edge of an edge operation: `--edge E` or `--vertices A,B`.
uint32_t chosen_edge(const Args& args, const Topology& t) {
    const std::string* index = args.value("edge");
    const std::string* pair = args.value("vertices");
    if (!index && !pair)
        throw UsageError("--op " + args.required("op") + " needs --edge E or --vertices A,B");
    if (index && pair) throw UsageError("--edge and --vertices both name the edge; give one");
    if (index) {
        const uint32_t e = parse_uint32("--edge", *index, 0, 0xfffffffeu);
        if (e >= t.num_edges())
            throw Error(ErrorCode::invalid_argument, "--edge: edge " + std::to_string(e) +
                                                         " is out of range (the cage has " +
                                                         std::to_string(t.num_edges()) + " edges)");
        return e;
    }
    const size_t comma = pair->find(',');
    if (comma == std::string::npos)
        throw UsageError("--vertices: expected A,B, got '" + *pair + "'");
    const uint32_t a = parse_uint32("--vertices", pair->substr(0, comma), 0, 0xfffffffeu);
    const uint32_t b = parse_uint32("--vertices", pair->substr(comma + 1), 0, 0xfffffffeu);
    const uint32_t e =
        a < t.num_vertices() && b < t.num_vertices() ? t.find_edge(a, b) : kInvalidIndex;
    if (e == kInvalidIndex)
        throw Error(ErrorCode::invalid_argument, "--vertices: no edge joins vertices " +
                                                     std::to_string(a) + " and " +
                                                     std::to_string(b));
    return e;
}

/// What `option` does not mean for `op`: a usage error rather than a silently ignored value.
void refuse_unused(const Args& args, const std::string& op,
                   std::initializer_list<const char*> used) {
    for (const char* option :
         {"faces", "edge", "vertices", "t", "split", "resolution", "density", "texture", "scheme"}) {
        if (!args.has(option)) continue;
        if (std::find_if(used.begin(), used.end(),
                         [&](const char* u) { return std::string(u) == option; }) == used.end())
            throw UsageError(std::string("--") + option + " does not apply to --op " + op);
    }
}

double parse_density(const std::string& text) {
    char* end = nullptr;
    const double x = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(x) || !(x > 0.0))
        throw UsageError("--density: expected a positive number of colors per unit area, got '" +
                         text + "'");
    return x;
}

/// A resolution change as an edit: the same cage, every element mapped to itself; colors
/// of elements whose resolution stays are the copied ones (resample.hpp).
EditResult same_topology_result(const Cage& cage, const MeshColors& old, MeshColors colors) {
    EditResult r;
    r.cage = cage;
    const ColorLayout &ol = old.layout(), &nl = colors.layout();
    const Topology& t = nl.topology();
    r.map.vertices.resize(t.num_vertices());
    for (uint32_t v = 0; v < t.num_vertices(); ++v) r.map.vertices[v] = v;
    r.map.edges.resize(t.num_edges());
    for (uint32_t e = 0; e < t.num_edges(); ++e) r.map.edges[e] = {e};
    r.map.faces.resize(t.num_faces());
    for (uint32_t f = 0; f < t.num_faces(); ++f) r.map.faces[f] = {f};
    uint64_t copied = t.num_vertices();
    for (uint32_t e = 0; e < t.num_edges(); ++e)
        if (ol.edge_resolution(e) == nl.edge_resolution(e)) copied += nl.edge_resolution(e) - 1;
    for (uint32_t f = 0; f < t.num_faces(); ++f)
        if (ol.face_resolution(f) == nl.face_resolution(f)) copied += nl.face_color_count(f);
    r.colors_copied = copied;
    r.colors_resampled = colors.num_colors() - copied;
    r.colors = std::move(colors);
    return r;
}

void write_map(JsonWriter& json, const EditResult& r) {
    uint64_t vertices_kept = 0, vertices_renumbered = 0, vertices_removed = 0;
    for (uint32_t v = 0; v < r.map.vertices.size(); ++v) {
        const uint32_t n = r.map.vertices[v];
        (n == kInvalidIndex ? vertices_removed : n == v ? vertices_kept : vertices_renumbered)++;
    }
    uint64_t faces_kept = 0, faces_changed = 0, faces_removed = 0;
    for (uint32_t f = 0; f < r.map.faces.size(); ++f) {
        const auto& n = r.map.faces[f];
        (n.empty() ? faces_removed : (n.size() == 1 && n[0] == f) ? faces_kept : faces_changed)++;
    }
    uint64_t edges_whole = 0, edges_split = 0, edges_removed = 0;
    for (const auto& n : r.map.edges)
        (n.empty() ? edges_removed : n.size() == 1 ? edges_whole : edges_split)++;
    json.key("map").begin_object();
    json.field("vertices_same_index", vertices_kept)
        .field("vertices_renumbered", vertices_renumbered)
        .field("vertices_removed", vertices_removed)
        .field("faces_same_index", faces_kept)
        .field("faces_changed", faces_changed)
        .field("faces_removed", faces_removed)
        .field("edges_one_new_edge", edges_whole)
        .field("edges_split", edges_split)
        .field("edges_removed", edges_removed);
    // Every old face whose index or shape changed, with the new faces covering it.
    json.key("faces").begin_array();
    for (uint32_t f = 0; f < r.map.faces.size(); ++f) {
        const auto& n = r.map.faces[f];
        if (n.size() == 1 && n[0] == f) continue;
        json.begin_object().field("old", f).key("new").begin_array();
        for (uint32_t x : n) json.value(x);
        json.end_array().end_object();
    }
    json.end_array();
    json.key("vertices").begin_array();
    for (uint32_t v = 0; v < r.map.vertices.size(); ++v) {
        if (r.map.vertices[v] == v) continue;
        json.begin_object().field("old", v);
        if (r.map.vertices[v] == kInvalidIndex)
            json.key("new").value(false);
        else
            json.field("new", r.map.vertices[v]);
        json.end_object();
    }
    json.end_array();
    json.end_object();
}

void write_counts(JsonWriter& json, const std::string& key, const Topology& t,
                  uint64_t num_colors) {
    json.key(key).begin_object();
    json.field("vertices", t.num_vertices())
        .field("edges", t.num_edges())
        .field("faces", t.num_faces())
        .field("colors", num_colors)
        .end_object();
}

int run_edit(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    const std::string& cage_path = args.required("cage");
    const std::string& op_name = args.required("op");
    const Op op = parse_choice<Op>("--op", op_name, op_names());
    const std::string& out_cage = args.required("out-cage");
    const std::string& out_colors = args.required("out");
    if (out_cage.size() < 4 || out_cage.compare(out_cage.size() - 4, 4, ".obj") != 0)
        throw UsageError("--out-cage: the cage is written as OBJ (tags kept); name it .obj, not '" +
                         out_cage + "'");
    if (out_cage == out_colors) throw UsageError("--out-cage and --out name the same file");
    float t = 0.5f;
    FaceSplit how = FaceSplit::quads;
    switch (op) {
        case Op::set_resolution:
            refuse_unused(args, op_name, {"faces", "resolution", "density", "texture", "scheme"});
            args.required("faces");
            if (int(args.has("resolution")) + int(args.has("density")) + int(args.has("texture")) !=
                1)
                throw UsageError(
                    "--op set-resolution needs one of --resolution R, --density D and --texture "
                    "TEX");
            if (args.has("resolution")) (void)parse_resolution(*args.value("resolution"));
            if (args.has("density")) (void)parse_density(*args.value("density"));
            break;
        case Op::subdivide_faces:
        case Op::delete_faces:
            refuse_unused(args, op_name, {"faces"});
            args.required("faces");
            break;
        case Op::split_face:
            refuse_unused(args, op_name, {"faces", "split"});
            args.required("faces");
            how = parse_choice<FaceSplit>("--split", args.value_or("split", "quads"),
                                          {{"u", FaceSplit::u},
                                           {"v", FaceSplit::v},
                                           {"quads", FaceSplit::quads},
                                           {"triangles", FaceSplit::triangles}});
            break;
        case Op::split_edge:
            refuse_unused(args, op_name, {"edge", "vertices", "t"});
            if (const std::string* text = args.value("t")) {
                char* end = nullptr;
                const double x = std::strtod(text->c_str(), &end);
                if (text->empty() || *end != '\0' || !(x > 0.0 && x < 1.0))
                    throw UsageError("--t: expected a number inside (0, 1), got '" + *text + "'");
                t = float(x);
            }
            break;
        case Op::collapse_edge:
        case Op::merge_triangles:
            refuse_unused(args, op_name, {"edge", "vertices"});
            break;
    }
    check_output_file("--out-cage", out_cage);
    check_output_file("--out", out_colors);

    const LoadedCage loaded = load_cage(cage_path, args);
    MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    const Topology& topology = *loaded.topology;
    // The edited colors beside the old ones (about as many) and the edit's plan, the new
    // cage and its topology (kEditBytesPerFace); the files are then written from them
    // without a copy (docs/performance.md, "Peak memory of `edit`").
    check_memory(
        "edit: mesh colors beside " + colors_path + "'s " + std::to_string(colors.num_colors()),
        uint64_t(colors.colors().size_bytes()) +
            uint64_t(topology.num_faces()) * kEditBytesPerFace);
    EditResult r;
    switch (op) {
        case Op::subdivide_faces:
            r = subdivide_faces(
                loaded.cage, colors,
                parse_index_list("--faces", args.required("faces"), topology.num_faces(), "face"));
            break;
        case Op::delete_faces:
            r = delete_faces(
                loaded.cage, colors,
                parse_index_list("--faces", args.required("faces"), topology.num_faces(), "face"));
            break;
        case Op::split_face:
            r = split_face(
                loaded.cage, colors,
                parse_index_list("--faces", args.required("faces"), topology.num_faces(), "face"),
                how);
            break;
        case Op::split_edge:
            r = split_edge(loaded.cage, colors, chosen_edge(args, topology), t);
            break;
        case Op::collapse_edge:
            r = collapse_edge(loaded.cage, colors, chosen_edge(args, topology));
            break;
        case Op::merge_triangles:
            r = merge_triangles(loaded.cage, colors, chosen_edge(args, topology));
            break;
        case Op::set_resolution: {
            const std::vector<uint32_t> faces =
                parse_index_list("--faces", args.required("faces"), topology.num_faces(), "face");
            std::vector<uint32_t> resolutions;
            if (const std::string* text = args.value("resolution")) {
                resolutions = {parse_resolution(*text)};
            } else if (const std::string* texture = args.value("texture")) {
                // As many colors per face as texels its UV polygon covers (bake's rule).
                const bake::TextureInfo info = bake::texture_info(*texture);
                resolutions =
                    bake::resolutions_for_texture(loaded.cage, topology, colors.layout().division(),
                                                  faces, info.width, info.height);
            } else {
                // Areas on the limit surface under the scheme rule, or on the cage without one.
                const SchemeChoice choice = choose_scheme(args, loaded);
                std::optional<subdiv::LimitSurface> surface;
                if (choice.scheme) {
                    check_scheme_fits(colors_path, colors.layout().division(), choice.scheme, true);
                    surface.emplace(build_surface(loaded, *choice.scheme, args));
                }
                resolutions = subdiv::resolutions_for_density(
                    surface ? &*surface : nullptr, loaded.cage, colors.layout(), faces,
                    parse_density(*args.value("density")));
            }
            r = same_topology_result(loaded.cage, colors,
                                     set_face_resolutions(colors, faces, resolutions));
            break;
        }
    }

    // The old colors go before the files are written (only their counts are reported);
    // the new ones are streamed to the file (save_mesh_colors), never encoded in memory.
    const uint64_t old_colors = colors.num_colors();
    colors = MeshColors();
    // Both files, or neither.
    AtomicFileSet files;
    {
        const std::string obj = io::format_obj(r.cage);
        write_file_atomically(files.add(out_cage), obj.data(), obj.size());
    }
    save_mesh_colors(files.add(out_colors), r.colors, args, out_colors);
    files.commit();

    if (args.has("json")) {
        JsonWriter json;
        json.begin_object();
        json.field("op", op_name).field("cage", out_cage).field("colors_file", out_colors);
        write_counts(json, "before", topology, old_colors);
        write_counts(json, "after", r.colors.topology(), r.colors.num_colors());
        json.field("colors_copied", r.colors_copied).field("colors_resampled", r.colors_resampled);
        write_map(json, r);
        json.end_object();
        print(json.str());
    } else if (!args.has("quiet")) {
        const Topology& nt = r.colors.topology();
        print("edit " + op_name + ": wrote " + out_cage + " (" + std::to_string(nt.num_vertices()) +
              " vertices, " + std::to_string(nt.num_faces()) + " faces) and " + out_colors + " (" +
              std::to_string(r.colors.num_colors()) +
              " colors: " + std::to_string(r.colors_copied) + " copied, " +
              std::to_string(r.colors_resampled) + " resampled)\n");
    }
    return 0;
}

}  // namespace

Command edit_command() {
    CommandSpec spec;
    spec.name = "edit";
    spec.usage = "FILE --cage CAGE --op OP [selection] --out-cage CAGE2 --out FILE2 [options]";
    spec.summary = "edit a painted cage's topology, keeping its colors";
    spec.description =
        "Apply one topology edit to CAGE and its mesh colors FILE (.mcol) and write the new cage "
        "(OBJ, tags carried over) and its mesh colors. Colors the edit does not touch are kept bit "
        "for bit; touched ones are resampled from the old colored surface. CAGE2 and FILE2 are "
        "written as one set: on any error neither is written.";
    spec.options = {
        {"cage", "CAGE", "the cage FILE was made for"},
        {"op", "OP",
         "set-resolution, subdivide-faces, split-face, split-edge, collapse-edge, delete-faces or "
         "merge-triangles"},
        {"faces", "LIST", "faces of the face operations: '0-9,14,20-25' or 'all'"},
        {"edge", "E",
         "edge of the edge operations, by index (see --json of a split, or --vertices)"},
        {"vertices", "A,B", "edge of the edge operations, by its two vertices"},
        {"t", "T", "split-edge: where, from the edge's lower vertex, in (0, 1) (default 0.5)"},
        {"split", "HOW",
         "split-face: u, v (a quad into two through its edge midpoints), quads (one per corner "
         "around the centre, default) or triangles (a fan from corner 0)"},
        {"resolution", "R", "set-resolution: the new resolution of the faces"},
        {"density", "D",
         "set-resolution: colors per unit area of the limit surface (of the cage with --scheme "
         "none), a power of two per face"},
        {"texture", "TEX",
         "set-resolution: about as many colors per face as texels its UVs cover in TEX (the "
         "cage needs UVs), a power of two per face"},
        scheme_option(),
        {"out-cage", "CAGE2", "the edited cage to write (.obj)"},
        {"out", "FILE2", "the edited mesh colors to write (.mcol)"},
        {"json", "", "print the counts and the old -> new map as JSON"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        "Operations (docs/cli.md, 'edit'):\n"
        "  set-resolution   --resolution R, --density D or --texture TEX for the faces; only\n"
        "                   what changes is resampled (raising interpolates, lowering uses\n"
        "                   the mip-map filter)\n"
        "  subdivide-faces  one level: quads into 4, triangles into 4 (or 3 quads), N-gons into\n"
        "                   N quads, at half the resolution: every color stays an old color\n"
        "  split-face       --split u|v|quads|triangles\n"
        "  split-edge       a vertex on the edge at --t; faces on it gain a corner\n"
        "  collapse-edge    the edge's two vertices become one at its middle\n"
        "  delete-faces     remove faces (and vertices no face uses any more)\n"
        "  merge-triangles  the two triangles on the edge become one quad\n"
        "Refused (exit 2, nothing written): indices out of range, an edit that would make the\n"
        "cage non-manifold or degenerate, a split that does not fit the face.\n\n"
        "Example:\n"
        "  meshcolors edit cube.mcol --cage data/opensubdiv-shapes/catmark_cube.obj \\\n"
        "    --op subdivide-faces --faces 0-2 --out-cage cube2.obj --out cube2.mcol\n";
    return {spec, run_edit};
}

}  // namespace meshcolors::cli
