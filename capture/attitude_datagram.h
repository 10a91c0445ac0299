#pragma once
// The documented live attitude message (one UDP datagram = one JSON object, UTF-8, <= 1 KiB):
//
//   {"type": "attitude", "utc_ns": 1661438700000000000,
//    "roll_deg": 3.1, "pitch_deg": 2.0, "yaw_deg": 245.2,          // ZYX, yaw = true heading
//    "rates_dps": [0.1, -0.2, 0.05]}                               // optional p, q, r [deg/s]
//
// "utc" (ISO-8601 with zone) may replace "utc_ns"; either must lie in 1980 .. 2200. The time is
// the sample time of the attitude solution on the UTC scale, not the send time. Unknown keys are
// rejected so that a sender's typo does not pass silently. The input is untrusted (network): every
// field is range-checked.

#include <string_view>

#include "core/meta_samples.h"
#include "core/result.h"

namespace aotrack::capture {

core::Result<core::AttitudeSample> parse_attitude_datagram(std::string_view datagram);

}  // namespace aotrack::capture
