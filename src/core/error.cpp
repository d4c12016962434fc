#include "meshcolors/core/error.hpp"

namespace meshcolors {

const char* to_string(ErrorCode code) noexcept {
    switch (code) {
        case ErrorCode::invalid_argument: return "invalid argument";
        case ErrorCode::invalid_topology: return "invalid topology";
        case ErrorCode::parse: return "parse error";
        case ErrorCode::corrupt_file: return "corrupt file";
        case ErrorCode::io: return "i/o error";
        case ErrorCode::unsupported: return "unsupported";
        case ErrorCode::cancelled: return "cancelled";
        case ErrorCode::backend: return "backend failure";
        case ErrorCode::internal: return "internal error";
    }
    return "error";
}

}  // namespace meshcolors
