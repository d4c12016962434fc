// Options and input steps that several subcommands share.

#include <cstdio>

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::cli {

std::vector<Command> all_commands() {
    return {info_command(), new_command(), sample_command(), bake_command(), unbake_command(),
            render_command(), crackcheck_command(), pack_command()};
}

OptionSpec resolution_option() {
    return {"resolution", "R",
            "resolution of every face, 1 to " + std::to_string(kMaxResolution) +
                " (1: vertex colors only; powers of two allow mip-maps)"};
}

OptionSpec positioning_option() {
    return {"positioning", "P", "how quads interpolate: quad (bilinear, default) or triangle-pair"};
}

OptionSpec allow_non_manifold_option() {
    return {"allow-non-manifold", "", "accept edges shared by three or more faces"};
}

OptionSpec allow_inconsistent_orientation_option() {
    return {"allow-inconsistent-orientation", "",
            "accept neighbouring faces that disagree on orientation"};
}

OptionSpec quiet_option() { return {"quiet", "", "print nothing but the requested output"}; }

OptionSpec scheme_option() {
    return {"scheme", "S",
            "subdivision scheme: catmark, loop, bilinear, or none (default: the cage's own "
            "polygons)"};
}

std::optional<Scheme> parse_scheme_option(const Args& args) {
    const std::string text = args.value_or("scheme", "none");
    if (text == "none") return std::nullopt;
    try {
        return parse_scheme(text);
    } catch (const Error&) {
        throw UsageError("--scheme: '" + text + "' is not catmark, loop, bilinear or none");
    }
}

FaceDivision division_for(const std::optional<Scheme>& scheme) {
    return scheme ? face_division(*scheme) : FaceDivision::natural;
}

LimitSurface build_surface(const LoadedCage& cage, Scheme scheme, const Args& args) {
    SurfaceOptions options;
    options.scheme = scheme;
    options.topology = topology_options(args);
    return LimitSurface::build(cage.cage, options);
}

uint32_t parse_resolution(const std::string& text) {
    return parse_uint32("--resolution", text, 1, kMaxResolution);
}

Positioning parse_positioning(const std::string& text) {
    return parse_choice<Positioning>(
        "--positioning", text,
        {{"quad", Positioning::quad}, {"triangle-pair", Positioning::triangle_pair}});
}

const char* positioning_name(Positioning positioning) {
    return positioning == Positioning::triangle_pair ? "triangle-pair" : "quad";
}

TopologyOptions topology_options(const Args& args) {
    TopologyOptions options;
    options.allow_non_manifold_edges = args.has("allow-non-manifold");
    options.allow_inconsistent_orientation = args.has("allow-inconsistent-orientation");
    return options;
}

LoadedCage load_cage(const std::string& path, const TopologyOptions& options) {
    LoadedCage loaded;
    loaded.cage = read_cage(path);
    if (loaded.cage.name.empty()) loaded.cage.name = path;
    try {
        loaded.topology = std::make_shared<const Topology>(loaded.cage.topology(options));
    } catch (const Error& e) {
        // Point at the option that accepts what was rejected.
        const std::string message = e.what();
        if (e.code() == ErrorCode::invalid_topology) {
            if (!options.allow_non_manifold_edges &&
                message.find("non-manifold") != std::string::npos) {
                throw Error(e.code(), message + " (--allow-non-manifold accepts it)");
            }
            if (!options.allow_inconsistent_orientation &&
                message.find("orient") != std::string::npos) {
                throw Error(e.code(), message + " (--allow-inconsistent-orientation accepts it)");
            }
        }
        throw;
    }
    return loaded;
}

void print(const std::string& text) { std::fwrite(text.data(), 1, text.size(), stdout); }

// --- texture wrap ----------------------------------------------------------------------

OptionSpec wrap_option() {
    return {"wrap", "W",
            "what a 2D texture reads outside [0, 1]: repeat (default, as renderers do), clamp "
            "(the border texels extend) or mirror"};
}

WrapMode parse_wrap(const Args& args) {
    const std::string text = args.value_or("wrap", "repeat");
    if (const std::optional<WrapMode> mode = parse_wrap_mode(text)) return *mode;
    throw UsageError(args.command() + ": --wrap takes repeat, clamp or mirror, not '" + text + "'");
}

}  // namespace meshcolors::cli
