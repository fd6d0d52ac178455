#pragma once
// The content digest of a gains file: `lpvfe design` writes it (key `digest`), every reader recomputes it
// and refuses a file whose content no longer matches (an edit by hand, a merge, a truncated copy) unless
// the user allows edited gains (io/gains_file.h).
//
// What it covers: the canonical content, not the text: every value the reader keeps (provenance, vehicle,
// damper, road model, noise, design, verification, model, gains, discrete table), each as "key=value\n" in a
// fixed order, numbers as their shortest round-trip decimal text (std::to_chars, -0 written as 0 since TOML
// reads "-0" back as the integer 0), matrices with their shape first, strings with their length first. So
// comments, spacing, key order and number spelling ("2.0" for "2") do not matter; any changed value does.
// A new GainsFile field must be added to canonicalGainsContent, or edits of it go unnoticed.
//
// Which hash: CRC-64/XZ (the polynomial 0x42F0E1EBA9EA3693, reflected, init and xorout all ones: the check
// of xz files) from Boost.CRC, a dependency already (Boost headers). It detects every change of up to 64
// bits in a row and any other change but for a chance of 2^-64. It is an integrity check, not a signature:
// whoever edits a file on purpose can recompute it; it guards against edits that nobody meant to be used.
#include <string>

#include "lpvfe/io/gains_file.h"

namespace lpvfe::io {

// "key=value\n" lines of every value of `gains` but `source`, `digest` and the load warnings.
std::string canonicalGainsContent(const GainsFile& gains);
// CRC-64/XZ of `bytes`.
unsigned long long crc64(const std::string& bytes);
// The digest as written to the file: "crc64:" and 16 lower-case hex digits of crc64(canonicalGainsContent).
std::string gainsDigest(const GainsFile& gains);

}  // namespace lpvfe::io
