#include "lcl/core/factor.hpp"

#include <string>

namespace lcl {

void Factor::print(std::ostream& os) const {
  os << "Factor on";
  for (Key key : keys_) os << ' ' << key;
}

void checkLinearizationShape(const Factor& factor, const Values& values,
                             const LinearizedFactor& lin) {
  std::vector<int> tangent_dims;
  for (Key key : factor.keys()) tangent_dims.push_back(tangentDim(values.valueAt(key)));
  checkLinearizationShape(factor, tangent_dims, lin);
}

void checkLinearizationShape(const Factor& factor, const std::vector<int>& tangent_dims,
                             const LinearizedFactor& lin) {
  const KeyVector& keys = factor.keys();
  auto fail = [&keys](const std::string& problem) {
    std::string names;
    for (Key key : keys) names += " " + key.toString();
    throw InvalidArgument("factor on" + names + ": " + problem);
  };
  const auto rows = static_cast<Eigen::Index>(factor.dim());
  if (lin.residual.size() != rows) {
    fail("linearize() gave a residual of " + std::to_string(lin.residual.size()) +
         " entries, dim() is " + std::to_string(rows));
  }
  if (lin.jacobians.size() != keys.size()) {
    fail("linearize() gave " + std::to_string(lin.jacobians.size()) + " Jacobian blocks for " +
         std::to_string(keys.size()) + " keys");
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const MatrixX& J = lin.jacobians[k];
    const auto cols = static_cast<Eigen::Index>(tangent_dims[k]);
    if (J.rows() != rows || J.cols() != cols) {
      fail("Jacobian block " + std::to_string(k) + " (" + keys[k].toString() + ") is " +
           std::to_string(J.rows()) + "x" + std::to_string(J.cols()) + ", expected " +
           std::to_string(rows) + "x" + std::to_string(cols));
    }
  }
}

NoiseModelFactor::NoiseModelFactor(KeyVector keys, NoiseModel noise_model)
    : Factor(std::move(keys)), noise_model_(std::move(noise_model)) {}

double NoiseModelFactor::error(const Values& values) const {
  return noise_model_.loss(unwhitenedError(values));
}

void NoiseModelFactor::linearize(const Values& values, LinearizedFactor& out) const {
  out.residual = unwhitenedError(values, &out.jacobians);
  whitenInPlace(out.residual, out.jacobians);
}

void NoiseModelFactor::whitenInPlace(VectorX& r, std::vector<MatrixX>& J) const {
  const MatrixX& R = noise_model_.sqrtInformation();
  r = R * r;
  const double scale = noise_model_.robustScale(r.norm());
  r *= scale;
  for (MatrixX& block : J) block = scale * (R * block);
}

namespace detail {

const MatrixX& checkedSqrtInformation(const NoiseModel& noise_model, int residual_dim,
                                      const KeyVector& keys) {
  if (noise_model.dim() == residual_dim) return noise_model.sqrtInformation();
  std::string names;
  for (Key key : keys) names += " " + key.toString();
  throw InvalidArgument("factor on" + names + ": noise model has dimension " +
                        std::to_string(noise_model.dim()) + ", residual has " +
                        std::to_string(residual_dim));
}

}  // namespace detail
}  // namespace lcl
