#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <viscogas/physics/gas.hpp>

namespace viscogas::physics {

using std::numbers::pi;

namespace {
// Torquato (1995), 2D: the freezing point and random close packing of hard disks.
constexpr double kFreezing = 0.69, kRandomClosePacking = 0.82;

double henderson(double phi) {
  return (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
}
double henderson_derivative(double phi) {
  return (2.0 * (1.0 - 7.0 * phi / 16.0) - 7.0 / 16.0 * (1.0 - phi)) / std::pow(1.0 - phi, 3);
}
}  // namespace

double contact_value_g2(double phi, PairCorrelation pc) {
  if (pc == PairCorrelation::kTorquato && phi > kFreezing)
    return henderson(kFreezing) * (kRandomClosePacking - kFreezing) / (kRandomClosePacking - phi);
  return henderson(phi);
}

double contact_value_g2_derivative(double phi, PairCorrelation pc) {
  if (pc == PairCorrelation::kTorquato && phi > kFreezing) {
    const double d = kRandomClosePacking - phi;
    return henderson(kFreezing) * (kRandomClosePacking - kFreezing) / (d * d);
  }
  return henderson_derivative(phi);
}

double packing_limit(PairCorrelation pc) {
  return pc == PairCorrelation::kTorquato ? kRandomClosePacking : 1.0;
}

const char* pair_correlation_name(PairCorrelation pc) {
  return pc == PairCorrelation::kTorquato ? "torquato" : "henderson";
}

EnskogDiskTransport enskog_disk_transport(double phi, PairCorrelation pc) {
  const double g2 = contact_value_g2(phi, pc), c = phi * phi * g2;
  return {1.0 / g2 + 2.0 * phi + (1.0 + 8.0 / pi) * c, 1.0 / g2 + 3.0 * phi + (2.25 + 4.0 / pi) * c,
          (16.0 / pi) * c};
}

double Gas::number_density() const {
  return 4.0 * phi / (pi * sigma * sigma);
}

double Gas::g2() const {
  return contact_value_g2(phi, pair_correlation);
}

double Gas::collision_frequency(double T) const {
  return 2.0 * number_density() * sigma * g2() * std::sqrt(pi * T / mass);
}

double Gas::mean_free_path() const {
  return 1.0 / (std::sqrt(2.0 * pi) * number_density() * sigma * g2());
}

double Gas::thermal_speed(double T) const {
  return std::sqrt(2.0 * T / mass);
}

double Gas::compressibility(double eps) const {
  return 1.0 + (1.0 + eps) * phi * g2();
}

namespace {
// Z = 1 + 2 phi g2(phi) and phi dZ/dphi.
std::pair<double, double> elastic_z(double phi, PairCorrelation pc) {
  const double g2 = contact_value_g2(phi, pc);
  const double dg2 = contact_value_g2_derivative(phi, pc);
  return {1.0 + 2.0 * phi * g2, phi * (2.0 * g2 + 2.0 * phi * dg2)};
}
}  // namespace

double Gas::isobaric_density_response() const {
  const auto [z, phi_dz] = elastic_z(phi, pair_correlation);
  return 1.0 / (1.0 + phi_dz / z);
}

double Gas::heat_capacity_p() const {
  const auto [z, phi_dz] = elastic_z(phi, pair_correlation);
  return 1.0 + z * z / (z + phi_dz);
}

double Gas::structure_factor0() const {
  const auto [z, phi_dz] = elastic_z(phi, pair_correlation);
  return 1.0 / (z + phi_dz);
}

double Gas::thermal_diffusivity() const {
  const double kappa0 = (2.0 / sigma) * std::sqrt(T0 / (pi * mass));
  return enskog_disk_transport(phi, pair_correlation).kappa * kappa0 /
         (number_density() * heat_capacity_p());
}

double Gas::pressure(double T, double eps) const {
  return number_density() * T * compressibility(eps);
}

double Gas::box_side(double N) const {
  return std::sqrt(N * pi * sigma * sigma / (4.0 * phi));
}

int coarse_boxes_per_side(double box_side, double length) {
  return std::max(1, static_cast<int>(std::lround(box_side / length)));
}

}  // namespace viscogas::physics
