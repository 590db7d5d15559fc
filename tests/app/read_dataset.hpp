#pragma once
// Reads back what a run wrote to its results.h5, for the run tests.
#include <hdf5.h>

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

}  // namespace viscogas::test
