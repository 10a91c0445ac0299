#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/angles.h"
#include "core/time.h"
#include "flare/sun_in_camera.h"
#include "flare/sun_position.h"
#include "sequence/sequence_loader.h"
#include "sequence/sequence_writer.h"
#include "sequence/sequence_yaml.h"
#include "sim/aircraft_shape.h"
#include "sim/hash_noise.h"
#include "sim/renderer.h"
#include "terrain/dtm.h"
#include "terrain/geoid.h"

namespace aotrack::sim {
namespace {

using core::Error;
using core::Result;

core::UtcNs utc_at(const Scenario& s, double t_s) {
  return s.start_utc + static_cast<core::UtcNs>(std::llround(t_s * 1e9));
}

Eigen::Vector3d sun_dir_ned(core::UtcNs utc, const core::Geodetic& g) {
  const double dt = core::delta_t_espenak_meeus(core::decimal_year(core::civil_from_utc(utc)));
  const flare::SunObserver obs{core::rad2deg(g.lat_rad), core::rad2deg(g.lon_rad), g.alt_m};
  return flare::compute_sun_position(core::julian_day(utc), 0.0, dt, obs, flare::Atmosphere{})
      .dir_ned();
}

// Ownship samples from an imported sequence (nav + attitude), 10 Hz over the scenario.
Result<OwnshipTrajectory> trajectory_from_log(Scenario& s, std::vector<std::string>& notes) {
  const LogTrajectory& lg = *s.ownship.log;
  auto seq = sequence::load_sequence(lg.sequence);
  if (!seq) return Error{"ownship.log: " + seq.error().message};
  const core::MetaFeed feed = seq->make_meta_feed();
  if (!feed.nav_first() || !feed.attitude_first()) {
    return Error{"ownship.log: " + lg.sequence.string() + ": needs nav and attitude samples"};
  }
  std::optional<terrain::Geoid> geoid;
  if (feed.options().altitude_reference == core::AltitudeReference::kMsl) {
    auto g = terrain::Geoid::open_egm96();
    if (!g) {
      notes.push_back("log altitudes are MSL and the EGM96 grid is missing: used as ellipsoidal (" +
                      g.error().message + ")");
    } else {
      geoid = std::move(*g);
    }
  }
  // Start where both nav and attitude are valid.
  core::UtcNs t0 = std::max(*feed.nav_first(), *feed.attitude_first()) +
                   static_cast<core::UtcNs>(std::llround(lg.start_offset_s * 1e9));
  std::vector<OwnshipState> samples;
  const double span = s.duration_s + 2.0;
  for (double t = 0.0; t <= span + 1e-9; t += 0.1) {
    const core::UtcNs u = t0 + static_cast<core::UtcNs>(std::llround(t * 1e9));
    const core::FrameMeta m = feed.at(u);
    if (!m.valid()) {
      if (samples.empty()) {
        return Error{"ownship.log: no valid nav and attitude at " + core::format_utc(u) + " (" +
                     core::meta_flags_to_string(m.flags) + ")"};
      }
      break;
    }
    OwnshipState st;
    st.t_s = t;
    st.position = m.position;
    if (geoid) st.position.alt_m += geoid->undulation_m(m.position.lat_rad, m.position.lon_rad);
    st.q_BN = m.q_BN;
    samples.push_back(st);
  }
  if (samples.size() < 2) return Error{"ownship.log: fewer than two valid samples in the window"};
  // Velocity by central differences in the local NED.
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = std::min(samples.size() - 1, i + 1);
    const core::LocalNed ned(samples[i].position);
    samples[i].vel_ned_mps =
        (ned.ned_from_geodetic(samples[b].position) - ned.ned_from_geodetic(samples[a].position)) /
        (samples[b].t_s - samples[a].t_s);
  }
  s.start_utc = t0;
  s.start = samples.front().position;
  if (samples.back().t_s + 1e-6 < s.duration_s) {
    notes.push_back("the log ends " + std::to_string(samples.back().t_s) +
                    " s after the start: duration shortened");
    s.duration_s = samples.back().t_s;
  }
  return OwnshipTrajectory::from_samples(std::move(samples));
}

}  // namespace

Result<Scenario> apply_options(Scenario s, const SimOptions& o) {
  if (o.seed) s.seed = *o.seed;
  if (o.log) {
    if (!s.ownship.log) return Error{"--log: the scenario has no ownship.log to replace"};
    s.ownship.log->sequence = *o.log;
  }
  if (o.duration_s) {
    if (!(*o.duration_s > 0.0)) return Error{"--duration must be > 0"};
    s.duration_s = *o.duration_s;
  }
  if (o.camera) {
    std::vector<core::CameraSpec> keep;
    std::string ids;
    for (const auto& c : s.cameras) {
      ids += (ids.empty() ? "" : ", ") + c.id;
      if (c.id == *o.camera) keep.push_back(c);
    }
    if (keep.empty())
      return Error{"--camera '" + *o.camera + "' is not in the scenario (" + ids + ")"};
    s.cameras = keep;
  }
  if (o.width || o.height) {
    for (auto& c : s.cameras) {
      core::Intrinsics& k = c.intrinsics;
      const int w = o.width.value_or(k.width);
      const int h = o.height.value_or(k.height);
      const double sx = static_cast<double>(w) / k.width;
      const double sy = static_cast<double>(h) / k.height;
      k.fx *= sx;
      k.fy *= sy;
      k.cx = (k.cx + 0.5) * sx - 0.5;
      k.cy = (k.cy + 0.5) * sy - 0.5;
      k.width = w;
      k.height = h;
    }
  }
  return s;
}

Result<SimWorld> build_world(Scenario s) {
  SimWorld w;
  if (s.ownship.log) {
    auto t = trajectory_from_log(s, w.notes);
    if (!t) return t.error();
    w.ownship = std::make_unique<OwnshipTrajectory>(std::move(*t));
  } else {
    double t_end = s.duration_s + 1.0;
    for (const Intruder& in : s.intruders) t_end = std::max(t_end, in.t_cpa_s + 1.0);
    w.ownship = std::make_unique<OwnshipTrajectory>(OwnshipTrajectory::from_programme(s, t_end));
  }
  for (const Intruder& in : s.intruders) {
    auto tr = IntruderTrack::solve(in, *w.ownship);
    if (!tr) return tr.error();
    w.intruders.push_back(std::move(*tr));
  }
  const Environment& env = s.environment;
  if (env.dtm.empty()) {
    w.terrain = std::make_unique<RenderTerrain>(RenderTerrain::flat(s.start, env.ground_alt_m));
    std::ostringstream t;
    t << "flat ground at " << env.ground_alt_m << " m";
    w.terrain_text = t.str();
  } else {
    terrain::DtmOptions opt;
    opt.vertical = terrain::VerticalDatum::kEllipsoidEgm96;
    auto dtm = terrain::Dtm::open(env.dtm.string(), opt);
    if (!dtm) {
      opt.vertical = terrain::VerticalDatum::kAsStored;
      auto d2 = terrain::Dtm::open(env.dtm.string(), opt);
      if (!d2) return Error{"environment.dtm: " + dtm.error().message};
      w.notes.push_back("DTM heights used as stored (no EGM96 correction): " + dtm.error().message);
      dtm = std::move(d2);
    }
    // Grid around the start covering the flight plus the visible range.
    const core::LocalNed ned(core::Geodetic{s.start.lat_rad, s.start.lon_rad, 0.0});
    double reach = 0.0;
    for (const OwnshipState& st : w.ownship->samples()) {
      reach = std::max(reach, ned.ned_from_geodetic(st.position).head<2>().norm());
    }
    const double view = std::min(180000.0, 5.0 * env.visibility_m);
    const double half = reach + view;
    const double spacing = std::max(0.5 * (*dtm)->min_post_spacing_m(), half / 700.0);
    const int n = static_cast<int>(std::ceil(half / spacing));
    terrain::DtmSampler sampler = (*dtm)->sampler();
    w.terrain = std::make_unique<RenderTerrain>(RenderTerrain::from_heights(
        s.start, spacing, n,
        [&sampler](double lat, double lon) -> std::optional<double> {
          const terrain::HeightSample h = sampler.height(lat, lon);
          if (!h.ok()) return std::nullopt;
          return h.height_m;
        },
        env.ground_alt_m));
    std::ostringstream t;
    t << "DTM " << env.dtm.string() << " resampled at " << spacing << " m over +-" << half / 1000.0
      << " km (outside: flat at " << env.ground_alt_m << " m)";
    w.terrain_text = t.str();
  }
  w.scenario = std::move(s);
  return w;
}

Result<SimSummary> run_simulation(const Scenario& scenario, const std::filesystem::path& out,
                                  const SimOptions& options, const SimProgress& progress) {
  auto applied = apply_options(scenario, options);
  if (!applied) return applied.error();
  auto world_r = build_world(std::move(*applied));
  if (!world_r) return world_r.error();
  SimWorld& world = *world_r;
  const Scenario& s = world.scenario;

  // Sequence description.
  sequence::SequenceDescription desc;
  desc.name = s.name;
  desc.description = s.description.empty() ? "simulated by aotrack sim" : s.description;
  desc.start_utc = s.start_utc;
  for (const auto& c : s.cameras) {
    core::CameraSpec cam = c;
    core::FramesSpec f;
    f.kind = core::FramesKind::kImages;
    f.path = "frames/" + c.id;
    cam.frames = f;
    desc.cameras.push_back(cam);
  }
  sequence::NavSourceSpec nav;
  nav.description = "simulated GPS";
  nav.max_gap_s = std::max(2.0, 3.0 / s.errors.gps.rate_hz);
  desc.nav = nav;
  sequence::AttitudeSourceSpec att;
  att.description = "simulated IMU/AHRS";
  att.max_gap_s = std::max(1.0, 3.0 / s.errors.imu.rate_hz);
  desc.attitude = att;
  desc.dtm = s.environment.dtm;
  desc.flat_ground_height_m = s.environment.ground_alt_m;  // everywhere the DTM does not cover
  sequence::WriterColumns cols;
  cols.nav_velocity = true;
  cols.nav_fix = true;
  cols.ownship_velocity = true;
  cols.intruder_velocity = true;
  cols.ghost_magnification = true;
  cols.ghost_intensity = true;
  cols.visibility_occluded = true;
  cols.visibility_wingspan = true;
  auto writer_r = sequence::SequenceWriter::create(out, desc, cols, options.overwrite);
  if (!writer_r) return writer_r.error();
  sequence::SequenceWriter& wr = **writer_r;
  auto check = [](const core::Status& st) -> std::optional<Error> {
    if (!st) return st.error();
    return std::nullopt;
  };

  // Measured meta: GPS and IMU with their errors.
  const double T = s.duration_s;
  const std::uint64_t gps_key = hash_keys(s.seed, 0x677073ULL);
  const std::uint64_t imu_key = hash_keys(s.seed, 0x696d75ULL);
  const GpsErrors& ge = s.errors.gps;
  for (std::int64_t i = 0;; ++i) {
    const double t = static_cast<double>(i) / ge.rate_hz;
    if (t > T + 1e-9) break;
    const OwnshipState st = world.ownship->at(t);
    core::NavSample n;
    n.utc_ns = utc_at(s, t);
    const double dn = ge.horizontal_noise_m * gauss_box_muller(hash_keys(gps_key, i, 1));
    const double de = ge.horizontal_noise_m * gauss_box_muller(hash_keys(gps_key, i, 2));
    const double dd = ge.vertical_noise_m * gauss_box_muller(hash_keys(gps_key, i, 3));
    const core::LocalNed ned(st.position);
    n.position = ned.geodetic_from_ned(Eigen::Vector3d(dn, de, dd));
    n.vel_ned_mps = st.vel_ned_mps;
    n.fix = core::kFix3D;
    if (auto e = check(wr.write_nav(n))) return *e;
  }
  const ImuErrors& ie = s.errors.imu;
  for (std::int64_t i = 0;; ++i) {
    const double t = static_cast<double>(i) / ie.rate_hz;
    if (t > T + 1e-9) break;
    const OwnshipState truth = world.ownship->at(t);
    sequence::OwnshipTruthRow tr;
    tr.utc_ns = utc_at(s, t);
    tr.position = truth.position;
    tr.attitude = truth.euler();
    tr.vel_ned_mps = truth.vel_ned_mps;
    if (auto e = check(wr.write_ownship_truth(tr))) return *e;
    core::EulerZYX m = world.ownship->at(t - ie.delay_s).euler();
    m.roll += ie.roll_bias_rad + ie.attitude_noise_rad * gauss_box_muller(hash_keys(imu_key, i, 1));
    m.pitch +=
        ie.pitch_bias_rad + ie.attitude_noise_rad * gauss_box_muller(hash_keys(imu_key, i, 2));
    m.yaw = core::wrap_pi(m.yaw + ie.yaw_bias_rad +
                          ie.attitude_noise_rad * gauss_box_muller(hash_keys(imu_key, i, 3)));
    if (auto e = check(wr.write_attitude(core::AttitudeSample::from_euler(tr.utc_ns, m))))
      return *e;
  }

  // Frames.
  std::vector<PreparedCamera> cams;
  for (const auto& c : s.cameras) cams.emplace_back(c);
  std::vector<AircraftShape> shapes;
  for (const IntruderTrack& it : world.intruders) {
    shapes.push_back(make_aircraft_shape(it.spec().shape, it.spec().wingspan_m));
  }
  const Renderer renderer(s.environment, s.sensor, *world.terrain, s.seed);
  const auto n_frames = static_cast<std::int64_t>(std::floor(T * s.frame_rate_hz + 1e-9)) + 1;
  for (std::int64_t k = 0; k < n_frames; ++k) {
    const double t = static_cast<double>(k) / s.frame_rate_hz;
    const core::UtcNs utc = utc_at(s, t);
    const OwnshipState own = world.ownship->at(t);
    FrameInput in;
    in.frame_index = k;
    in.t_s = t;
    in.ownship_ecef = core::ecef_from_geodetic(own.position);
    in.R_NE = core::R_NE(own.position.lat_rad, own.position.lon_rad);
    in.R_BN = own.q_BN.toRotationMatrix();
    in.sun_ned = sun_dir_ned(utc, own.position);
    for (std::size_t i = 0; i < world.intruders.size(); ++i) {
      const IntruderTrack& it = world.intruders[i];
      AircraftInFrame a;
      a.id = it.spec().id;
      a.shape = &shapes[i];
      a.appearance = it.spec().appearance;
      a.wingspan_m = it.spec().wingspan_m;
      a.centre_ecef = it.position_ecef(t);
      for (int j = 0; j < kBlurSamples; ++j) {
        const double tj = t + s.sensor.exposure_s * ((j + 0.5) / kBlurSamples - 0.5);
        a.pos_ecef[static_cast<std::size_t>(j)] = it.position_ecef(tj);
      }
      a.R_EB = it.R_EB();
      in.aircraft.push_back(a);
      sequence::IntruderTruthRow ir;
      ir.utc_ns = utc;
      ir.id = a.id;
      ir.position = it.position(t);
      ir.wingspan_m = a.wingspan_m;
      ir.vel_ned_mps = it.vel_ned_mps();
      if (auto e = check(wr.write_intruder_truth(ir))) return *e;
    }
    for (std::size_t c = 0; c < cams.size(); ++c) {
      const PreparedCamera& cam = cams[c];
      const std::string& id = cam.spec().id;
      RenderedFrame fr = renderer.render(in, cam, static_cast<int>(c), s.output.sky_mask);
      if (auto e = check(wr.write_frame(id, k, utc, fr.image))) return *e;
      const flare::SunInCamera sc = flare::sun_in_camera(in.sun_ned, in.R_BN, cam.model());
      sequence::FlareTruthRow f;
      f.frame_index = k;
      f.camera = id;
      f.utc_ns = utc;
      f.alpha_true_rad = sc.line.alpha_rad;
      f.sun_off_axis_rad = sc.off_axis_rad;
      f.sun_in_image = sc.image.in_image;
      if (fr.flare.sun_in_front) f.sun_px = fr.flare.sun_px;
      f.ghost_count = static_cast<int>(fr.flare.ghosts.size());
      f.sun_visible = fr.sun_visible;
      if (auto e = check(wr.write_flare_truth(f))) return *e;
      for (const GhostInstance& g : fr.flare.ghosts) {
        sequence::FlareGhostTruthRow gr;
        gr.frame_index = k;
        gr.camera = id;
        gr.ghost = g.index;
        gr.centre_px = g.centre_px;
        gr.radius_px = g.radius_px;
        gr.magnification = g.magnification;
        gr.intensity = g.intensity;
        if (auto e = check(wr.write_flare_ghost_truth(gr))) return *e;
      }
      for (const AircraftTruth& a : fr.aircraft) {
        sequence::VisibilityTruthRow v;
        v.frame_index = k;
        v.camera = id;
        v.utc_ns = utc;
        v.intruder_id = a.id;
        v.pixel = a.pixel;
        v.in_view = a.in_view;
        v.range_m = a.range_m;
        v.occluded = a.occluded;
        v.wingspan_px = a.wingspan_px;
        if (auto e = check(wr.write_visibility_truth(v))) return *e;
      }
      if (s.output.sky_mask) {
        if (auto e = check(wr.write_sky_mask(id, k, fr.sky_mask))) return *e;
      }
    }
    if (progress) progress(k + 1, n_frames);
  }
  if (auto e = check(wr.close())) return *e;
  if (auto e =
          check(sequence::save_sequence_yaml(wr.written_description(), out / "sequence.yaml"))) {
    return *e;
  }
  SimSummary sum;
  sum.frames = n_frames;
  sum.cameras = static_cast<int>(cams.size());
  sum.duration_s = T;
  sum.terrain = world.terrain_text;
  sum.notes = world.notes;
  return sum;
}

}  // namespace aotrack::sim
