#include "plant/validate.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace adrc::plant::validate {

std::string to_string(double value) {
  std::ostringstream s;
  s.precision(10);
  s << value;
  return s.str();
}

std::string to_string(const Eigen::Vector3d& v) {
  return "(" + to_string(v.x()) + ", " + to_string(v.y()) + ", " + to_string(v.z()) + ")";
}

void fail(std::string_view field, std::string_view value, std::string_view allowed) {
  throw ConfigError(
      {"PlantConfig", std::string(field), -1, std::string(value), std::string(allowed), ""});
}

void in_range(std::string_view field, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {  // also rejects NaN
    fail(field, to_string(value), "[" + to_string(lo) + ", " + to_string(hi) + "]");
  }
}

void positive(std::string_view field, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) fail(field, to_string(value), "finite and > 0");
}

void non_negative(std::string_view field, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) fail(field, to_string(value), "finite and >= 0");
}

void finite(std::string_view field, const Eigen::Vector3d& v) {
  if (!v.allFinite()) fail(field, to_string(v), "finite components");
}

void non_negative(std::string_view field, const Eigen::Vector3d& v) {
  if (!v.allFinite() || (v.array() < 0.0).any()) {
    fail(field, to_string(v), "finite components >= 0");
  }
}

void symmetric_positive(std::string_view field, const Eigen::Matrix3d& m, bool allow_zero) {
  const double scale = m.cwiseAbs().maxCoeff();
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    std::ostringstream s;
    s << "[" << m.row(0) << "; " << m.row(1) << "; " << m.row(2) << "]";
    fail(field, s.str(), "a finite symmetric matrix");
  }
  const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues();
  const bool ok = allow_zero ? eig.minCoeff() >= -1e-15 * scale : eig.minCoeff() > 0.0;
  if (!ok) {
    fail(field, "matrix with eigenvalues " + to_string(eig),
         allow_zero ? "positive semi-definite" : "positive definite");
  }
}

}  // namespace adrc::plant::validate
