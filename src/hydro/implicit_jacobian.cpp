#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <viscogas/hydro/implicit_jacobian.hpp>

namespace viscogas::hydro {
namespace {

constexpr int kVariables = 4;  // nu, p_x, p_y, Theta: the blocks of StateLayout
// A column of a local discretisation touches a few dozen rows; more means a global
// coupling in some implicit effect, which this sparse Jacobian is not made for.
constexpr std::size_t kMaxRowsPerColumn = 400;

// Typical size of each variable block (root mean square, floored), for perturbations.
std::vector<double> block_scales(const StateLayout& L, const double* y) {
  std::vector<double> s(kVariables);
  for (int v = 0; v < kVariables; ++v) {
    double sum = 0.0;
    for (std::size_t k = 0; k < L.n; ++k) sum += y[v * L.n + k] * y[v * L.n + k];
    s[v] = std::max(std::sqrt(sum / static_cast<double>(L.n)), 1e-6);
  }
  return s;
}

}  // namespace

ImplicitJacobian::ImplicitJacobian(RightHandSide& rhs, std::uint64_t seed) {
  const Grid& g = rhs.grid();
  const StateLayout& L = rhs.layout();
  const std::size_t size = L.size();

  // A generic state: every derivative that is structurally nonzero is nonzero here.
  std::vector<double> y(size, 0.0), f0(size), f1(size);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k < L.n; ++k) {
    y[L.nu() + k] = 1.0 + 0.3 * u(rng);
    y[L.px() + k] = 0.2 * u(rng);
    y[L.py() + k] = 0.2 * u(rng);
    y[L.theta() + k] = 1.0 + 0.3 * u(rng);
  }
  rhs.evaluate(0.0, y.data(), f0.data(), Which::kImplicit);

  // offsets[a]: (output variable, di, dj) that a change of variable a at a cell reaches.
  std::vector<std::set<std::tuple<int, int, int>>> offsets(kVariables);
  const int probes[2][2] = {{g.nx / 2, g.ny / 2}, {0, g.ny - 1}};
  for (const auto& probe : probes) {
    const int pi = probe[0], pj = probe[1];
    const std::size_t cell = g.index(pi, pj);
    for (int a = 0; a < kVariables; ++a) {
      const std::size_t col = a * L.n + cell;
      const double saved = y[col];
      y[col] += 1e-3 * std::max(std::abs(saved), 0.1);
      rhs.evaluate(0.0, y.data(), f1.data(), Which::kImplicit);
      y[col] = saved;
      for (int b = 0; b < kVariables; ++b)
        for (int j = 0; j < g.ny; ++j)
          for (int i = 0; i < g.nx; ++i) {
            const std::size_t row = b * L.n + g.index(i, j);
            if (f1[row] != f0[row])
              offsets[a].insert({b, (i - pi + g.nx) % g.nx, (j - pj + g.ny) % g.ny});
          }
      if (f1[L.clock()] != f0[L.clock()])
        throw std::logic_error("implicit part changes the collision clock");
    }
  }

  // Column patterns (translates of the probed one).
  std::vector<std::vector<std::int64_t>> rows_of_column(size);
  for (int a = 0; a < kVariables; ++a)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const std::size_t col = a * L.n + g.index(i, j);
        auto& rows = rows_of_column[col];
        rows.push_back(static_cast<std::int64_t>(col));  // the diagonal, always
        for (const auto& [b, di, dj] : offsets[a])
          rows.push_back(
              static_cast<std::int64_t>(b * L.n + g.index((i + di) % g.nx, (j + dj) % g.ny)));
        std::sort(rows.begin(), rows.end());
        rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
        if (rows.size() > kMaxRowsPerColumn)
          throw std::runtime_error("implicit part couples " + std::to_string(rows.size()) +
                                   " entries to one variable: not a local stencil");
      }
  rows_of_column[L.clock()] = {static_cast<std::int64_t>(L.clock())};

  // CSC: each column's rows, ascending, one column after the other; and each row's columns,
  // for the colouring.
  std::vector<std::vector<std::int64_t>> columns_of_row(size);
  start_.assign(size + 1, 0);
  for (std::size_t col = 0; col < size; ++col) {
    start_[col + 1] = start_[col] + static_cast<std::int64_t>(rows_of_column[col].size());
    for (auto row : rows_of_column[col]) {
      index_.push_back(row);
      columns_of_row[row].push_back(static_cast<std::int64_t>(col));
    }
  }

  // Greedy colouring: a column takes the smallest colour no column sharing a row has.
  std::vector<int> colour(size, -1), seen;
  for (std::size_t col = 0; col < size; ++col) {
    seen.assign(colours_ + 1, 0);
    for (auto row : rows_of_column[col])
      for (auto other : columns_of_row[row])
        if (colour[other] >= 0) seen[colour[other]] = 1;
    int c = 0;
    while (seen[c]) ++c;
    colour[col] = c;
    colours_ = std::max(colours_, c + 1);
  }
  columns_of_colour_.assign(colours_, {});
  for (std::size_t col = 0; col < size; ++col)
    columns_of_colour_[colour[col]].push_back(static_cast<std::int64_t>(col));
  perturbed_.resize(size);
  f_perturbed_.resize(size);
}

void ImplicitJacobian::evaluate(RightHandSide& rhs, double tau, const double* y, const double* fy,
                                double* values) {
  const StateLayout& L = rhs.layout();
  const std::vector<double> scale = block_scales(L, y);
  const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
  std::copy(y, y + L.size(), perturbed_.begin());
  std::vector<double> step;
  for (const auto& cols : columns_of_colour_) {
    step.resize(cols.size());
    for (std::size_t q = 0; q < cols.size(); ++q) {
      const auto col = cols[q];
      const auto var = static_cast<std::size_t>(col) / L.n;  // 4: the clock
      const double typical = var < kVariables ? scale[var] : 1.0;
      const double h = root_eps * std::max(std::abs(y[col]), typical);
      perturbed_[col] = y[col] + h;
      step[q] = perturbed_[col] - y[col];  // the increment actually represented
    }
    rhs.evaluate(tau, perturbed_.data(), f_perturbed_.data(), Which::kImplicit);
    for (std::size_t q = 0; q < cols.size(); ++q) {
      const auto col = cols[q];
      for (auto p = start_[col]; p < start_[col + 1]; ++p)
        values[p] = (f_perturbed_[index_[p]] - fy[index_[p]]) / step[q];
      perturbed_[col] = y[col];
    }
  }
}

double ImplicitJacobian::check_product(RightHandSide& rhs, double tau, const double* y,
                                       const double* values, std::uint64_t seed) const {
  const StateLayout& L = rhs.layout();
  const std::size_t size = L.size();
  const std::vector<double> scale = block_scales(L, y);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> v(size, 0.0), yp(size), f0(size), f1(size), jv(size, 0.0);
  for (std::size_t i = 0; i < 4 * L.n; ++i) v[i] = u(rng) * scale[i / L.n];
  const double e = 1e-7;
  for (std::size_t i = 0; i < size; ++i) yp[i] = y[i] + e * v[i];
  rhs.evaluate(tau, y, f0.data(), Which::kImplicit);
  rhs.evaluate(tau, yp.data(), f1.data(), Which::kImplicit);
  for (std::size_t col = 0; col < size; ++col)
    for (auto p = start_[col]; p < start_[col + 1]; ++p) jv[index_[p]] += values[p] * v[col];
  double diff = 0.0, norm = 0.0;
  for (std::size_t i = 0; i < size; ++i) {
    const double d = (f1[i] - f0[i]) / e;
    diff = std::max(diff, std::abs(jv[i] - d));
    norm = std::max(norm, std::abs(d));
  }
  return norm > 0.0 ? diff / norm : diff;
}

}  // namespace viscogas::hydro
