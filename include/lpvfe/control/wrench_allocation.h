#pragma once
// Allocation of the body's requested wrench over the four dampers of the full vehicle (issue 13's
// fault-tolerant redistribution, docs/control.md "Full vehicle: allocation").
//
// A per-corner law (skyhook on the body point above the corner, ...) asks each damper for a force; summed
// on the rigid body (vehicle/full_vehicle.h, x forward, y left, z up) these make the wrench
//   w = [F_heave, M_pitch, M_roll] = B f,   B = [1 ... 1; x_1 ... x_4; -y_1 ... -y_4]
// with f_i the force corner i puts on the body (N; f_i = -u_f,i). A weak corner cannot deliver its share:
// at this instant its damper can put only a force in [lo_i, hi_i] on the body (alpha_hat_i times the static
// forces at the softest and hardest duty, deliverableRange). The allocation finds the corner forces that
// reproduce w best within those ranges, so the healthy corners take up what the weak one cannot:
//   minimise  (B f - w)^T W (B f - w) + epsilon sum_i (f_i - p_i)^2   subject to  lo_i <= f_i <= hi_i
// W = diag(1, 1/l_pitch^2, 1/l_roll^2) weighs the moments by the lever arms (l_pitch the half wheelbase,
// l_roll the half track) so that a newton of heave and a newton at the corner count alike; p is the
// per-corner request (the law's own force), and the small epsilon (relative to the heave weight) picks,
// among the corner forces that give the same wrench (4 unknowns, 3 equations: the warp mode is free), the
// one nearest to it. Solved exactly: the objective is strictly convex, so its minimiser over the box is the
// best of the minimisers over the faces of the box (each corner free, at lo or at hi: 81 faces of 4
// variables) that lie in the box (a few microseconds: per sample and vehicle).
// Units: N, N m, m.
#include <array>

#include <Eigen/Dense>

namespace lpvfe::control {

inline constexpr int kAllocationCorners = 4;
using CornerArray = std::array<double, kAllocationCorners>;

struct AllocationGeometry {
  CornerArray x{};  // corner positions from the centre of gravity, m (vehicle::FullVehicle::cornerX)
  CornerArray y{};  // m (cornerY)
};

struct AllocationOptions {
  double epsilon = 1e-4;  // weight of the distance to the per-corner request, relative to the heave weight 1
};

struct AllocationResult {
  CornerArray force{};         // f_i, the force on the body, N
  Eigen::Vector3d wrench;      // B f: what the allocated forces make, [N, N m, N m]
  int faces_inside = 0;         // faces whose restricted minimiser lay in the box (diagnostic)
};

// The wrench of corner forces: B f.
Eigen::Vector3d bodyWrench(const AllocationGeometry& geometry, const CornerArray& force);

// Throws std::invalid_argument for a range with lo > hi or a geometry whose B has not full rank.
AllocationResult allocateWrench(const Eigen::Vector3d& wrench, const CornerArray& preferred, const CornerArray& lo, const CornerArray& hi,
                                const AllocationGeometry& geometry, const AllocationOptions& options = {});

// The force corner's damper can put on the body at this instant, [lo, hi] (N): -alpha_hat times the
// (saturated) static force at the softest and the hardest duty (the ER damper's force rises with the duty
// in the direction of z_def_dot), ordered.
struct ForceRange {
  double lo = 0.0, hi = 0.0;
};
ForceRange deliverableRange(double force_at_soft, double force_at_hard, double alpha_hat);

}  // namespace lpvfe::control
