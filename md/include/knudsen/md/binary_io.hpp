#pragma once
// Checkpoints: raw little-endian binary of plain data and vectors of it, with a check on every
// read so that a truncated or foreign file is an InputError, not garbage.

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "knudsen/common/error.hpp"

namespace knudsen::md {

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out) : out_(out) {}
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  template <class T, class A>
  void put(const std::vector<T, A>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(values.size());
    out_.write(reinterpret_cast<const char*>(values.data()),
               static_cast<std::streamsize>(values.size() * sizeof(T)));
  }
  void put(const std::string& text) {
    put<std::uint64_t>(text.size());
    out_.write(text.data(), static_cast<std::streamsize>(text.size()));
  }
  // For field lists shared by writing and reading (see exchange functions): write a field, or
  // the number of elements of a container whose elements are then written one by one.
  template <class T>
  void field(const T& value) {
    put(value);
  }
  template <class Container>
  void count(const Container& values) {
    put<std::uint64_t>(values.size());
  }

 private:
  std::ostream& out_;
};

class BinaryReader {
 public:
  BinaryReader(std::istream& in, std::string source) : in_(in), source_(std::move(source)) {}
  template <class T>
  void get(T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    read(reinterpret_cast<char*>(&value), sizeof(T));
  }
  template <class T, class A>
  void get(std::vector<T, A>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    std::uint64_t size = 0;
    get(size);
    if (size > (std::uint64_t{1} << 40) / sizeof(T)) fail();
    values.resize(size);
    read(reinterpret_cast<char*>(values.data()), size * sizeof(T));
  }
  void get(std::string& text) {
    std::uint64_t size = 0;
    get(size);
    if (size > (std::uint64_t{1} << 32)) fail();
    text.resize(size);
    read(text.data(), size);
  }
  template <class T>
  void field(T& value) {
    get(value);
  }
  template <class Container>
  void count(Container& values) {
    const auto n = get<std::uint64_t>();
    if (n > (std::uint64_t{1} << 32)) fail();
    values.resize(n);
  }
  template <class T>
  T get() {
    T value{};
    get(value);
    return value;
  }
  const std::string& source() const { return source_; }

 private:
  void read(char* data, std::size_t bytes) {
    in_.read(data, static_cast<std::streamsize>(bytes));
    if (static_cast<std::size_t>(in_.gcount()) != bytes) fail();
  }
  [[noreturn]] void fail() const {
    throw InputError("checkpoint '" + source_ + "' is truncated or not a knudsen checkpoint");
  }
  std::istream& in_;
  std::string source_;
};

}  // namespace knudsen::md
