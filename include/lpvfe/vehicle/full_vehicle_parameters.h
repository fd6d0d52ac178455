#pragma once
// Geometry and inertias of the 7-DOF full vehicle (heave, pitch, roll, four wheels), and its four corners.
//
// Frame: x forward, y left, z up. Corner order everywhere: front-left, front-right, rear-left, rear-right.
// The body point above corner i moves as z_s_i = z + x_i * theta - y_i * phi  (small angles), with
// x_i = +a (front) or -b (rear), y_i = +track/2 (left) or -track/2 (right); theta is pitch (positive
// raises the front), phi roll (positive raises the right side).
// Defaults: the 1/5-scale Soben-car (docs/vehicle-models.md explains each choice).
#include <array>
#include <string>

#include "lpvfe/vehicle/parameters.h"

namespace lpvfe::vehicle {

enum Corner : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };
inline constexpr int kCornerCount = 4;
inline constexpr std::array<const char*, kCornerCount> kCornerNames = {"front-left", "front-right",
                                                                      "rear-left", "rear-right"};

struct FullVehicleParameters {
  std::string name = "soben-car-full";
  double wheelbase = 0.52;  // m (a 2.6 m car at 1/5 scale)
  double cg_to_front = 0.26;  // a, m; b = wheelbase - a
  double track_front = 0.31;  // m
  double track_rear = 0.31;   // m
  // Body inertias about the centre of gravity, kg m^2. Pitch: dynamic index I_y / (M a b) = 1.0
  // (typical of cars: front and rear decouple); roll: I_x = 0.55 M (track/2)^2 (typical ratio).
  double inertia_pitch = 0.6138;
  double inertia_roll = 0.1199;
  // Total sprung mass is the sum of the corners' m_s; each corner carries its own damper and faults.
  std::array<VehicleParameters, kCornerCount> corners;
  double sprung_mass() const {
    double m = 0.0;
    for (const auto& c : corners) m += c.corner.m_s;
    return m;
  }
  double cg_to_rear() const { return wheelbase - cg_to_front; }
};

}  // namespace lpvfe::vehicle
