#include "lpvfe/vehicle/road.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <sstream>

#include <unsupported/Eigen/FFT>

#include "lpvfe/error.h"
#include "lpvfe/number_text.h"
#include "vehicle/signal_table.h"

namespace lpvfe::vehicle {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kIsoN0 = 0.1;  // cycles/m, ISO 8608 reference spatial frequency

// A uniform double in [0, 1) from the top 53 bits of the engine: the same on every standard library.
double uniform01(std::mt19937_64& engine) { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }

}  // namespace

// ---------------------------------------------------------------------------------------------------- sine
SineRoad::SineRoad(double amplitude, double frequency, double phase)
    : amplitude_(amplitude), omega_(kTwoPi * frequency), phase_(phase) {
  if (!(amplitude >= 0.0) || !std::isfinite(amplitude)) {
    throw InputError("Sine road amplitude " + numberText(amplitude) + " m must be a finite number >= 0.");
  }
  if (!(frequency >= 0.0) || !std::isfinite(frequency)) {
    throw InputError("Sine road frequency " + numberText(frequency) + " Hz must be a finite number >= 0.");
  }
  if (!std::isfinite(phase)) throw InputError("Sine road phase " + numberText(phase) + " rad must be finite.");
}

double SineRoad::height(double t) const { return amplitude_ * std::sin(omega_ * t + phase_); }
double SineRoad::velocity(double t) const { return amplitude_ * omega_ * std::cos(omega_ * t + phase_); }

// ---------------------------------------------------------------------------------------------------- bump
BumpRoad::BumpRoad(double height, double length, double speed, double start)
    : height_(height), start_(start), duration_(length / speed), omega_(kTwoPi * speed / length) {
  if (!std::isfinite(height)) throw InputError("Bump height " + numberText(height) + " m must be finite.");
  if (!(length > 0.0) || !std::isfinite(length)) {
    throw InputError("Bump length " + numberText(length) + " m must be a finite number > 0.");
  }
  if (!(speed > 0.0) || !std::isfinite(speed)) {
    throw InputError("Road speed " + numberText(speed) + " m/s must be a finite number > 0 for a bump.");
  }
  if (!std::isfinite(start)) throw InputError("Bump time " + numberText(start) + " s must be finite.");
}

double BumpRoad::height(double t) const {
  const double tau = t - start_;
  if (tau <= 0.0 || tau >= duration_) return 0.0;
  return 0.5 * height_ * (1.0 - std::cos(omega_ * tau));
}

double BumpRoad::velocity(double t) const {
  const double tau = t - start_;
  if (tau <= 0.0 || tau >= duration_) return 0.0;
  return 0.5 * height_ * omega_ * std::sin(omega_ * tau);
}

// ------------------------------------------------------------------------------------------------ ISO 8608
double Iso8608Road::referencePsd(char iso_class) {
  const char c = (iso_class >= 'a' && iso_class <= 'h') ? static_cast<char>(iso_class - 'a' + 'A') : iso_class;
  if (c < 'A' || c > 'H') {
    throw InputError(std::string("ISO 8608 road class '") + iso_class + "' is not one of A..H.");
  }
  // Class A: 16e-6 m^3; every class is 4 times (12 dB above) the previous one.
  return 16e-6 * std::pow(4.0, c - 'A');
}

double Iso8608Road::referencePsd(char iso_class, double n) {
  const double r = n / kIsoN0;
  return referencePsd(iso_class) / (r * r);
}

double Iso8608Road::referenceVariance() const {
  return options_.geometric_scale * referencePsd(options_.iso_class) * kIsoN0 * kIsoN0 *
         (1.0 / options_.n_min - 1.0 / options_.n_max);
}

Iso8608Road::Iso8608Road(const Options& options) : options_(options) {
  const double g0 = options.geometric_scale * referencePsd(options.iso_class);  // validates the class
  if (!(options.geometric_scale > 0.0 && options.geometric_scale <= 1.0)) {
    throw InputError("ISO 8608 road geometric scale " + numberText(options.geometric_scale) + " must lie in (0, 1].");
  }
  if (!(options.speed > 0.0) || !std::isfinite(options.speed)) {
    throw InputError("ISO 8608 road speed " + numberText(options.speed) + " m/s must be a finite number > 0.");
  }
  if (!(options.n_min > 0.0) || !(options.n_max > options.n_min) || !std::isfinite(options.n_max)) {
    throw InputError("ISO 8608 band [" + numberText(options.n_min) + ", " + numberText(options.n_max) +
                     "] cycles/m must satisfy 0 < n_min < n_max.");
  }
  if (!(options.min_length >= 0.0) || !std::isfinite(options.min_length)) {
    throw InputError("ISO 8608 road length " + numberText(options.min_length) + " m must be a finite number >= 0.");
  }
  if (!(options.points_per_wavelength >= 4.0) || !std::isfinite(options.points_per_wavelength)) {
    throw InputError("ISO 8608 grid points_per_wavelength " + numberText(options.points_per_wavelength) +
                     " must be a finite number >= 4.");
  }
  // At least 10 periods of the longest wave, so the bottom of the band is resolved by >= 10 spectral lines.
  length_ = std::max(options.min_length, 10.0 / options.n_min);
  // At least points_per_wavelength grid points per shortest wavelength (8: Hermite error ~1e-3, see the
  // header); N a power of two for the FFT.
  const double max_step = 1.0 / (options.points_per_wavelength * options.n_max);
  std::size_t n_points = 16;
  // 2^24 points is 256 MB of grid and 800 MB of FFT work space while building: beyond that the request is a
  // mistake (e.g. a time span in ms), not a road.
  constexpr std::size_t kMaxPoints = std::size_t{1} << 24;
  while (static_cast<double>(n_points) * max_step < length_) {
    n_points *= 2;
    if (n_points > kMaxPoints) {
      throw InputError("ISO 8608 road of " + numberText(length_) + " m at a grid step of " + numberText(max_step) +
                       " m needs more than 2^24 points; shorten the time span or lower iso_n_max.");
    }
  }
  step_ = length_ / static_cast<double>(n_points);

  const double dn = 1.0 / length_;
  const auto k_min = static_cast<std::size_t>(std::ceil(options.n_min * length_));
  const auto k_max = std::min(static_cast<std::size_t>(std::floor(options.n_max * length_)), n_points / 2 - 1);
  std::vector<std::complex<double>> spectrum(n_points), slope_spectrum(n_points);
  std::mt19937_64 engine(options.seed);
  for (std::size_t k = std::max<std::size_t>(k_min, 1); k <= k_max; ++k) {
    const double n = static_cast<double>(k) * dn;
    const double amplitude = std::sqrt(2.0 * g0 * (kIsoN0 / n) * (kIsoN0 / n) * dn);
    const double phase = kTwoPi * uniform01(engine);
    spectrum[k] = std::polar(amplitude, phase);
    slope_spectrum[k] = spectrum[k] * std::complex<double>(0.0, kTwoPi * n);  // d/dx of e^{i 2 pi n x}
  }
  // Unscaled inverse FFT: out_j = sum_k X_k exp(+i 2 pi j k / N); its real part is sum_k A_k cos(2 pi n_k x_j + phi_k).
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::Unscaled);
  std::vector<std::complex<double>> out(n_points);
  const auto index_count = static_cast<Eigen::Index>(n_points);
  z_.resize(n_points);
  dzdx_.resize(n_points);
  fft.inv(out.data(), spectrum.data(), index_count);
  for (std::size_t j = 0; j < n_points; ++j) z_[j] = out[j].real();
  fft.inv(out.data(), slope_spectrum.data(), index_count);
  for (std::size_t j = 0; j < n_points; ++j) dzdx_[j] = out[j].real();
}

namespace {
struct HermiteCell {
  std::size_t j0, j1;
  double s;  // position in the cell, [0, 1)
};
HermiteCell locate(double x, double step, std::size_t n) {
  const double u = x / step;
  const double cell = std::floor(u);
  const double s = u - cell;
  // Periodic wrap; fmod keeps the index exact for the lengths used here (|x| << 2^53 steps).
  double wrapped = std::fmod(cell, static_cast<double>(n));
  if (wrapped < 0.0) wrapped += static_cast<double>(n);
  const auto j0 = static_cast<std::size_t>(wrapped) % n;
  return {j0, (j0 + 1) % n, s};
}
}  // namespace

double Iso8608Road::heightAtDistance(double x) const {
  const auto [j0, j1, s] = locate(x, step_, z_.size());
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * z_[j0] + (s3 - 2 * s2 + s) * step_ * dzdx_[j0] + (-2 * s3 + 3 * s2) * z_[j1] +
         (s3 - s2) * step_ * dzdx_[j1];
}

double Iso8608Road::slopeAtDistance(double x) const {
  const auto [j0, j1, s] = locate(x, step_, z_.size());
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * z_[j0] + (-6 * s2 + 6 * s) * z_[j1]) / step_ + (3 * s2 - 4 * s + 1) * dzdx_[j0] +
         (3 * s2 - 2 * s) * dzdx_[j1];
}

double Iso8608Road::height(double t) const { return heightAtDistance(options_.speed * t); }
double Iso8608Road::velocity(double t) const { return options_.speed * slopeAtDistance(options_.speed * t); }

// ---------------------------------------------------------------------------------------------------- file
struct FileRoad::Table {
  detail::SignalTable data;
};

FileRoad::FileRoad(const std::string& path)
    : table_(std::make_unique<Table>(Table{detail::readSignalTable(path, "z_r", "road file")})) {}
FileRoad::~FileRoad() = default;

double FileRoad::height(double t) const { return table_->data.linear(t); }
double FileRoad::velocity(double t) const { return table_->data.slope(t); }

// ------------------------------------------------------------------------------------------------- factory
std::unique_ptr<RoadProfile> makeRoad(const RoadSpec& spec, double time_span) {
  switch (spec.kind) {
    case RoadSpec::Kind::kSine:
      return std::make_unique<SineRoad>(spec.amplitude, spec.frequency, spec.phase);
    case RoadSpec::Kind::kBump:
      return std::make_unique<BumpRoad>(spec.bump_height, spec.bump_length, spec.speed, spec.bump_time);
    case RoadSpec::Kind::kIso8608: {
      if (!(time_span >= 0.0) || !std::isfinite(time_span)) {
        throw InputError("Road time span " + numberText(time_span) + " s must be a finite number >= 0.");
      }
      Iso8608Road::Options options;
      options.iso_class = spec.iso_class;
      options.speed = spec.speed;
      options.seed = spec.seed;
      options.n_min = spec.iso_n_min;
      options.n_max = spec.iso_n_max;
      options.geometric_scale = spec.iso_geometric_scale;
      options.min_length = spec.speed > 0.0 ? spec.speed * time_span : 0.0;
      return std::make_unique<Iso8608Road>(options);
    }
    case RoadSpec::Kind::kFile:
      if (spec.file.empty()) throw InputError("Road kind \"file\" needs a file name (road.file).");
      return std::make_unique<FileRoad>(spec.file);
  }
  throw InputError("Unknown road kind.");
}

// ----------------------------------------------------------------------------------------------- tracks
TrackInput leftTrack(const RoadProfile& road) { return TrackInput(road); }

TrackInput rightTrack(const RoadProfile& road, const RoadSpec& spec) {
  if (!std::isfinite(spec.right_track_scale) || !std::isfinite(spec.right_track_delay)) {
    throw InputError("Right track scale " + numberText(spec.right_track_scale) + " and delay " +
                     numberText(spec.right_track_delay) + " s must be finite.");
  }
  return TrackInput(road, spec.right_track_scale, spec.right_track_delay);
}

double largestCornerDelay(const RoadSpec& spec, double wheelbase) {
  if (!(wheelbase >= 0.0) || !std::isfinite(wheelbase)) {
    throw InputError("Wheelbase " + numberText(wheelbase) + " m must be a finite number >= 0.");
  }
  if (!(spec.speed > 0.0) || !std::isfinite(spec.speed)) {
    throw InputError("Road speed " + numberText(spec.speed) + " m/s must be > 0 to delay the rear axle.");
  }
  return wheelbase / spec.speed + std::abs(spec.right_track_delay);
}

std::array<TrackInput, 4> cornerInputs(const RoadProfile& road, const RoadSpec& spec, double wheelbase) {
  largestCornerDelay(spec, wheelbase);  // validates wheelbase and speed
  const double rear_delay = wheelbase / spec.speed;
  const TrackInput left = leftTrack(road);
  const TrackInput right = rightTrack(road, spec);
  return {left, right, left.delayed(rear_delay), right.delayed(rear_delay)};
}

}  // namespace lpvfe::vehicle
