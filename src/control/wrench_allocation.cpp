// Weighted least-squares allocation of the body wrench over the four corners. See wrench_allocation.h.
#include "lpvfe/control/wrench_allocation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace lpvfe::control {
namespace {

Eigen::Matrix<double, 3, kAllocationCorners> wrenchMap(const AllocationGeometry& geometry) {
  Eigen::Matrix<double, 3, kAllocationCorners> b;
  for (std::size_t i = 0; i < kAllocationCorners; ++i) {
    const auto c = static_cast<Eigen::Index>(i);
    b(0, c) = 1.0;
    b(1, c) = geometry.x[i];
    b(2, c) = -geometry.y[i];
  }
  return b;
}

}  // namespace

Eigen::Vector3d bodyWrench(const AllocationGeometry& geometry, const CornerArray& force) {
  return wrenchMap(geometry) * Eigen::Map<const Eigen::Matrix<double, kAllocationCorners, 1>>(force.data());
}

AllocationResult allocateWrench(const Eigen::Vector3d& wrench, const CornerArray& preferred, const CornerArray& lo, const CornerArray& hi,
                                const AllocationGeometry& geometry, const AllocationOptions& options) {
  const Eigen::Matrix<double, 3, kAllocationCorners> b = wrenchMap(geometry);
  if (Eigen::FullPivLU<Eigen::Matrix<double, 3, kAllocationCorners>>(b).rank() < 3) {
    throw std::invalid_argument("allocateWrench: the corners do not span heave, pitch and roll");
  }
  double pitch_arm = 0.0, roll_arm = 0.0;
  for (std::size_t i = 0; i < kAllocationCorners; ++i) {
    if (!(lo[i] <= hi[i])) throw std::invalid_argument("allocateWrench: a corner's range has lo > hi (or NaN)");
    pitch_arm += std::abs(geometry.x[i]) / kAllocationCorners;
    roll_arm += std::abs(geometry.y[i]) / kAllocationCorners;
  }
  const Eigen::Vector3d weight(1.0, 1.0 / (pitch_arm * pitch_arm), 1.0 / (roll_arm * roll_arm));
  // J(f) = (B f - w)^T W (B f - w) + eps |f - p|^2: H = B^T W B + eps I (half the Hessian), g = H f - r.
  const Eigen::Matrix4d h = b.transpose() * weight.asDiagonal() * b + options.epsilon * Eigen::Matrix4d::Identity();
  const Eigen::Map<const Eigen::Vector4d> p(preferred.data());
  const Eigen::Vector4d r = b.transpose() * weight.asDiagonal() * wrench + options.epsilon * p;
  // The minimiser of a strictly convex quadratic over a box is, on the face of the box whose relative
  // interior holds it, the minimiser over that face's affine hull. So: every face (each corner free, at lo
  // or at hi: 3^4 = 81), its restricted minimiser, kept if it lies in the box; the best of those is exact.
  Eigen::Vector4d f = Eigen::Vector4d::Zero();
  double best = std::numeric_limits<double>::infinity();
  AllocationResult result;
  for (int face = 0; face < 81; ++face) {
    std::array<int, kAllocationCorners> state{};  // 0 free, 1 at lo, 2 at hi
    int code = face;
    for (int& s_i : state) {
      s_i = code % 3;
      code /= 3;
    }
    Eigen::Vector4d candidate = Eigen::Vector4d::Zero();
    std::vector<Eigen::Index> free_set;
    for (std::size_t i = 0; i < kAllocationCorners; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if (state[i] == 0) free_set.push_back(k);
      else candidate(k) = state[i] == 1 ? lo[i] : hi[i];
    }
    if (!free_set.empty()) {
      const auto m = static_cast<Eigen::Index>(free_set.size());
      Eigen::MatrixXd h_ff(m, m);
      Eigen::VectorXd rhs(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs(a) = r(free_set[static_cast<std::size_t>(a)]) - h.row(free_set[static_cast<std::size_t>(a)]).dot(candidate);
        for (Eigen::Index c = 0; c < m; ++c) h_ff(a, c) = h(free_set[static_cast<std::size_t>(a)], free_set[static_cast<std::size_t>(c)]);
      }
      const Eigen::VectorXd solution = h_ff.ldlt().solve(rhs);
      bool inside = true;
      for (Eigen::Index a = 0; a < m; ++a) {
        const Eigen::Index k = free_set[static_cast<std::size_t>(a)];
        const std::size_t i = static_cast<std::size_t>(k);
        candidate(k) = solution(a);
        if (!(solution(a) >= lo[i] - 1e-12 && solution(a) <= hi[i] + 1e-12)) inside = false;
      }
      if (!inside) continue;
    }
    const double objective = candidate.dot(h * candidate) - 2.0 * r.dot(candidate);
    ++result.faces_inside;
    if (objective < best) {
      best = objective;
      f = candidate;
    }
  }
  for (std::size_t i = 0; i < kAllocationCorners; ++i) f(static_cast<Eigen::Index>(i)) = std::clamp(f(static_cast<Eigen::Index>(i)), lo[i], hi[i]);
  for (std::size_t i = 0; i < kAllocationCorners; ++i) result.force[i] = f(static_cast<Eigen::Index>(i));
  result.wrench = b * f;
  return result;
}

ForceRange deliverableRange(double force_at_soft, double force_at_hard, double alpha_hat) {
  const double a = -alpha_hat * force_at_soft, c = -alpha_hat * force_at_hard;
  return {std::min(a, c), std::max(a, c)};
}

}  // namespace lpvfe::control
