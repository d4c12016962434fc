// `meshcolors paint`: brush stamps and strokes from a text file, painted onto mesh colors
// at their positions on the limit surface (or the cage), written to a new .mcol file.

#include "meshcolors/core/paint.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "json.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/core/fill.hpp"
#include "meshcolors/core/memory.hpp"
#include "meshcolors/core/point_index.hpp"
#include "progress.hpp"

namespace meshcolors::cli {
namespace {

/// One line of a strokes file.
struct PaintCommand {
    size_t line = 0;
    bool is_stroke = false;
    float radius = 0.0f;
    float spacing = 0.0f;           // strokes only
    std::vector<float> values;      // one per channel
    std::vector<glm::vec3> points;  // the stamp's centre, or the stroke's polyline
};

/// Reads a strokes file (docs/cli.md, "paint"): `stamp x y z radius v1 [v2 ...]` and
/// `stroke radius spacing v1 [v2 ...] : x y z [x y z ...]`, one a line; blank lines and
/// lines starting with '#' are skipped. Errors are Error(parse) prefixed "name:line: ".
class StrokesReader {
  public:
    explicit StrokesReader(std::string name) : name_(std::move(name)) {}

    std::vector<PaintCommand> read(std::istream& in) {
        std::vector<PaintCommand> commands;
        std::string line;
        while (std::getline(in, line)) {
            ++line_;
            std::istringstream stream(line);
            std::vector<std::string> tokens;
            std::string token;
            while (stream >> token) tokens.push_back(token);
            if (tokens.empty() || tokens[0][0] == '#') continue;
            if (tokens[0] == "stamp") {
                commands.push_back(parse_stamp(tokens));
            } else if (tokens[0] == "stroke") {
                commands.push_back(parse_stroke(tokens));
            } else {
                fail("unknown command '" + tokens[0] + "' (expected stamp or stroke)");
            }
        }
        if (in.bad()) throw Error(ErrorCode::io, name_ + ": read error");
        if (commands.empty()) {
            throw Error(ErrorCode::parse, name_ + ": no stamp or stroke in the file");
        }
        return commands;
    }

  private:
    [[noreturn]] void fail(const std::string& message) const {
        throw Error(ErrorCode::parse, name_ + ":" + std::to_string(line_) + ": " + message);
    }

    float number(const std::string& what, const std::string& text) const {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') {
            fail(what + ": expected a number, got '" + text + "'");
        }
        if (!std::isfinite(value) || std::abs(value) > 3e38) {
            fail(what + " is not a finite number: '" + text + "'");
        }
        return float(value);
    }

    float positive(const std::string& what, const std::string& text) const {
        const float value = number(what, text);
        if (!(value > 0.0f)) fail(what + " " + text + " is not greater than 0");
        return value;
    }

    PaintCommand parse_stamp(const std::vector<std::string>& t) const {
        if (t.size() < 6) {
            fail("stamp: expected 'stamp x y z radius v1 [v2 ...]', got " +
                 std::to_string(t.size() - 1) + " values");
        }
        PaintCommand c;
        c.line = line_;
        c.points.push_back(glm::vec3(number("x", t[1]), number("y", t[2]), number("z", t[3])));
        c.radius = positive("radius", t[4]);
        for (size_t k = 5; k < t.size(); ++k) {
            c.values.push_back(number("value " + std::to_string(k - 4), t[k]));
        }
        return c;
    }

    PaintCommand parse_stroke(const std::vector<std::string>& t) const {
        const auto colon = std::find(t.begin(), t.end(), ":");
        if (colon == t.end()) {
            fail(
                "stroke: expected 'stroke radius spacing v1 [v2 ...] : x y z [x y z ...]' "
                "(no ':' before the points)");
        }
        const size_t head = size_t(colon - t.begin());
        if (head < 4) {
            fail("stroke: expected radius, spacing and at least one value before ':'");
        }
        const size_t coordinates = t.size() - head - 1;
        if (coordinates == 0 || coordinates % 3 != 0) {
            fail("stroke: expected x y z triples after ':', got " + std::to_string(coordinates) +
                 " numbers");
        }
        PaintCommand c;
        c.line = line_;
        c.is_stroke = true;
        c.radius = positive("radius", t[1]);
        c.spacing = positive("spacing", t[2]);
        for (size_t k = 3; k < head; ++k) {
            c.values.push_back(number("value " + std::to_string(k - 2), t[k]));
        }
        for (size_t k = head + 1; k < t.size(); k += 3) {
            c.points.push_back(
                glm::vec3(number("x", t[k]), number("y", t[k + 1]), number("z", t[k + 2])));
        }
        return c;
    }

    std::string name_;
    size_t line_ = 0;
};

float parse_opacity(const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !(value >= 0.0 && value <= 1.0)) {
        throw UsageError("--opacity: expected a number from 0 to 1, got '" + text + "'");
    }
    return float(value);
}

std::string point_text(const glm::vec3& p) {
    char text[96];
    std::snprintf(text, sizeof text, "(%.6g, %.6g, %.6g)", double(p.x), double(p.y), double(p.z));
    return text;
}

std::string number_text(float x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.6g", double(x));
    return text;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

int run_paint(const Args& args) {
    const auto start = std::chrono::steady_clock::now();
    const std::string& colors_path = args.single_positional("FILE");
    // Check every option value before reading anything.
    const std::string& cage_path = args.required("cage");
    const std::string& strokes_path = args.required("strokes");
    const std::string& out_path = args.required("out");
    Brush brush;
    brush.falloff =
        parse_choice<Falloff>("--falloff", args.value_or("falloff", "smooth"),
                              {{"constant", Falloff::constant}, {"smooth", Falloff::smooth}});
    brush.blend = parse_choice<BlendMode>("--blend", args.value_or("blend", "replace"),
                                          {{"replace", BlendMode::replace},
                                           {"add", BlendMode::add},
                                           {"multiply", BlendMode::multiply},
                                           {"max", BlendMode::max}});
    brush.opacity = parse_opacity(args.value_or("opacity", "1"));
    const bool quiet = args.has("quiet");
    SchemeChoice choice = choose_scheme(args, cage_path);  // --scheme checked before reading
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;
    check_output_file("--out", out_path);

    std::vector<PaintCommand> commands;
    {
        std::ifstream file(strokes_path);
        if (!file) {
            throw Error(ErrorCode::io,
                        "cannot open strokes file '" + strokes_path + "': " + std::strerror(errno));
        }
        commands = StrokesReader(strokes_path).read(file);
    }

    const LoadedCage loaded = load_cage(cage_path, args);
    choice = choose_scheme(args, loaded);  // a NURBS cage has its exact surface
    MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    for (const PaintCommand& c : commands) {
        if (c.values.size() != colors.channels()) {
            throw Error(ErrorCode::invalid_argument,
                        strokes_path + ":" + std::to_string(c.line) + ": " +
                            std::to_string(c.values.size()) + " values for " + colors_path +
                            "'s colors of " + std::to_string(colors.channels()) + " channels");
        }
    }

    // Where every color is: the limit surface with a scheme, the cage's polygons without,
    // computed on the fly for the blocks of colors a brush reaches (point_index.hpp:
    // BlockPointIndex, about 50 bytes per block of 256 colors; no position is held).
    const ColorLayout& layout = colors.layout();
    BlockPointIndexOptions options;
    check_memory("paint: the spatial index of " + std::to_string(colors.num_colors()) + " colors",
                 BlockPointIndex::memory_estimate(colors.num_colors(), options.block_size));
    std::optional<subdiv::LimitSurface> surface;
    PositionRange positions;
    if (scheme) {
        check_scheme_fits(colors_path, layout, scheme, true);
        surface.emplace(build_surface(loaded, *scheme, args));
        positions = [&](uint64_t b, uint64_t e, glm::vec3* out) {
            surface->color_positions(layout, b, e, out);
        };
    } else {
        positions = [&](uint64_t b, uint64_t e, glm::vec3* out) {
            color_positions(loaded.cage, layout, b, e, out);
        };
    }
    const auto index_start = std::chrono::steady_clock::now();
    BlockPointIndex index;
    {
        ProgressLine progress("paint: index", quiet);
        options.progress = progress.callback();
        options.breaks = {layout.num_vertex_colors(),
                          layout.num_vertex_colors() + layout.num_edge_colors()};
        index = BlockPointIndex::build(colors.num_colors(), positions, options);
    }
    const double index_seconds = seconds_since(index_start);

    // Every point of the file must be on the surface: within its radius of a color.
    for (const PaintCommand& c : commands) {
        for (size_t k = 0; k < c.points.size(); ++k) {
            if (index.any_within(c.points[k], c.radius)) continue;
            throw Error(ErrorCode::invalid_argument,
                        strokes_path + ":" + std::to_string(c.line) + ": " +
                            (c.is_stroke ? "stroke point " + std::to_string(k + 1) + " "
                                         : std::string("stamp centre ")) +
                            point_text(c.points[k]) + " is off the surface: no color of " +
                            colors_path + " lies within its radius " + number_text(c.radius) +
                            " (scheme " + choice.name() + ")");
        }
    }

    const auto paint_start = std::chrono::steady_clock::now();
    std::vector<uint64_t> reached;
    std::vector<uint32_t> redraw;
    uint64_t stamps = 0;
    struct Done {
        size_t line;
        bool is_stroke;
        uint64_t stamps;
        uint64_t colors;
    };
    std::vector<Done> done;
    {
        ProgressLine progress("paint", quiet);
        const ProgressFunction report = progress.callback();
        for (size_t k = 0; k < commands.size(); ++k) {
            const PaintCommand& c = commands[k];
            brush.radius = c.radius;
            brush.value = c.values;
            try {
                const PaintChange change = c.is_stroke
                                               ? stroke(colors, index, c.points, c.spacing, brush)
                                               : stamp(colors, index, c.points[0], brush);
                reached.insert(reached.end(), change.colors.begin(), change.colors.end());
                redraw.insert(redraw.end(), change.redraw_faces.begin(), change.redraw_faces.end());
                stamps += change.stamps;
                done.push_back({c.line, c.is_stroke, change.stamps, change.colors.size()});
            } catch (const Error& e) {
                throw Error(e.code(),
                            strokes_path + ":" + std::to_string(c.line) + ": " + e.what());
            }
            if (report && !report(k + 1, commands.size())) {
                throw Error(ErrorCode::cancelled, "paint: cancelled");
            }
        }
    }
    const double paint_seconds = seconds_since(paint_start);
    std::sort(reached.begin(), reached.end());
    reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
    std::sort(redraw.begin(), redraw.end());
    redraw.erase(std::unique(redraw.begin(), redraw.end()), redraw.end());

    save_mesh_colors(out_path, colors, args);  // atomic: no partial file on failure

    if (args.has("json")) {
        JsonWriter w;
        w.begin_object();
        w.field("file", colors_path);
        w.field("cage", loaded.cage.name);
        w.field("strokes", strokes_path);
        w.field("out", out_path);
        w.field("scheme", choice.name());
        w.field("scheme_source", choice.source);
        w.field("falloff", to_string(brush.falloff));
        w.field("blend", to_string(brush.blend));
        w.field("opacity", double(brush.opacity));
        w.field("colors", colors.num_colors());
        w.field("commands", uint64_t(commands.size()));
        w.field("stamps", stamps);
        w.field("colors_reached", uint64_t(reached.size()));
        w.field("faces_to_redraw", uint64_t(redraw.size()));
        w.field("index_depth", index.depth());
        w.field("index_blocks", index.blocks());
        w.field("index_bytes", uint64_t(index.memory_bytes()));
        w.field("index_seconds", index_seconds);
        w.field("paint_seconds", paint_seconds);
        w.field("seconds", seconds_since(start));
        w.key("lines").begin_array();
        for (const Done& d : done) {
            w.begin_object();
            w.field("line", uint64_t(d.line));
            w.field("command", d.is_stroke ? "stroke" : "stamp");
            w.field("stamps", d.stamps);
            w.field("colors", d.colors);
            w.end_object();
        }
        w.end_array();
        w.end_object();
        print(w.str());
    } else if (!quiet) {
        print("wrote " + out_path + ": " + std::to_string(commands.size()) + " commands (" +
              std::to_string(stamps) + " stamps) reached " + std::to_string(reached.size()) +
              " of " + std::to_string(colors.num_colors()) + " colors on " +
              std::to_string(redraw.size()) + " faces; " + to_string(brush.falloff) + " falloff, " +
              to_string(brush.blend) + " blend; " + choice.describe() + "\n");
    }
    return 0;
}

}  // namespace

Command paint_command() {
    CommandSpec spec;
    spec.name = "paint";
    spec.usage = "FILE --cage CAGE --strokes STROKES --out FILE2 [options]";
    spec.summary = "paint brush stamps and strokes onto mesh colors";
    spec.description =
        "Paint the stamps and strokes listed in STROKES onto the mesh colors in FILE (.mcol, "
        "made for CAGE) and write the result to FILE2. A stamp changes exactly the colors "
        "whose positions (on the limit surface with a scheme, on the cage's polygons "
        "without) lie within its radius of its centre. FILE2 is written atomically: on any "
        "error (a malformed line, a point off the surface) no file is left behind.";
    spec.options = {
        {"cage", "CAGE", "the cage FILE was made for"},
        {"strokes", "STROKES", "the strokes file (see below)"},
        {"out", "FILE2", "the .mcol file to write"},
        scheme_option(),
        {"falloff", "F", "constant or smooth (default: 1 at the centre to 0 at the rim)"},
        {"blend", "B", "replace (default), add, multiply or max"},
        {"opacity", "O", "the brush weight at its centre, 0 to 1 (default 1)"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        {"json", "", "print a JSON report instead of a line of text"},
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Strokes file: one command a line; blank lines and lines starting with # are skipped.\n"
        "  stamp x y z radius v1 [v2 ...]\n"
        "  stroke radius spacing v1 [v2 ...] : x y z [x y z ...]\n"
        "One value per channel (u8 colors: 0 to 1 for 0 to 255). A stroke stamps along its\n"
        "polyline every spacing x radius, and at its last point. Each stamp centre and each\n"
        "stroke point must lie within its radius of a color, else the line is an error.\n\n"
        "Example:\n"
        "  meshcolors paint cow.mcol --cage data/spot/cow.obj --strokes strokes.txt \\\n"
        "    --out cow-painted.mcol --blend max\n";
    return {spec, run_paint};
}

}  // namespace meshcolors::cli
