#include "tracking/track.h"

namespace aotrack::tracking {

std::string_view status_name(TrackStatus s) {
  switch (s) {
    case TrackStatus::kTentative:
      return "tentative";
    case TrackStatus::kConfirmed:
      return "confirmed";
    case TrackStatus::kCoasting:
      return "coasting";
    case TrackStatus::kDeleted:
      return "deleted";
  }
  return "unknown";
}

std::string_view reject_name(RejectReason r) {
  switch (r) {
    case RejectReason::kNone:
      return "none";
    case RejectReason::kStatic:
      return "static";
    case RejectReason::kGround:
      return "ground";
    case RejectReason::kFlareMask:
      return "flare_mask";
    case RejectReason::kFlareMotion:
      return "flare_motion";
  }
  return "unknown";
}

std::optional<RejectReason> reject_from_name(std::string_view name) {
  for (RejectReason r : {RejectReason::kNone, RejectReason::kStatic, RejectReason::kGround,
                         RejectReason::kFlareMask, RejectReason::kFlareMotion}) {
    if (reject_name(r) == name) return r;
  }
  return std::nullopt;
}

}  // namespace aotrack::tracking
