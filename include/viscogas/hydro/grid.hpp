#pragma once
// Periodic staggered (MAC) grid in reduced lengths (units l0/2). Cell (i, j) has its centre
// at ((i + 1/2) hx, (j + 1/2) hy); x-face (i, j) is the left face of cell (i, j), at
// (i hx, (j + 1/2) hy); y-face (i, j) the lower face, at ((i + 1/2) hx, j hy); corner (i, j)
// the lower-left corner, at (i hx, j hy). nu, Theta live at centres, p_x, w_x on x-faces,
// p_y, w_y on y-faces, tau_xy on corners. Every array is indexed j nx + i.

#include <cstddef>
#include <vector>

namespace viscogas::hydro {

struct Grid {
  int nx = 0, ny = 0;
  double lx = 0.0, ly = 0.0;  // box sides, reduced units
  double hx = 0.0, hy = 0.0;

  Grid() = default;
  Grid(int nx_, int ny_, double lx_, double ly_)
      : nx(nx_), ny(ny_), lx(lx_), ly(ly_), hx(lx_ / nx_), hy(ly_ / ny_) {}
  // A grid of nx x ny cells of the given sides hx, hy (a block of a larger grid: its cells
  // exactly as wide as the larger grid's, bit for bit).
  static Grid of_cells(int nx_, int ny_, double hx_, double hy_) {
    Grid g;
    g.nx = nx_, g.ny = ny_, g.hx = hx_, g.hy = hy_, g.lx = nx_ * hx_, g.ly = ny_ * hy_;
    return g;
  }
  std::size_t cells() const { return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  double cell_area() const { return hx * hy; }
};

// A rectangle of cells, i in [i0, i1), j in [j0, j1): the cells a right-hand side owns within
// its grid (all of them when serial; a rank's block inside its halo under MPI,
// decomposition.hpp).
struct OwnedCells {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0;
  std::size_t count() const {
    return static_cast<std::size_t>(i1 - i0) * static_cast<std::size_t>(j1 - j0);
  }
};

// Periodic neighbour tables (built once): east/west/north/south of every index, and
// two steps west/south for the upwind-biased stencils.
struct Neighbours {
  std::vector<std::size_t> e, w, n, s, ww, ss, ee, nn;
  explicit Neighbours(const Grid& g);
};

// Layout of the ODE state vector y: [nu | p_x | p_y | Theta | C], C the collision clock.
struct StateLayout {
  std::size_t n;  // cells
  explicit StateLayout(const Grid& g) : n(g.cells()) {}
  explicit StateLayout(std::size_t cells) : n(cells) {}
  std::size_t size() const { return 4 * n + 1; }
  std::size_t nu() const { return 0; }
  std::size_t px() const { return n; }
  std::size_t py() const { return 2 * n; }
  std::size_t theta() const { return 3 * n; }
  std::size_t clock() const { return 4 * n; }
};

}  // namespace viscogas::hydro
