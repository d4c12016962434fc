// `meshcolors sample`: evaluates mesh colors at points of the cage listed in a text file.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <utility>

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/evaluate.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/subdiv/limit_surface.hpp"

namespace meshcolors::cli {
namespace {

/// Reads a points file: one point per line, `face u v` or `face sub u v`; blank lines and
/// lines starting with '#' are skipped. Every point is checked against `layout`; errors are
/// Error(parse) or Error(invalid_argument) prefixed with "name:line: ".
class PointsReader {
  public:
    PointsReader(std::string name, const ColorLayout& layout)
        : name_(std::move(name)), layout_(layout) {}

    std::vector<FacePoint> read(std::istream& in) {
        std::vector<FacePoint> points;
        std::string line;
        while (std::getline(in, line)) {
            ++line_number_;
            std::vector<std::string> tokens = split(line);
            if (tokens.empty() || tokens[0][0] == '#') continue;
            points.push_back(parse_point(tokens));
        }
        if (in.bad()) fail(ErrorCode::io, "read error");
        return points;
    }

  private:
    static std::vector<std::string> split(const std::string& line) {
        std::vector<std::string> tokens;
        std::istringstream stream(line);
        std::string token;
        while (stream >> token) tokens.push_back(token);
        return tokens;
    }

    [[noreturn]] void fail(ErrorCode code, const std::string& message) const {
        throw Error(code, name_ + ":" + std::to_string(line_number_) + ": " + message);
    }

    uint64_t parse_index(const char* what, const std::string& text) const {
        uint64_t value = 0;
        for (char c : text) {
            if (c < '0' || c > '9') {
                fail(ErrorCode::parse,
                     std::string(what) + ": expected a whole number, got '" + text + "'");
            }
            value = std::min<uint64_t>(value * 10 + uint64_t(c - '0'), uint64_t(1) << 40);
        }
        return value;
    }

    float parse_parameter(const char* what, const std::string& text) const {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') {
            fail(ErrorCode::parse, std::string(what) + ": expected a number, got '" + text + "'");
        }
        if (!std::isfinite(value)) {  // nan, inf, and overflow (strtod gives HUGE_VAL)
            fail(ErrorCode::invalid_argument,
                 std::string(what) + " is not a finite number: '" + text + "'");
        }
        if (!(value >= 0.0 && value <= 1.0)) {
            fail(ErrorCode::invalid_argument,
                 std::string(what) + " " + text + " is outside [0, 1]");
        }
        return static_cast<float>(value);
    }

    FacePoint parse_point(const std::vector<std::string>& tokens) const {
        if (tokens.size() != 3 && tokens.size() != 4) {
            fail(ErrorCode::parse, "expected 3 values (face u v) or 4 (face sub u v), got " +
                                       std::to_string(tokens.size()));
        }
        const bool has_sub = tokens.size() == 4;
        const Topology& topology = layout_.topology();
        const uint64_t face = parse_index("face", tokens[0]);
        const uint64_t sub = has_sub ? parse_index("sub-face", tokens[1]) : 0;
        FacePoint p;
        p.u = parse_parameter("u", tokens[has_sub ? 2 : 1]);
        p.v = parse_parameter("v", tokens[has_sub ? 3 : 2]);
        if (face >= topology.num_faces()) {
            fail(ErrorCode::invalid_argument, "face " + tokens[0] + " is out of range (cage has " +
                                                  std::to_string(topology.num_faces()) + " faces)");
        }
        p.face = static_cast<uint32_t>(face);
        const uint32_t subfaces = layout_.num_subfaces(p.face);
        if (sub >= subfaces) {
            fail(ErrorCode::invalid_argument, "sub-face " + tokens[1] + " is out of range (face " +
                                                  tokens[0] + " has " + std::to_string(subfaces) +
                                                  (subfaces == 1 ? " sub-face)" : " sub-faces)"));
        }
        p.sub = static_cast<uint32_t>(sub);
        if (layout_.face_shape(p.face) == FaceShape::triangle &&
            double(p.u) + double(p.v) > 1.0 + 1e-6) {
            fail(ErrorCode::invalid_argument, "u + v = " + std::to_string(p.u + p.v) +
                                                  " is greater than 1 on triangle " + tokens[0]);
        }
        // The core's own check, in case it knows more than the tests above.
        try {
            validate_point(layout_, p, line_number_);
        } catch (const Error& e) {
            fail(e.code(), e.what());
        }
        return p;
    }

    std::string name_;
    const ColorLayout& layout_;
    size_t line_number_ = 0;
};

int run_sample(const Args& args) {
    const std::string& colors_path = args.single_positional("FILE");
    const std::string& cage_path = args.required("cage");
    const std::string& points_path = args.required("at");
    const Filter filter =
        parse_choice<Filter>("--filter", args.value_or("filter", "linear"),
                             {{"nearest", Filter::nearest}, {"linear", Filter::linear}});

    SchemeChoice choice = choose_scheme(args, cage_path);  // --scheme checked before reading
    const std::optional<subdiv::Scheme>& scheme = choice.scheme;

    const LoadedCage loaded = load_cage(cage_path, args);
    choice = choose_scheme(args, loaded);  // a NURBS cage has its exact surface
    const MeshColors colors = load_mesh_colors(colors_path, loaded.topology, args);
    std::optional<subdiv::LimitSurface> surface;
    if (scheme) {  // without one, the cage's polygons take either division
        check_scheme_fits(colors_path, colors.layout(), scheme, true);
        surface.emplace(build_surface(loaded, *scheme, args));
    }

    std::vector<FacePoint> points;
    if (points_path == "-") {
        points = PointsReader("<stdin>", colors.layout()).read(std::cin);
    } else {
        std::ifstream file(points_path);
        if (!file) {
            throw Error(ErrorCode::io,
                        "cannot open points file '" + points_path + "': " + std::strerror(errno));
        }
        points = PointsReader(points_path, colors.layout()).read(file);
    }

    const std::vector<float> values = evaluate(colors, points, filter);
    std::vector<subdiv::LimitPoint> limit;
    if (surface) {
        for (size_t i = 0; i < points.size(); ++i) {
            try {
                surface->validate(points[i], i);
            } catch (const Error& e) {
                throw Error(e.code(), points_path + ": " + e.what());
            }
        }
        limit = surface->evaluate(points);
    }
    const uint32_t channels = colors.channels();
    std::string out;
    char number[32];
    for (size_t i = 0; i < points.size(); ++i) {
        if (surface) {
            const subdiv::LimitPoint& lp = limit[i];
            const double xyz[6] = {lp.position.x, lp.position.y, lp.position.z,
                                   lp.normal.x,   lp.normal.y,   lp.normal.z};
            for (double x : xyz) {
                std::snprintf(number, sizeof number, "%.9g ", x);
                out += number;
            }
        }
        for (uint32_t c = 0; c < channels; ++c) {
            std::snprintf(number, sizeof number, c == 0 ? "%.9g" : " %.9g",
                          double(values[i * channels + c]));
            out += number;
        }
        out += '\n';
        if (out.size() > (1u << 16)) {
            print(out);
            out.clear();
        }
    }
    print(out);
    return 0;
}

}  // namespace

Command sample_command() {
    CommandSpec spec;
    spec.name = "sample";
    spec.usage = "FILE --cage CAGE --at POINTS [options]";
    spec.summary = "evaluate mesh colors at points of the cage";
    spec.description =
        "Evaluate the mesh colors in FILE (.mcol, made for CAGE) at the points listed in the "
        "file POINTS ('-': standard input) and print one line per point: its channel values "
        "separated by spaces.";
    spec.options = {
        {"cage", "CAGE", "the cage FILE was made for"},
        {"at", "POINTS", "points file, or - for standard input"},
        scheme_option(),
        {"filter", "F",
         "linear (default: bilinear per quad cell, linear per triangle cell) or nearest (the "
         "closest lattice color)"},
        allow_non_manifold_option(),
        allow_inconsistent_orientation_option(),
        strict_option(),
        quiet_option(),
    };
    spec.details =
        scheme_rule_help() + "\n" +
        "Points file: one point per line, 'face u v', or 'face sub u v' where sub picks the\n"
        "sub-face of a divided face (N-gons; every non-quad with --scheme catmark or\n"
        "bilinear; 0 otherwise). u and v lie in [0, 1]; on a triangle u + v <= 1. Blank lines\n"
        "and lines starting with # are skipped. With --scheme, each line starts with the\n"
        "limit position and normal: x y z nx ny nz, then the channel values.\n\n"
        "Example:\n"
        "  printf '0 0 0\\n0 0.5 0.5\\n' |\n"
        "    meshcolors sample cube.mcol --cage data/opensubdiv-shapes/catmark_cube.obj --at -\n";
    return {spec, run_sample};
}

}  // namespace meshcolors::cli
