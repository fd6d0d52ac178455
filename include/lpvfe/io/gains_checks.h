#pragma once
// Checks of a gains file's content that do not depend on its digest (io/gains_digest.h), so they hold for an
// edited file the user chose to allow, and for an old file without a digest. readGainsFile runs them after
// the structural checks; each failure is an InputError "<file>: key '<table.key>' ..." naming the value.
//   - every matrix and vector entry finite, and no entry beyond kMaxGainsEntry in magnitude;
//   - physical parameters in sane ranges (masses, stiffnesses, tau > 1e-6 s, the sample time, the force
//     range: 0 <= rho_eps < rho_max <= force_max, ...);
//   - rho_grid ascending from -rho_max to rho_max, every value distinct except the band edges +-rho_eps of a
//     banded design, which appear exactly twice (a repeated value marks a segment boundary); the two
//     vertex_rho values distinct, ascending and within [-rho_max, rho_max];
//   - the discrete observer stable at every table point: the spectral radius of Phi below 1, except for the
//     alpha mode where the design holds alpha (Phi's alpha row or column the unit vector: the band where alpha
//     is frozen, the unobservable rho = 0 of a paper-vertex design), whose other modes must be stable;
//   - the model consistent with the vehicle and road model the file says it was made for: A0, A1, C0, C1, B_w
//     rebuilt from [vehicle] (vehicle/quarter_car.h, as the design built them) and [road_model], B_nu and
//     D_nu from [noise], equal to the file's to 1e-9 relative (the writer writes them exactly). A vehicle
//     section edited without the matrices, or matrices pasted from another car, are refused.
#include "lpvfe/io/gains_file.h"

namespace lpvfe::io {

// No entry of a gains file's matrices comes near this (the largest, the tyre stiffness over the unsprung
// mass of a car, is about 1e4..1e6); 1e308 is a corrupted file, and products of such entries overflow.
inline constexpr double kMaxGainsEntry = 1e12;

void checkGainsPlausible(const GainsFile& gains);

}  // namespace lpvfe::io
