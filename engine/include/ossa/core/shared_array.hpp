#pragma once
// SharedArray<T>: an array whose copies share one buffer, for data that is
// written once (an importer filling a track) and then only read, often from
// several owners (glTF animations whose samplers name the same accessors).
//
// Reading goes through a const std::vector<T>& (the conversion, or vector());
// copying copies a pointer. Writing (push_back, resize, edit(), ...) first
// copies the buffer when another SharedArray shares it (copy on write), so a
// copy never sees another's edits. sameBuffer() tells whether two share one.
// Like std::vector, one object is not written from two threads at once; copies
// on different threads are independent.
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

namespace ossa {

template <class T>
class SharedArray {
 public:
  using value_type = T;
  using size_type = std::size_t;
  using const_iterator = typename std::vector<T>::const_iterator;
  using iterator = const_iterator;  ///< reading only: writes go through edit()

  SharedArray() = default;
  SharedArray(std::vector<T> values)  // NOLINT: a vector is an array
      : data_(values.empty() ? nullptr : std::make_shared<std::vector<T>>(std::move(values))) {}
  SharedArray(std::initializer_list<T> values) : SharedArray(std::vector<T>(values)) {}
  template <class It>
  SharedArray(It first, It last) : SharedArray(std::vector<T>(first, last)) {}

  /// The values (an empty vector when there are none).
  const std::vector<T>& vector() const { return data_ ? *data_ : none(); }
  operator const std::vector<T>&() const { return vector(); }  // NOLINT: reads like the vector it holds

  std::size_t size() const { return data_ ? data_->size() : 0; }
  bool empty() const { return size() == 0; }
  const T* data() const { return vector().data(); }
  const_iterator begin() const { return vector().begin(); }
  const_iterator end() const { return vector().end(); }
  const T& operator[](std::size_t i) const { return (*data_)[i]; }
  const T& front() const { return data_->front(); }
  const T& back() const { return data_->back(); }

  /// True when both hold the same buffer (not only equal values); false when either is empty.
  bool sameBuffer(const SharedArray& other) const { return data_ && data_ == other.data_; }
  /// The buffer, for identity (null when empty).
  const void* buffer() const { return data_.get(); }

  /// The values to write: the buffer copied first when another SharedArray shares it.
  std::vector<T>& edit() {
    if (!data_ || data_.use_count() > 1)
      data_ = std::make_shared<std::vector<T>>(data_ ? *data_ : std::vector<T>{});
    return *data_;
  }
  void push_back(const T& v) { edit().push_back(v); }
  template <class... A>
  T& emplace_back(A&&... a) { return edit().emplace_back(std::forward<A>(a)...); }
  void reserve(std::size_t n) { edit().reserve(n); }
  void resize(std::size_t n) { edit().resize(n); }
  void resize(std::size_t n, const T& v) { edit().resize(n, v); }
  void assign(std::size_t n, const T& v) { edit().assign(n, v); }
  template <class It>
  void assign(It first, It last) { edit().assign(first, last); }
  /// Appends [first, last) (`at` must be end(): the only place an array that may be shared is grown).
  template <class It>
  void insert(const_iterator at, It first, It last) {
    (void)at;
    std::vector<T>& v = edit();
    v.insert(v.end(), first, last);
  }
  void clear() { data_.reset(); }

  friend bool operator==(const SharedArray& a, const SharedArray& b) { return a.vector() == b.vector(); }
  friend bool operator==(const SharedArray& a, const std::vector<T>& b) { return a.vector() == b; }

 private:
  static const std::vector<T>& none() {
    static const std::vector<T> nothing;
    return nothing;
  }

  std::shared_ptr<std::vector<T>> data_;  ///< null when empty; written only through edit(), when not shared
};

}  // namespace ossa
