#pragma once
// A MAT file's structure checked by hand before matio parses it (src/io only; docs/fuzzing.md "MAT
// pre-validation"). matio 1.5 allocates what a corrupt header declares while it parses the header itself
// (Mat_VarReadNextInfo: a 932-byte file made it take 4 GB), before lpvfe sees a size to check, so
// MatReader calls this first. What it checks, every size against the bytes that can hold it:
//   - the 128-byte header: the version (0x0100: v5/v7; 0x0200: v7.3) and the endian indicator ("IM"/"MI");
//     anything else (MAT v4 included, which matio would try next) is not read;
//   - v5/v7: each top-level data element's tag (miMATRIX or miCOMPRESSED, its byte count within the bytes
//     left in the file); in each miMATRIX (for miCOMPRESSED: in its first kMatHeaderWindow inflated bytes,
//     whose miMATRIX may declare at most 1032 times the compressed bytes, zlib's limit) the array flags,
//     dimensions and name sub-elements within the element, the class (a real double array; what lpvfe
//     refuses anyway, before matio could recurse into a cell or struct), and the real part's tag: a numeric
//     type whose byte count lies within the element and holds the dimensions' product of elements;
//   - v7.3 (HDF5): the header and HDF5's signature at byte 512; the rest is HDF5's own parsing.
// InputError names the file, the element's byte offset and, once it is read, the variable.
#include <cstddef>
#include <string>

namespace lpvfe::io::detail {

// Bytes of a variable's header read (inflated, for a compressed one) and checked: MATLAB's names are at
// most 63 characters, so a real header takes well under 200 bytes.
inline constexpr std::size_t kMatHeaderWindow = 4096;

void precheckMatFile(const std::string& path);

}  // namespace lpvfe::io::detail
