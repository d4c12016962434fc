// Input steps of the rt commands (rt_inputs.hpp).

#include "rt_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "meshcolors/core/error.hpp"
#include "meshcolors/core/file_format.hpp"

namespace meshcolors::cli {
namespace {

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
        const size_t end = text.find(sep, start);
        parts.push_back(text.substr(start, end - start));
        if (end == std::string::npos) break;
        start = end + 1;
    }
    return parts;
}

}  // namespace

std::pair<uint32_t, uint32_t> parse_size(const std::string& what, const std::string& text) {
    const std::vector<std::string> parts = split(text, 'x');
    if (parts.size() == 1) {
        const uint32_t n = parse_uint32(what, parts[0], 1, 16384);
        return {n, n};
    }
    if (parts.size() != 2) throw UsageError(what + ": expected WxH, got '" + text + "'");
    return {parse_uint32(what, parts[0], 1, 16384), parse_uint32(what, parts[1], 1, 16384)};
}

double parse_double(const std::string& what, const std::string& text) {
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end == text.c_str() || *end != '\0')
        throw UsageError(what + ": expected a number, got '" + text + "'");
    if (!std::isfinite(value)) throw UsageError(what + ": '" + text + "' is not finite");
    return value;
}

rt::View parse_view(const std::string& text) {
    const std::vector<std::string> parts = split(text, ',');
    if (parts.size() != 2 && parts.size() != 3)
        throw UsageError("--view: expected AZ,EL or AZ,EL,DIST, got '" + text + "'");
    rt::View v;
    v.azimuth_degrees = parse_double("--view azimuth", parts[0]);
    v.elevation_degrees = parse_double("--view elevation", parts[1]);
    if (v.elevation_degrees < -90.0 || v.elevation_degrees > 90.0)
        throw UsageError("--view: elevation " + parts[1] + " is outside [-90, 90]");
    if (parts.size() == 3) {
        v.distance = parse_double("--view distance", parts[2]);
        if (!(v.distance > 0.0)) throw UsageError("--view: distance must be positive");
    }
    return v;
}

SchemeChoice rt_scheme(const Args& args, const LoadedCage& cage, const std::string* mcol_path) {
    SchemeChoice choice = choose_scheme(args, cage);
    if (choice.scheme) return choice;
    const Topology& topology = *cage.topology;
    bool triangles = topology.num_faces() > 0;
    for (uint32_t f = 0; f < topology.num_faces() && triangles; ++f)
        triangles = topology.face_size(f) == 3;
    const char* fits = triangles ? "loop" : "catmark";
    if (args.has("scheme"))
        throw UsageError(args.command() +
                         ": --scheme none has no limit surface to ray-trace (use --scheme " + fits +
                         (triangles ? "" : " or bilinear") + ")");
    if (mcol_path && is_mesh_colors_file(*mcol_path)) {
        const MeshColorsFileInfo info = read_mesh_colors_info(*mcol_path);
        if (info.division == FaceDivision::quads) {
            choice.scheme = subdiv::Scheme::catmark;
            choice.source =
                "the quad face division of " + *mcol_path + ", as catmark divides faces";
            return choice;
        }
        if (triangles) {
            choice.scheme = subdiv::Scheme::loop;
            choice.source = "the natural face division of " + *mcol_path +
                            " on an all-triangle cage, as loop divides faces";
            return choice;
        }
    }
    choice.scheme = triangles ? subdiv::Scheme::loop : subdiv::Scheme::catmark;
    choice.source = std::string("default for ray tracing: ") + fits + " (the cage's own polygons " +
                    "have no limit surface; " +
                    (triangles ? "all faces are triangles" : "not all faces are triangles") + ")";
    return choice;
}

void check_division(const std::string& path, const MeshColors& colors, subdiv::Scheme scheme) {
    check_scheme_fits(path, colors.layout(), scheme, false);
}

rt::Texture to_texture(io::Image image, WrapMode wrap) {
    rt::TextureImage t;
    t.width = image.width;
    t.height = image.height;
    t.channels = std::min(image.channels, rt::kMaxTextureChannels);
    if (t.channels == image.channels) {
        t.pixels = std::move(image.pixels);
    } else {
        t.pixels.resize(size_t(t.width) * t.height * t.channels);
        for (size_t i = 0; i < size_t(t.width) * t.height; ++i)
            for (uint32_t c = 0; c < t.channels; ++c)
                t.pixels[i * t.channels + c] = image.pixels[i * image.channels + c];
    }
    return rt::Texture(std::move(t), wrap);
}

OptionSpec displacement_channel_option() {
    return {"channel", "N",
            "displacement channel to use (default 0; a file with several channels says which "
            "one is used)"};
}

uint32_t parse_displacement_channel(const Args& args) {
    return parse_uint32("--channel", args.value_or("channel", "0"), 0, 65535);
}

namespace {

void check_channel(const std::string& path, uint32_t channels, uint32_t channel,
                   const std::function<void(const std::string&)>& note) {
    if (channel >= channels)
        throw Error(ErrorCode::invalid_argument,
                    path + " has " + std::to_string(channels) +
                        (channels == 1 ? " channel" : " channels") + "; --channel " +
                        std::to_string(channel) + " is out of range (0 .. " +
                        std::to_string(channels - 1) + ")");
    if (channels > 1 && note)
        note("displacement: " + path + " has " + std::to_string(channels) +
             " channels; using channel " + std::to_string(channel) + " (--channel N)");
}

}  // namespace

std::shared_ptr<const rt::DisplacementMap> load_displacement(
    const std::string& path, const LoadedCage& cage, const subdiv::LimitSurface& surface,
    subdiv::Scheme scheme, uint32_t channel, WrapMode wrap,
    const std::function<void(const std::string&)>& note) {
    if (is_mesh_colors_file(path)) {
        auto colors = std::make_shared<const MeshColors>(read_mesh_colors(path, cage.topology));
        check_division(path, *colors, scheme);
        check_channel(path, colors->channels(), channel, note);
        return std::make_shared<const rt::DisplacementMap>(
            rt::DisplacementMap::from_mesh_colors(std::move(colors), Filter::linear, channel));
    }
    if (!surface.has_uvs())
        throw Error(ErrorCode::invalid_argument, path + ": a displacement texture needs UVs, and " +
                                                     cage.cage.name + " has none");
    io::Image image = io::read_image(path);
    check_channel(path, image.channels, channel, note);
    if (channel >= rt::kMaxTextureChannels)
        throw Error(ErrorCode::invalid_argument,
                    path + ": --channel " + std::to_string(channel) + " is beyond the " +
                        std::to_string(rt::kMaxTextureChannels) + " channels a texture may have");
    auto texture = std::make_shared<const rt::Texture>(to_texture(std::move(image), wrap));
    return std::make_shared<const rt::DisplacementMap>(
        rt::DisplacementMap::from_texture(std::move(texture), surface, channel));
}

}  // namespace meshcolors::cli
