#pragma once
// Internal to the campaign module: how the DesignCache of one process of an MPI campaign gets the designs
// another process makes. Without it every rank made every design for itself: the same SDP solve and
// verification repeated on each rank (a campaign of 3 designs on 64 ranks made 192), and on nodes with
// different CPUs or BLAS builds the ranks could disagree in the last bits of a design. With it each design
// is made once in the whole run, by the first rank that needs it, and every rank uses that one design
// (passed as the gains file's text, whose numbers are written in their shortest exact form: bit for bit).
// Rank 0 keeps the registry (mpi_execution.cpp implements both ends).
#include <optional>
#include <string>

namespace lpvfe::campaign::detail {

// A design made elsewhere: the gains file's text (io::gainsFileText), or the error that made it fail (every
// case of a failed design fails alike, on every rank).
struct SharedDesign {
  std::string gains_text;
  std::string error;
};

class DesignExchange {
 public:
  virtual ~DesignExchange() = default;
  // Before this process makes the design named `key` (DesignCache's key: everything the design depends on):
  // the design when another process made it or is making it (then this waits for it), or nullopt when this
  // process is to make it, and then publish it.
  virtual std::optional<SharedDesign> fetch(const std::string& key) = 0;
  virtual void publish(const std::string& key, const SharedDesign& design) = 0;
};

}  // namespace lpvfe::campaign::detail
