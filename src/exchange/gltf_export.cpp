// glTF 2.0 binary (.glb) through tinygltf (Debian's libtinygltf: the shared library, so
// its JSON and stb dependencies stay inside it): the render mesh of the gl layer's
// tessellation, TEXCOORD_0 on the level-0 atlas, the PNG level images in the binary chunk.
// An atlas of several pages: one primitive per page (the triangles of the faces on it), each
// with its own material over its own page's texture (glTF has no UDIM tiles).

#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "asset_parts.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/gl/tessellation.hpp"
#include "meshcolors/io/image.hpp"

namespace meshcolors::exchange {
namespace {

// The one buffer of the .glb and the views into it (each 4-byte aligned, as accessors of
// 4-byte components require).
struct BinaryChunk {
    tinygltf::Model& model;

    int add_view(const void* data, size_t size, int target) {
        std::vector<unsigned char>& bytes = model.buffers[0].data;
        bytes.resize((bytes.size() + 3) & ~size_t(3), 0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = bytes.size();
        view.byteLength = size;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(data);
        bytes.insert(bytes.end(), p, p + size);
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    }

    // A float accessor of `components` per element over `values` (count * components).
    int add_floats(const std::vector<float>& values, int components, int type, bool bounds) {
        tinygltf::Accessor a;
        a.bufferView =
            add_view(values.data(), values.size() * sizeof(float), TINYGLTF_TARGET_ARRAY_BUFFER);
        a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
        a.count = values.size() / size_t(components);
        a.type = type;
        if (bounds) {
            a.minValues.assign(size_t(components), 0.0);
            a.maxValues.assign(size_t(components), 0.0);
            for (size_t i = 0; i < values.size(); ++i) {
                const size_t c = i % size_t(components);
                if (i < size_t(components) || values[i] < a.minValues[c])
                    a.minValues[c] = values[i];
                if (i < size_t(components) || values[i] > a.maxValues[c])
                    a.maxValues[c] = values[i];
            }
        }
        model.accessors.push_back(a);
        return int(model.accessors.size() - 1);
    }

    // An image in the binary chunk, with a texture over it through sampler 0.
    int add_texture(const std::vector<uint8_t>& png, const std::string& name) {
        tinygltf::Image image;
        image.name = name;
        image.mimeType = "image/png";
        image.bufferView = add_view(png.data(), png.size(), 0);
        model.images.push_back(image);
        tinygltf::Texture texture;
        texture.name = name;
        texture.sampler = 0;
        texture.source = int(model.images.size() - 1);
        model.textures.push_back(texture);
        return int(model.textures.size() - 1);
    }
};

}  // namespace

ExportResult export_glb(const std::string& path, const Cage& cage, const MeshColors& colors,
                        const subdiv::LimitSurface* surface, const atlas::MeshColorAtlas& atlas,
                        const ExportOptions& options) {
    if (asset_format(path) != AssetFormat::glb)
        throw Error(ErrorCode::invalid_argument, path + ": export_glb writes .glb files");
    detail::check_inputs(cage, colors, atlas);
    const uint32_t levels = detail::exported_levels(atlas, options);
    const uint64_t total = 2 + uint64_t(levels) * atlas.pages;
    detail::report(options, 0, total);

    gl::TessellationOptions tessellation;
    tessellation.subdivisions = options.subdivisions;
    const gl::RenderMesh mesh =
        gl::tessellate(cage, colors.layout(), surface, &atlas, tessellation);
    if (mesh.indices.empty())
        throw Error(ErrorCode::invalid_argument,
                    path + ": nothing to export (every face of " + cage.name + " is a hole)");
    const size_t V = mesh.vertices.size();
    std::vector<float> position(3 * V), normal(3 * V), uv0(2 * V), uv1;
    const glm::vec2 size0(float(atlas.width(0)), float(atlas.height(0)));
    for (size_t i = 0; i < V; ++i) {
        const gl::RenderVertex& v = mesh.vertices[i];
        std::memcpy(&position[3 * i], &v.position, 3 * sizeof(float));
        std::memcpy(&normal[3 * i], &v.normal, 3 * sizeof(float));
        // The level-0 texel coordinate ts + td, normalised on its own page (glTF's v = 0 is
        // the image's top row: the level images are stored top-down, so flip).
        const glm::vec2 uv = (v.ts + v.td) / size0;
        uv0[2 * i] = uv.x;
        uv0[2 * i + 1] = 1.0f - uv.y;
    }
    if (options.all_levels) {
        uv1.resize(2 * V);
        for (size_t i = 0; i < V; ++i) {
            uv1[2 * i] = mesh.vertices[i].td.x;
            uv1[2 * i + 1] = mesh.vertices[i].td.y;
        }
    }
    detail::report(options, 1, total);

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "meshcolors export";
    model.buffers.resize(1);
    BinaryChunk chunk{model};
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.attributes["POSITION"] = chunk.add_floats(position, 3, TINYGLTF_TYPE_VEC3, true);
    primitive.attributes["NORMAL"] = chunk.add_floats(normal, 3, TINYGLTF_TYPE_VEC3, false);
    primitive.attributes["TEXCOORD_0"] = chunk.add_floats(uv0, 2, TINYGLTF_TYPE_VEC2, false);
    if (options.all_levels)
        primitive.attributes["TEXCOORD_1"] = chunk.add_floats(uv1, 2, TINYGLTF_TYPE_VEC2, false);
    // The triangles of each page (a triangle lies in one face, so on one page), in order.
    const uint32_t pages = atlas.pages;
    std::vector<std::vector<uint32_t>> page_indices(pages);
    if (pages == 1) {
        page_indices[0].assign(mesh.indices.begin(), mesh.indices.end());
    } else {
        for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
            const gl::RenderVertex& v = mesh.vertices[mesh.indices[k]];
            const uint32_t page = atlas.blocks[atlas.face_block[v.face] + v.sub].page;
            page_indices[page].insert(page_indices[page].end(), &mesh.indices[k],
                                      &mesh.indices[k] + 3);
        }
    }
    std::vector<tinygltf::Primitive> primitives;
    for (uint32_t p = 0; p < pages; ++p) {
        if (page_indices[p].empty()) continue;
        tinygltf::Accessor a;
        a.bufferView =
            chunk.add_view(page_indices[p].data(), page_indices[p].size() * sizeof(uint32_t),
                           TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
        a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
        a.count = page_indices[p].size();
        a.type = TINYGLTF_TYPE_SCALAR;
        model.accessors.push_back(a);
        tinygltf::Primitive piece = primitive;
        piece.indices = int(model.accessors.size() - 1);
        piece.material = int(p);
        primitives.push_back(piece);
    }

    // Bilinear without mip-maps: a viewer's own mip chain would mix unrelated faces; the
    // atlas's levels need the 4D coordinates (docs/atlas.md, "Exporting").
    tinygltf::Sampler sampler;
    sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    sampler.wrapS = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
    model.samplers.push_back(sampler);
    // Textures page by page, level after level: page p's level l is texture l + p levels
    // (page 0's level 0 is texture 0, as with one page).
    std::vector<tinygltf::Value::Array> level_table(pages);
    for (uint32_t p = 0; p < pages; ++p) {
        for (uint32_t l = 0; l < levels; ++l) {
            detail::report(options, 2 + uint64_t(p) * levels + l, total);
            const std::string name =
                "meshcolors_level" + std::to_string(l) +
                (pages > 1 ? "_" + std::to_string(atlas::udim_tile(p)) : std::string());
            const int texture =
                chunk.add_texture(io::encode_image(".png", detail::level_image(atlas, l, p),
                                                   io::PixelFormat::u8, path + " (" + name + ")"),
                                  name);
            tinygltf::Value::Object entry;
            entry["level"] = tinygltf::Value(int(l));
            entry["texture"] = tinygltf::Value(texture);
            entry["width"] = tinygltf::Value(int(atlas.width(l)));
            entry["height"] = tinygltf::Value(int(atlas.height(l)));
            level_table[p].push_back(tinygltf::Value(std::move(entry)));
        }
    }

    for (uint32_t p = 0; p < pages; ++p) {
        tinygltf::Material material;
        material.name = pages > 1 ? "meshcolors_" + std::to_string(atlas::udim_tile(p))
                                  : std::string("meshcolors");
        material.pbrMetallicRoughness.baseColorTexture.index = int(p * levels);
        material.pbrMetallicRoughness.baseColorTexture.texCoord = 0;
        material.pbrMetallicRoughness.metallicFactor = 0.0;
        material.pbrMetallicRoughness.roughnessFactor = 1.0;
        material.doubleSided = true;
        if (options.all_levels) {
            // Where a shader finds every level and t_delta (docs/atlas.md, "Exporting").
            tinygltf::Value::Object meshcolors;
            meshcolors["levels"] = tinygltf::Value(std::move(level_table[p]));
            meshcolors["td_texcoord"] = tinygltf::Value(1);
            if (pages > 1) meshcolors["tile"] = tinygltf::Value(int(atlas::udim_tile(p)));
            tinygltf::Value::Object extras;
            extras["meshcolors"] = tinygltf::Value(std::move(meshcolors));
            material.extras = tinygltf::Value(std::move(extras));
        }
        model.materials.push_back(material);
    }

    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = cage.name;
    gltf_mesh.primitives = primitives;
    model.meshes.push_back(gltf_mesh);
    tinygltf::Node node;
    node.mesh = 0;
    node.name = cage.name;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, stream, false, true))
        throw Error(ErrorCode::internal, path + ": tinygltf could not serialise the model");
    const std::string bytes = stream.str();
    detail::report(options, total, total);
    write_file_atomically(path, bytes.data(), bytes.size());

    ExportResult result;
    result.format = AssetFormat::glb;
    result.files.push_back(path);
    result.vertices = V;
    result.faces = mesh.num_triangles();
    result.texcoords = V;
    result.levels = levels;
    result.width = atlas.width(0);
    result.height = atlas.height(0);
    result.pages = pages;
    return result;
}

}  // namespace meshcolors::exchange
