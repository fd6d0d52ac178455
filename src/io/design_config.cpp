#include "lpvfe/io/design_config.h"

#include "io/toml_document.h"

namespace lpvfe::io {

using detail::NumberRule;
using detail::TomlTable;

DesignConfig loadDesignConfig(const std::string& path) {
  const TomlTable root = TomlTable::parseFile(path);
  root.rejectUnknownKeys({"road_model", "noise", "synthesis", "discrete", "verification"});
  DesignConfig c;
  c.source = path;
  if (const auto road = root.optionalTable("road_model")) {
    road->rejectUnknownKeys({"kind", "frequency", "corner"});
    if (road->contains("kind")) c.road_kind = parseRoadKind(road->string("kind"), road->file(), road->keyPath("kind"));
    c.road_frequency = road->number("frequency", c.road_frequency, NumberRule::kPositive);
    c.road_corner = road->number("corner", c.road_corner, NumberRule::kPositive);
  }
  if (const auto noise = root.optionalTable("noise")) {
    noise->rejectUnknownKeys({"z_def", "zs_ddot", "road", "damper_force"});
    c.noise_z_def = noise->number("z_def", c.noise_z_def, NumberRule::kNonNegative);
    c.noise_zs_ddot = noise->number("zs_ddot", c.noise_zs_ddot, NumberRule::kNonNegative);
    c.noise_road = noise->number("road", c.noise_road, NumberRule::kNonNegative);
    c.noise_force = noise->number("damper_force", c.noise_force, NumberRule::kNonNegative);
  }
  if (const auto s = root.optionalTable("synthesis")) {
    s->rejectUnknownKeys({"scheduling", "objective", "gamma_inf", "gamma_inf_factor", "theta", "rho_max", "rho_eps",
                          "decay_rate", "max_pole_magnitude", "margin", "pole_disk_center", "min_damping_ratio",
                          "performance_output"});
    if (s->contains("scheduling")) c.scheduling = parseScheduling(s->string("scheduling"), s->file(), s->keyPath("scheduling"));
    if (s->contains("performance_output"))
      c.performance_output = parsePerformanceOutput(s->string("performance_output"), s->file(), s->keyPath("performance_output"));
    if (s->contains("objective")) c.objective = parseObjective(s->string("objective"), s->file(), s->keyPath("objective"));
    c.gamma_inf = s->number("gamma_inf", c.gamma_inf, NumberRule::kNonNegative);
    c.gamma_inf_factor = s->number("gamma_inf_factor", c.gamma_inf_factor, NumberRule::kPositive);
    if (c.gamma_inf_factor <= 1.0) s->fail("gamma_inf_factor", "must be > 1, got " + detail::formatNumber(c.gamma_inf_factor));
    c.theta = s->number("theta", c.theta, NumberRule::kFraction);
    if (c.theta <= 0.0 || c.theta >= 1.0) s->fail("theta", "must lie strictly inside (0, 1), got " + detail::formatNumber(c.theta));
    c.rho_max = s->number("rho_max", c.rho_max, NumberRule::kNonNegative);
    c.rho_eps = s->number("rho_eps", c.rho_eps, NumberRule::kNonNegative);
    c.decay_rate = s->number("decay_rate", c.decay_rate, NumberRule::kNonNegative);
    c.max_pole_magnitude = s->number("max_pole_magnitude", c.max_pole_magnitude, NumberRule::kNonNegative);
    c.margin = s->number("margin", c.margin, NumberRule::kPositive);
    c.pole_disk_center = s->number("pole_disk_center", c.pole_disk_center, NumberRule::kNonNegative);
    if (c.pole_disk_center > 0.0 && c.max_pole_magnitude == 0.0)
      s->fail("pole_disk_center", "needs max_pole_magnitude > 0 (the disk's radius), got max_pole_magnitude = 0");
    // (Centre 0: the decay_rate >= max_pole_magnitude check of `lpvfe design` names decay_rate.)
    if (c.pole_disk_center > 0.0 && c.pole_disk_center + c.max_pole_magnitude <= c.decay_rate)
      s->fail("pole_disk_center",
              "puts the pole disk |lambda + " + detail::formatNumber(c.pole_disk_center) + "| <= " +
                  detail::formatNumber(c.max_pole_magnitude) + " right of -decay_rate (" + detail::formatNumber(c.decay_rate) +
                  " 1/s): no eigenvalue can lie in both");
    c.min_damping_ratio = s->number("min_damping_ratio", c.min_damping_ratio, NumberRule::kFraction);
    if (c.min_damping_ratio >= 1.0)
      s->fail("min_damping_ratio", "must be below 1 (1 would allow real eigenvalues only, an empty LMI region), got " +
                                       detail::formatNumber(c.min_damping_ratio));
  }
  if (const auto d = root.optionalTable("discrete")) {
    d->rejectUnknownKeys({"sample_time"});
    c.sample_time = d->number("sample_time", c.sample_time, NumberRule::kPositive);
    if (c.sample_time > 0.01) d->fail("sample_time", "must be at most 0.01 s (the wheel-hop mode), got " + detail::formatNumber(c.sample_time));
  }
  if (const auto v = root.optionalTable("verification")) {
    v->rejectUnknownKeys({"points"});
    c.verification_points = static_cast<int>(v->unsignedInteger("points", static_cast<unsigned>(c.verification_points)));
    if (c.verification_points < 3) v->fail("points", "must be at least 3");
  }
  return c;
}

}  // namespace lpvfe::io
