#include "lpvfe/lti/frequency_response.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "lti/text.h"

namespace lpvfe::lti {
namespace {

using Complex = std::complex<double>;

void requireFiniteFrequency(double omega) {
  if (!std::isfinite(omega)) {
    throw std::invalid_argument("frequencyResponse: the frequency omega must be finite, but it is " +
                                detail::number(omega) + " rad/s.");
  }
}

// C (point I - A)^-1 B + D for any complex point (j w, or e^(j w Ts)).
Eigen::MatrixXcd evaluate(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                          const Eigen::MatrixXd& D, Complex point, double omega) {
  const Eigen::Index n = A.rows();
  Eigen::MatrixXcd response = D.cast<Complex>();
  if (n == 0 || B.cols() == 0 || C.rows() == 0) {
    return response;
  }
  Eigen::MatrixXcd resolvent = -A.cast<Complex>();
  resolvent.diagonal().array() += point;
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(resolvent);
  // Below machine epsilon the solve carries no correct digit: the point sits on a pole.
  if (!(lu.rcond() > std::numeric_limits<double>::epsilon())) {
    throw std::invalid_argument("frequencyResponse: omega = " + detail::number(omega) +
                                " rad/s is (numerically) a pole of the system, where the response is undefined.");
  }
  response.noalias() += C.cast<Complex>() * lu.solve(B.cast<Complex>());
  return response;
}

double largestSingularValue(const Eigen::MatrixXcd& response) {
  if (response.size() == 0) {
    return 0.0;
  }
  // Singular values only: no U, V needed.
  return Eigen::JacobiSVD<Eigen::MatrixXcd>(response).singularValues()(0);
}

template <typename System>
Eigen::MatrixXd singularValuesOnGrid(const System& system, const std::vector<double>& omegas) {
  system.validate();
  const Eigen::Index count = std::min(system.outputs(), system.inputs());
  Eigen::MatrixXd values(static_cast<Eigen::Index>(omegas.size()), count);
  for (std::size_t k = 0; k < omegas.size(); ++k) {
    const Eigen::MatrixXcd response = frequencyResponse(system, omegas[k]);
    if (count > 0) {
      // JacobiSVD returns the singular values sorted in decreasing order.
      values.row(static_cast<Eigen::Index>(k)) =
          Eigen::JacobiSVD<Eigen::MatrixXcd>(response).singularValues().transpose();
    }
  }
  return values;
}

template <typename System>
double peakOnGrid(const System& system, const std::vector<double>& omegas, double* peak_frequency) {
  if (omegas.empty()) {
    throw std::invalid_argument("peakGainOnGrid: the frequency grid is empty; give at least one frequency.");
  }
  system.validate();
  double peak = -1.0;
  double where = omegas.front();
  for (const double omega : omegas) {
    const double gain = largestSingularValue(frequencyResponse(system, omega));
    if (gain > peak) {
      peak = gain;
      where = omega;
    }
  }
  if (peak_frequency != nullptr) {
    *peak_frequency = where;
  }
  return peak;
}

}  // namespace

Eigen::MatrixXcd frequencyResponse(const StateSpace& system, double omega) {
  system.validate();
  requireFiniteFrequency(omega);
  return evaluate(system.A, system.B, system.C, system.D, Complex(0.0, omega), omega);
}

Eigen::MatrixXcd frequencyResponse(const DiscreteStateSpace& system, double omega) {
  system.validate();
  requireFiniteFrequency(omega);
  return evaluate(system.A, system.B, system.C, system.D, std::polar(1.0, omega * system.Ts), omega);
}

std::vector<double> logspace(double w_min, double w_max, int n) {
  if (!(std::isfinite(w_min) && std::isfinite(w_max) && w_min > 0.0 && w_max >= w_min)) {
    throw std::invalid_argument("logspace: need finite 0 < w_min <= w_max, but w_min = " + detail::number(w_min) +
                                " and w_max = " + detail::number(w_max) + ".");
  }
  if (n < 1) {
    throw std::invalid_argument("logspace: the number of points must be >= 1, but it is " + std::to_string(n) +
                                ".");
  }
  if (n == 1) {
    if (w_min != w_max) {
      throw std::invalid_argument("logspace: one point cannot span [" + detail::number(w_min) + ", " +
                                  detail::number(w_max) + "]; give n >= 2 or w_min = w_max.");
    }
    return {w_min};
  }
  std::vector<double> grid(static_cast<std::size_t>(n));
  const double log_min = std::log10(w_min);
  const double step = (std::log10(w_max) - log_min) / (n - 1);
  for (int k = 0; k < n; ++k) {
    grid[static_cast<std::size_t>(k)] = std::pow(10.0, log_min + step * k);
  }
  // pow(10, log10(w)) is not always w to the last bit; callers rely on the ends being the requested ones.
  grid.front() = w_min;
  grid.back() = w_max;
  return grid;
}

Eigen::MatrixXd singularValues(const StateSpace& system, const std::vector<double>& omegas) {
  return singularValuesOnGrid(system, omegas);
}

Eigen::MatrixXd singularValues(const DiscreteStateSpace& system, const std::vector<double>& omegas) {
  return singularValuesOnGrid(system, omegas);
}

double maxSingularValue(const StateSpace& system, double omega) {
  return largestSingularValue(frequencyResponse(system, omega));
}

double maxSingularValue(const DiscreteStateSpace& system, double omega) {
  return largestSingularValue(frequencyResponse(system, omega));
}

double peakGainOnGrid(const StateSpace& system, const std::vector<double>& omegas, double* peak_frequency) {
  return peakOnGrid(system, omegas, peak_frequency);
}

double peakGainOnGrid(const DiscreteStateSpace& system, const std::vector<double>& omegas,
                      double* peak_frequency) {
  return peakOnGrid(system, omegas, peak_frequency);
}

}  // namespace lpvfe::lti
