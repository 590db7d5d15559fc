#pragma once
// Raw binary fields for checkpoint files (md and hydro runs, src/app/run_*.cpp): values of
// trivially copyable types as their bytes, vectors as a 64-bit length and their elements.
// Checkpoints are read back by the same build on the same machine kind, so no byte order
// or padding conversion is done; a magic word at the start of each file tells the kinds
// apart, and a stream that runs short is the reader's error to report.

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace viscogas::io {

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
template <typename T>
void get_vec(std::istream& i, std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  std::uint64_t n = 0;
  get(i, n);
  if (n > (1ull << 34)) throw std::runtime_error("corrupt checkpoint");
  v.resize(n);
  i.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
inline std::string get_string(std::istream& i) {
  std::vector<char> text;
  get_vec(i, text);
  return {text.begin(), text.end()};
}

}  // namespace viscogas::io
