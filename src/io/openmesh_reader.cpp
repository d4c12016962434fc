// PLY and OFF through OpenMesh's readers.
//
// OpenMesh's own importer changes the mesh when a face cannot be added to its half-edge
// structure (a non-manifold "complex" edge or vertex, or an orientation that disagrees
// with a neighbour): it re-adds the face on fresh copies of its vertices, and it silently
// drops faces with repeated or invalid vertices. A cage must be what the file says, so this
// importer records every face exactly as the reader hands it over, in file order, and
// reports the first face OpenMesh would have to change. The counts the file declares
// (which the readers pass to reserve()) are compared with what was read, so a reader that
// skips a face or stops early is an error too.

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "file_contents.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::io {

namespace {

using Mesh = OpenMesh::PolyMesh_ArrayKernelT<>;

/// Records faces verbatim and refuses (without changing the mesh) every face OpenMesh's
/// importer would have dropped or rebuilt on duplicated vertices.
class CageImporter : public OpenMesh::IO::ImporterT<Mesh> {
  public:
    explicit CageImporter(Mesh& mesh) : ImporterT<Mesh>(mesh), mesh_(mesh) {}

    /// The readers call this once with the counts from the file header. Nothing is
    /// reserved: a forged header must not make us allocate.
    void reserve(unsigned int num_vertices, unsigned int /*num_edges*/,
                 unsigned int num_faces) override {
        declared_vertices = num_vertices;
        declared_faces = num_faces;
        has_declared_counts = true;
    }

    OpenMesh::FaceHandle add_face(const VHandles& corners) override {
        const size_t face = face_sizes.size();
        face_sizes.push_back(static_cast<uint32_t>(
            std::min<size_t>(corners.size(), std::numeric_limits<uint32_t>::max())));
        for (const auto& v : corners) face_vertices.push_back(static_cast<uint32_t>(v.idx()));
        if (!problem.empty()) return OpenMesh::FaceHandle();

        if (corners.size() < 3) {
            report(face, ErrorCode::parse,
                   "has " + std::to_string(corners.size()) + " corners but needs at least 3");
            return OpenMesh::FaceHandle();
        }
        for (const auto& v : corners) {
            if (v.idx() < 0 || size_t(v.idx()) >= mesh_.n_vertices()) {
                report(face, ErrorCode::parse,
                       "references vertex " + std::to_string(v.idx()) + " but only " +
                           std::to_string(mesh_.n_vertices()) + " vertices are defined");
                return OpenMesh::FaceHandle();
            }
        }
        std::vector<int> sorted;
        sorted.reserve(corners.size());
        for (const auto& v : corners) sorted.push_back(v.idx());
        std::sort(sorted.begin(), sorted.end());
        const auto repeated = std::adjacent_find(sorted.begin(), sorted.end());
        if (repeated != sorted.end()) {
            report(face, ErrorCode::invalid_topology,
                   "(" + corner_list(corners) + ") repeats vertex " + std::to_string(*repeated));
            return OpenMesh::FaceHandle();
        }
        const OpenMesh::FaceHandle handle = mesh_.add_face(corners);
        if (!handle.is_valid())
            report(face, ErrorCode::invalid_topology,
                   "(" + corner_list(corners) +
                       ") cannot join the faces before it: it would make a non-manifold edge "
                       "or vertex, or its orientation disagrees with a neighbour");
        return handle;
    }

    std::vector<uint32_t> face_sizes;
    std::vector<uint32_t> face_vertices;
    unsigned int declared_vertices = 0;
    unsigned int declared_faces = 0;
    bool has_declared_counts = false;
    std::string problem;  ///< the first face at fault, empty if none
    ErrorCode problem_code = ErrorCode::parse;

  private:
    static std::string corner_list(const VHandles& corners) {
        std::string out = "vertices";
        for (const auto& v : corners) out += " " + std::to_string(v.idx());
        return out;
    }

    void report(size_t face, ErrorCode code, const std::string& what) {
        problem = "face " + std::to_string(face) + " " + what;
        problem_code = code;
    }

    Mesh& mesh_;
};

/// Silences OpenMesh's global log streams while it reads, restoring them afterwards.
class QuietOpenMesh {
  public:
    QuietOpenMesh()
        : err_(::omerr().is_enabled()), log_(::omlog().is_enabled()), out_(::omout().is_enabled()) {
        ::omerr().disable();
        ::omlog().disable();
        ::omout().disable();
    }
    ~QuietOpenMesh() {
        if (err_) ::omerr().enable();
        if (log_) ::omlog().enable();
        if (out_) ::omout().enable();
    }
    QuietOpenMesh(const QuietOpenMesh&) = delete;
    QuietOpenMesh& operator=(const QuietOpenMesh&) = delete;

  private:
    bool err_, log_, out_;
};

/// OpenMesh's IOManager, its readers (which keep per-file state) and its log streams are
/// process-wide: one read at a time.
std::mutex& openmesh_mutex() {
    static std::mutex mutex;
    return mutex;
}

/// OpenMesh's OFF reader takes a '#' comment for numbers and reads a different mesh (or
/// none) without complaint; refuse such files by name instead.
void reject_off_comments(const std::string& path, const std::string& text) {
    const size_t first_line_end = std::min(text.find('\n'), text.size());
    if (text.substr(0, first_line_end).find("BINARY") != std::string::npos)
        return;  // binary data may hold any byte
    const size_t hash = text.find('#');
    if (hash == std::string::npos) return;
    const size_t line = size_t(std::count(text.begin(), text.begin() + long(hash), '\n')) + 1;
    throw Error(ErrorCode::unsupported,
                path + ":" + std::to_string(line) +
                    ": '#' comments in OFF files are not supported (OpenMesh's OFF reader "
                    "misreads them)");
}

/// Whitespace-separated tokens of text[begin, end), counting stops at `limit`.
uint64_t count_tokens(const std::string& text, size_t begin, uint64_t limit) {
    uint64_t count = 0;
    bool in_token = false;
    for (size_t i = begin; i < text.size() && count < limit; ++i) {
        const bool blank = std::isspace(static_cast<unsigned char>(text[i])) != 0;
        if (!blank && !in_token) ++count;
        in_token = !blank;
    }
    return count;
}

/// A PLY property: a scalar of `size` bytes, or a list (a count of `count_size` bytes, then
/// items of `size` bytes each).
struct PlyProperty {
    bool is_list = false;
    uint64_t count_size = 0;
    uint64_t size = 0;
};

struct PlyElement {
    std::string name;
    uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

uint64_t ply_type_size(const std::string& type) {
    if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
    if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
    if (type == "int" || type == "uint" || type == "int32" || type == "uint32" || type == "float" ||
        type == "float32")
        return 4;
    if (type == "double" || type == "float64") return 8;
    return 0;
}

/// OpenMesh's readers do not notice a file that ends early: they repeat the last values
/// they read and hand over faces made of them. The faces it read give a lower bound on the
/// size of a complete file (values for ASCII, bytes for binary PLY); a file below that bound
/// is truncated. `face_sizes` are the corner counts OpenMesh passed for each face. Binary
/// OFF is not checked.
void check_complete(const std::string& path, const std::string& text, uint64_t num_vertices,
                    const std::vector<uint32_t>& face_sizes) {
    const auto truncated = [&path](uint64_t need, uint64_t have, const char* unit) {
        throw Error(ErrorCode::parse, path + ": the file ends early: it needs at least " +
                                          std::to_string(need) + " " + unit +
                                          " of data for its vertices and faces but holds " +
                                          std::to_string(have));
    };
    uint64_t face_corners = 0;
    for (const uint32_t n : face_sizes) face_corners += n;

    if (text.compare(0, 3, "ply") != 0) {  // OFF: keyword, nv nf ne, x y z..., n i0 i1...
        const size_t line_end = std::min(text.find('\n'), text.size());
        const std::string first_line = text.substr(0, line_end);
        if (first_line.find("BINARY") != std::string::npos) return;
        uint64_t header = 4;
        if (first_line.find("nOFF") != std::string::npos) ++header;  // a dimension follows
        const uint64_t need = 3 * num_vertices + face_sizes.size() + face_corners;
        const uint64_t have = count_tokens(text, 0, header + need);
        if (have < header + need) truncated(need, have - std::min(have, header), "values");
        return;
    }

    const size_t end = text.find("end_header");
    if (end == std::string::npos) return;  // OpenMesh would not have read it
    size_t data = text.find('\n', end);
    if (data == std::string::npos) return;
    ++data;
    std::istringstream header(text.substr(0, end));
    std::vector<PlyElement> elements;
    std::string format;
    for (std::string line; std::getline(header, line);) {
        std::istringstream tokens(line);
        std::string word;
        tokens >> word;
        if (word == "format") {
            tokens >> format;
        } else if (word == "element") {
            PlyElement element;
            tokens >> element.name >> element.count;
            elements.push_back(element);
        } else if (word == "property" && !elements.empty()) {
            PlyProperty property;
            std::string type;
            tokens >> type;
            if (type == "list") {
                std::string count_type, item_type;
                tokens >> count_type >> item_type;
                property.is_list = true;
                property.count_size = ply_type_size(count_type);
                property.size = ply_type_size(item_type);
            } else {
                property.size = ply_type_size(type);
            }
            elements.back().properties.push_back(property);
        }
    }
    const bool ascii = format == "ascii";
    // What each element needs at least: values (ASCII) or bytes (binary). The first list of
    // "face" holds the corners OpenMesh read; other lists count as empty.
    constexpr uint64_t kHuge = uint64_t(1) << 62;
    uint64_t need = 0;
    for (const PlyElement& element : elements) {
        uint64_t per_item = 0;
        uint64_t corner_size = 0;
        bool first_list = true;
        for (const PlyProperty& property : element.properties) {
            per_item += ascii ? 1 : (property.is_list ? property.count_size : property.size);
            if (property.is_list && first_list && element.name == "face")
                corner_size = ascii ? 1 : property.size;
            if (property.is_list) first_list = false;
        }
        uint64_t count = element.count;
        if (element.name == "vertex") count = num_vertices;
        if (element.name == "face") count = face_sizes.size();
        if (per_item && count > kHuge / per_item) return;  // beyond any real file
        need += count * per_item;
        if (element.name == "face") need += face_corners * corner_size;
        if (need > kHuge) return;
    }
    if (ascii) {
        const uint64_t have = count_tokens(text, data, need);
        if (have < need) truncated(need, have, "values");
    } else if (text.size() - data < need) {
        truncated(need, text.size() - data, "bytes");
    }
}

}  // namespace

Cage read_openmesh(const std::string& path) {
    // OpenMesh says only "false" for a missing file: find out why ourselves. The text is
    // also what the checks below look at.
    const std::string text = detail::read_file_contents(path);
    if (detail::lower_extension(path) == ".off") reject_off_comments(path, text);

    Mesh mesh;
    CageImporter importer(mesh);
    bool ok = false;
    {
        std::lock_guard<std::mutex> lock(openmesh_mutex());
        QuietOpenMesh quiet;
        OpenMesh::IO::Options options;  // positions and faces only
        try {
            ok = OpenMesh::IO::IOManager().read(path, importer, options);
        } catch (const std::bad_alloc&) {
            throw Error(ErrorCode::parse, path +
                                              ": OpenMesh ran out of memory reading it "
                                              "(element counts too large?)");
        }
    }
    // A file that ends early explains a bad face better than the face does.
    check_complete(path, text, mesh.n_vertices(), importer.face_sizes);
    if (!importer.problem.empty())
        throw Error(importer.problem_code, path + ": " + importer.problem);
    if (!ok) throw Error(ErrorCode::parse, path + ": OpenMesh cannot read it as PLY or OFF");
    if (importer.has_declared_counts) {
        if (mesh.n_vertices() != importer.declared_vertices)
            throw Error(ErrorCode::parse,
                        path + ": the file declares " + std::to_string(importer.declared_vertices) +
                            " vertices but " + std::to_string(mesh.n_vertices()) + " were read");
        if (importer.face_sizes.size() != importer.declared_faces)
            throw Error(ErrorCode::parse,
                        path + ": the file declares " + std::to_string(importer.declared_faces) +
                            " faces but " + std::to_string(importer.face_sizes.size()) +
                            " were read");
    }
    if (mesh.n_vertices() >= std::numeric_limits<uint32_t>::max())
        throw Error(ErrorCode::parse, path + ": more than 4294967295 vertices");

    Cage cage;
    cage.name = path;
    cage.positions.reserve(mesh.n_vertices());
    for (const auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            throw Error(ErrorCode::parse, path + ": vertex " + std::to_string(v.idx()) +
                                              " has a non-finite coordinate");
        cage.positions.emplace_back(p[0], p[1], p[2]);
    }
    cage.face_sizes = std::move(importer.face_sizes);
    cage.face_vertices = std::move(importer.face_vertices);
    return cage;
}

}  // namespace meshcolors::io
