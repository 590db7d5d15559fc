#pragma once
// Raw binary fields for checkpoint files (md and hydro runs, src/app/run_*.cpp): values of
// trivially copyable types as their bytes, vectors as a 64-bit length and their elements.
// Checkpoints are read back by the same build on the same machine kind, so no byte order
// or padding conversion is done; a magic word at the start of each file tells the kinds
// apart, a checksum at its end (fnv1a64 of all before it; src/app/run.cpp) tells a damaged
// file, and a stream that runs short is the reader's error to report. Lengths are checked
// against the bytes left in the stream before anything is allocated: a corrupt length fails
// the stream (as a short one does) instead of allocating terabytes.

#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace viscogas::io {

// FNV-1a, 64 bits (Fowler, Noll, Vo): the checksum that ends a checkpoint file.
inline std::uint64_t fnv1a64(const char* data, std::size_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t k = 0; k < n; ++k) {
    h ^= static_cast<unsigned char>(data[k]);
    h *= 0x100000001b3ull;
  }
  return h;
}

template <typename T>
void put(std::ostream& o, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put<std::uint64_t>(o, v.size());
  o.write(reinterpret_cast<const char*>(v.data()),
          static_cast<std::streamsize>(v.size() * sizeof(T)));
}
inline void put_string(std::ostream& o, const std::string& s) {
  put_vec(o, std::vector<char>(s.begin(), s.end()));
}

template <typename T>
void get(std::istream& i, T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  i.read(reinterpret_cast<char*>(&v), sizeof(T));
}
// Bytes left to read in i (or 2^40 if the stream cannot tell).
inline std::uint64_t bytes_left(std::istream& i) {
  const auto here = i.tellg();
  if (here < 0) return 1ull << 40;
  i.seekg(0, std::ios::end);
  const auto end = i.tellg();
  i.seekg(here);
  return end >= here ? static_cast<std::uint64_t>(end - here) : 0;
}
// A count of items that take at least `min_bytes` each in the rest of the stream: 0 with the
// stream failed if they cannot fit.
inline std::uint64_t get_count(std::istream& i, std::uint64_t min_bytes) {
  std::uint64_t n = 0;
  get(i, n);
  if (i && min_bytes > 0 && n > bytes_left(i) / min_bytes) {
    i.setstate(std::ios::failbit);
    return 0;
  }
  return i ? n : 0;
}
template <typename T>
void get_vec(std::istream& i, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  const std::uint64_t n = get_count(i, sizeof(T));
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
inline std::string get_string(std::istream& i) {
  std::vector<char> text;
  get_vec(i, text);
  return {text.begin(), text.end()};
}

}  // namespace viscogas::io
