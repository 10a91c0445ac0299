#include "eval/flare_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>

#include "core/angles.h"
#include "core/rotation.h"
#include "eval/flare_plots.h"
#include "eval/flare_sequences.h"
#include "flare/flare_detector.h"
#include "flare/flare_verifier.h"
#include "flare/sun_for_frame.h"
#include "sequence/frame_reader.h"
#include "sequence/sequence_csv.h"
#include "sequence/sequence_loader.h"

namespace aotrack::eval {

namespace fs = std::filesystem;

namespace {

constexpr double kKmPerDegLat = 111.195;  // mean meridian degree [km]
constexpr double kReferenceWindowPx = 120.0;

struct FrameRef {
  std::size_t seq = 0;
  std::string camera;
  std::int64_t frame_index = 0;
  core::UtcNs utc_ns = 0;
  double alpha_true_rad = 0.0;
};

// Inputs of the sun prediction for one frame, perturbable one at a time.
struct SunInputs {
  core::UtcNs t = 0;
  flare::SunObserver obs{0, 0, 0};
  core::EulerZYX attitude;
};

flare::SunInCamera predict(const SunInputs& in, const core::CameraModel& cam) {
  return flare::sun_for_frame(in.t, in.obs, core::R_BN_from_euler(in.attitude), cam);
}

// CPU time of the calling thread [ms]: the stage's cost without the time other processes on a
// shared machine take from it (the evaluation runs OpenCV on one thread, see the command).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// Errors and convergence of one sweep point.
struct Samples {
  std::vector<double> initial, final;
  int converged = 0;
};

ErrorStats stats_of(const std::vector<double>& v, int converged) {
  ErrorStats s = error_stats(v);
  s.converged_fraction = v.empty() ? 0.0 : static_cast<double>(converged) / v.size();
  return s;
}

nlohmann::json stats_json(const ErrorStats& s) {
  return {{"n", s.n},
          {"median", s.median},
          {"q25", s.q25},
          {"q75", s.q75},
          {"q95", s.q95},
          {"max", s.max},
          {"converged_fraction", s.converged_fraction}};
}

std::string fmt(double v, int digits = 2) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string tick(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::vector<std::string> FlareEvalOptions::validate() const {
  std::vector<std::string> e;
  if (sequences.empty()) e.push_back("--sequence: give at least one sequence directory");
  if (out_dir.empty()) e.push_back("--out: required");
  if (max_frames < 0) e.push_back("--max-frames: must be >= 0");
  if (min_ghosts < 1) e.push_back("--min-ghosts: must be >= 1");
  if (!(min_sun_visible >= 0 && min_sun_visible <= 1))
    e.push_back("--min-sun-visible: must be in [0, 1]");
  for (double w : widths_px) {
    if (!(w >= 4 && w <= 2000)) e.push_back("widths: " + tick(w) + " outside [4, 2000]");
  }
  return e;
}

ErrorStats error_stats(std::vector<double> errors_deg) {
  ErrorStats s;
  s.n = static_cast<int>(errors_deg.size());
  if (errors_deg.empty()) return s;
  std::sort(errors_deg.begin(), errors_deg.end());
  s.median = quantile(errors_deg, 0.5);
  s.q25 = quantile(errors_deg, 0.25);
  s.q75 = quantile(errors_deg, 0.75);
  s.q95 = quantile(errors_deg, 0.95);
  s.max = errors_deg.back();
  return s;
}

core::Result<FlareEvalResult> run_flare_evaluation(const FlareEvalOptions& opt) {
  if (const auto e = opt.validate(); !e.empty()) return core::Error{e.front()};
  const auto say = [&](const std::string& s) {
    if (opt.progress) opt.progress(s);
  };
  std::vector<LoadedFlareSequence> seqs;
  for (const auto& dir : opt.sequences) {
    auto s = load_flare_sequence(dir);
    if (!s) return s.error();
    seqs.push_back(std::move(s).value());
  }
  FlareEvalResult res;

  // Flare frames: enough ghosts, in front of the camera.
  std::vector<FrameRef> all;
  for (std::size_t i = 0; i < seqs.size(); ++i) {
    int count = 0;
    for (const auto& row : seqs[i].flare) {
      if (row.ghost_count < opt.min_ghosts || !row.sun_px) continue;
      if (row.sun_visible && *row.sun_visible < opt.min_sun_visible) {
        ++res.sun_hidden_frames;
        continue;
      }
      all.push_back({i, row.camera, row.frame_index, row.utc_ns, row.alpha_true_rad});
      ++count;
    }
    res.sequences.push_back(seqs[i].name + ": " + std::to_string(count) + " flare frames");
  }
  res.candidates_frames = static_cast<int>(all.size());
  std::vector<FrameRef> chosen;
  if (opt.max_frames == 0 || static_cast<int>(all.size()) <= opt.max_frames) {
    chosen = all;
  } else {
    for (int k = 0; k < opt.max_frames; ++k) {
      chosen.push_back(all[static_cast<std::size_t>((static_cast<double>(k) + 0.5) * all.size() /
                                                    opt.max_frames)]);
    }
  }
  if (chosen.empty())
    return core::Error{"no frame with >= " + std::to_string(opt.min_ghosts) +
                       " ghosts in the given sequences"};

  // One detector per window width; the reference one (120 px) serves the other sweeps.
  flare::FlareConfig base;
  base.declare_unverified = false;
  std::vector<flare::FlareDetector> by_width;
  for (double w : opt.widths_px) {
    flare::FlareConfig c = base;
    c.window_width_px = w;
    auto d = flare::FlareDetector::create(c);
    if (!d) return d.error();
    by_width.push_back(std::move(d).value());
  }
  auto ref_det = flare::FlareDetector::create(base);
  if (!ref_det) return ref_det.error();
  flare::FlareDetector& det = *ref_det;

  Frames frames(seqs);
  std::vector<Samples> width_s(opt.widths_px.size());
  std::map<std::string, std::vector<Samples>> sweep_s;
  const std::vector<std::pair<std::string, const std::vector<double>*>> sweep_defs = {
      {"time", &opt.time_offsets_min},        {"date", &opt.date_offsets_days},
      {"latitude", &opt.position_offsets_km}, {"longitude", &opt.position_offsets_km},
      {"altitude", &opt.altitude_offsets_m},  {"roll", &opt.attitude_offsets_deg},
      {"pitch", &opt.attitude_offsets_deg},   {"yaw", &opt.attitude_offsets_deg}};
  for (const auto& [name, xs] : sweep_defs) sweep_s[name].resize(xs->size());
  std::vector<double> sun_err, image_err, sun_ms, image_ms;
  int sun_conv = 0, image_conv = 0;

  std::vector<core::MetaFeed> feeds;
  for (const auto& ls : seqs) feeds.push_back(ls.seq.make_meta_feed());
  const auto t_start = std::chrono::steady_clock::now();
  int done = 0;
  for (const FrameRef& f : chosen) {
    const auto& ls = seqs[f.seq];
    const core::CameraSpec* spec = ls.seq.description.find_camera(f.camera);
    if (spec == nullptr) continue;
    const core::CameraModel cam = spec->model();
    auto img = frames.read(f.seq, f.camera, f.frame_index);
    if (!img) return img.error();
    const core::FrameMeta meta = feeds[f.seq].at(f.utc_ns);
    if (!meta.valid()) continue;
    SunInputs in;
    in.t = f.utc_ns;
    in.obs = {core::rad2deg(meta.position.lat_rad), core::rad2deg(meta.position.lon_rad),
              meta.position.alt_m};
    in.attitude = meta.attitude();
    const auto err_of = [&](double alpha) {
      return core::rad2deg(core::line_angle_diff(alpha, f.alpha_true_rad));
    };
    const auto run = [&](flare::FlareDetector& d, const SunInputs& s, Samples& out) {
      const flare::SunInCamera sun = predict(s, cam);
      auto r = d.detect(*img, cam, sun, nullptr);
      if (!r) return;
      out.initial.push_back(err_of(sun.line.alpha_rad));
      out.final.push_back(err_of(r->alpha_rad));
      out.converged += r->converged ? 1 : 0;
    };
    for (std::size_t k = 0; k < by_width.size(); ++k) run(by_width[k], in, width_s[k]);
    {
      const flare::SunInCamera sun = predict(in, cam);
      const double c0 = thread_cpu_ms();
      auto r = det.detect(*img, cam, sun, nullptr);
      const double c1 = thread_cpu_ms();
      auto ri = det.detect(*img, cam, std::nullopt, nullptr);
      const double c2 = thread_cpu_ms();
      if (r) {
        sun_err.push_back(err_of(r->alpha_rad));
        sun_ms.push_back(c1 - c0);
        sun_conv += r->converged ? 1 : 0;
        res.sun_observed += r->sun_observed ? 1 : 0;
      }
      if (ri) {
        image_err.push_back(err_of(ri->alpha_rad));
        image_ms.push_back(c2 - c1);
        image_conv += ri->converged ? 1 : 0;
        (ri->method == flare::FlareMethod::kSunInFrame ? res.image_used_sun_blob
                                                       : res.image_sweep_only) += 1;
      }
    }
    for (const auto& [name, xs] : sweep_defs) {
      auto& samples = sweep_s[name];
      for (std::size_t k = 0; k < xs->size(); ++k) {
        const double x = (*xs)[k];
        SunInputs s = in;
        if (name == "time") s.t += static_cast<core::UtcNs>(std::llround(x * 60.0 * 1e9));
        if (name == "date") s.t += static_cast<core::UtcNs>(std::llround(x * 86400.0 * 1e9));
        if (name == "latitude")
          s.obs.lat_deg = std::clamp(s.obs.lat_deg + x / kKmPerDegLat, -90.0, 90.0);
        if (name == "longitude") {
          s.obs.lon_deg = core::wrap_180(
              s.obs.lon_deg + x / (kKmPerDegLat * std::cos(core::deg2rad(in.obs.lat_deg))));
        }
        if (name == "altitude") s.obs.elevation_m = std::max(-400.0, s.obs.elevation_m + x);
        if (name == "roll") s.attitude.roll += core::deg2rad(x);
        if (name == "pitch") s.attitude.pitch += core::deg2rad(x);
        if (name == "yaw") s.attitude.yaw += core::deg2rad(x);
        run(det, s, samples[k]);
      }
    }
    ++done;
    if (done % 25 == 0 || done == static_cast<int>(chosen.size())) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
      say("flare frames " + std::to_string(done) + "/" + std::to_string(chosen.size()) + ", " +
          fmt(el, 0) + " s");
    }
  }
  res.frames = done;

  Sweep width{"width", "px @3296", {}};
  for (std::size_t k = 0; k < opt.widths_px.size(); ++k) {
    width.points.push_back({opt.widths_px[k], stats_of(width_s[k].initial, 0),
                            stats_of(width_s[k].final, width_s[k].converged)});
  }
  res.sweeps.push_back(width);
  const std::map<std::string, std::string> units = {
      {"time", "min"},   {"date", "days"}, {"latitude", "km"}, {"longitude", "km"},
      {"altitude", "m"}, {"roll", "deg"},  {"pitch", "deg"},   {"yaw", "deg"}};
  for (const auto& [name, xs] : sweep_defs) {
    Sweep s{name, units.at(name), {}};
    for (std::size_t k = 0; k < xs->size(); ++k) {
      const Samples& sm = sweep_s[name][k];
      s.points.push_back({(*xs)[k], stats_of(sm.initial, 0), stats_of(sm.final, sm.converged)});
    }
    res.sweeps.push_back(s);
  }
  res.sun = stats_of(sun_err, sun_conv);
  res.image = stats_of(image_err, image_conv);
  {
    const ErrorStats a = error_stats(sun_ms);
    const ErrorStats b = error_stats(image_ms);
    res.sun_ms_median = a.median;
    res.sun_ms_q95 = a.q95;
    res.image_ms_median = b.median;
    res.image_ms_q95 = b.q95;
  }

  // Sequential pass with verification: intruders inside the window must never become flares.
  if (opt.intruder_check) {
    flare::FlareConfig cfg;
    auto d = flare::FlareDetector::create(cfg);
    if (!d) return d.error();
    for (std::size_t i = 0; i < seqs.size(); ++i) {
      const auto& ls = seqs[i];
      const core::MetaFeed& feed = feeds[i];
      for (const auto& cam_spec : ls.seq.description.cameras) {
        auto ts = ls.seq.timestamps.find(cam_spec.id);
        if (ts == ls.seq.timestamps.end()) continue;
        const core::CameraModel cam = cam_spec.model();
        flare::FlareVerifier verifier(cfg, cam.intrinsics().width);
        for (const auto& row : ts->second) {
          auto img = frames.read(i, cam_spec.id, row.frame_index);
          if (!img) return img.error();
          const core::FrameMeta meta = feed.at(row.utc_ns);
          std::optional<flare::SunInCamera> sun;
          if (meta.valid()) {
            SunInputs in;
            in.t = row.utc_ns;
            in.obs = {core::rad2deg(meta.position.lat_rad), core::rad2deg(meta.position.lon_rad),
                      meta.position.alt_m};
            in.attitude = meta.attitude();
            sun = predict(in, cam);
          }
          auto r = d->detect(*img, cam, sun, &verifier);
          if (!r) return r.error();
          ++res.sequential_frames;
          res.declared_flares += static_cast<long>(r->flares.size());
          const auto key = std::make_pair(cam_spec.id, row.frame_index);
          const auto ghosts = ls.ghosts.equal_range(key);
          for (const auto& fl : r->flares) {
            for (auto g = ghosts.first; g != ghosts.second; ++g) {
              if ((fl.centre_px - g->second.centre_px).norm() <= g->second.radius_px + 3.0) {
                ++res.declared_on_ghosts;
                break;
              }
            }
          }
          const flare::FlareWindow win{r->alpha_rad, r->principal_point_px, r->window_width_px,
                                       cam.intrinsics().width, cam.intrinsics().height};
          const auto vis = ls.visibility.equal_range(key);
          for (auto v = vis.first; v != vis.second; ++v) {
            const auto& vr = v->second;
            if (!vr.in_view || vr.occluded.value_or(false) || !win.contains(vr.pixel)) continue;
            ++res.intruder_in_window_frames;
            // The flares that cover the intruder (its mask disc, or its disc plus half the
            // intruder's span), and whether each lies on a true ghost.
            const double half_span = 0.5 * vr.wingspan_px.value_or(0.0);
            const double margin = cfg.scaled(cfg.mask_margin_px, cam.intrinsics().width);
            int covering = 0;
            int off_ghost = 0;
            for (const auto& fl : r->flares) {
              const double dist = (fl.centre_px - vr.pixel).norm();
              if (dist > std::max(fl.radius_px + margin, fl.radius_px + half_span + 2.0)) continue;
              ++covering;
              bool on_ghost = false;
              for (auto g = ghosts.first; g != ghosts.second && !on_ghost; ++g) {
                on_ghost = (fl.centre_px - g->second.centre_px).norm() <= g->second.radius_px + 3.0;
              }
              off_ghost += on_ghost ? 0 : 1;
            }
            if (covering == 0) continue;
            ++res.intruder_declared_flare;
            res.intruder_declared_off_ghost += off_ghost > 0 ? 1 : 0;
            res.intruder_hits.push_back(
                ls.name + " frame " + std::to_string(row.frame_index) + " intruder " +
                vr.intruder_id + ": " +
                (off_ghost > 0 ? "declared a flare" : "under the mask of a true ghost"));
          }
        }
        say("sequential pass: " + ls.name + " / " + cam_spec.id);
      }
    }
  }

  // Report.
  std::ostringstream md;
  md << "# Lens flare evaluation (paper Section III)\n\n";
  md << "Flare frames evaluated: " << res.frames << " (of " << res.candidates_frames
     << " with >= " << opt.min_ghosts << " ghosts and the sun at least " << fmt(opt.min_sun_visible)
     << " visible through cloud; " << res.sun_hidden_frames
     << " more had the ghosts but the sun behind cloud, which hides them)\n\n";
  for (const auto& s : res.sequences) md << "- " << s << "\n";
  md << "\nAngular error |alpha - alpha_true| [deg]; alpha_true is the flare line of the true sun "
        "through the principal point (truth/flare.csv). \"initial\" is the sun prediction from "
        "the measured (or perturbed) meta alone, \"final\" after the window / candidates / fit "
        "refinement. w in pixels at the paper's 3296 px width (scaled to the frames).\n\n";
  md << "## Sun-based against image-based (Fig. 9), w = 120\n\n";
  md << "Sun-based runs that found the sun disk near its predicted image (sun_snap_deg): "
     << res.sun_observed << ". ";
  md << "Image-based runs that found the sun blob (sun_in_frame): " << res.image_used_sun_blob
     << ", sweep only: " << res.image_sweep_only
     << ". Cost = CPU time of the stage on one "
        "thread [ms per frame].\n\n";
  md << "| method | n | median | q25 | q75 | q95 | max | converged | median ms | q95 ms |\n";
  md << "|---|---|---|---|---|---|---|---|---|---|\n";
  md << "| sun | " << res.sun.n << " | " << fmt(res.sun.median) << " | " << fmt(res.sun.q25)
     << " | " << fmt(res.sun.q75) << " | " << fmt(res.sun.q95) << " | " << fmt(res.sun.max) << " | "
     << fmt(100 * res.sun.converged_fraction, 0) << " % | " << fmt(res.sun_ms_median) << " | "
     << fmt(res.sun_ms_q95) << " |\n";
  md << "| image | " << res.image.n << " | " << fmt(res.image.median) << " | " << fmt(res.image.q25)
     << " | " << fmt(res.image.q75) << " | " << fmt(res.image.q95) << " | " << fmt(res.image.max)
     << " | " << fmt(100 * res.image.converged_fraction, 0) << " % | " << fmt(res.image_ms_median)
     << " | " << fmt(res.image_ms_q95) << " |\n\n";
  for (const auto& s : res.sweeps) {
    md << "## " << s.name << " (" << s.unit << ")\n\n";
    md << "| " << s.name
       << " | n | initial median | initial q95 | final median | final q25 | "
          "final q75 | final q95 | converged |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : s.points) {
      md << "| " << tick(p.x) << " | " << p.final.n << " | " << fmt(p.initial.median) << " | "
         << fmt(p.initial.q95) << " | " << fmt(p.final.median) << " | " << fmt(p.final.q25) << " | "
         << fmt(p.final.q75) << " | " << fmt(p.final.q95) << " | "
         << fmt(100 * p.final.converged_fraction, 0) << " % |\n";
    }
    md << "\n";
  }
  md << "## Intruders inside the flare window (sequential pass with verification)\n\n";
  md << "- frames run: " << res.sequential_frames << "; flares declared: " << res.declared_flares
     << ", of which on a true ghost: " << res.declared_on_ghosts << "\n";
  md << "- (frame, intruder) pairs with the intruder inside the window: "
     << res.intruder_in_window_frames
     << "; declared a flare or under the mask: " << res.intruder_declared_flare
     << " (declared a flare, no true ghost there: " << res.intruder_declared_off_ghost
     << "; under the mask of a flare on a true ghost: "
     << res.intruder_declared_flare - res.intruder_declared_off_ghost << ")\n";
  for (const auto& h : res.intruder_hits) md << "  - " << h << "\n";
  md << "\n";
  // The flare stage's targets (docs/flare.md).
  const auto attitude_ok = [&](const std::string& name) {
    for (const auto& s : res.sweeps) {
      if (s.name != name) continue;
      for (const auto& p : s.points) {
        if (std::abs(p.x) <= 4.0 + 1e-9 && (p.final.median > 1.0 || p.final.q95 > 3.0))
          return false;
      }
    }
    return true;
  };
  const double ratio = res.sun_ms_median > 0 ? res.image_ms_median / res.sun_ms_median : 0.0;
  md << "## Targets\n\n| target | measured | met |\n|---|---|---|\n";
  md << "| sun-based median <= 1 deg, q95 <= 3 deg (w = 120) | median " << fmt(res.sun.median)
     << ", q95 " << fmt(res.sun.q95) << " | "
     << (res.sun.median <= 1.0 && res.sun.q95 <= 3.0 ? "yes" : "no") << " |\n";
  md << "| image-based q95 <= 10 deg | " << fmt(res.image.q95) << " | "
     << (res.image.q95 <= 10.0 ? "yes" : "no") << " |\n";
  for (const char* a : {"roll", "pitch", "yaw"}) {
    md << "| refinement compensates " << a
       << " errors up to +-4 deg (final median <= 1, q95 <= 3) | see table | "
       << (attitude_ok(a) ? "yes" : "no") << " |\n";
  }
  md << "| image-based cost <= 5x sun-based (median ms) | " << fmt(ratio, 1) << "x | "
     << (ratio <= 5.0 ? "yes" : "no") << " |\n";
  md << "| no intruder inside the window declared a flare | " << res.intruder_declared_off_ghost
     << " of " << res.intruder_in_window_frames << " | "
     << (res.intruder_declared_off_ghost == 0 ? "yes" : "no") << " |\n";
  md << "| ... nor under the mask of a flare on a true ghost (masked, not declared) | "
     << res.intruder_declared_flare - res.intruder_declared_off_ghost << " of "
     << res.intruder_in_window_frames << " | " << (res.intruder_declared_flare == 0 ? "yes" : "no")
     << " |\n";
  res.markdown = md.str();

  nlohmann::json j;
  j["frames"] = res.frames;
  j["candidate_frames"] = res.candidates_frames;
  j["sun_hidden_frames"] = res.sun_hidden_frames;
  j["sun_observed"] = res.sun_observed;
  j["min_sun_visible"] = opt.min_sun_visible;
  j["sequences"] = res.sequences;
  j["sun"] = stats_json(res.sun);
  j["image"] = stats_json(res.image);
  j["sun_ms"] = {{"median", res.sun_ms_median}, {"q95", res.sun_ms_q95}};
  j["image_ms"] = {{"median", res.image_ms_median}, {"q95", res.image_ms_q95}};
  j["image_methods"] = {{"sun_in_frame", res.image_used_sun_blob}, {"image", res.image_sweep_only}};
  for (const auto& s : res.sweeps) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& p : s.points) {
      pts.push_back(
          {{"x", p.x}, {"initial", stats_json(p.initial)}, {"final", stats_json(p.final)}});
    }
    j["sweeps"][s.name] = {{"unit", s.unit}, {"points", pts}};
  }
  j["sequential"] = {{"frames", res.sequential_frames},
                     {"declared_flares", res.declared_flares},
                     {"declared_on_ghosts", res.declared_on_ghosts},
                     {"intruder_in_window", res.intruder_in_window_frames},
                     {"intruder_declared_flare", res.intruder_declared_flare},
                     {"intruder_declared_off_ghost", res.intruder_declared_off_ghost},
                     {"intruder_hits", res.intruder_hits}};
  res.json = j;

  // Files.
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  {
    std::ofstream f(opt.out_dir / "flare_eval.md");
    f << res.markdown;
    std::ofstream g(opt.out_dir / "flare_eval.json");
    g << j.dump(2) << '\n';
    if (!f || !g) return core::Error{opt.out_dir.string() + ": cannot write the report"};
  }
  const auto write_png = [&](const std::string& file, const cv::Mat& img) -> bool {
    return cv::imwrite((opt.out_dir / file).string(), img);
  };
  const std::map<std::string, std::pair<std::string, std::string>> fig = {
      {"width", {"fig8_width.png", "Fig. 8: error against the window width w"}},
      {"time", {"fig10_time.png", "Fig. 10: error against a time offset"}},
      {"date", {"fig10_date.png", "Fig. 10: error against a date offset"}},
      {"latitude", {"fig10_latitude.png", "Error against a latitude offset"}},
      {"longitude", {"fig10_longitude.png", "Error against a longitude offset"}},
      {"altitude", {"fig10_altitude.png", "Error against an altitude offset"}},
      {"roll", {"fig11_roll.png", "Fig. 11: error against a roll offset"}},
      {"pitch", {"fig11_pitch.png", "Fig. 11: error against a pitch offset"}},
      {"yaw", {"fig11_yaw.png", "Fig. 11: error against a yaw offset"}}};
  for (const auto& s : res.sweeps) {
    BoxPlotSpec spec;
    spec.title = fig.at(s.name).second + " (" + std::to_string(res.frames) + " frames)";
    spec.x_label = s.name + " [" + s.unit + "]";
    for (const auto& p : s.points) {
      spec.x_ticks.push_back(tick(p.x));
      spec.boxes.push_back(p.final);
      if (s.name != "width") spec.line.push_back(p.initial.median);
    }
    spec.y_max = s.name == "width" ? 10.0 : 8.0;
    spec.target = 1.0;
    spec.target_name = "1 deg (median target)";
    if (!write_png(fig.at(s.name).first, box_plot(spec))) {
      return core::Error{(opt.out_dir / fig.at(s.name).first).string() + ": cannot write"};
    }
  }
  {
    BoxPlotSpec spec;
    spec.title = "Fig. 9: sun-based vs image-based, w = 120 (median " + fmt(res.sun_ms_median) +
                 " vs " + fmt(res.image_ms_median) + " ms per frame)";
    spec.x_label = "method";
    spec.x_ticks = {"sun", "image"};
    spec.boxes = {res.sun, res.image};
    spec.y_max = 20.0;
    spec.box_name = "final error";
    spec.target = 10.0;
    spec.target_name = "10 deg (image q95 target)";
    if (!write_png("fig9_methods.png", box_plot(spec))) {
      return core::Error{(opt.out_dir / "fig9_methods.png").string() + ": cannot write"};
    }
  }
  return res;
}

}  // namespace aotrack::eval
