#include "lpvfe/estimation/lpv_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lpvfe/vehicle/corner_forces.h"

namespace lpvfe::estimation {

// The gains file's tables in the kernel's layout (row-major per grid point), and the design pointing into them.
struct LpvObserver::Tables {
  std::vector<double> grid, phi, gamma, gamma_ramp;
  std::vector<lpvfe_segment> segments;
  lpvfe_lpv_design design{};
  Tables() = default;
  Tables(const Tables&) = delete;  // the design points into the vectors
  Tables& operator=(const Tables&) = delete;
};

namespace {

void appendRowMajor(const Eigen::MatrixXd& m, std::vector<double>& out) {
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) out.push_back(m(i, j));
  }
}

lpvfe_spring_design springDesign(const vehicle::VehicleParameters& vehicle, bool compensate) {
  const vehicle::SpringNonlinearity& spring = vehicle.spring;
  lpvfe_spring_design d{};
  d.k_s = vehicle.corner.k_s;
  d.k_s3 = spring.k_s3;
  d.bump = spring.bump_stop_gap > 0.0 && spring.bump_stop_k > 0.0 ? 1 : 0;  // as vehicle::springForce
  d.bump_stop_gap = spring.bump_stop_gap;
  d.bump_stop_k = spring.bump_stop_k;
  d.nonlinear = spring.k_s3 != 0.0 || d.bump ? 1 : 0;
  // A linear spring's F_s - k_s z_def is exactly 0: the kernel skips it.
  d.compensate = compensate && d.nonlinear ? 1 : 0;
  return d;
}

}  // namespace

LpvObserver::LpvObserver(const io::GainsFile& gains, const LpvObserverOptions& options)
    : vehicle_(gains.vehicle), sample_time_(gains.sample_time), delay_(0) {
  const OnlineDamperModel damper(gains.vehicle.damper, options.rate, gains.sample_time);
  delay_ = damper.delay();
  const std::vector<double>& grid = gains.rho_grid;
  const int n = gains.states();
  if (n > kMaxStates || gains.phi.size() != grid.size() || gains.gamma.size() != grid.size() ||
      gains.gamma_ramp.size() != grid.size() || grid.size() < 2 || grid.size() > 65535 || gains.alpha_index < 0 ||
      gains.alpha_index >= n) {
    throw std::invalid_argument("LPV observer: inconsistent gains table in " + gains.source);
  }
  static_assert(kMaxStates == LPVFE_MAX_STATES, "the kernel's state holds the largest model");
  auto tables = std::make_shared<Tables>();
  tables->grid = grid;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    appendRowMajor(gains.phi[i], tables->phi);
    appendRowMajor(gains.gamma[i], tables->gamma);
    appendRowMajor(gains.gamma_ramp[i], tables->gamma_ramp);
  }
  const bool banded = gains.schedulingKind() == io::Scheduling::kBanded;
  // Segments: runs of strictly ascending grid points (a repeated or reset point starts a new one).
  lpvfe_segment current{};
  for (std::size_t i = 1; i <= grid.size(); ++i) {
    if (i == grid.size() || !(grid[i] > grid[i - 1])) {
      current.last = static_cast<unsigned short>(i - 1);
      const double middle = 0.5 * (grid[current.first] + grid[current.last]);
      current.frozen = banded && std::abs(middle) < gains.rho_eps ? 1 : 0;
      tables->segments.push_back(current);
      current.first = static_cast<unsigned short>(i);
    }
  }
  const auto& segments = tables->segments;
  const bool has_frozen = std::any_of(segments.begin(), segments.end(), [](const lpvfe_segment& s) { return s.frozen != 0; });
  const bool has_active = std::any_of(segments.begin(), segments.end(), [](const lpvfe_segment& s) { return s.frozen == 0; });
  if (!has_active || (banded && !has_frozen)) {
    throw std::invalid_argument("LPV observer: the rho table of " + gains.source + " lacks a segment of its schedule");
  }
  lpvfe_lpv_design& d = tables->design;
  d.damper = damper.kernelDesign();
  d.spring = springDesign(gains.vehicle, options.compensate_spring);
  d.states = static_cast<unsigned>(n);
  d.alpha_index = static_cast<unsigned>(gains.alpha_index);
  d.grid_points = static_cast<unsigned>(grid.size());
  d.grid = tables->grid.data();
  d.segment_count = static_cast<unsigned>(segments.size());
  d.segments = segments.data();
  d.phi = tables->phi.data();
  d.gamma = tables->gamma.data();
  d.gamma_ramp = tables->gamma_ramp.data();
  d.rho_max = gains.rho_max;
  d.rho_eps = gains.rho_eps;
  d.banded = banded ? 1 : 0;
  d.rate_freeze = options.rate_uncertainty_factor * gains.noise_z_def * damper.rateNoiseGain();
  d.output_decay = options.output_time_constant > 0.0 ? std::exp(-gains.sample_time / options.output_time_constant) : 0.0;
  d.output_gain = 1.0 - d.output_decay;
  d.alpha_initial = options.alpha_initial;
  d.alpha_min = options.alpha_min;
  d.alpha_max = options.alpha_max;
  tables_ = std::move(tables);
  reset();
}

const lpvfe_lpv_design& LpvObserver::kernelDesign() const { return tables_->design; }

void LpvObserver::reset() {
  lpvfe_lpv_reset(&tables_->design, &state_);
  aligned_ = SensorSample{};
}

LpvObserver::Vector LpvObserver::state() const {
  Vector x(static_cast<Eigen::Index>(tables_->design.states));
  for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = state_.x[i];
  return x;
}

EstimatorOutput LpvObserver::step(const SensorSample& sample) { return finish(prepare(sample).zs_ddot); }

const SensorSample& LpvObserver::prepare(const SensorSample& raw) {
  checkDuty(raw.d_c);
  const lpvfe_input in = toKernel(raw);
  aligned_ = fromKernel(*lpvfe_lpv_prepare(&tables_->design, &state_, &in));
  return aligned_;
}

double LpvObserver::estimatedBodyForce() const { return -state_.spring_force - state_.alpha_filtered * state_.rho; }

EstimatorOutput LpvObserver::finish(double zs_ddot) {
  lpvfe_output kernel{};
  lpvfe_lpv_finish(&tables_->design, &state_, zs_ddot, &kernel);
  EstimatorOutput out;
  out.alpha_hat = kernel.alpha_hat;
  out.rho = kernel.rho;
  out.z_def_dot = kernel.z_def_dot;
  out.alpha_updating = kernel.alpha_updating != 0;
  out.outside_design_range = kernel.outside_design_range != 0;
  return out;
}

}  // namespace lpvfe::estimation
