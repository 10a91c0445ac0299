#include "eval/track_evaluation.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "tracking/association.h"
#include "tracking/bearing.h"

namespace aotrack::eval {
namespace {

constexpr double kTtcScoredS = 30.0;  // a time to collision is scored inside this [s]

using tracking::TrackReport;

double iou_offset(double iou) { return (1.0 - iou) / (1.0 + iou); }

std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Truth of every intruder at one frame.
struct FrameTruth {
  std::vector<std::optional<RelativeTruth>> rel;  // by intruder index
  std::vector<double> size_rad;                   // angular size by intruder index
  std::vector<char> in_view;
};

}  // namespace

std::vector<std::string> EvalOptions::validate() const {
  std::vector<std::string> e;
  auto check = [&](const char* key, double v, double lo, double hi) {
    if (!std::isfinite(v) || v < lo || v > hi) {
      e.push_back(std::string(key) + " = " + std::to_string(v) + " outside [" + std::to_string(lo) +
                  ", " + std::to_string(hi) + "]");
    }
  };
  check("min_object_px", min_object_px, 0.0, 1000.0);
  check("match_iou", match_iou, 1e-6, 1.0);
  check("false_positive_iou", false_positive_iou, 0.0, match_iou);
  check("explained_fraction", explained_fraction, 0.0, 1.0);
  check("flare_margin_px", flare_margin_px, 0.0, 1000.0);
  check("aot_range_m", aot_range_m, 1.0, 1e6);
  check("encounter_max_gap_frames", encounter_max_gap_frames, 0, 1000);
  check("encounter_min_frames", encounter_min_frames, 1, 100000);
  check("encounter_max_min_range_m", encounter_max_min_range_m, 0.0, 1e6);
  check("edr_window_frames", edr_window_frames, 1, 100000);
  check("edr_window_fraction", edr_window_fraction, 0.0, 1.0);
  check("edr_min_range_m", edr_min_range_m, 0.0, 1e6);
  return e;
}

double EvalOptions::match_radius(double size_rad) const { return size_rad * iou_offset(match_iou); }
double EvalOptions::false_positive_radius(double size_rad) const {
  return size_rad * iou_offset(false_positive_iou);
}

TrackEvaluation evaluate_tracks(const SequenceTruth& truth, const std::vector<TrackReport>& tracks,
                                const EvalOptions& opt) {
  TrackEvaluation ev;
  ev.sequence = truth.name();
  ev.frames = static_cast<int>(truth.frames().size());
  ev.duration_s = truth.duration_s();
  const auto& ids = truth.intruder_ids();
  const std::size_t ni = ids.size();

  std::map<std::int64_t, std::vector<const TrackReport*>> by_frame;
  std::map<std::int64_t, std::string> final_reason;
  for (const TrackReport& r : tracks) {
    by_frame[r.frame_index].push_back(&r);
    final_reason[r.id] = std::string(tracking::reject_name(r.rejection.reason));
  }
  ev.track_ids = static_cast<int>(final_reason.size());
  for (const auto& [id, reason] : final_reason) {
    if (reason != "none") ++ev.rejections[reason];
  }
  if (!truth.has_visibility()) {
    ev.notes.push_back("no truth/visibility.csv: AFDR, EDR and CLEAR-MOT not evaluated");
  }
  if (!truth.has_flare_truth()) {
    ev.notes.push_back("no truth/flare_ghosts.csv: false tracks are not attributed to flares");
  }

  // Per track id: the evidence over its valid frames.
  struct TrackStats {
    int valid = 0, matched = 0, flare = 0, fp_frames = 0;
    std::int64_t first = 0, last = 0;
    std::string camera;
    std::string rejection;
  };
  std::map<std::int64_t, TrackStats> stats;
  ev.intruders.resize(ni);
  std::vector<std::vector<double>> errors(ni);
  std::vector<std::vector<double>> range_err(ni), ttc_err(ni);  // relative errors
  std::vector<int> range_in(ni, 0), ttc_in(ni, 0);              // within two sigma
  for (std::size_t i = 0; i < ni; ++i) {
    ev.intruders[i].id = ids[i];
    ev.intruders[i].cpa = truth.cpa(ids[i]);
  }
  // Matches per intruder per frame position: the matched valid track ids (for EDR).
  std::vector<std::vector<std::vector<std::int64_t>>> matched_ids(
      ni, std::vector<std::vector<std::int64_t>>(truth.frames().size()));
  std::vector<FrameTruth> frame_truth(truth.frames().size());
  // The first matching frame of every (intruder, track id).
  std::vector<std::map<std::int64_t, FirstTrack>> first_match(ni);
  // CLEAR-MOT state.
  std::vector<std::optional<std::int64_t>> last_match(ni);
  double motp_sum = 0.0;

  for (std::size_t fi = 0; fi < truth.frames().size(); ++fi) {
    const EvalFrame& f = truth.frames()[fi];
    FrameTruth& ft = frame_truth[fi];
    ft.rel.resize(ni);
    ft.size_rad.assign(ni, 0.0);
    ft.in_view.assign(ni, 0);
    for (std::size_t i = 0; i < ni; ++i) {
      ft.rel[i] = truth.relative(ids[i], f.utc_ns);
      if (!ft.rel[i]) continue;
      const double min_size = opt.min_object_px * truth.ifov_rad("");
      ft.size_rad[i] = std::max(ft.rel[i]->wingspan_m / ft.rel[i]->range_m, min_size);
      ft.in_view[i] = truth.has_visibility() ? truth.in_view(f.frame_index, ids[i]) : 1;
      if (ft.in_view[i] && truth.has_visibility()) {
        IntruderResult& ir = ev.intruders[i];
        ++ir.frames_in_view;
        ir.max_range_in_view_m = std::max(ir.max_range_in_view_m.value_or(0.0), ft.rel[i]->range_m);
      }
    }
    std::vector<const TrackReport*> valid;
    if (const auto it = by_frame.find(f.frame_index); it != by_frame.end()) {
      for (const TrackReport* r : it->second) {
        if (r->valid) valid.push_back(r);
      }
    }
    // Angles between every valid track and every intruder.
    const std::size_t nh = valid.size();
    std::vector<double> angle(nh * ni, std::numeric_limits<double>::infinity());
    for (std::size_t h = 0; h < nh; ++h) {
      const TrackReport& r = *valid[h];
      TrackStats& s = stats[r.id];
      if (s.valid == 0) {
        s.first = f.frame_index;
        s.camera = r.camera_id;
      }
      ++s.valid;
      s.last = f.frame_index;
      bool matched = false, fp = true;
      for (std::size_t i = 0; i < ni; ++i) {
        if (!ft.rel[i]) continue;
        const double a = tracking::angle_between(r.bearing_ned, ft.rel[i]->bearing_ned);
        angle[h * ni + i] = a;
        if (a <= opt.match_radius(ft.size_rad[i])) {
          matched = true;
          matched_ids[i][fi].push_back(r.id);
          IntruderResult& ir = ev.intruders[i];
          ++ir.frames_matched;
          errors[i].push_back(a * 1e3);
          ++ir.matched_by[r.id];
          if (r.range) {
            const double range_truth = ft.rel[i]->range_m;
            range_err[i].push_back(std::abs(r.range->range_m - range_truth) / range_truth);
            range_in[i] += std::abs(r.range->range_m - range_truth) <= 2.0 * r.range->range_sigma_m;
            const double ttc = static_cast<double>(ir.cpa.utc_ns - f.utc_ns) * 1e-9;
            if (r.range->ttc_s && ttc > 0 && ttc <= kTtcScoredS) {
              ttc_err[i].push_back(std::abs(*r.range->ttc_s - ttc) / ttc);
              ttc_in[i] += std::abs(*r.range->ttc_s - ttc) <= 2.0 * *r.range->ttc_sigma_s;
            }
          }
          FirstTrack ftk;
          ftk.frame_index = f.frame_index;
          ftk.utc_ns = f.utc_ns;
          ftk.track_id = r.id;
          ftk.distance_m = ft.rel[i]->range_m;
          ftk.ttc_s = static_cast<double>(ir.cpa.utc_ns - f.utc_ns) * 1e-9;
          ftk.error_mrad = a * 1e3;
          first_match[i].try_emplace(r.id, ftk);
        }
        if (a <= opt.false_positive_radius(ft.size_rad[i])) fp = false;
      }
      s.matched += matched;
      s.fp_frames += fp;
      if (r.pixel) {
        for (const auto* g : truth.ghosts(f.frame_index, r.camera_id)) {
          if ((*r.pixel - g->centre_px).norm() <= g->radius_px + opt.flare_margin_px) {
            ++s.flare;
            break;
          }
        }
      }
    }

    // AFDR pairs.
    for (std::size_t i = 0; i < ni && truth.has_visibility(); ++i) {
      if (!ft.rel[i] || !ft.in_view[i] || ft.rel[i]->range_m > opt.aot_range_m) continue;
      ++ev.aot.afdr_pairs;
      if (!matched_ids[i][fi].empty()) ++ev.aot.afdr_detected;
    }

    // CLEAR-MOT: keep last frame's correspondences that still hold, then assign the rest.
    if (truth.has_visibility()) {
      std::vector<int> gt;
      for (std::size_t i = 0; i < ni; ++i) {
        if (ft.rel[i] && ft.in_view[i]) gt.push_back(static_cast<int>(i));
      }
      ev.mot.ground_truth += static_cast<int>(gt.size());
      std::vector<char> hyp_used(nh, 0), gt_done(ni, 0);
      int matches = 0;
      for (int i : gt) {
        if (!last_match[i]) continue;
        for (std::size_t h = 0; h < nh; ++h) {
          if (!hyp_used[h] && valid[h]->id == *last_match[i] &&
              angle[h * ni + i] <= opt.match_radius(ft.size_rad[i])) {
            hyp_used[h] = 1;
            gt_done[i] = 1;
            ++matches;
            motp_sum += angle[h * ni + i];
          }
        }
      }
      std::vector<int> rows, cols;
      for (int i : gt) {
        if (!gt_done[i]) rows.push_back(i);
      }
      for (std::size_t h = 0; h < nh; ++h) {
        if (!hyp_used[h]) cols.push_back(static_cast<int>(h));
      }
      std::vector<tracking::GateEntry> gates;
      for (int i : rows) {
        for (int h : cols) {
          const double a = angle[static_cast<std::size_t>(h) * ni + static_cast<std::size_t>(i)];
          const double r = opt.match_radius(ft.size_rad[i]);
          gates.push_back({a <= r, a / r});
        }
      }
      const auto asg = tracking::global_nearest_neighbour(gates, static_cast<int>(rows.size()),
                                                          static_cast<int>(cols.size()), 2.0);
      for (std::size_t k = 0; k < rows.size(); ++k) {
        const int c = asg.measurement_of_track[k];
        if (c < 0) continue;
        const int i = rows[k];
        const std::size_t h = static_cast<std::size_t>(cols[static_cast<std::size_t>(c)]);
        hyp_used[h] = 1;
        gt_done[i] = 1;
        ++matches;
        motp_sum += angle[h * ni + static_cast<std::size_t>(i)];
        if (last_match[i] && *last_match[i] != valid[h]->id) ++ev.mot.id_switches;
        last_match[i] = valid[h]->id;
      }
      ev.mot.matches += matches;
      ev.mot.misses += static_cast<int>(gt.size()) - matches;
      for (std::size_t h = 0; h < nh; ++h) ev.mot.false_positives += !hyp_used[h];
    }
  }

  // The first valid track of an intruder is the earliest match by a track that is on it: one
  // matching it in at least explained_fraction of its own valid frames (a track that only
  // passes by, or wanders through clutter, does not count).
  for (std::size_t i = 0; i < ni; ++i) {
    IntruderResult& ir = ev.intruders[i];
    ir.median_error_mrad = median(errors[i]);
    auto score = [](const std::vector<double>& err, int in) {
      EstimateScore e;
      e.frames = static_cast<int>(err.size());
      e.median_rel_error = median(err);
      if (e.frames > 0) e.within_two_sigma = static_cast<double>(in) / e.frames;
      return e;
    };
    ir.range = score(range_err[i], range_in[i]);
    ir.ttc = score(ttc_err[i], ttc_in[i]);
    for (const auto& [id, ftk] : first_match[i]) {
      const int valid = stats[id].valid;
      if (ir.matched_by[id] < opt.explained_fraction * valid) continue;
      if (!ir.first || ftk.frame_index < ir.first->frame_index) ir.first = ftk;
    }
  }

  // False tracks.
  for (const auto& [id, s] : stats) {
    ++ev.valid_track_ids;
    if (s.fp_frames > 0) ++ev.aot.false_positive_tracks;
    if (s.matched >= opt.explained_fraction * s.valid) continue;
    FalseTrack t;
    t.id = id;
    t.first_valid_frame = s.first;
    t.last_valid_frame = s.last;
    t.valid_frames = s.valid;
    t.matched_frames = s.matched;
    t.cause = 2 * s.flare >= s.valid ? "flare" : "other";
    t.camera = s.camera;
    t.later_rejection = final_reason[id] == "none" ? "" : final_reason[id];
    ev.flare_false_tracks += t.cause == "flare";
    ev.false_tracks.push_back(t);
  }

  // AOT.
  ev.aot.flight_hours = ev.duration_s / 3600.0;
  ev.aot.hfar = ev.aot.flight_hours > 0 ? ev.aot.false_positive_tracks / ev.aot.flight_hours : 0.0;
  if (ev.aot.afdr_pairs > 0) {
    ev.aot.afdr = static_cast<double>(ev.aot.afdr_detected) / ev.aot.afdr_pairs;
  }
  if (truth.has_visibility()) {
    const auto& frames = truth.frames();
    for (std::size_t i = 0; i < ni; ++i) {
      // Frame positions within range and in view, split at gaps.
      std::vector<std::vector<std::size_t>> encounters;
      std::optional<std::int64_t> last_index;
      for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const FrameTruth& ft = frame_truth[fi];
        if (!ft.rel[i] || !ft.in_view[i] || ft.rel[i]->range_m > opt.aot_range_m) continue;
        if (!last_index ||
            frames[fi].frame_index - *last_index > opt.encounter_max_gap_frames + 1) {
          encounters.emplace_back();
        }
        encounters.back().push_back(fi);
        last_index = frames[fi].frame_index;
      }
      for (const auto& e : encounters) {
        AotEncounter enc;
        enc.intruder = ids[i];
        enc.first_frame = frames[e.front()].frame_index;
        enc.last_frame = frames[e.back()].frame_index;
        enc.frames = static_cast<int>(e.size());
        enc.min_range_m = std::numeric_limits<double>::infinity();
        for (std::size_t fi : e)
          enc.min_range_m = std::min(enc.min_range_m, frame_truth[fi].rel[i]->range_m);
        enc.valid = enc.frames >= opt.encounter_min_frames &&
                    enc.min_range_m <= opt.encounter_max_min_range_m;
        // Earliest moment some window of edr_window_frames has one id matched in enough of it.
        const int need =
            static_cast<int>(std::ceil(opt.edr_window_fraction * opt.edr_window_frames));
        std::optional<std::size_t> best;  // position in e
        for (std::size_t s = 0; s < e.size(); ++s) {
          std::map<std::int64_t, int> count;
          for (std::size_t k = s;
               k < e.size() && k < s + static_cast<std::size_t>(opt.edr_window_frames); ++k) {
            bool hit = false;
            for (std::int64_t id : matched_ids[i][e[k]]) {
              if (++count[id] >= need) hit = true;
            }
            if (hit) {
              if (!best || k < *best) best = k;
              break;
            }
          }
          if (best && *best <= s) break;
        }
        if (best) {
          enc.detection_frame = frames[e[*best]].frame_index;
          enc.detection_range_m = frame_truth[e[*best]].rel[i]->range_m;
          enc.detected = *enc.detection_range_m >= opt.edr_min_range_m ||
                         static_cast<int>(*best) < opt.edr_window_frames;
        }
        if (enc.valid) {
          ++ev.aot.valid_encounters;
          ev.aot.detected_encounters += enc.detected;
        }
        ev.aot.encounters.push_back(enc);
      }
    }
    if (ev.aot.valid_encounters > 0) {
      ev.aot.edr = static_cast<double>(ev.aot.detected_encounters) / ev.aot.valid_encounters;
    }
    if (ev.mot.ground_truth > 0) {
      ev.mot.mota =
          1.0 - static_cast<double>(ev.mot.misses + ev.mot.false_positives + ev.mot.id_switches) /
                    ev.mot.ground_truth;
    }
    if (ev.mot.matches > 0) ev.mot.motp_mrad = motp_sum / ev.mot.matches * 1e3;
  }
  return ev;
}

}  // namespace aotrack::eval
