// Options and input steps that several subcommands share.

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "commands.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "progress.hpp"
#include "usd_tool.hpp"

namespace meshcolors::cli {

std::vector<Command> all_commands() {
    // One command a line, in the order --help lists them.
    std::vector<Command> commands;
    commands.push_back(info_command());
    commands.push_back(new_command());
    commands.push_back(sample_command());
    commands.push_back(bake_command());
    commands.push_back(unbake_command());
    commands.push_back(render_command());
    commands.push_back(crackcheck_command());
    commands.push_back(pack_command());
    commands.push_back(export_command());
    commands.push_back(edit_command());
    commands.push_back(transfer_command());
    commands.push_back(paint_command());
    commands.push_back(batch_command());
    return commands;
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

OptionSpec strict_option() {
    return {"strict", "",
            "refuse cage files with statements meshcolors does not read (default: a warning)"};
}

void warn(const Args& args, const std::string& text) {
    if (!args.has("quiet")) std::fprintf(stderr, "meshcolors: warning: %s\n", text.c_str());
}

namespace {
// Files of at least this many bytes show progress while read or written.
constexpr uint64_t kProgressBytes = uint64_t(1) << 26;
}  // namespace

MeshColors load_mesh_colors(const std::string& path, std::shared_ptr<const Topology> topology,
                            const Args& args) {
    std::error_code error;
    const uintmax_t size = std::filesystem::file_size(path, error);
    ProgressLine progress("load " + path, args.has("quiet"));
    return read_mesh_colors(
        path, std::move(topology),
        !error && size >= kProgressBytes ? progress.callback() : ProgressFunction());
}

void save_mesh_colors(const std::string& path, const MeshColors& colors, const Args& args,
                      const std::string& shown) {
    ProgressLine progress("save " + (shown.empty() ? path : shown), args.has("quiet"));
    write_mesh_colors(
        path, colors,
        colors.colors().size_bytes() >= kProgressBytes ? progress.callback() : ProgressFunction());
}

io::PixelFormat pixel_format_for(const std::string& path) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    std::string ext;
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash))
        ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == "exr" || ext == "hdr" || ext == "tif" || ext == "tiff" || ext == "pfm")
        return io::PixelFormat::f32;
    return io::PixelFormat::u8;
}

void write_output_image(const Args& args, const std::string& path, const io::Image& image,
                        AtomicFileSet* set) {
    const io::PixelFormat format = pixel_format_for(path);
    if (format == io::PixelFormat::u8) {
        uint64_t outside = 0;
        for (float x : image.pixels) outside += !(x >= 0.0f && x <= 1.0f);
        if (outside > 0)
            warn(args, path + ": " + std::to_string(outside) +
                           " samples outside [0, 1] are clipped in this 8-bit format; write "
                           ".exr or .tif to keep them");
    }
    io::write_image(path, image, format, set);
}

OptionSpec scheme_option() {
    return {"scheme", "S",
            "subdivision scheme: catmark, loop, bilinear, or none (the cage's own polygons); "
            "default: the cage's file name prefix (catmark_, loop_, bilinear_), else none"};
}

std::string SchemeChoice::name() const { return scheme ? to_string(*scheme) : "none"; }

std::string SchemeChoice::describe() const { return "scheme: " + name() + " (" + source + ")"; }

SchemeChoice choose_scheme(const Args& args, const std::string& cage_path) {
    SchemeChoice choice;
    if (const std::string* text = args.value("scheme")) {
        choice.source = "the --scheme option";
        if (*text == "none") return choice;
        try {
            choice.scheme = subdiv::parse_scheme(*text);
        } catch (const Error&) {
            throw UsageError("--scheme: '" + *text + "' is not catmark, loop, bilinear or none");
        }
        return choice;
    }
    if (is_usd_path(cage_path)) {
        // A USD mesh says its scheme (subdivisionScheme): docs/usd.md.
        const std::string scheme = usd_cage(cage_path).scheme;
        choice.source = "the USD mesh's subdivisionScheme";
        if (scheme != "none") choice.scheme = subdiv::parse_scheme(scheme);
        return choice;
    }
    try {
        choice.scheme = subdiv::scheme_from_file_name(cage_path);
        choice.source =
            std::string("from the file name prefix '") + to_string(*choice.scheme) + "_'";
    } catch (const Error&) {
        choice.source = "default: the cage's own polygons";
    }
    return choice;
}

SchemeChoice choose_scheme(const Args& args, const LoadedCage& cage) {
    SchemeChoice choice = choose_scheme(args, cage.cage.name);
    if (args.has("scheme") || !cage.cage.has_nurbs()) return choice;
    const uint32_t polygons = cage.cage.nurbs->first_face;
    choice.scheme = subdiv::Scheme::catmark;
    choice.source =
        "the cage's NURBS surfaces, exact; " +
        (polygons ? std::string("catmark for its ") + std::to_string(polygons) + " polygon faces"
                  : std::string("no polygon faces"));
    return choice;
}

void check_scheme_fits(const std::string& path, FaceDivision division,
                       const std::optional<subdiv::Scheme>& scheme, bool polygons) {
    const FaceDivision wanted = division_for(scheme);
    if (division == wanted) return;
    const std::string name = scheme ? to_string(*scheme) : "none";
    const std::string fits = division == FaceDivision::natural
                                 ? (polygons ? "--scheme none (the cage's own polygons) or "
                                               "--scheme loop (triangle cages)"
                                             : "--scheme loop (triangle cages)")
                                 : "--scheme catmark or --scheme bilinear";
    throw Error(ErrorCode::invalid_argument,
                path + " divides faces as '" + to_string(division) + "' but the " +
                    (scheme ? name + " surface" : std::string("cage's own polygons")) +
                    " need" + (scheme ? "s" : "") + " '" + to_string(wanted) + "': use " + fits +
                    ", or make it again with --scheme " + name);
}

std::string scheme_rule_help() {
    return "Without --scheme the scheme follows the cage's file name, as OpenSubdiv's shapes\n"
           "are named (catmark_*, loop_*, bilinear_*), else none: the cage's own polygons.\n"
           "The output says which scheme was chosen and why.\n";
}

bool is_mesh_colors_file(const std::string& path) {
    // docs/file-format.md: every .mcol file starts with these 8 bytes.
    static constexpr char kMagic[8] = {'M', 'C', 'O', 'L', 'O', 'R', 'S', '\0'};
    std::ifstream file(path, std::ios::binary);
    char head[8] = {};
    return file.read(head, sizeof head) && std::memcmp(head, kMagic, sizeof head) == 0;
}

FaceDivision division_for(const std::optional<subdiv::Scheme>& scheme) {
    return scheme ? subdiv::face_division(*scheme) : FaceDivision::natural;
}

subdiv::LimitSurface build_surface(const LoadedCage& cage, subdiv::Scheme scheme,
                                   const Args& args) {
    subdiv::SurfaceOptions options;
    options.scheme = scheme;
    options.topology = topology_options(args);
    return subdiv::LimitSurface::build(cage.cage, options);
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

LoadedCage load_cage(const std::string& path, const Args& args) {
    const TopologyOptions options = topology_options(args);
    io::CageReadOptions read_options;
    read_options.strict = args.has("strict");
    read_options.warn = [&args](const std::string& text) { warn(args, text); };
    LoadedCage loaded;
    loaded.cage = is_usd_path(path) ? usd_cage(path).cage : io::read_cage(path, read_options);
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

namespace {

/// The directory a path lies in ("." for a bare name).
std::string parent_of(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

[[noreturn]] void fail_output(const std::string& option, const std::string& path,
                              const std::string& why) {
    throw Error(ErrorCode::io, option + ": cannot write " + path + ": " + why);
}

void check_writable_directory(const std::string& option, const std::string& path,
                              const std::string& dir) {
    struct stat info{};
    if (::stat(dir.c_str(), &info) != 0)
        fail_output(option, path, "directory " + dir + " does not exist");
    if (!S_ISDIR(info.st_mode)) fail_output(option, path, dir + " is not a directory");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        fail_output(option, path, "directory " + dir + ": " + std::strerror(errno));
}

}  // namespace

void check_output_file(const std::string& option, const std::string& path) {
    if (path.empty()) fail_output(option, "''", "empty path");
    struct stat info{};
    if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode))
        fail_output(option, path, "it is a directory");
    check_writable_directory(option, path, parent_of(path));
}

void check_output_directory(const std::string& option, const std::string& path) {
    if (path.empty()) fail_output(option, "''", "empty path");
    struct stat info{};
    if (::stat(path.c_str(), &info) == 0) {
        if (!S_ISDIR(info.st_mode)) fail_output(option, path, "it is not a directory");
        check_writable_directory(option, path, path);
        return;
    }
    // Created with its missing parents: the nearest existing ancestor must take them.
    std::string ancestor = parent_of(path);
    while (::stat(ancestor.c_str(), &info) != 0 && ancestor != "." && ancestor != "/")
        ancestor = parent_of(ancestor);
    check_writable_directory(option, path, ancestor);
}

void print(const std::string& text) { std::fwrite(text.data(), 1, text.size(), stdout); }

std::string format_number(double x) {
    char text[64];
    std::snprintf(text, sizeof text, "%.6g", x);
    return text;
}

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
