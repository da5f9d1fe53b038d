#pragma once
//! @file buffer.hpp
//! Fixed-capacity storage for the planner's search memory, reserved once and touched only as it
//! is used. `Buffer<T>` holds raw storage for `capacity` objects of a trivially destructible type
//! T: nothing is constructed or zero-filled when it is reserved, so the operating system maps
//! pages only as the search writes to them, and a plan that stores a few thousand nodes costs a
//! few thousand nodes of resident memory whatever the capacity. `zeroed` storage comes from
//! calloc, whose large blocks are fresh zero pages, also mapped on first write.
//!
//! Allocation failure is reported by `reserve()` returning false, with or without exceptions.
//! `prefault()` writes to every page (and `lock` asks mlock to keep them resident), for flight
//! code that wants the first plan to run as fast as later ones.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/mman.h>
#include <unistd.h>
#define SBMPO_HAVE_MLOCK 1
#endif

namespace sbmpo::detail {

template <class T>
class Buffer {
  static_assert(std::is_trivially_destructible<T>::value,
                "Buffer<T> holds trivially destructible types only (it never runs destructors)");

 public:
  Buffer() = default;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;
  Buffer(Buffer&& o) noexcept : p_(o.p_), n_(o.n_) {
    o.p_ = nullptr;
    o.n_ = 0;
  }
  Buffer& operator=(Buffer&& o) noexcept {
    if (this != &o) {
      release();
      p_ = o.p_;
      n_ = o.n_;
      o.p_ = nullptr;
      o.n_ = 0;
    }
    return *this;
  }
  ~Buffer() { release(); }

  //! Room for `n` objects; storage that is already at least that big is kept as it is (its
  //! contents too). `zeroed`: fresh storage reads as zero bytes. Returns false, and holds
  //! nothing, when the memory cannot be had.
  [[nodiscard]] bool reserve(std::size_t n, bool zeroed) noexcept {
    if (n <= n_ && p_ != nullptr) return true;
    release();
    if (n == 0) return true;
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) return false;
    void* p = zeroed ? std::calloc(n, sizeof(T)) : std::malloc(n * sizeof(T));
    if (p == nullptr) return false;
    p_ = static_cast<T*>(p);
    n_ = n;
    return true;
  }
  void release() noexcept {
    std::free(p_);
    p_ = nullptr;
    n_ = 0;
  }

  //! Write to every page so that none faults later; with `lock`, also mlock them (best effort:
  //! returns false when locking was asked for and refused, e.g. by RLIMIT_MEMLOCK).
  [[nodiscard]] bool prefault(bool lock) noexcept {
    if (p_ == nullptr) return true;
    volatile unsigned char* b = reinterpret_cast<volatile unsigned char*>(p_);
    const std::size_t bytes = n_ * sizeof(T);
    for (std::size_t i = 0; i < bytes; i += 4096) b[i] = b[i];
    if (bytes > 0) b[bytes - 1] = b[bytes - 1];
#if defined(SBMPO_HAVE_MLOCK)
    if (lock) return ::mlock(static_cast<const void*>(p_), bytes) == 0;
#else
    (void)lock;
#endif
    return !lock;
  }

  T* data() noexcept { return p_; }
  const T* data() const noexcept { return p_; }
  T& operator[](std::size_t i) noexcept { return p_[i]; }
  const T& operator[](std::size_t i) const noexcept { return p_[i]; }
  std::size_t capacity() const noexcept { return n_; }

 private:
  T* p_ = nullptr;
  std::size_t n_ = 0;
};

}  // namespace sbmpo::detail
