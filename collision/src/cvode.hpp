#pragma once
// One branch segment integrated by SUNDIALS CVODE with root finding.
#include "segment.hpp"

namespace mesocontact::collision::detail {

struct CvodeSettings {
  double rtol = 1e-12, atol = 1e-15;
};

// Integrates from (t0, d0, v0). `restart` false continues the previous segment
// (same branch) without re-initialising CVODE (after an observer root).
Hit advance_cvode(const Segment& segment, double t0, double d0, double v0, bool restart, const CvodeSettings& settings,
                  Recorder* recorder);

}  // namespace mesocontact::collision::detail
