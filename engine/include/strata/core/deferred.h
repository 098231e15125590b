// Storage for an object the kernel may build later in the same scope: std::optional's
// interface without its cost on construction. GCC 12 zeroes the whole storage of a
// default-constructed std::optional<T> when T is large (a Bsdf's ~950 bytes, the
// microfacet normal map's ~210): up to four such blocks were zeroed on every bounce,
// almost always to stay empty.
#pragma once

#include <new>
#include <utility>

namespace strata {

template <class T>
class Deferred {
 public:
  Deferred() {}  // the storage stays uninitialised until emplace()
  Deferred(const Deferred&) = delete;
  Deferred& operator=(const Deferred&) = delete;
  ~Deferred() { reset(); }

  template <class... Args>
  T& emplace(Args&&... args) {
    reset();
    T* object = ::new (static_cast<void*>(storage_)) T(std::forward<Args>(args)...);
    engaged_ = true;
    return *object;
  }
  void reset() {
    if (engaged_) get().~T();
    engaged_ = false;
  }

  explicit operator bool() const { return engaged_; }
  T& operator*() { return get(); }
  const T& operator*() const { return get(); }
  T* operator->() { return &get(); }
  const T* operator->() const { return &get(); }

 private:
  T& get() { return *std::launder(reinterpret_cast<T*>(storage_)); }
  const T& get() const { return *std::launder(reinterpret_cast<const T*>(storage_)); }

  alignas(T) unsigned char storage_[sizeof(T)];
  bool engaged_ = false;
};

}  // namespace strata
