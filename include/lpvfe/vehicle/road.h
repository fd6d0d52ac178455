#pragma once
// Road profiles z_r(t): the vertical displacement (m) under a tyre as a function of time (s), and its rate
// dz_r/dt (m/s), which the tyre force and the observer's road model need. All profiles are immutable after
// construction and cheap to evaluate: an ODE right-hand side queries them millions of times.
//
//   SineRoad       z_r = a sin(2 pi f t + phi)                                      (paper's test input)
//   BumpRoad       z_r = h/2 (1 - cos(2 pi v (t - t0) / l)) for t0 <= t <= t0 + l/v, 0 elsewhere
//   Iso8608Road    random road of an ISO 8608 class driven at speed v: z_r(t) = z(v t) with a spatial
//                  displacement PSD G_d(n) = G_d(n0) (n / n0)^-2, n0 = 0.1 cycles/m (see the class below)
//   FileRoad       samples (t, z_r) from a CSV file, linear interpolation, held at the end values
//
// Track views: TrackInput applies a scale and a time delay to a shared profile, so one generated road serves
// the four corners of a full vehicle: front-left sees z_r(t), front-right s_R z_r(t - d_R) (RoadSpec's
// right_track_scale / right_track_delay), and the rear wheels the same as their front wheel delayed by
// wheelbase / speed.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lpvfe/vehicle/signal_specs.h"

namespace lpvfe::vehicle {

class RoadProfile {
 public:
  virtual ~RoadProfile() = default;
  virtual double height(double t) const = 0;    // z_r, m
  virtual double velocity(double t) const = 0;  // dz_r/dt, m/s
};

class SineRoad final : public RoadProfile {
 public:
  // amplitude m, frequency Hz, phase rad. Throws lpvfe::InputError for a negative amplitude or frequency.
  SineRoad(double amplitude, double frequency, double phase = 0.0);
  double height(double t) const override;
  double velocity(double t) const override;

 private:
  double amplitude_;
  double omega_;  // rad/s
  double phase_;
};

class BumpRoad final : public RoadProfile {
 public:
  // A single (1 - cos) bump of `height` m and `length` m, driven over at `speed` m/s, starting at `start` s.
  // It lasts length / speed seconds and peaks at its middle; z_r and dz_r/dt are continuous (0 outside).
  // Throws lpvfe::InputError unless length > 0 and speed > 0.
  BumpRoad(double height, double length, double speed, double start);
  double height(double t) const override;
  double velocity(double t) const override;
  double duration() const { return duration_; }  // s

 private:
  double height_;
  double start_;
  double duration_;
  double omega_;  // rad/s of the cosine: 2 pi / duration
};

// ISO 8608 random road.
//
// Generation (spectral representation, ISO 8608 Annex F style): the spatial profile over a length L is the
// sum of cosines at the discrete wavenumbers n_k = k / L inside [n_min, n_max], each with amplitude
// A_k = sqrt(2 G_d(n_k) dn), dn = 1 / L, and an independent uniform random phase. Amplitudes are
// deterministic, so the periodogram matches the class line bin by bin; the sum of many independent-phase
// cosines is Gaussian to a very good approximation. It is evaluated on a uniform grid of N = 2^m points by one
// inverse FFT for z and one for dz/dx (exact spectral derivative), and interpolated in between by cubic Hermite
// polynomials on (z, dz/dx): C1, so dz_r/dt exists everywhere and is the exact derivative of height(t). The grid
// holds at least Options::points_per_wavelength (default 8) points per shortest wavelength 1/n_max, for which
// the Hermite error is ~(2 pi/8)^4/384 ~ 1e-3 of the shortest wave's amplitude. L is at least 10 / n_min, so
// the bottom of the band is resolved by >= 10 lines. By construction the profile is periodic in L: it is defined for every t
// (negative times of delayed rear wheels included) without a seam; L is made at least the requested length,
// so no stretch repeats within a simulation.
//
// Reproducibility: the phases come from std::mt19937_64(seed) turned into doubles bit-wise (not through
// std::uniform_real_distribution, whose algorithm differs between standard libraries), so the same seed gives
// the same road on every platform. Cost: O(N log N) once, O(1) per query, 16 bytes per grid point.
class Iso8608Road final : public RoadProfile {
 public:
  // G_d(n0) in m^3 of class 'A'..'H' (geometric mean of the class: A = 16e-6, each class 4 times the previous).
  // Throws lpvfe::InputError for another letter (lower case is accepted).
  static double referencePsd(char iso_class);
  // Reference PSD of the class at spatial frequency n (cycles/m), m^3.
  static double referencePsd(char iso_class, double n);

  struct Options {
    char iso_class = 'C';
    double speed = 10.0;          // m/s
    std::uint64_t seed = 1;
    double n_min = 0.011;         // cycles/m
    double n_max = 2.83;          // cycles/m
    double min_length = 0.0;      // m of road needed (e.g. speed * (duration + largest delay))
    double points_per_wavelength = 8.0;  // grid points per shortest wavelength 1/n_max (>= 4)
    // The class's road for a vehicle built at this geometric scale s (0.2 for a 1/5 car): the profile
    // z'(x) = s z(x / s), whose PSD is s times the class's at every spatial frequency (G_d ~ n^-2), so
    // heights scale by sqrt(s). 1: the class as ISO 8608 states it.
    double geometric_scale = 1.0;
  };
  // Throws lpvfe::InputError for a bad class, speed <= 0, a band that is not 0 < n_min < n_max, or a
  // geometric scale outside (0, 1].
  explicit Iso8608Road(const Options& options);

  double height(double t) const override;
  double velocity(double t) const override;
  // The spatial profile itself, x in m (periodic in length()).
  double heightAtDistance(double x) const;
  double slopeAtDistance(double x) const;  // dz/dx

  double length() const { return length_; }      // m, period of the profile
  double gridStep() const { return step_; }      // m
  double speed() const { return options_.speed; }
  const Options& options() const { return options_; }
  // Variance the class line predicts over the generated band: G_d(n0) n0^2 (1/n_min - 1/n_max), m^2.
  double referenceVariance() const;

 private:
  Options options_;
  double length_ = 0.0;
  double step_ = 0.0;
  std::vector<double> z_;     // z at x_j = j * step_
  std::vector<double> dzdx_;  // dz/dx at x_j
};

class FileRoad final : public RoadProfile {
 public:
  // CSV with a header row and columns t (s) and z_r (m); see docs/interfaces.md Linear interpolation, held
  // at the end values outside the file's time span; velocity() is the slope of the interpolant (piecewise
  // constant, 0 outside). Throws lpvfe::InputError naming the file and the line for bad content.
  explicit FileRoad(const std::string& path);
  ~FileRoad() override;
  double height(double t) const override;
  double velocity(double t) const override;

 private:
  struct Table;
  std::unique_ptr<Table> table_;
};

// Builds the profile a RoadSpec describes. `time_span` (s) is how long the road will be driven, largest delay
// included (e.g. duration + wheelbase/speed + |right_track_delay|); only the ISO 8608 road uses it, to generate
// enough distinct road (it is periodic beyond). Throws lpvfe::InputError for an invalid spec.
std::unique_ptr<RoadProfile> makeRoad(const RoadSpec& spec, double time_span = 0.0);

// A view of a shared road profile with a scale and a time delay: z = scale * z_r(t - delay). It does not own
// the profile, which must outlive it.
class TrackInput {
 public:
  explicit TrackInput(const RoadProfile& road, double scale = 1.0, double delay = 0.0)
      : road_(&road), scale_(scale), delay_(delay) {}
  double heightAt(double t) const { return scale_ * road_->height(t - delay_); }
  double velocityAt(double t) const { return scale_ * road_->velocity(t - delay_); }
  // The same track seen `extra_delay` seconds later (e.g. by the rear wheel).
  TrackInput delayed(double extra_delay) const { return TrackInput(*road_, scale_, delay_ + extra_delay); }
  double scale() const { return scale_; }
  double delay() const { return delay_; }

 private:
  const RoadProfile* road_;
  double scale_;
  double delay_;
};

TrackInput leftTrack(const RoadProfile& road);
TrackInput rightTrack(const RoadProfile& road, const RoadSpec& spec);  // right_track_scale / right_track_delay

// The four corners' inputs in the order front-left, front-right, rear-left, rear-right; the rear axle is
// delayed by wheelbase / spec.speed. Throws lpvfe::InputError unless wheelbase >= 0 and spec.speed > 0.
std::array<TrackInput, 4> cornerInputs(const RoadProfile& road, const RoadSpec& spec, double wheelbase);
// Largest delay cornerInputs applies (s): what to add to the duration for makeRoad's time_span.
double largestCornerDelay(const RoadSpec& spec, double wheelbase);

}  // namespace lpvfe::vehicle
