#include <fmt/format.h>

#include <tuple>
#include <viscogas/io/xdmf.hpp>

namespace viscogas::io {

Xdmf::Xdmf(std::string h5_file, std::string length_unit, std::string time_meaning)
    : h5_(std::move(h5_file)),
      unit_(std::move(length_unit)),
      time_meaning_(std::move(time_meaning)) {}

std::string Xdmf::data_item(const std::string& group, const std::string& name,
                            const std::string& dims) const {
  return fmt::format(
      "<DataItem Dimensions=\"{}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{}:{}/{}</DataItem>",
      dims, h5_, group, name);
}

// Scalar attributes (datasets of `dims`) and vectors (`dims` x 3) centred at `center`.
std::string Xdmf::attributes(const std::string& center, const std::string& group,
                             const std::string& dims, const std::vector<std::string>& scalars,
                             const std::vector<std::string>& vectors) const {
  std::string s;
  for (const auto& [names, type, shape] :
       {std::tuple{&scalars, "Scalar", dims}, std::tuple{&vectors, "Vector", dims + " 3"}})
    for (const auto& name : *names)
      s += fmt::format(
          "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"{}\">\n     {}\n    "
          "</Attribute>\n",
          name, type, center, data_item(group, name, shape));
  return s;
}

std::string Xdmf::grid_head(const std::string& name, double time, const Info& info) const {
  std::string s = fmt::format(
      "   <Grid Name=\"{}\" GridType=\"Uniform\">\n    <Time Value=\"{:.17g}\"/>\n", name, time);
  for (const auto& [key, value] : info)
    s += fmt::format("    <Information Name=\"{}\" Value=\"{:.17g}\"/>\n", key, value);
  return s;
}

void Xdmf::add_cells(const std::string& group, double time, const Info& info, int nx, int ny,
                     double dx, double dy, const std::vector<std::string>& scalars,
                     const std::vector<std::string>& vectors) {
  std::string s = grid_head(fmt::format("s{:03d}", count_++), time, info);
  // Nodes z, y, x (slowest first): one node thick in z, so the cells lie in the x-y plane.
  s += fmt::format("    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 {} {}\"/>\n", ny + 1,
                   nx + 1);
  s += fmt::format(
      "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      "     <DataItem Dimensions=\"3\" Format=\"XML\">0 0 0</DataItem>\n"
      "     <DataItem Dimensions=\"3\" Format=\"XML\">{:.17g} {:.17g} {:.17g}</DataItem>\n"
      "    </Geometry>\n",
      dx, dy, dx);
  s += attributes("Cell", group, fmt::format("{} {}", ny, nx), scalars, vectors);
  grids_ += s + "   </Grid>\n";
}

void Xdmf::add_points(const std::string& group, double time, const Info& info, std::size_t n,
                      const std::string& vertices, const std::string& positions,
                      const std::vector<std::string>& scalars,
                      const std::vector<std::string>& vectors) {
  std::string s = grid_head(fmt::format("s{:03d}", count_++), time, info);
  const std::string dims = fmt::format("{}", n);
  s += fmt::format(
      "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{0}\" NodesPerElement=\"1\">\n"
      "     <DataItem Dimensions=\"{0}\" NumberType=\"Int\" Precision=\"8\" "
      "Format=\"HDF\">{1}:{2}</DataItem>\n    </Topology>\n",
      n, h5_, vertices);
  s += fmt::format("    <Geometry GeometryType=\"XYZ\">\n     {}\n    </Geometry>\n",
                   data_item(group, positions, dims + " 3"));
  s += attributes("Node", group, dims, scalars, vectors);
  grids_ += s + "   </Grid>\n";
}

std::string Xdmf::text() const {
  return fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Information Name=\"length_unit\" Value=\"{}\"/>\n"
      "  <Information Name=\"time\" Value=\"{}\"/>\n"
      "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n{}"
      "  </Grid>\n </Domain>\n</Xdmf>\n",
      unit_, time_meaning_, grids_);
}

}  // namespace viscogas::io
