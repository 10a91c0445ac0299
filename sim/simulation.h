#pragma once
// Runs a scenario: builds the true trajectories, the terrain and the cameras, renders every frame
// of every camera, and streams the result into a sequence directory (sequence::SequenceWriter):
// frames, timestamps, nav.csv and attitude.csv as the sensors measured them (with the scenario's
// GPS/IMU errors), sequence.yaml, and truth/ (true ownship pose, intruder trajectories, per
// frame and camera the intruders' pixels, visibility and range, alpha_true and the ghosts,
// optionally the sky mask).
//
// Threading: the caller's thread drives the frames; rendering inside uses TBB (parallel rows).
// Output is bit-identical for the same scenario and seed whatever the thread count.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.h"
#include "sim/intruder_track.h"
#include "sim/ownship_trajectory.h"
#include "sim/render_terrain.h"
#include "sim/scenario.h"

namespace aotrack::sim {

struct SimOptions {
  std::optional<int> width;  // render size override (intrinsics scaled, field of view kept)
  std::optional<int> height;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> camera;         // render only this camera id
  bool overwrite = false;                    // allow a non-empty output directory
  std::optional<std::filesystem::path> log;  // replaces ownship.log.sequence
};

struct SimSummary {
  std::int64_t frames = 0;  // per camera
  int cameras = 0;
  double duration_s = 0.0;
  std::string terrain;             // "flat at 400 m" / "DTM <path> (...)"
  std::vector<std::string> notes;  // things the user should know (datum fallbacks, ...)
};

// Called after every rendered frame (all cameras) with (done, total).
using SimProgress = std::function<void(std::int64_t, std::int64_t)>;

// Applies the options to a scenario (seed, duration, camera selection, size).
core::Result<Scenario> apply_options(Scenario s, const SimOptions& o);

// The scenario's world: trajectories and terrain, built once, reused for every frame.
struct SimWorld {
  Scenario scenario;  // with options applied and the log's start filled in
  std::unique_ptr<OwnshipTrajectory> ownship;
  std::vector<IntruderTrack> intruders;
  std::unique_ptr<RenderTerrain> terrain;
  std::string terrain_text;
  std::vector<std::string> notes;
};
core::Result<SimWorld> build_world(Scenario s);

core::Result<SimSummary> run_simulation(const Scenario& scenario, const std::filesystem::path& out,
                                        const SimOptions& options, const SimProgress& progress);

}  // namespace aotrack::sim
