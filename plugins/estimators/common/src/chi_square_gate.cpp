#include "furrow/estimators/chi_square_gate.hpp"

#include <boost/math/distributions/chi_squared.hpp>

namespace furrow::estimators {

double chi_square_quantile(int degrees_of_freedom, double probability) {
  const boost::math::chi_squared distribution(static_cast<double>(degrees_of_freedom));
  return boost::math::quantile(distribution, probability);
}

InnovationGate::InnovationGate(int dimension, double probability)
    : threshold_(chi_square_quantile(dimension, probability)) {}

}  // namespace furrow::estimators
