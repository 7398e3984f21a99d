// PodVector<T>: a growable array of a trivially copyable T that grows with
// std::realloc instead of allocate-copy-free.
//
// Why: the zerotree decoder's node and list arrays grow one element at a
// time to sizes it cannot know in advance (the stream may be cut anywhere,
// and its declared node budget is untrusted, so reserving it would let a
// stream claim gigabytes). With std::vector every doubling copies the array
// into fresh pages, so a decode touches about twice the memory it keeps, and
// the copies and page faults were half the dense decode's time. realloc of a
// large block remaps its pages (glibc: mremap) or extends it in place: no
// copy, and pages already touched stay touched.
//
// Invariants: elements [0, size) are constructed; new elements from resize(n)
// are value-initialized (T{}, so default member initializers apply);
// capacity only grows, except through shrink_to_fit() and the destructor.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

namespace nmc::detail {

template <class T>
class PodVector {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "PodVector moves its elements with realloc");

 public:
  PodVector() = default;
  PodVector(const PodVector& other) { *this = other; }
  PodVector(PodVector&& other) noexcept { swap(other); }
  PodVector& operator=(const PodVector& other) {
    if (this != &other) {
      clear();
      reserve(other.size_);
      if (other.size_ != 0) std::memcpy(static_cast<void*>(data_), other.data_, other.size_ * sizeof(T));
      size_ = other.size_;
    }
    return *this;
  }
  PodVector& operator=(PodVector&& other) noexcept {
    PodVector(std::move(other)).swap(*this);
    return *this;
  }
  ~PodVector() { std::free(data_); }

  void swap(PodVector& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t capacity() const { return capacity_; }
  T* data() { return data_; }
  const T* data() const { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

  void clear() { size_ = 0; }
  void push_back(const T& value) {
    if (size_ == capacity_) grow(size_ + 1);
    data_[size_++] = value;
  }
  void resize(std::size_t n) {
    if (n > capacity_) grow(n);
    for (std::size_t i = size_; i < n; ++i) ::new (static_cast<void*>(data_ + i)) T{};
    size_ = n;
  }
  void resize(std::size_t n, const T& value) {
    if (n > capacity_) grow(n);
    for (std::size_t i = size_; i < n; ++i) data_[i] = value;
    size_ = n;
  }
  void assign(std::size_t n, const T& value) {
    clear();
    resize(n, value);
  }
  template <class It>
  void assign(It first, It last) {
    clear();
    reserve(static_cast<std::size_t>(last - first));
    for (; first != last; ++first) data_[size_++] = *first;
  }
  void reserve(std::size_t n) {
    if (n > capacity_) reallocate(n);
  }
  void shrink_to_fit() {
    if (size_ == 0) {
      std::free(data_);
      data_ = nullptr;
      capacity_ = 0;
    } else if (size_ < capacity_) {
      reallocate(size_);
    }
  }

 private:
  // Doubling keeps push_back amortized O(1) when realloc does have to copy.
  void grow(std::size_t needed) {
    std::size_t n = capacity_ < 16 ? 16 : 2 * capacity_;
    if (n < needed) n = needed;
    reallocate(n);
  }
  void reallocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    void* p = std::realloc(static_cast<void*>(data_), n * sizeof(T));
    if (p == nullptr) throw std::bad_alloc();
    data_ = static_cast<T*>(p);
    capacity_ = n;
  }

  T* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace nmc::detail
