#pragma once
// The answer of one false-track filter for one track at one frame.
//
// Every filter compares two hypotheses on the same recent measurements: the artifact it looks
// for (an image-fixed spot, a fixed ground point, a flare on the flare line) and a distant object
// at a fixed direction in NED (what an aircraft on a collision course is over a second or two).
// It rejects only when the artifact explains the measurements well AND the distant-object
// hypothesis explains them clearly worse; when the geometry cannot tell the two apart (level
// flight, no parallax), it stays undecided and the track stays valid.

#include <string>

namespace aotrack::tracking {

enum class Decision { kUndecided, kPass, kReject };

struct FilterVerdict {
  Decision decision = Decision::kUndecided;
  double artifact_residual = 0.0;  // RMS residual of the artifact hypothesis [px or mrad]
  double object_residual = 0.0;    // RMS residual of the distant-object hypothesis [same]
  std::string detail;              // the figures, human readable (kept with a rejection)
};

}  // namespace aotrack::tracking
