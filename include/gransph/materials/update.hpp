#pragma once
// What a law's update returns: the state at the end of the step and whether the law could
// integrate it (as MFront's `integrate` reports its result). A law does not throw per particle;
// the caller (the SPH loop, the point driver) turns a failure into its error, naming the
// particle or step, with the law's failure_message for the start-of-step state.
#include <string>

#include "gransph/core/types.hpp"

namespace gransph::materials {

enum class Status : unsigned char {
  ok,
  failed,  ///< no end-of-step state (the Anand-Gu return found no admissible active set)
};

template <class State>
struct Update {
  State state;
  Status status = Status::ok;
  bool ok() const { return status == Status::ok; }
};

/// Why law.update(s0, D, W, dt) failed: the law's own failure_message, if it has one (called
/// once, after the loop that met the failure).
template <class L>
std::string failure_message(const L& law, const typename L::State& s0, const Mat3& D, const Mat3& W, double dt) {
  if constexpr (requires { law.failure_message(s0, D, W, dt); })
    return law.failure_message(s0, D, W, dt);
  else
    return std::string(L::model) + ": the update failed";
}

}  // namespace gransph::materials
