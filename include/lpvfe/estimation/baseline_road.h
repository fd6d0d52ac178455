#pragma once
// The road model a baseline estimator (smo, ekf, lti) is told: the LPV observer's own, read from the gains
// file's road_model, so that every estimator of a run assumes the same road.
//
// The baselines carry two road states r = [z_r, r2] after the quarter-car's four (z_r drives the tyre):
//  - sine, angular frequency omega (rad/s): r2 = z_r', r' = [[0, 1], [-omega^2, 0]] r (undamped bumps; the
//    LPV observer's sineRoadModel);
//  - first-order, corner c (rad/s): r' = [[-c, 1], [0, -c]] r, i.e. z_r' = -c z_r + r2 with r2 a slowly
//    decaying drive (m/s). z_r follows the LPV observer's firstOrderRoadModel (z_r' = -c z_r + noise) with its
//    noise given a state of its own, so that the road block stays observable through z_r: a second state
//    decoupled from z_r would be an unobservable mode, which the sliding-mode design's pole placement
//    cannot handle. Both eigenvalues are -c < 0: the quarter car with this road has no invariant zero of the
//    fault channel (z_def = z_f = 0 forces z_s = z_us = z_r linear in t, and a road made of (p + q t) e^{-ct}
//    is then 0), as the sine road's has none.
// `rate()` (rad/s) is omega or c: the road's characteristic frequency, which the baselines' defaults scale
// with (the process noise on r2, the sliding motion's pole radius, the initial covariance of r2).
#include <Eigen/Dense>
#include <string>

namespace lpvfe::estimation {

class BaselineRoad {
 public:
  enum class Kind { kSine, kFirstOrder };

  static BaselineRoad sine(double omega) { return BaselineRoad(Kind::kSine, omega); }
  static BaselineRoad firstOrder(double corner) { return BaselineRoad(Kind::kFirstOrder, corner); }

  Kind kind() const { return kind_; }
  double rate() const { return rate_; }  // rad/s
  // What the checks call it: "omega_road (rad/s)" or "road corner (rad/s)".
  std::string rateName() const { return kind_ == Kind::kSine ? "omega_road (rad/s)" : "road corner (rad/s)"; }
  // r' = dynamics() r, r = [z_r, r2].
  Eigen::Matrix2d dynamics() const {
    Eigen::Matrix2d A;
    if (kind_ == Kind::kSine) {
      A << 0.0, 1.0, -rate_ * rate_, 0.0;
    } else {
      A << -rate_, 1.0, 0.0, -rate_;
    }
    return A;
  }

 private:
  BaselineRoad(Kind kind, double rate) : kind_(kind), rate_(rate) {}
  Kind kind_;
  double rate_;
};

}  // namespace lpvfe::estimation
