// GrowArray<T>: the store's arrays (records, slots) for 10^7 objects. A std::vector that
// doubles copies every element into fresh memory, so creating a million objects one by one
// spends its time moving records and faulting in pages it has just written twice. Here a large
// block grows by mremap (the kernel moves the page tables: no copy, no new faults for the
// pages already there) and a small one by realloc.
//
// T must be relocatable by moving its bytes: trivially copyable types and Value (a kind and a
// payload whose heap parts are reference counted; nothing points back into the array).
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

namespace acumen {

template <class T>
class GrowArray {
 public:
  GrowArray() = default;
  GrowArray(const GrowArray&) = delete;
  GrowArray& operator=(const GrowArray&) = delete;
  GrowArray(GrowArray&& o) noexcept { steal(o); }
  GrowArray& operator=(GrowArray&& o) noexcept {
    if (this != &o) {
      release();
      steal(o);
    }
    return *this;
  }
  ~GrowArray() { release(); }

  size_t size() const { return n_; }
  bool empty() const { return n_ == 0; }
  T* data() { return p_; }
  const T* data() const { return p_; }
  T& operator[](size_t i) { return p_[i]; }
  const T& operator[](size_t i) const { return p_[i]; }
  T* begin() { return p_; }
  T* end() { return p_ + n_; }
  const T* begin() const { return p_; }
  const T* end() const { return p_ + n_; }
  T& back() { return p_[n_ - 1]; }

  void resize(size_t n) { resize(n, T()); }
  void resize(size_t n, const T& v) {
    if (n > cap_) grow(n);
    for (size_t i = n_; i < n; ++i) new (p_ + i) T(v);
    for (size_t i = n; i < n_; ++i) p_[i].~T();
    n_ = n;
  }
  void push_back(T v) {
    if (n_ == cap_) grow(n_ + 1);
    new (p_ + n_) T(std::move(v));
    ++n_;
  }
  void clear() { resize(0); }

 private:
  static constexpr size_t kMapBytes = size_t{1} << 20;  // from 1 MiB on: mmap and mremap
  T* p_ = nullptr;
  size_t n_ = 0, cap_ = 0;
  bool mapped_ = false;

  static size_t pageRound(size_t b) { return (b + 4095) & ~size_t{4095}; }

  void grow(size_t need) {
    size_t cap = cap_ * 2 > need ? cap_ * 2 : need;
    if (cap < 16) cap = 16;
    size_t bytes = cap * sizeof(T);
    void* p;
    if (bytes >= kMapBytes) {
      bytes = pageRound(bytes);
      if (mapped_) {
        p = mremap(p_, pageRound(cap_ * sizeof(T)), bytes, MREMAP_MAYMOVE);
      } else {
        p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p != MAP_FAILED) {
          if (n_) std::memcpy(p, static_cast<void*>(p_), n_ * sizeof(T));
          std::free(p_);
        }
      }
      if (p == MAP_FAILED) throw std::bad_alloc();
      // Transparent huge pages where the system allows them on request: a few hundred faults
      // instead of tens of thousands for the arrays of a million objects.
      madvise(p, bytes, MADV_HUGEPAGE);
      mapped_ = true;
      cap = bytes / sizeof(T);
    } else {
      p = std::realloc(static_cast<void*>(p_), bytes);
      if (!p) throw std::bad_alloc();
    }
    p_ = static_cast<T*>(p);
    cap_ = cap;
  }
  void release() {
    for (size_t i = 0; i < n_; ++i) p_[i].~T();
    if (mapped_)
      munmap(p_, pageRound(cap_ * sizeof(T)));
    else
      std::free(p_);
    p_ = nullptr;
    n_ = cap_ = 0;
    mapped_ = false;
  }
  void steal(GrowArray& o) {
    p_ = o.p_;
    n_ = o.n_;
    cap_ = o.cap_;
    mapped_ = o.mapped_;
    o.p_ = nullptr;
    o.n_ = o.cap_ = 0;
    o.mapped_ = false;
  }
};

}  // namespace acumen
