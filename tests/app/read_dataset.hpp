#pragma once
// Reads back what a run wrote to its results.h5, and checks on it, for the run tests.
#include <hdf5.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace viscogas::test {

// All values of the double dataset `path` of `file`, row-major.
inline std::vector<double> read_dataset(const std::filesystem::path& file,
                                        const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, path.c_str(), H5P_DEFAULT);
  const hid_t sp = H5Dget_space(d);
  const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
  std::vector<double> v(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

// A column of the run's time series, /series/<name>.
inline std::vector<double> read_series(const std::filesystem::path& file, const char* name) {
  return read_dataset(file, std::string("/series/") + name);
}

// A snapshot asked for at `asked` and taken at `at` (in the unit of `rows`, the recorded
// column it was taken at: every step's tau, or every md row's time) was taken at the first
// row at or past `asked`.
inline void check_taken_at_first_row(const std::vector<double>& rows, double asked, double at) {
  INFO("asked " << asked << ", taken at " << at);
  const auto row = std::find(rows.begin(), rows.end(), at);
  REQUIRE(row != rows.end());
  CHECK(at >= asked);
  if (row != rows.begin()) CHECK(*(row - 1) < asked);
}

}  // namespace viscogas::test
