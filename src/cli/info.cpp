// `meshcolors info`: counts of a cage and of a color layout on it.

#include <algorithm>
#include <filesystem>
#include <optional>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/mesh_colors.hpp"
#include "meshcolors/nurbs/cage.hpp"

namespace meshcolors::cli {
namespace {

/// What a colors file adds to the report.
struct ColorsFileReport {
    std::string path;
    uint32_t channels = 0;
    ColorType type = ColorType::u8;
    uint64_t color_bytes = 0;  // bytes of color data in memory (colors x channels x type)
    uint64_t file_bytes = 0;   // size of the file on disk
};

/// What the CAD reader (io/cad.hpp) found: trimmed faces (drawn through their render
/// triangulations) and faces it refused.
struct CadReport {
    uint32_t trimmed_patches = 0;
    uint32_t trim_open_boundaries = 0;  // open patch boundaries of trimmed patches
    uint32_t refused_faces = 0;
};

std::optional<CadReport> cad_report(const Cage& cage) {
    if (!cage.nurbs || (cage.nurbs->render_meshes.empty() && cage.nurbs->refused_faces.empty()))
        return std::nullopt;
    const NurbsModel& model = *cage.nurbs;
    CadReport r;
    for (uint32_t p = 0; p < model.patches.size(); ++p)
        if (model.render_mesh(p) != nullptr) ++r.trimmed_patches;
    for (const OpenBoundary& open : model.open_boundaries)
        if (model.render_mesh(open.boundary.patch) != nullptr) ++r.trim_open_boundaries;
    r.refused_faces = uint32_t(model.refused_faces.size());
    return r;
}

struct InfoReport {
    std::string cage;
    uint32_t vertices = 0, edges = 0, faces = 0;
    uint32_t triangles = 0, quads = 0, ngons = 0;
    uint32_t boundary_edges = 0, non_manifold_edges = 0, unused_vertices = 0;
    uint32_t degenerate_edges = 0;            // collapsed span edges (NURBS poles)
    std::shared_ptr<const NurbsModel> nurbs;  // the cage's NURBS part, if any
    bool closed = false;
    bool has_uvs = false;
    uint64_t uv_count = 0;
    uint64_t tags = 0;
    Positioning positioning = Positioning::quad;
    FaceDivision division = FaceDivision::natural;
    uint32_t divided_faces = 0;  // faces that hold their colors in quad sub-faces
    uint32_t resolution_min = 0, resolution_max = 0;
    bool power_of_two = false;
    uint64_t colors_total = 0, colors_vertex = 0, colors_edge = 0, colors_face = 0;
    std::optional<ColorsFileReport> file;
    std::string scheme, scheme_source;  // empty with --colors (the file has its division)
    std::optional<CadReport> cad;
};

/// The name of a face division in the command's output.
const char* division_name(FaceDivision division) {
    return division == FaceDivision::quads ? "quads" : "natural";
}

InfoReport make_report(const LoadedCage& loaded, const ColorLayout& layout) {
    const Topology& topology = *loaded.topology;
    InfoReport r;
    r.cage = loaded.cage.name;
    r.vertices = topology.num_vertices();
    r.edges = topology.num_edges();
    r.faces = topology.num_faces();
    for (uint32_t f = 0; f < r.faces; ++f) {
        const uint32_t n = topology.face_size(f);
        (n == 3 ? r.triangles : n == 4 ? r.quads : r.ngons) += 1;
    }
    r.boundary_edges = topology.num_boundary_edges();
    r.non_manifold_edges = topology.num_non_manifold_edges();
    r.unused_vertices = topology.num_unused_vertices();
    r.degenerate_edges = topology.num_degenerate_edges();
    r.nurbs = loaded.cage.nurbs;
    r.closed = topology.is_closed();
    r.has_uvs = loaded.cage.has_uvs();
    r.uv_count = loaded.cage.uvs.size();
    r.tags = loaded.cage.tags.size();
    r.positioning = layout.positioning();
    r.division = layout.division();
    for (uint32_t f = 0; f < r.faces; ++f) {
        if (layout.face_shape(f) == FaceShape::divided) ++r.divided_faces;
    }
    const auto& res = layout.face_resolutions();
    if (!res.empty()) {
        r.resolution_min = *std::min_element(res.begin(), res.end());
        r.resolution_max = *std::max_element(res.begin(), res.end());
    }
    r.power_of_two = layout.is_power_of_two();
    r.colors_total = layout.num_colors();
    r.colors_vertex = layout.num_vertex_colors();
    r.colors_edge = layout.num_edge_colors();
    r.colors_face = layout.num_face_colors();
    r.cad = cad_report(loaded.cage);
    return r;
}

std::string format_json(const InfoReport& r) {
    JsonWriter w;
    w.begin_object();
    w.field("cage", r.cage);
    w.field("vertices", r.vertices).field("edges", r.edges).field("faces", r.faces);
    w.field("triangles", r.triangles).field("quads", r.quads).field("ngons", r.ngons);
    w.field("boundary_edges", r.boundary_edges);
    w.field("non_manifold_edges", r.non_manifold_edges);
    w.field("unused_vertices", r.unused_vertices);
    if (r.degenerate_edges || r.nurbs) w.field("degenerate_edges", r.degenerate_edges);
    w.field("closed", r.closed);
    w.field("uvs", r.has_uvs).field("uv_count", r.uv_count);
    w.field("tags", r.tags);
    w.field("positioning", positioning_name(r.positioning));
    w.field("division", division_name(r.division));
    if (!r.scheme.empty()) w.field("scheme", r.scheme).field("scheme_source", r.scheme_source);
    w.field("divided_faces", r.divided_faces);
    if (r.nurbs) {
        const NurbsModel& m = *r.nurbs;
        auto boundary = [&](const PatchBoundary& b) {
            w.begin_object();
            w.field("patch", b.patch).field("side", nurbs::to_string(b.side));
            w.field("name", m.patches[b.patch].name);
            w.end_object();
        };
        w.key("nurbs").begin_object();
        w.field("patches", uint32_t(m.patches.size()));
        w.field("span_faces", uint32_t(m.faces.size()));
        w.field("polygon_faces", m.first_face);
        w.field("join_tolerance", m.join_tolerance);
        w.key("joined_boundaries").begin_array();
        for (const PatchJoin& j : m.joins) {
            w.begin_object();
            w.key("a");
            boundary(j.a);
            w.key("b");
            boundary(j.b);
            w.field("reversed", j.reversed);
            w.end_object();
        }
        w.end_array();
        w.key("open_boundaries").begin_array();
        for (const OpenBoundary& o : m.open_boundaries) {
            w.begin_object();
            w.field("patch", o.boundary.patch).field("side", nurbs::to_string(o.boundary.side));
            w.field("name", m.patches[o.boundary.patch].name);
            w.field("reason", o.reason);
            w.end_object();
        }
        w.end_array();
        w.field("degenerate_edges", m.num_degenerate_edges);
        w.end_object();
    }
    w.key("resolution").begin_object();
    w.field("min", r.resolution_min).field("max", r.resolution_max);
    w.field("power_of_two", r.power_of_two);
    w.end_object();
    w.key("colors").begin_object();
    w.field("total", r.colors_total).field("vertex", r.colors_vertex);
    w.field("edge", r.colors_edge).field("face", r.colors_face);
    w.end_object();
    if (r.file) {
        w.key("file").begin_object();
        w.field("path", r.file->path);
        w.field("channels", r.file->channels);
        w.field("type", to_string(r.file->type));
        w.field("color_bytes", r.file->color_bytes);
        w.field("file_bytes", r.file->file_bytes);
        w.end_object();
    }
    if (r.cad) {
        w.key("cad").begin_object();
        w.field("trimmed_patches", r.cad->trimmed_patches);
        w.field("trim_open_boundaries", r.cad->trim_open_boundaries);
        w.field("refused_faces", r.cad->refused_faces);
        w.end_object();
    }
    w.end_object();
    return w.str();
}

std::string format_text(const InfoReport& r) {
    std::vector<std::pair<std::string, std::string>> rows;
    auto add = [&](const std::string& key, const std::string& value) {
        rows.emplace_back(key, value);
    };
    auto yes_no = [](bool b) { return std::string(b ? "yes" : "no"); };
    add("cage", r.cage);
    add("vertices", std::to_string(r.vertices));
    add("edges", std::to_string(r.edges));
    add("faces", std::to_string(r.faces));
    add("triangles", std::to_string(r.triangles));
    add("quads", std::to_string(r.quads));
    add("ngons", std::to_string(r.ngons));
    add("boundary edges", std::to_string(r.boundary_edges));
    add("non-manifold edges", std::to_string(r.non_manifold_edges));
    add("unused vertices", std::to_string(r.unused_vertices));
    if (r.degenerate_edges || r.nurbs) add("degenerate edges", std::to_string(r.degenerate_edges));
    if (r.nurbs) {
        const NurbsModel& m = *r.nurbs;
        add("nurbs patches", std::to_string(m.patches.size()));
        add("span faces", std::to_string(m.faces.size()) + " (after " +
                              std::to_string(m.first_face) + " polygon faces)");
        add("joined boundaries", std::to_string(m.joins.size()));
        add("open boundaries", std::to_string(m.open_boundaries.size()));
        for (const OpenBoundary& o : m.open_boundaries)
            add("open boundary", "patch " + std::to_string(o.boundary.patch) + " " +
                                     nurbs::to_string(o.boundary.side) + " (" +
                                     m.patches[o.boundary.patch].name + "): " + o.reason);
        add("join tolerance", format_number(m.join_tolerance));
    }
    add("closed", yes_no(r.closed));
    add("uvs", r.has_uvs ? "yes (" + std::to_string(r.uv_count) + " values)" : "no");
    add("tags", std::to_string(r.tags));
    add("positioning", positioning_name(r.positioning));
    if (!r.scheme.empty()) add("scheme", r.scheme + " (" + r.scheme_source + ")");
    add("division", division_name(r.division));
    add("divided faces", std::to_string(r.divided_faces));
    add("resolution min", std::to_string(r.resolution_min));
    add("resolution max", std::to_string(r.resolution_max));
    add("power of two", yes_no(r.power_of_two));
    add("colors total", std::to_string(r.colors_total));
    add("colors vertex", std::to_string(r.colors_vertex));
    add("colors edge", std::to_string(r.colors_edge));
    add("colors face", std::to_string(r.colors_face));
    if (r.file) {
        add("colors file", r.file->path);
        add("channels", std::to_string(r.file->channels));
        add("type", to_string(r.file->type));
        add("color bytes", std::to_string(r.file->color_bytes));
        add("file bytes", std::to_string(r.file->file_bytes));
    }
    if (r.cad) {
        add("cad trimmed patches", std::to_string(r.cad->trimmed_patches));
        add("cad trim boundaries", std::to_string(r.cad->trim_open_boundaries));
        add("cad refused faces", std::to_string(r.cad->refused_faces));
    }
    size_t width = 0;
    for (const auto& row : rows) width = std::max(width, row.first.size());
    std::string text;
    for (const auto& [key, value] : rows) {
        text += key + ":" + std::string(width - key.size() + 1, ' ') + value + "\n";
    }
    return text;
}

int run_info(const Args& args) {
    const std::string& cage_path = args.single_positional("CAGE");
    const std::string* colors_path = args.value("colors");
    if (colors_path && args.has("resolution")) {
        throw UsageError(
            "info: --resolution and --colors cannot be combined (the colors "
            "file has its own resolutions)");
    }
    if (colors_path && args.has("positioning")) {
        throw UsageError(
            "info: --positioning and --colors cannot be combined (the colors "
            "file has its own positioning)");
    }
    // Check every option value before reading anything.
    const uint32_t resolution = parse_resolution(args.value_or("resolution", "1"));
    const Positioning positioning = parse_positioning(args.value_or("positioning", "quad"));
    if (colors_path && args.has("scheme")) {
        throw UsageError(
            "info: --scheme and --colors cannot be combined (the colors file has its own face "
            "division)");
    }
    (void)choose_scheme(args, cage_path);  // --scheme checked before reading

    LoadedCage loaded = load_cage(cage_path, args);
    const SchemeChoice choice = choose_scheme(args, loaded);  // NURBS: the exact surface
    const FaceDivision division = division_for(choice.scheme);
    InfoReport report;
    if (colors_path) {
        // The report reads faces from the topology, which holds its own corner array, and
        // no position: the cage's corner lists and positions go before the colors are read
        // (peak memory, docs/performance.md).
        std::vector<uint32_t>().swap(loaded.cage.face_vertices);
        std::vector<uint32_t>().swap(loaded.cage.face_sizes);
        std::vector<glm::vec3>().swap(loaded.cage.positions);
        const MeshColors colors = load_mesh_colors(*colors_path, loaded.topology, args);
        report = make_report(loaded, colors.layout());
        ColorsFileReport file;
        file.path = *colors_path;
        file.channels = colors.channels();
        file.type = colors.type();
        file.color_bytes = colors.colors().size_bytes();
        std::error_code ec;
        const auto size = std::filesystem::file_size(*colors_path, ec);
        file.file_bytes = ec ? 0 : uint64_t(size);
        report.file = file;
    } else {
        report =
            make_report(loaded, ColorLayout::uniform(loaded.topology, resolution, positioning, division));
        report.scheme = choice.name();
        report.scheme_source = choice.source;
    }
    print(args.has("json") ? format_json(report) : format_text(report));
    return 0;
}

}  // namespace

Command info_command() {
    CommandSpec spec;
    spec.name = "info";
    spec.usage = "CAGE [--resolution R | --colors FILE] [options]";
    spec.summary = "counts of a cage and of the mesh colors on it";
    spec.description =
        "Print the counts of a cage (vertices, edges, faces, boundary, UVs, tags) and of the "
        "mesh colors on it: either a uniform layout at resolution R (default 1) or the "
        "layout stored in a .mcol file.";
    spec.options = {
        resolution_option(),
        {"colors", "FILE", "report the mesh colors stored in FILE (made for CAGE)"},
        positioning_option(),
        scheme_option(),
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        {"json", "", "print a JSON object instead of key: value lines"},
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Example:\n"
        "  meshcolors info data/opensubdiv-shapes/catmark_cube.obj --resolution 4 --json\n";
    return {spec, run_info};
}

}  // namespace meshcolors::cli
