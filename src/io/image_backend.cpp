// Loads the OpenImageIO module (io/detail/image_backend.hpp) on first use.

#include "meshcolors/io/detail/image_backend.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "meshcolors/core/error.hpp"

namespace meshcolors::io::detail {

namespace {

constexpr const char* kModuleFile = "libmeshcolors_oiio.so";

/// Where to look, in order: the environment's choice alone when set; else beside the
/// executable or library that holds this code (build/bin, the install's bin) and in its
/// meshcolors/ (a shared libmeshcolors_io.so in lib/), the install's lib/meshcolors and the
/// build tree.
std::vector<std::string> module_candidates() {
    if (const char* env = std::getenv(kImageBackendEnv); env != nullptr && *env != '\0')
        return {env};
    std::vector<std::string> paths;
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&module_candidates), &info) != 0 &&
        info.dli_fname != nullptr) {
        const std::string self = info.dli_fname;
        const size_t slash = self.rfind('/');
        const std::string dir = slash == std::string::npos ? "." : self.substr(0, slash);
        paths.push_back(dir + "/" + kModuleFile);
        paths.push_back(dir + "/meshcolors/" + kModuleFile);
    }
    paths.push_back(std::string(MESHCOLORS_OIIO_INSTALL_DIR) + "/" + kModuleFile);
    paths.push_back(MESHCOLORS_OIIO_BUILD_PATH);
    return paths;
}

ImageBackend* load() {
    std::string tried;
    for (const std::string& path : module_candidates()) {
        void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (module == nullptr) {
            const char* why = ::dlerror();
            tried += (tried.empty() ? "" : "; ") + (why != nullptr ? std::string(why) : path);
            continue;
        }
        // Never closed: the backend and OpenImageIO's threads live until the process ends.
        auto factory = reinterpret_cast<ImageBackendFactory>(::dlsym(module, kImageBackendFactory));
        if (factory == nullptr) {
            tried += (tried.empty() ? "" : "; ") + path + ": no " + kImageBackendFactory;
            continue;
        }
        return factory();
    }
    throw Error(ErrorCode::unsupported, "cannot load the OpenImageIO module " +
                                            std::string(kModuleFile) + " (set " + kImageBackendEnv +
                                            " to its path): " + tried);
}

}  // namespace

ImageBackend& image_backend() {
    static std::once_flag once;
    static ImageBackend* backend = nullptr;
    std::call_once(once, [] { backend = load(); });
    return *backend;
}

void check(const Outcome& outcome) {
    if (!outcome.ok) throw Error(outcome.code, outcome.message);
}

}  // namespace meshcolors::io::detail
