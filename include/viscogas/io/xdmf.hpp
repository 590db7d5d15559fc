#pragma once
// XDMF 3 text describing snapshots stored in an HDF5 file, so that ParaView (its Xdmf3 reader)
// opens a run's snapshots as a time series: one Uniform grid per snapshot in a Temporal
// collection, its data read from the HDF5 file beside the .xdmf file.
//   cells:  a rectilinear grid of nx x ny cells in the x-y plane (a 3D mesh one node thick,
//           z = 0), cell-centred scalars (datasets (ny, nx)) and vectors ((ny, nx, 3));
//   points: a set of n points (Polyvertex, one vertex each: `vertices`, an int64 dataset
//           0 ... n-1) at positions (n, 3), point scalars (n) and vectors (n, 3).
// Vectors are stored with a zero z component (Hdf5File::write_vectors): ParaView's reader
// has no XDMF functions to join two datasets. Every grid carries Information items (e.g.
// tau, physical time) besides its Time value, and the file states its length unit and what
// Time means. tests/cli/check_xdmf.py checks a file against its HDF5.
#include <string>
#include <utility>
#include <vector>

namespace viscogas::io {

class Xdmf {
 public:
  using Info = std::vector<std::pair<std::string, double>>;
  // h5_file: the HDF5 file's name relative to the .xdmf file; length_unit: e.g. "sigma".
  Xdmf(std::string h5_file, std::string length_unit, std::string time_meaning);

  void add_cells(const std::string& group, double time, const Info& info, int nx, int ny, double dx,
                 double dy, const std::vector<std::string>& scalars,
                 const std::vector<std::string>& vectors);
  void add_points(const std::string& group, double time, const Info& info, std::size_t n,
                  const std::string& vertices, const std::string& positions,
                  const std::vector<std::string>& scalars, const std::vector<std::string>& vectors);
  std::string text() const;

 private:
  std::string data_item(const std::string& group, const std::string& name,
                        const std::string& dims) const;
  std::string attributes(const std::string& center, const std::string& group,
                         const std::string& dims, const std::vector<std::string>& scalars,
                         const std::vector<std::string>& vectors) const;
  std::string grid_head(const std::string& name, double time, const Info& info) const;

  std::string h5_, unit_, time_meaning_, grids_;
  int count_ = 0;
};

}  // namespace viscogas::io
