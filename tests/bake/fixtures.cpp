#include "fixtures.hpp"

#include <cmath>
#include <filesystem>

#include "meshcolors/io/image.hpp"
#include "meshcolors/io/mesh_file.hpp"
#include "test_data.hpp"

namespace fs = std::filesystem;

namespace meshcolors::testing {

namespace {

std::string texture_dir() {
    static const std::string dir = scratch_dir("bake_textures");
    return dir;
}

}  // namespace

BakeCage load_bake_cage(const std::string& path) {
    BakeCage loaded;
    loaded.cage = io::read_cage(path);
    TopologyOptions options;
    options.allow_non_manifold_edges = true;
    options.allow_inconsistent_orientation = true;
    loaded.topology = std::make_shared<const Topology>(loaded.cage.topology(options));
    return loaded;
}

const BakeCage& cow() {
    static const BakeCage loaded = load_bake_cage(spot_cow());
    return loaded;
}

double smooth_function(double s, double t, uint32_t c) {
    const double pi = 3.14159265358979323846;
    if (c == 0) return 0.5 + 0.4 * std::sin(2.0 * pi * s) * std::cos(2.0 * pi * t);
    return 0.5 + 0.4 * std::cos(2.0 * pi * s) * std::sin(2.0 * pi * t);
}

std::string smooth_texture() {
    static const std::string path = [] {
        io::Image image;
        image.width = image.height = 512;
        image.channels = 2;
        image.pixels.resize(size_t(512) * 512 * 2);
        for (uint32_t y = 0; y < 512; ++y)
            for (uint32_t x = 0; x < 512; ++x)
                for (uint32_t c = 0; c < 2; ++c)
                    image.at(x, y, c) =
                        float(smooth_function((x + 0.5) / 512.0, (y + 0.5) / 512.0, c));
        const std::string p = texture_dir() + "/smooth.exr";
        io::write_image(p, image, io::PixelFormat::f32);
        return p;
    }();
    return path;
}

double linear_function(double s, double t) { return 0.2 + 0.3 * s + 0.4 * t; }

std::string linear_texture() {
    static const std::string path = [] {
        io::Image image;
        image.width = image.height = 256;
        image.channels = 1;
        image.pixels.resize(size_t(256) * 256);
        for (uint32_t y = 0; y < 256; ++y)
            for (uint32_t x = 0; x < 256; ++x)
                image.at(x, y, 0) = float(linear_function((x + 0.5) / 256.0, (y + 0.5) / 256.0));
        const std::string p = texture_dir() + "/linear.exr";
        io::write_image(p, image, io::PixelFormat::f32);
        return p;
    }();
    return path;
}

std::string constant_texture(uint8_t r, uint8_t g, uint8_t b) {
    const std::string path = texture_dir() + "/constant_" + std::to_string(r) + "_" +
                             std::to_string(g) + "_" + std::to_string(b) + ".png";
    if (fs::exists(path)) return path;
    io::Image image;
    image.width = image.height = 64;
    image.channels = 3;
    image.pixels.resize(size_t(64) * 64 * 3);
    for (size_t i = 0; i < size_t(64) * 64; ++i) {
        image.pixels[3 * i + 0] = float(r) / 255.0f;
        image.pixels[3 * i + 1] = float(g) / 255.0f;
        image.pixels[3 * i + 2] = float(b) / 255.0f;
    }
    io::write_image(path, image, io::PixelFormat::u8);
    return path;
}

}  // namespace meshcolors::testing
