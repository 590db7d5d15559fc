#pragma once
// A minimal RAII writer over the HDF5 C API (serial HDF5 1.10): groups, double datasets
// of rank 1 or 2, and scalar/string attributes. Errors throw io::OutputError.

#include <hdf5.h>

#include <filesystem>
#include <string>
#include <vector>

namespace viscogas::io {

class Hdf5File {
 public:
  explicit Hdf5File(const std::filesystem::path& path);  // creates (truncates)
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  // Creates group "path" (parents must exist), e.g. "/modes/k0".
  void create_group(const std::string& path);
  // 1D dataset.
  void write(const std::string& path, const std::vector<double>& data);
  // 2D dataset, row-major rows x cols.
  void write(const std::string& path, const std::vector<double>& data, std::size_t rows,
             std::size_t cols);
  // The 2-vectors (x[k], y[k]) as 3-vectors (x, y, 0): a dataset of shape (shape..., 3), the
  // form ParaView reads as a vector (io/xdmf.hpp). x and y hold the product of shape values.
  void write_vectors(const std::string& path, const std::vector<double>& x,
                     const std::vector<double>& y, const std::vector<std::size_t>& shape);
  // 1D integer (int64) dataset 0, 1, ..., n - 1 (e.g. the vertices of a point set for XDMF).
  void write_indices(const std::string& path, std::size_t n);
  // Attributes on an object (group or dataset) at obj_path ("/" for the root).
  void attribute(const std::string& obj_path, const std::string& name, double value);
  void attribute(const std::string& obj_path, const std::string& name, long long value);
  void attribute(const std::string& obj_path, const std::string& name, const std::string& value);
  void close();

 private:
  // A dataset of `type` (H5T_NATIVE_DOUBLE, ...) and shape dims from `data`, row-major.
  void write_dataset(const std::string& path, hid_t type, const void* data,
                     const std::vector<hsize_t>& dims);
  hid_t file_ = -1;
  std::string name_;
};

}  // namespace viscogas::io
