#pragma once
// The ISO 2631-1:1997 frequency weighting W_k (vertical whole-body vibration, seated, standing and recumbent
// persons; Annex A of the standard), as a discrete filter for a sampled acceleration.
//
// The standard defines the weighting analytically as the product of four factors in the Laplace variable s
// (omega_i = 2 pi f_i):
//   band-limiting high-pass  H_h(s) = s^2 / (s^2 + omega_1 s / Q_1 + omega_1^2)
//   band-limiting low-pass   H_l(s) = omega_2^2 / (s^2 + omega_2 s / Q_1 + omega_2^2)
//   a-v transition           H_t(s) = (1 + s / omega_3) / (1 + s / (Q_4 omega_4) + s^2 / omega_4^2)
//   upward step              H_s(s) = (s^2 + omega_5 s / Q_5 + omega_5^2) / (s^2 + omega_6 s / Q_6 + omega_6^2)
// with, for W_k (Table A.2): f_1 = 0.4 Hz, f_2 = 100 Hz, Q_1 = 1/sqrt(2) (second-order Butterworth band
// limits), f_3 = f_4 = 12.5 Hz, Q_4 = 0.63, f_5 = 2.37 Hz, Q_5 = 0.91, f_6 = 3.35 Hz, Q_6 = 0.91, gain K = 1.
// H_s has DC gain (f_5 / f_6)^2 = 0.50 and unit gain at high frequency: the weighting is about 0.5 from
// 0.5 Hz to 2 Hz and about 1 from 4 Hz to 10 Hz, where people are most sensitive to vertical vibration.
// Units: input and output in m/s^2 (the weighting is dimensionless).
//
// Discretisation: each factor is one biquad, mapped by the bilinear transform with prewarping at the
// factor's own characteristic frequency (omega_1, omega_2, omega_4, sqrt(omega_5 omega_6)):
//   s = (omega_p / tan(omega_p T / 2)) (z - 1) / (z + 1),
// so each factor's gain and phase are exact at its prewarp frequency, DC maps to DC and stability is kept
// for every T. The discrete response deviates from the analytic one only as frequencies approach the
// Nyquist frequency (measured in tests/control/wk_filter_test.cpp: within 1 % up to 100 Hz at 1 kHz).
// The sample time must put f_2 = 100 Hz below the Nyquist frequency (T < 5 ms).
// Direct form II transposed, no allocation after construction; the state starts at rest (zero).
#include <array>
#include <complex>

namespace lpvfe::control {

struct WkParameters {
  double f1 = 0.4, f2 = 100.0;  // Hz: band limits
  double q1 = 0.70710678118654752;
  double f3 = 12.5, f4 = 12.5, q4 = 0.63;  // Hz: acceleration-velocity transition
  double f5 = 2.37, q5 = 0.91, f6 = 3.35, q6 = 0.91;  // Hz: upward step
};

// The standard's analytic weighting H(j 2 pi f) (dimensionless) at f (Hz).
std::complex<double> wkAnalyticResponse(double f_hz, const WkParameters& parameters = {});

class WkFilter {
 public:
  // Throws std::invalid_argument unless 0 < sample_time < 1 / (2 f2).
  explicit WkFilter(double sample_time, const WkParameters& parameters = {});

  // One sample of the acceleration (m/s^2) in, the weighted acceleration a_w (m/s^2) out.
  double step(double a) {
    double x = a;
    for (Section& s : sections_) {
      const double y = s.b0 * x + s.z1;
      s.z1 = s.b1 * x - s.a1 * y + s.z2;
      s.z2 = s.b2 * x - s.a2 * y;
      x = y;
    }
    return x;
  }
  void reset();
  // The discrete filter's response H(exp(j 2 pi f T)) at f (Hz).
  std::complex<double> response(double f_hz) const;
  double sampleTime() const { return sample_time_; }

 private:
  struct Section {
    double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;  // a0 normalised to 1
    double z1 = 0.0, z2 = 0.0;
  };
  double sample_time_;
  std::array<Section, 4> sections_;
};

}  // namespace lpvfe::control
