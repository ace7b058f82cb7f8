#pragma once
// Closed-form motion on one linear branch and its first switching time.
#include "segment.hpp"

namespace mesocontact::collision::detail {

Hit advance_exact(const Segment& segment, double t0, double d0, double v0, Recorder* recorder, int samples);

}  // namespace mesocontact::collision::detail
