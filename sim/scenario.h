#pragma once
// The typed scenario of a simulated flight: place and time, the ownship and its manoeuvre
// programme (or a recorded trajectory), intruders by encounter geometry, cameras, environment,
// sensor model, sensor errors and the seed. Loaded and validated from YAML by
// sim/scenario_yaml.h; documented for users in docs/simulator.md and config/scenarios/README.md.
//
// Units: SI inside (m, s, m/s, rad). YAML keys carry `_deg`, `_m`, `_s`, `_mps`, `_hz` suffixes;
// the loader converts degrees to radians.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/geodesy.h"
#include "core/time.h"
#include "sequence/sequence.h"

namespace aotrack::sim {

// One step of the ownship's manoeuvre programme, starting at at_s after the scenario start.
struct Manoeuvre {
  enum class Kind {
    kHeadingChange,  // heading command steps by delta_rad; bank builds up and decays (Scenario H)
    kTurn,           // rate-one-style turn: heading command advances at rate_rps for duration_s
    kClimb,          // vertical speed vs_mps for duration_s (negative = descent)
  };
  Kind kind = Kind::kHeadingChange;
  double at_s = 0.0;
  double delta_rad = 0.0;   // kHeadingChange
  double rate_rps = 0.0;    // kTurn: heading rate, + = right
  double duration_s = 0.0;  // kTurn, kClimb
  double vs_mps = 0.0;      // kClimb
};

// A recorded trajectory (a sequence directory with nav.csv and attitude.csv, e.g. made by
// `aotrack import g1000`) replacing the programme. The scenario's start time is taken from it.
struct LogTrajectory {
  std::filesystem::path sequence;  // directory holding sequence.yaml (relative: to the scenario)
  double start_offset_s = 0.0;     // scenario t = 0 is this long after the log's first sample
};

struct Ownship {
  // Programme flight (ignored with a log).
  double speed_mps = 60.0;   // true airspeed = ground speed (no wind)
  double heading_rad = 0.0;  // initial true heading
  std::vector<Manoeuvre> manoeuvres;
  double max_bank_rad = 0.35;     // bank limit of the heading controller
  double roll_rate_rps = 0.17;    // bank-angle rate limit (bank transitions)
  double heading_gain = 0.25;     // heading-rate demand per heading error [1/s]
  double trim_pitch_rad = 0.035;  // pitch attitude in level flight (angle of attack)
  double turbulence_rad = 0.003;  // RMS-ish attitude jitter (smooth, ~1 s correlation)
  std::optional<LogTrajectory> log;
};

// An intruder, given by its encounter geometry relative to the ownship at the closest point of
// approach (CPA).
struct Intruder {
  enum class Geometry {
    kHeadOn,      // from ahead (bearing 0 unless given), opposite direction
    kCrossing,    // from the side at a constant relative bearing (collision-course geometry)
    kOvertaking,  // the ownship overtakes a slower intruder ahead
    kBearing,     // from any relative bearing, constant-bearing approach
  };
  enum class Shape { kLowWing, kHighWing, kGlider };
  enum class Appearance { kDark, kBright };

  std::string id = "A";
  Geometry geometry = Geometry::kHeadOn;
  double bearing_rad = 0.0;         // relative bearing of the approach (+ = right)
  double elevation_rad = 0.0;       // elevation of the approach line (+ = from above)
  double t_cpa_s = 30.0;            // time of CPA after the scenario start
  double miss_distance_m = 100.0;   // distance at CPA
  double miss_direction_rad = 0.0;  // where the miss vector points: 0 above, pi/2 right, pi below
  double speed_mps = 50.0;
  double wingspan_m = 10.0;
  Shape shape = Shape::kLowWing;
  Appearance appearance = Appearance::kDark;
};

// One lens-flare ghost: centre c + m (s - c) (+ decentring), size and peak intensity.
struct GhostSpec {
  double magnification = -0.5;  // m_k; negative = on the far side of the principal point
  double radius_frac = 0.01;    // radius as a fraction of the image width
  int blades = 6;               // aperture polygon sides; 0 = disk
  double rotation_rad = 0.0;    // polygon rotation
  double intensity = 0.05;      // peak added radiance at strength 1 [full scale]
  double rim = 0.3;             // extra brightness at the rim (0 = flat disk)
};

struct FlareModel {
  double strength = 1.0;                // global scale of ghosts, bloom and starburst; 0 = off
  double outside_fov_rad = 0.26;        // ghosts fade out this far outside the field of view
  double decentring_px = 4.0;           // max distance of a ghost centre from the ideal line
  double bloom = 1.0;                   // veiling glare around the sun
  int starburst_rays = 6;               // spikes (one per aperture blade pair edge)
  double starburst_length_frac = 0.18;  // spike length as a fraction of the image width
  std::vector<GhostSpec> ghosts;        // empty = the default ghost chain
};

struct Clouds {
  double cover = 0.0;           // fraction of the sky covered [0, 1]
  double base_alt_m = 2500.0;   // altitude of the (thin) cloud layer above the ellipsoid
  double scale_m = 1500.0;      // typical cloud size
  double brightness = 1.1;      // sunlit cloud radiance [full scale]; > 1 over-exposes
  double darkness = 0.5;        // how dark thick cloud cores get [0, 1]
  double wind_north_mps = 4.0;  // drift of the cloud field
  double wind_east_mps = 2.0;
};

struct Environment {
  std::filesystem::path dtm;      // GDAL-readable DTM; empty = flat ground (relative: to scenario)
  double ground_alt_m = 400.0;    // flat ground height above the ellipsoid (also outside the DTM)
  double visibility_m = 60000.0;  // meteorological visibility at sea level
  double haze_scale_height_m = 1500.0;
  double sky_brightness = 0.15;   // air light at the horizon away from the sun [full scale]
  double zenith_darkness = 0.6;   // how much darker the zenith sky is [0, 1]
  double sun_glow = 1.0;          // forward-scattering aureole around the sun
  double ground_albedo = 0.18;    // mean terrain reflectance
  double texture_contrast = 0.5;  // procedural terrain texture contrast [0, 1]
  Clouds clouds;
  FlareModel flare;
};

struct SensorModel {
  double exposure_s = 0.002;     // exposure time (motion blur of the intruders)
  double gain = 1.0;             // radiance -> full scale
  double exposure_drift = 0.03;  // relative exposure change amplitude over time
  double exposure_drift_period_s = 20.0;
  double vignetting = 0.3;       // relative fall-off at the image corner
  double full_well_e = 10000.0;  // electrons at full scale (shot noise)
  double read_noise_e = 15.0;    // read noise [electrons RMS]
  double gamma = 2.2;            // output = linear^(1/gamma)
  int bits = 8;                  // 8 or 16
};

struct ImuErrors {
  double rate_hz = 50.0;
  double attitude_noise_rad = 0.0017;  // white noise per sample (each axis)
  double roll_bias_rad = 0.0;
  double pitch_bias_rad = 0.0;
  double yaw_bias_rad = 0.0;
  double delay_s = 0.0;  // the recorded attitude is the truth this long ago
};

struct GpsErrors {
  double rate_hz = 5.0;
  double horizontal_noise_m = 1.5;
  double vertical_noise_m = 3.0;
};

struct SensorErrors {
  ImuErrors imu;
  GpsErrors gps;
};

struct OutputOptions {
  bool sky_mask = false;  // write truth/sky_mask/<camera>/{index:06}.png
};

struct Scenario {
  std::filesystem::path source_file;  // the YAML it was loaded from (for relative paths)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double frame_rate_hz = 10.0;
  core::UtcNs start_utc = 0;
  core::Geodetic start;  // altitude above the ellipsoid
  Ownship ownship;
  std::vector<Intruder> intruders;
  std::vector<core::CameraSpec> cameras;  // without frames; ids unique
  Environment environment;
  SensorModel sensor;
  SensorErrors errors;
  OutputOptions output;
};

// The paper's nose pod: two 8 MP (3296 x 2472) cameras, 60 deg horizontal field of view each,
// mounted 25 deg left and right of the nose, 3 deg down, so their fields overlap by 10 deg.
std::vector<core::CameraSpec> nose_pod_cameras();

// The default ghost chain of a multi-element lens (magnifications between -1.2 and 0.9).
std::vector<GhostSpec> default_ghosts();

// A scenario path relative to the scenario file's directory, absolute paths unchanged.
std::filesystem::path resolve_scenario_path(const Scenario& s, const std::filesystem::path& p);

}  // namespace aotrack::sim
