// StateWriter / StateReader: the byte encoding of engine state inside a checkpoint (checkpoint.h). Values
// are written in their in-memory representation (the bytes of a double, not its decimal text, so a restored
// value is bit-identical), little-endian, a vector as its u64 length and then its elements. Each engine class
// that holds state a continuation needs writes and reads its own fields (save / restore), in one fixed order.
// Written by hand: the encoding is one memcpy per value, and a serialisation library would still need each
// class to list its fields.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "wetgran/checkpoint_error.h"

namespace wetgran::engine {

static_assert(std::endian::native == std::endian::little, "checkpoints are written little-endian");

template <class T>
concept StateScalar = std::is_arithmetic_v<T>;

class StateWriter {
 public:
  template <StateScalar T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  template <StateScalar T, class A>
  void put(const std::vector<T, A>& v) {
    put<std::uint64_t>(v.size());
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  template <StateScalar T, std::size_t N>
  void put(const std::array<T, N>& v) {
    out_.append(reinterpret_cast<const char*>(v.data()), N * sizeof(T));
  }
  void put(std::string_view s) {
    put<std::uint64_t>(s.size());
    out_.append(s);
  }
  // Bytes as they are, no length prefix.
  void append(std::string_view raw) { out_.append(raw); }
  // Overwrites the value at byte `at` (written before as the same type).
  template <StateScalar T>
  void put_at(std::size_t at, T v) {
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void reserve(std::size_t n) { out_.reserve(n); }
  std::size_t size() const { return out_.size(); }
  const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

// Reads what a StateWriter wrote, in the same order. Running past the end throws CheckpointError.
class StateReader {
 public:
  explicit StateReader(std::string_view in) : in_(in) {}

  template <StateScalar T>
  T get() {
    T v;
    std::memcpy(&v, take(sizeof(T)), sizeof(T));
    return v;
  }
  template <StateScalar T>
  void get(T& v) {
    v = get<T>();
  }
  template <StateScalar T, class A>
  void get(std::vector<T, A>& v) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left() / sizeof(T)) fail("a vector longer than the bytes left");
    v.resize(n);
    if (n > 0) std::memcpy(v.data(), take(n * sizeof(T)), n * sizeof(T));  // no null pointer into memcpy
  }
  // A vector whose length the run's parameters fix (the disk count): a stored length that differs is refused
  // before anything is allocated for it.
  template <StateScalar T, class A>
  void get(std::vector<T, A>& v, std::uint64_t expected, const char* what) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n != expected) fail(std::string(what) + " of " + std::to_string(n) + ", not " + std::to_string(expected));
    pos_ -= sizeof(std::uint64_t);
    get(v);
  }
  template <StateScalar T, std::size_t N>
  void get(std::array<T, N>& v) {
    std::memcpy(v.data(), take(N * sizeof(T)), N * sizeof(T));
  }
  void get(std::string& s) {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > left()) fail("a string longer than the bytes left");
    s.assign(take(n), n);
  }
  std::size_t left() const { return in_.size() - pos_; }
  // Throws CheckpointError naming what is inconsistent.
  [[noreturn]] static void fail(const std::string& what) {
    throw CheckpointError("checkpoint state is inconsistent: " + what);
  }

 private:
  const char* take(std::size_t n) {
    if (n > left()) fail("it ends early");
    const char* p = in_.data() + pos_;
    pos_ += n;
    return p;
  }
  std::string_view in_;
  std::size_t pos_ = 0;
};

}  // namespace wetgran::engine
