#include <viscogas/io/hdf5_file.hpp>
#include <viscogas/io/output_dir.hpp>

namespace viscogas::io {
namespace {

void check(herr_t status, const std::string& what) {
  if (status < 0) throw OutputError("HDF5: " + what + " failed");
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw OutputError("HDF5: " + what + " failed");
  return id;
}

// Closes an HDF5 handle with the given closer at scope exit.
struct Handle {
  hid_t id;
  herr_t (*closer)(hid_t);
  ~Handle() {
    if (id >= 0) closer(id);
  }
};

}  // namespace

Hdf5File::Hdf5File(const std::filesystem::path& path) : name_(path.string()) {
  file_ =
      checked(H5Fcreate(name_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + name_);
}

Hdf5File::~Hdf5File() {
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5File::close() {
  if (file_ >= 0) check(H5Fclose(file_), "close " + name_);
  file_ = -1;
}

void Hdf5File::create_group(const std::string& path) {
  Handle g{checked(H5Gcreate2(file_, path.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "group " + path),
           H5Gclose};
}

void Hdf5File::write(const std::string& path, const std::vector<double>& data) {
  write_dataset(path, H5T_NATIVE_DOUBLE, data.data(), {data.size()});
}

void Hdf5File::write(const std::string& path, const std::vector<double>& data, std::size_t rows,
                     std::size_t cols) {
  if (rows * cols != data.size()) throw OutputError("HDF5: shape mismatch for " + path);
  write_dataset(path, H5T_NATIVE_DOUBLE, data.data(), {rows, cols});
}

void Hdf5File::write_vectors(const std::string& path, const std::vector<double>& x,
                             const std::vector<double>& y, const std::vector<std::size_t>& shape) {
  std::size_t n = 1;
  for (auto d : shape) n *= d;
  if (x.size() != n || y.size() != n) throw OutputError("HDF5: shape mismatch for " + path);
  std::vector<double> v(3 * n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    v[3 * k] = x[k];
    v[3 * k + 1] = y[k];
  }
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  dims.push_back(3);
  write_dataset(path, H5T_NATIVE_DOUBLE, v.data(), dims);
}

void Hdf5File::write_indices(const std::string& path, std::size_t n) {
  std::vector<long long> v(n);
  for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<long long>(k);
  write_dataset(path, H5T_NATIVE_LLONG, v.data(), {n});
}

void Hdf5File::write_dataset(const std::string& path, hid_t type, const void* data,
                             const std::vector<hsize_t>& dims) {
  Handle space{
      checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), "dataspace"),
      H5Sclose};
  Handle set{checked(H5Dcreate2(file_, path.c_str(), type, space.id, H5P_DEFAULT, H5P_DEFAULT,
                                H5P_DEFAULT),
                     "dataset " + path),
             H5Dclose};
  hsize_t values = 1;
  for (auto d : dims) values *= d;
  if (values > 0)
    check(H5Dwrite(set.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write " + path);
}

void Hdf5File::attribute(const std::string& obj_path, const std::string& name, double value) {
  Handle space{checked(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose};
  Handle attr{checked(H5Acreate_by_name(file_, obj_path.c_str(), name.c_str(), H5T_NATIVE_DOUBLE,
                                        space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "attribute " + name),
              H5Aclose};
  check(H5Awrite(attr.id, H5T_NATIVE_DOUBLE, &value), "write attribute " + name);
}

void Hdf5File::attribute(const std::string& obj_path, const std::string& name, long long value) {
  Handle space{checked(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose};
  Handle attr{checked(H5Acreate_by_name(file_, obj_path.c_str(), name.c_str(), H5T_NATIVE_LLONG,
                                        space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "attribute " + name),
              H5Aclose};
  check(H5Awrite(attr.id, H5T_NATIVE_LLONG, &value), "write attribute " + name);
}

void Hdf5File::attribute(const std::string& obj_path, const std::string& name,
                         const std::string& value) {
  Handle type{checked(H5Tcopy(H5T_C_S1), "string type"), H5Tclose};
  check(H5Tset_size(type.id, value.empty() ? 1 : value.size()), "string size");
  check(H5Tset_cset(type.id, H5T_CSET_UTF8), "string charset");
  Handle space{checked(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose};
  Handle attr{checked(H5Acreate_by_name(file_, obj_path.c_str(), name.c_str(), type.id, space.id,
                                        H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      "attribute " + name),
              H5Aclose};
  const char* text = value.empty() ? "" : value.c_str();
  check(H5Awrite(attr.id, type.id, text), "write attribute " + name);
}

}  // namespace viscogas::io
