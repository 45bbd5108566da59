#pragma once
// The written outputs of `gransph discover` (cases/README.md "Discrepancy workflow", Outputs).
#include <string>

#include "gransph/discovery/workflow.hpp"

namespace gransph::discovery {

/// bands-style outputs in `dir`: report.json, report.md, overlay.csv (data, initial and final model).
/// With `profiles`, the final fit's parameters also get their profile-likelihood intervals at
/// delta chi2 = 1 (profile(); a refit of the others at every point: cheap at the point tier,
/// hundreds of runs in the plate impact). They are computed before anything is written.
void write_report(const Problem& p, const Report& r, const std::string& dir, bool profiles);

}  // namespace gransph::discovery
