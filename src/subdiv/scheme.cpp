#include "meshcolors/subdiv/scheme.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

#include "meshcolors/core/error.hpp"

namespace meshcolors::subdiv {

const char* to_string(Scheme s) noexcept {
    switch (s) {
        case Scheme::catmark: return "catmark";
        case Scheme::loop: return "loop";
        case Scheme::bilinear: return "bilinear";
    }
    return "?";
}

Scheme parse_scheme(const std::string& name) {
    std::string n = name;
    std::transform(n.begin(), n.end(), n.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (n == "catmark" || n == "catmull-clark" || n == "catmullclark") return Scheme::catmark;
    if (n == "loop") return Scheme::loop;
    if (n == "bilinear") return Scheme::bilinear;
    throw Error(ErrorCode::invalid_argument,
                "unknown scheme '" + name + "' (known: catmark, loop, bilinear)");
}

Scheme scheme_from_file_name(const std::string& path) {
    const std::string stem = std::filesystem::path(path).stem().string();
    for (Scheme s : {Scheme::catmark, Scheme::loop, Scheme::bilinear}) {
        const std::string prefix = std::string(to_string(s)) + "_";
        if (stem.rfind(prefix, 0) == 0) return s;
    }
    throw Error(ErrorCode::invalid_argument,
                "cannot tell the scheme of " + path + " from its name (catmark_, loop_, bilinear_)");
}

FaceDivision face_division(Scheme s) noexcept {
    return s == Scheme::loop ? FaceDivision::natural : FaceDivision::quads;
}

SubdivisionRules rules_from_tags(const Cage& cage, const Topology& topology, Scheme scheme) {
    SubdivisionRules rules;
    const std::string prefix = cage.name.empty() ? std::string() : cage.name + ": ";
    for (size_t k = 0; k < cage.tags.size(); ++k) {
        const CageTag& tag = cage.tags[k];
        auto fail = [&](ErrorCode code, const std::string& what) {
            throw Error(code, prefix + "tag " + std::to_string(k) + " (" + tag.name + "): " + what);
        };
        auto expect_ints = [&](size_t n) {
            if (tag.ints.size() != n)
                fail(ErrorCode::invalid_argument, "expects " + std::to_string(n) + " integer(s), has " +
                                                      std::to_string(tag.ints.size()));
        };
        if (tag.name == "crease") {
            if (tag.ints.empty() || tag.ints.size() % 2 || tag.floats.empty() ||
                (tag.floats.size() != 1 && tag.floats.size() != tag.ints.size() / 2))
                fail(ErrorCode::invalid_argument,
                     "expects vertex pairs and one sharpness (or one per pair)");
            for (size_t j = 0; j + 1 < tag.ints.size(); j += 2) {
                const int64_t a = tag.ints[j], b = tag.ints[j + 1];
                const uint32_t e = (a < 0 || b < 0 || a >= topology.num_vertices() || b >= topology.num_vertices())
                                       ? kInvalidIndex
                                       : topology.find_edge(uint32_t(a), uint32_t(b));
                if (e == kInvalidIndex)
                    fail(ErrorCode::invalid_argument, "vertices " + std::to_string(a) + " and " +
                                                          std::to_string(b) + " share no edge");
                const double w = tag.floats.size() == 1 ? tag.floats[0] : tag.floats[j / 2];
                rules.creases.push_back({uint32_t(std::min(a, b)), uint32_t(std::max(a, b)), float(std::max(0.0, w))});
            }
        } else if (tag.name == "corner") {
            if (tag.ints.empty() || tag.floats.empty() ||
                (tag.floats.size() != 1 && tag.floats.size() != tag.ints.size()))
                fail(ErrorCode::invalid_argument, "expects vertices and one sharpness (or one per vertex)");
            for (size_t j = 0; j < tag.ints.size(); ++j) {
                const int64_t v = tag.ints[j];
                if (v < 0 || v >= topology.num_vertices())
                    fail(ErrorCode::invalid_argument, "vertex " + std::to_string(v) + " does not exist");
                const double w = tag.floats.size() == 1 ? tag.floats[0] : tag.floats[j];
                rules.corners.push_back({uint32_t(v), float(std::max(0.0, w))});
            }
        } else if (tag.name == "hole") {
            if (tag.ints.empty()) fail(ErrorCode::invalid_argument, "expects face indices");
            for (int64_t f : tag.ints) {
                if (f < 0 || f >= topology.num_faces())
                    fail(ErrorCode::invalid_argument, "face " + std::to_string(f) + " does not exist");
                rules.holes.push_back(uint32_t(f));
            }
        } else if (tag.name == "interpolateboundary") {
            expect_ints(1);
            switch (tag.ints[0]) {
                case 0: rules.boundary = BoundaryRule::none; break;
                case 1: rules.boundary = BoundaryRule::edge_and_corner; break;
                case 2: rules.boundary = BoundaryRule::edge_only; break;
                default: fail(ErrorCode::invalid_argument, "value " + std::to_string(tag.ints[0]) + " is not 0, 1 or 2");
            }
        } else if (tag.name == "facevaryinginterpolateboundary") {
            expect_ints(1);
            if (tag.ints[0] < 0 || tag.ints[0] > 5)
                fail(ErrorCode::invalid_argument, "value " + std::to_string(tag.ints[0]) + " is not in 0..5");
            rules.uvs = UvRule(tag.ints[0]);
        } else if (tag.name == "creasemethod") {
            if (tag.strings.size() != 1) fail(ErrorCode::invalid_argument, "expects one string");
            if (tag.strings[0] == "chaikin") rules.chaikin_creases = true;
            else if (tag.strings[0] == "normal") rules.chaikin_creases = false;
            else fail(ErrorCode::invalid_argument, "method '" + tag.strings[0] + "' is not normal or chaikin");
        } else if (tag.name == "smoothtriangles") {
            if (tag.strings.size() != 1) fail(ErrorCode::invalid_argument, "expects one string");
            if (scheme != Scheme::catmark) fail(ErrorCode::invalid_argument, "applies to Catmull-Clark cages only");
            if (tag.strings[0] == "smooth") rules.smooth_triangles = true;
            else if (tag.strings[0] == "catmark") rules.smooth_triangles = false;
            else fail(ErrorCode::invalid_argument, "value '" + tag.strings[0] + "' is not catmark or smooth");
        } else if (tag.name == "vertexedit" || tag.name == "edgeedit" || tag.name == "faceedit") {
            fail(ErrorCode::unsupported, "hierarchical edits are not supported by OpenSubdiv 3");
        } else {
            fail(ErrorCode::unsupported,
                 "unknown tag (known: crease, corner, hole, interpolateboundary, "
                 "facevaryinginterpolateboundary, creasemethod, smoothtriangles)");
        }
    }
    return rules;
}

}  // namespace meshcolors::subdiv
