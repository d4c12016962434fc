#pragma once
/// \file uninitialized.hpp
/// Large arrays that parallel stages fill: allocated without being written, so that their
/// pages are first touched (faulted in and zeroed by the kernel) by the TBB workers that
/// fill them, not value-initialised on the calling thread beforehand (a serial pass over
/// every byte, and on a 2-core machine half of a stage that writes hundreds of MB).

#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace meshcolors {

/// std::allocator whose construct() without arguments (what std::vector::resize(n) calls
/// for the new elements) leaves the element's bytes as they are; copies and push_back
/// construct as usual. For trivially copyable element types whose every byte the owner
/// writes before anyone reads it (the stage's determinism tests compare the bytes, so an
/// element left unwritten shows up there).
template <class T>
struct UninitializedAllocator : std::allocator<T> {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                  "uninitialised elements need a trivially copyable type");
    template <class U>
    struct rebind {
        using other = UninitializedAllocator<U>;
    };
    UninitializedAllocator() = default;
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}

    template <class U>
    void construct(U*) noexcept {}  // resize(n): allocated, not written
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};
template <class T, class U>
bool operator==(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) {
    return true;
}
template <class T, class U>
bool operator!=(const UninitializedAllocator<T>&, const UninitializedAllocator<U>&) {
    return false;
}

/// A vector whose resize(n) allocates n elements without writing them.
template <class T>
using UninitializedVector = std::vector<T, UninitializedAllocator<T>>;

}  // namespace meshcolors
