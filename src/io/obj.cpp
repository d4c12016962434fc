// Wavefront OBJ with OpenSubdiv's `t` tags: a parser that works on a memory buffer (no
// streams, no per-token allocation) and a writer whose output parses back to the same cage.
//
// Hostile input: every loop advances the cursor, every count read from the file is checked
// against the values actually present before anything is allocated for it, so memory stays
// O(file size) and time O(file size).

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "file_contents.hpp"
#include "meshcolors/core/atomic_file.hpp"
#include "meshcolors/core/error.hpp"
#include "meshcolors/io/mesh_file.hpp"

namespace meshcolors::io {

namespace {

constexpr uint64_t kMaxIndexCount = std::numeric_limits<uint32_t>::max();

/// A token for an error message: printable ASCII only, at most 40 characters, so that the
/// message stays on one line whatever the file holds.
std::string quote(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string out = "'";
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        const char c = token[i];
        out += (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    if (token.size() > kMax) out += "...";
    out += "'";
    return out;
}

/// Parses all of `token` as a decimal integer (optional sign). False on anything else,
/// including overflow of int64.
bool parse_int(std::string_view token, int64_t& value) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') {
        ++first;  // from_chars takes no '+'; "+-1" stays an error
        if (first != last && *first == '-') return false;
    }
    if (first == last) return false;
    const auto result = std::from_chars(first, last, value);
    return result.ec == std::errc() && result.ptr == last;
}

/// Parses all of `token` as a non-negative decimal integer.
bool parse_count(std::string_view token, uint64_t& value) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first == last || *first < '0' || *first > '9') return false;
    const auto result = std::from_chars(first, last, value);
    return result.ec == std::errc() && result.ptr == last;
}

enum class NumberStatus { ok, not_a_number, out_of_range };

/// Parses all of `token` as a decimal floating-point number (from_chars: locale-independent,
/// correctly rounded). "nan" and "inf" parse; callers reject non-finite values.
template <typename T>
NumberStatus parse_real(std::string_view token, T& value) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') {
        ++first;  // from_chars takes no '+'; "+-1" stays an error
        if (first != last && *first == '-') return NumberStatus::not_a_number;
    }
    if (first == last) return NumberStatus::not_a_number;
    const auto result = std::from_chars(first, last, value, std::chars_format::general);
    if (result.ptr != last) return NumberStatus::not_a_number;
    if (result.ec == std::errc()) return NumberStatus::ok;
    if (result.ec != std::errc::result_out_of_range) return NumberStatus::not_a_number;
    if constexpr (std::is_same_v<T, float>) {
        // from_chars<float> reports underflow (1e-50) as out of range too: a double tells
        // underflow, which rounds to zero or a denormal, from overflow.
        double wide = 0;
        const auto again = std::from_chars(first, last, wide, std::chars_format::general);
        if (again.ec == std::errc() && std::fabs(wide) <= double(FLT_MAX)) {
            value = static_cast<float>(wide);
            return NumberStatus::ok;
        }
    }
    return NumberStatus::out_of_range;
}

/// Length of the UTF-8 sequence at `p` (2 to 4), or 0 when it is not valid UTF-8 (overlong
/// forms, surrogates and code points past U+10FFFF included).
size_t utf8_sequence_length(const unsigned char* p, const unsigned char* end) {
    const unsigned char c = *p;
    size_t n = 0;
    uint32_t code = 0;
    if (c >= 0xc2 && c <= 0xdf) {
        n = 2;
        code = c & 0x1fu;
    } else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        code = c & 0x0fu;
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        code = c & 0x07u;
    } else {
        return 0;
    }
    if (size_t(end - p) < n) return 0;
    for (size_t k = 1; k < n; ++k) {
        if ((p[k] & 0xc0u) != 0x80u) return 0;
        code = (code << 6) | (p[k] & 0x3fu);
    }
    if ((n == 3 && code < 0x800) || (n == 4 && code < 0x10000) || code > 0x10ffff ||
        (code >= 0xd800 && code <= 0xdfff))
        return 0;
    return n;
}

/// OBJ statements that carry nothing a cage needs (display and grouping attributes).
bool is_ignored_statement(std::string_view keyword) {
    static constexpr std::string_view kIgnored[] = {
        "vn",     "g",          "o",         "s",     "usemtl",   "mtllib",   "l",
        "p",      "mg",         "lod",       "bevel", "c_interp", "d_interp", "usemap",
        "maplib", "shadow_obj", "trace_obj", "ctech", "stech"};
    for (const std::string_view k : kIgnored)
        if (keyword == k) return true;
    return false;
}

/// OBJ's free-form geometry (curves and surfaces: NURBS, Bezier, ...), not supported yet.
bool is_free_form_statement(std::string_view keyword) {
    static constexpr std::string_view kFreeForm[] = {"vp",   "cstype", "deg",  "bmat", "step",
                                                     "curv", "curv2",  "surf", "parm", "trim",
                                                     "hole", "scrv",   "sp",   "end",  "con"};
    for (const std::string_view k : kFreeForm)
        if (keyword == k) return true;
    return false;
}

class ObjParser {
  public:
    ObjParser(const char* data, size_t size, const std::string& name,
              const CageReadOptions& options)
        : p_(data), end_(data + size), name_(name), options_(options) {}

    Cage parse() {
        cage_.name = name_;
        check_text();
        while (p_ < end_) parse_statement();
        check_forward_references();
        if (cage_.face_sizes.empty()) fail_no_faces();
        if (options_.warn && warnings_ > kMaxObjWarnings)
            options_.warn(name_ + ": " + std::to_string(warnings_ - kMaxObjWarnings) +
                          " more statement" + (warnings_ - kMaxObjWarnings == 1 ? "" : "s") +
                          " ignored");
        return std::move(cage_);
    }

  private:
    [[noreturn]] void fail(const std::string& what) const {
        throw Error(ErrorCode::parse, name_ + ":" + std::to_string(statement_line_) + ": " + what);
    }

    /// Text or not: every byte is printable, blank, a line break or part of valid UTF-8.
    void check_text() {
        const auto* p = reinterpret_cast<const unsigned char*>(p_);
        const auto* end = reinterpret_cast<const unsigned char*>(end_);
        uint64_t line = 1;
        while (p < end) {
            const unsigned char c = *p;
            size_t n = 1;
            if (c == '\n') {
                ++line;
            } else if ((c < 0x20 && c != '\t' && c != '\r' && c != '\v' && c != '\f') ||
                       c == 0x7f || (c >= 0x80 && (n = utf8_sequence_length(p, end)) == 0)) {
                char byte[8];
                std::snprintf(byte, sizeof byte, "0x%02x", unsigned(c));
                throw Error(ErrorCode::parse,
                            name_ + ":" + std::to_string(line) + ": byte " + byte +
                                " is not text (" +
                                (c >= 0x80 ? "invalid UTF-8" : "a control character") +
                                "): not an OBJ file");
            }
            p += n;
        }
    }

    [[noreturn]] void fail_no_faces() const {
        if (free_form_line_ != 0)
            throw Error(ErrorCode::parse, name_ + ":" + std::to_string(free_form_line_) +
                                              ": free-form geometry (NURBS) is not supported yet: "
                                              "line " +
                                              std::to_string(free_form_line_) + " " +
                                              quote(free_form_text_) + "; the file has no faces");
        std::string why;
        if (first_unknown_line_ != 0)
            why = "line " + std::to_string(first_unknown_line_) + " " + quote(first_unknown_text_) +
                  " is not an OBJ statement: is it an OBJ file?";
        else if (!cage_.positions.empty())
            why = std::to_string(cage_.positions.size()) + " vertices but no 'f' statements";
        else
            why = "no 'f' statements";
        throw Error(ErrorCode::parse,
                    name_ + ": a cage needs faces, and this file has none (" + why + ")");
    }

    /// The rest of the current statement's line (for messages), without moving the cursor.
    std::string_view statement_text(const char* start) const {
        const char* q = start;
        while (q < end_ && *q != '\n' && *q != '\r') ++q;
        return {start, size_t(q - start)};
    }

    /// A statement meshcolors does not read: a warning (first ones one by one), or an
    /// error under strict.
    void ignored(const std::string& what) {
        if (options_.strict) fail(what + " (strict: every statement must be understood)");
        ++warnings_;
        if (options_.warn && warnings_ <= kMaxObjWarnings)
            options_.warn(name_ + ":" + std::to_string(statement_line_) + ": " + what);
    }

    static bool is_blank(char c) {
        return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
    }

    /// True when a backslash at `q` continues the line: it is followed by an optional '\r'
    /// and a '\n', or by the end of the buffer. Sets `after` past the line break.
    bool is_continuation(const char* q, const char*& after) const {
        if (*q != '\\') return false;
        const char* r = q + 1;
        if (r < end_ && *r == '\r') ++r;
        if (r == end_) {
            after = r;
            return true;
        }
        if (*r != '\n') return false;
        after = r + 1;
        return true;
    }

    /// Skips blanks and line continuations within the current statement.
    void skip_blanks() {
        while (p_ < end_) {
            const char* after = nullptr;
            if (is_blank(*p_)) {
                ++p_;
            } else if (is_continuation(p_, after)) {
                p_ = after;
                ++line_;
            } else {
                return;
            }
        }
    }

    /// The next token of the current statement, or an empty view at its end (a newline, a
    /// comment, or the end of the buffer). Leaves the cursor on the newline.
    std::string_view next_token() {
        skip_blanks();
        if (p_ == end_ || *p_ == '\n' || *p_ == '#') return {};
        const char* start = p_;
        const char* after = nullptr;
        while (p_ < end_ && !is_blank(*p_) && *p_ != '\n' && !is_continuation(p_, after)) ++p_;
        return {start, size_t(p_ - start)};
    }

    /// Moves past the end of the current statement: its remaining tokens, a trailing
    /// comment and the newline.
    void finish_statement() {
        while (!next_token().empty()) {
        }
        if (p_ < end_ && *p_ == '#') {
            const void* nl = std::memchr(p_, '\n', size_t(end_ - p_));
            p_ = nl ? static_cast<const char*>(nl) : end_;
        }
        if (p_ < end_) {  // on the '\n'
            ++p_;
            ++line_;
        }
    }

    void parse_statement() {
        statement_line_ = line_;
        const std::string_view keyword = next_token();
        if (keyword == "v") {
            parse_vertex();
        } else if (keyword == "vt") {
            parse_uv();
        } else if (keyword == "f") {
            parse_face();
        } else if (keyword == "t") {
            parse_tag();
        } else if (keyword.empty() || is_ignored_statement(keyword)) {
            // Blank lines, comments, normals, groups, materials, lines and points carry
            // nothing a cage needs.
        } else if (is_free_form_statement(keyword)) {
            if (free_form_line_ == 0) {
                free_form_line_ = statement_line_;
                free_form_text_ = std::string(statement_text(keyword.data()));
                ignored("free-form geometry (NURBS) is not supported yet; ignored: " +
                        quote(free_form_text_));
            }
        } else {
            if (first_unknown_line_ == 0) {
                first_unknown_line_ = statement_line_;
                first_unknown_text_ = std::string(statement_text(keyword.data()));
            }
            ignored("unknown OBJ statement " + quote(keyword) + " ignored");
        }
        finish_statement();
    }

    /// Reads up to `max_values` numbers; returns how many were read. Messages name the
    /// element as "<kind> <number>" ("vertex 12"), built only on failure.
    size_t read_reals(float* values, size_t min_values, size_t max_values, const char* kind,
                      size_t number) {
        const auto what = [&] { return std::string(kind) + " " + std::to_string(number); };
        size_t count = 0;
        for (std::string_view token = next_token(); !token.empty(); token = next_token()) {
            if (count == max_values)
                fail(what() + " has more than " + std::to_string(max_values) + " values");
            float value = 0;
            switch (parse_real(token, value)) {
                case NumberStatus::ok:
                    break;
                case NumberStatus::not_a_number:
                    fail(what() + " has a value " + quote(token) + " that is not a number");
                case NumberStatus::out_of_range:
                    fail(what() + " has a value " + quote(token) + " out of the range of float");
            }
            if (!std::isfinite(value))
                fail(what() + " has a non-finite coordinate " + quote(token));
            values[count++] = value;
        }
        if (count < min_values)
            fail(what() + " has " + std::to_string(count) + " values but needs at least " +
                 std::to_string(min_values));
        return count;
    }

    void parse_vertex() {
        if (cage_.positions.size() >= kMaxIndexCount) fail("more than 4294967295 vertices");
        // x y z, then an optional w, or the common r g b [a] extension: read and ignored.
        float values[7];
        read_reals(values, 3, 7, "vertex", cage_.positions.size() + 1);
        cage_.positions.emplace_back(values[0], values[1], values[2]);
    }

    void parse_uv() {
        if (cage_.uvs.size() >= kMaxIndexCount) fail("more than 4294967295 texture coordinates");
        // u [v [w]]: v defaults to 0, w is ignored.
        float values[3] = {0, 0, 0};
        read_reals(values, 1, 3, "texture coordinate", cage_.uvs.size() + 1);
        cage_.uvs.emplace_back(values[0], values[1]);
    }

    /// Resolves a 1-based or negative (relative) OBJ index against `defined` elements so far;
    /// returns the 0-based index. Positive indices past `defined` are allowed here (some
    /// writers put faces first) and checked at the end of the file.
    uint32_t resolve_index(std::string_view text, std::string_view corner, size_t defined,
                           const char* kind, uint64_t& max_reference, uint64_t& max_line) {
        int64_t index = 0;
        if (!parse_int(text, index))
            fail("face corner " + quote(corner) + " has a " + kind + " index " + quote(text) +
                 " that is not an integer");
        if (index == 0)
            fail("face corner " + quote(corner) + " has " + kind +
                 " index 0 (OBJ indices start at 1)");
        if (index < 0) {
            if (uint64_t(-(index + 1)) >= defined)  // -(index+1): no overflow at INT64_MIN
                fail("face corner " + quote(corner) + " has relative " + kind + " index " +
                     std::to_string(index) + " but only " + std::to_string(defined) + " " + kind +
                     (defined == 1 ? " is" : "s are") + " defined");
            return static_cast<uint32_t>(int64_t(defined) + index);
        }
        if (uint64_t(index) > kMaxIndexCount)
            fail("face corner " + quote(corner) + " has " + kind + " index " +
                 std::to_string(index) + ", beyond the 32-bit range");
        if (uint64_t(index) > max_reference) {
            max_reference = uint64_t(index);
            max_line = statement_line_;
        }
        return static_cast<uint32_t>(index - 1);
    }

    void parse_face() {
        int face_has_uvs = -1;  // unknown until the first corner
        size_t corners = 0;
        for (std::string_view corner = next_token(); !corner.empty(); corner = next_token()) {
            // v, v/vt, v//vn, v/vt/vn
            std::string_view parts[3];
            size_t num_parts = 0;
            size_t start = 0;
            for (size_t i = 0; i <= corner.size(); ++i) {
                if (i == corner.size() || corner[i] == '/') {
                    if (num_parts == 3) fail("face corner " + quote(corner) + " has too many '/'");
                    parts[num_parts++] = corner.substr(start, i - start);
                    start = i + 1;
                }
            }
            if (parts[0].empty() || (num_parts == 2 && parts[1].empty()) ||
                (num_parts == 3 && parts[2].empty()))
                fail("face corner " + quote(corner) + " is malformed");
            const bool has_uv = num_parts >= 2 && !parts[1].empty();
            if (face_has_uvs < 0) {
                face_has_uvs = has_uv;
            } else if (bool(face_has_uvs) != has_uv) {
                fail("face mixes corners with and without texture coordinates");
            }
            if (cage_.face_vertices.size() >= kMaxIndexCount) fail("more than 2^32 face corners");
            cage_.face_vertices.push_back(resolve_index(parts[0], corner, cage_.positions.size(),
                                                        "vertex", max_vertex_ref_,
                                                        max_vertex_ref_line_));
            if (has_uv)
                cage_.uv_indices.push_back(resolve_index(parts[1], corner, cage_.uvs.size(),
                                                         "texture coordinate", max_uv_ref_,
                                                         max_uv_ref_line_));
            if (num_parts == 3) {
                int64_t normal = 0;  // normals are not kept; the index must still be one
                if (!parse_int(parts[2], normal) || normal == 0)
                    fail("face corner " + quote(corner) + " has a malformed normal index " +
                         quote(parts[2]));
            }
            ++corners;
        }
        if (corners < 3)
            fail("face has " + std::to_string(corners) + " corner" + (corners == 1 ? "" : "s") +
                 " but needs at least 3");
        if (faces_with_uvs_ < 0) {
            faces_with_uvs_ = face_has_uvs;
            first_face_line_ = statement_line_;
        } else if (bool(faces_with_uvs_) != bool(face_has_uvs)) {
            fail(std::string("face ") + (face_has_uvs ? "has" : "has no") +
                 " texture coordinates but the first face (line " +
                 std::to_string(first_face_line_) + ") " + (faces_with_uvs_ ? "has" : "has none") +
                 "; either every face has them or none does");
        }
        cage_.face_sizes.push_back(static_cast<uint32_t>(corners));
    }

    void parse_tag() {
        const std::string_view name = next_token();
        if (name.empty()) fail("tag line has no tag name");
        const std::string_view counts = next_token();
        if (counts.empty())
            fail("tag " + quote(name) + " has no value counts (nints/nfloats/nstrings)");
        uint64_t n[3] = {0, 0, 0};
        {
            size_t num_parts = 0;
            size_t start = 0;
            for (size_t i = 0; i <= counts.size(); ++i) {
                if (i == counts.size() || counts[i] == '/') {
                    if (num_parts == 3 ||
                        !parse_count(counts.substr(start, i - start), n[num_parts]))
                        fail("tag " + quote(name) + " has malformed value counts " + quote(counts) +
                             " (expected nints/nfloats/nstrings)");
                    ++num_parts;
                    start = i + 1;
                }
            }
            if (num_parts != 3)
                fail("tag " + quote(name) + " has malformed value counts " + quote(counts) +
                     " (expected nints/nfloats/nstrings)");
        }
        // Collect the values first: the counts are only trusted once the line has them.
        values_.clear();
        for (std::string_view token = next_token(); !token.empty(); token = next_token())
            values_.push_back(token);
        const uint64_t present = values_.size();
        if (n[0] > present || n[1] > present || n[2] > present || n[0] + n[1] + n[2] != present)
            fail("tag " + quote(name) + " declares " + std::to_string(n[0]) + "/" +
                 std::to_string(n[1]) + "/" + std::to_string(n[2]) + " values but the line has " +
                 std::to_string(present));
        CageTag tag;
        tag.name.assign(name.data(), name.size());
        tag.ints.resize(n[0]);
        tag.floats.resize(n[1]);
        tag.strings.reserve(n[2]);
        size_t k = 0;
        for (auto& value : tag.ints) {
            if (!parse_int(values_[k], value))
                fail("tag " + quote(name) + " has an integer value " + quote(values_[k]) +
                     " that is not an integer");
            ++k;
        }
        for (auto& value : tag.floats) {
            switch (parse_real(values_[k], value)) {
                case NumberStatus::ok:
                    break;
                case NumberStatus::not_a_number:
                    fail("tag " + quote(name) + " has a float value " + quote(values_[k]) +
                         " that is not a number");
                case NumberStatus::out_of_range:
                    fail("tag " + quote(name) + " has a float value " + quote(values_[k]) +
                         " out of range");
            }
            if (!std::isfinite(value))
                fail("tag " + quote(name) + " has a non-finite float value " + quote(values_[k]));
            ++k;
        }
        for (; k < values_.size(); ++k) tag.strings.emplace_back(values_[k]);
        cage_.tags.push_back(std::move(tag));
    }

    void check_forward_references() {
        if (max_vertex_ref_ > cage_.positions.size()) {
            statement_line_ = max_vertex_ref_line_;
            fail("face corner references vertex " + std::to_string(max_vertex_ref_) + " but only " +
                 std::to_string(cage_.positions.size()) + " vertices are defined");
        }
        if (max_uv_ref_ > cage_.uvs.size()) {
            statement_line_ = max_uv_ref_line_;
            fail("face corner references texture coordinate " + std::to_string(max_uv_ref_) +
                 " but only " + std::to_string(cage_.uvs.size()) +
                 " texture coordinates are defined");
        }
    }

    const char* p_;
    const char* end_;
    const std::string& name_;
    const CageReadOptions& options_;
    size_t warnings_ = 0;
    uint64_t free_form_line_ = 0;  ///< line of the first free-form statement, 0: none
    std::string free_form_text_;
    uint64_t first_unknown_line_ = 0;  ///< line of the first unknown statement, 0: none
    std::string first_unknown_text_;
    uint64_t line_ = 1;            ///< physical line of the cursor
    uint64_t statement_line_ = 1;  ///< line where the current statement starts
    Cage cage_;
    int faces_with_uvs_ = -1;  ///< -1 before the first face, then whether it had UVs
    uint64_t first_face_line_ = 0;
    uint64_t max_vertex_ref_ = 0;  ///< largest positive vertex index used (1-based)
    uint64_t max_vertex_ref_line_ = 0;
    uint64_t max_uv_ref_ = 0;
    uint64_t max_uv_ref_line_ = 0;
    std::vector<std::string_view> values_;  ///< scratch for tag values
};

template <typename T>
void append_number(std::string& out, T value) {
    char buffer[64];
    // Shortest representation that parses back to the same value; locale-independent.
    const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
    out.append(buffer, result.ptr);
}

/// A tag name or string must survive as one whitespace-separated token.
bool is_writable_token(const std::string& token) {
    if (token.empty() || token[0] == '#' || token.back() == '\\') return false;
    for (const char c : token) {
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f' || c == '\0')
            return false;
    }
    return true;
}

[[noreturn]] void fail_format(const Cage& cage, const std::string& what) {
    throw Error(ErrorCode::invalid_argument,
                "cannot write " + (cage.name.empty() ? std::string("cage") : cage.name) +
                    " as OBJ: " + what);
}

void check_writable(const Cage& cage) {
    for (size_t i = 0; i < cage.positions.size(); ++i) {
        const auto& p = cage.positions[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail_format(cage, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    for (size_t i = 0; i < cage.uvs.size(); ++i) {
        if (!std::isfinite(cage.uvs[i].x) || !std::isfinite(cage.uvs[i].y))
            fail_format(cage, "texture coordinate " + std::to_string(i) + " is not finite");
    }
    uint64_t corners = 0;
    for (size_t f = 0; f < cage.face_sizes.size(); ++f) {
        if (cage.face_sizes[f] < 3)
            fail_format(cage, "face " + std::to_string(f) + " has fewer than 3 corners");
        corners += cage.face_sizes[f];
    }
    if (corners != cage.face_vertices.size())
        fail_format(cage, "face sizes add up to " + std::to_string(corners) + " corners but " +
                              std::to_string(cage.face_vertices.size()) + " are listed");
    if (cage.has_uvs() && cage.uv_indices.size() != cage.face_vertices.size())
        fail_format(cage, std::to_string(cage.uv_indices.size()) + " UV indices for " +
                              std::to_string(cage.face_vertices.size()) + " face corners");
    for (const uint32_t v : cage.face_vertices) {
        if (v >= cage.positions.size())
            fail_format(cage, "a face corner references vertex " + std::to_string(v) + " of " +
                                  std::to_string(cage.positions.size()));
    }
    for (const uint32_t t : cage.uv_indices) {
        if (t >= cage.uvs.size())
            fail_format(cage, "a face corner references UV " + std::to_string(t) + " of " +
                                  std::to_string(cage.uvs.size()));
    }
    for (const auto& tag : cage.tags) {
        if (!is_writable_token(tag.name))
            fail_format(cage, "tag name '" + tag.name + "' is not a single token");
        for (const double x : tag.floats) {
            if (!std::isfinite(x)) fail_format(cage, "tag " + tag.name + " has a non-finite value");
        }
        for (const auto& s : tag.strings) {
            if (!is_writable_token(s))
                fail_format(cage, "tag " + tag.name + " has a string that is not a single token");
        }
    }
}

}  // namespace

Cage parse_obj(const char* data, size_t size, const std::string& name,
               const CageReadOptions& options) {
    if (size == 0) throw Error(ErrorCode::parse, name + ": the file is empty (a cage needs faces)");
    return ObjParser(data, size, name, options).parse();
}

Cage read_obj(const std::string& path, const CageReadOptions& options) {
    const std::string text = detail::read_file_contents(path);
    return parse_obj(text.data(), text.size(), path, options);
}

std::string format_obj(const Cage& cage) {
    check_writable(cage);
    std::string out;
    out.reserve(cage.positions.size() * 32 + cage.uvs.size() * 24 + cage.face_vertices.size() * 14 +
                64);
    out += "# meshcolors cage: ";
    out += std::to_string(cage.positions.size()) + " vertices, ";
    out += std::to_string(cage.face_sizes.size()) + " faces\n";
    for (const auto& p : cage.positions) {
        out += "v ";
        append_number(out, p.x);
        out += ' ';
        append_number(out, p.y);
        out += ' ';
        append_number(out, p.z);
        out += '\n';
    }
    for (const auto& t : cage.uvs) {
        out += "vt ";
        append_number(out, t.x);
        out += ' ';
        append_number(out, t.y);
        out += '\n';
    }
    size_t corner = 0;
    for (const uint32_t size : cage.face_sizes) {
        out += 'f';
        for (uint32_t k = 0; k < size; ++k, ++corner) {
            out += ' ';
            append_number(out, uint64_t(cage.face_vertices[corner]) + 1);
            if (cage.has_uvs()) {
                out += '/';
                append_number(out, uint64_t(cage.uv_indices[corner]) + 1);
            }
        }
        out += '\n';
    }
    for (const auto& tag : cage.tags) {
        out += "t " + tag.name + ' ';
        append_number(out, tag.ints.size());
        out += '/';
        append_number(out, tag.floats.size());
        out += '/';
        append_number(out, tag.strings.size());
        for (const int64_t i : tag.ints) {
            out += ' ';
            append_number(out, i);
        }
        for (const double x : tag.floats) {
            out += ' ';
            append_number(out, x);
        }
        for (const auto& s : tag.strings) {
            out += ' ';
            out += s;
        }
        out += '\n';
    }
    return out;
}

void write_obj(const std::string& path, const Cage& cage) {
    const std::string text = format_obj(cage);
    write_file_atomically(path, text.data(), text.size());
}

}  // namespace meshcolors::io
