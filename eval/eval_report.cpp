#include "eval/eval_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/time.h"

namespace aotrack::eval {
namespace {

using nlohmann::json;

template <class T>
json opt(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string opt_fmt(const char* f, const std::optional<double>& v) {
  return v ? fmt(f, *v) : std::string("–");
}

std::optional<double> percent(const std::optional<double>& v) {
  return v ? std::optional<double>(100.0 * *v) : std::nullopt;
}

}  // namespace

json evaluation_to_json(const TrackEvaluation& ev, const EvalOptions& o) {
  json j;
  j["sequence"] = ev.sequence;
  j["frames"] = ev.frames;
  j["duration_s"] = ev.duration_s;
  j["track_ids"] = ev.track_ids;
  j["valid_track_ids"] = ev.valid_track_ids;
  j["rejections"] = ev.rejections;
  j["matching"] = {
      {"object_size", "max(wingspan / range, min_object_px * ifov) [rad]"},
      {"min_object_px", o.min_object_px},
      {"match_iou", o.match_iou},
      {"match_radius_of_size", o.match_radius(1.0)},
      {"false_positive_iou", o.false_positive_iou},
      {"false_positive_radius_of_size", o.false_positive_radius(1.0)},
      {"explained_fraction", o.explained_fraction},
  };
  json intruders = json::array();
  for (const auto& i : ev.intruders) {
    json r;
    r["id"] = i.id;
    if (i.first) {
      r["first_valid_track"] = {
          {"frame", i.first->frame_index}, {"utc", core::format_utc(i.first->utc_ns)},
          {"track_id", i.first->track_id}, {"distance_m", i.first->distance_m},
          {"ttc_s", i.first->ttc_s},       {"error_mrad", i.first->error_mrad}};
    } else {
      r["first_valid_track"] = nullptr;
    }
    r["cpa"] = {{"utc", core::format_utc(i.cpa.utc_ns)},
                {"range_m", i.cpa.range_m},
                {"inside_recording", i.cpa.inside}};
    r["frames_in_view"] = i.frames_in_view;
    r["frames_matched"] = i.frames_matched;
    r["max_range_in_view_m"] = opt(i.max_range_in_view_m);
    r["median_error_mrad"] = opt(i.median_error_mrad);
    auto score = [&](const EstimateScore& e) {
      return json{{"frames", e.frames},
                  {"median_rel_error", opt(e.median_rel_error)},
                  {"within_two_sigma", opt(e.within_two_sigma)}};
    };
    r["range_estimate"] = score(i.range);
    r["ttc_estimate"] = score(i.ttc);  // truth: time to closest approach, inside 30 s
    std::vector<std::pair<int, std::int64_t>> by;
    for (const auto& [id, n] : i.matched_by) by.emplace_back(n, id);
    std::sort(by.rbegin(), by.rend());
    json mb = json::array();
    for (std::size_t k = 0; k < by.size() && k < 10; ++k) {
      mb.push_back({{"track_id", by[k].second}, {"frames", by[k].first}});
    }
    r["matched_by"] = mb;  // the ten tracks that matched it most
    intruders.push_back(r);
  }
  j["intruders"] = intruders;
  json ft = json::array();
  for (const auto& t : ev.false_tracks) {
    ft.push_back(
        {{"id", t.id},
         {"first_valid_frame", t.first_valid_frame},
         {"last_valid_frame", t.last_valid_frame},
         {"valid_frames", t.valid_frames},
         {"matched_frames", t.matched_frames},
         {"cause", t.cause},
         {"camera", t.camera},
         {"later_rejection", t.later_rejection.empty() ? json(nullptr) : json(t.later_rejection)}});
  }
  j["false_tracks"] = {{"count", ev.false_tracks.size()},
                       {"flare", ev.flare_false_tracks},
                       {"other", static_cast<int>(ev.false_tracks.size()) - ev.flare_false_tracks},
                       {"tracks", ft}};
  json enc = json::array();
  for (const auto& e : ev.aot.encounters) {
    enc.push_back({{"intruder", e.intruder},
                   {"first_frame", e.first_frame},
                   {"last_frame", e.last_frame},
                   {"frames", e.frames},
                   {"min_range_m", e.min_range_m},
                   {"valid", e.valid},
                   {"detected", e.detected},
                   {"detection_frame", opt(e.detection_frame)},
                   {"detection_range_m", opt(e.detection_range_m)}});
  }
  j["aot"] = {{"afdr", opt(ev.aot.afdr)},
              {"afdr_pairs", ev.aot.afdr_pairs},
              {"afdr_detected", ev.aot.afdr_detected},
              {"hfar_per_hour", ev.aot.hfar},
              {"false_positive_tracks", ev.aot.false_positive_tracks},
              {"flight_hours", ev.aot.flight_hours},
              {"edr", opt(ev.aot.edr)},
              {"valid_encounters", ev.aot.valid_encounters},
              {"detected_encounters", ev.aot.detected_encounters},
              {"encounters", enc}};
  j["clear_mot"] = {{"mota", opt(ev.mot.mota)},
                    {"motp_mrad", opt(ev.mot.motp_mrad)},
                    {"ground_truth", ev.mot.ground_truth},
                    {"matches", ev.mot.matches},
                    {"false_positives", ev.mot.false_positives},
                    {"misses", ev.mot.misses},
                    {"id_switches", ev.mot.id_switches}};
  j["notes"] = ev.notes;
  return j;
}

std::string evaluation_to_markdown(const TrackEvaluation& ev) {
  std::ostringstream s;
  s << "### " << ev.sequence << "\n\n";
  s << "| intruder | first valid track: distance | TTC | frame | track | CPA range | frames in "
       "view "
       "| frames tracked |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& i : ev.intruders) {
    s << "| " << i.id << " | ";
    if (i.first) {
      s << fmt("%.0f m", i.first->distance_m) << " | " << fmt("%.1f s", i.first->ttc_s) << " | "
        << i.first->frame_index << " | " << i.first->track_id;
    } else {
      s << "not tracked | – | – | –";
    }
    s << " | " << fmt("%.0f m", i.cpa.range_m) << (i.cpa.inside ? "" : " (edge)") << " | "
      << i.frames_in_view << " | " << i.frames_matched << " |\n";
  }
  s << "\n| intruder | range: frames | median error | within 2σ | TTC (≤ 30 s): frames | median "
       "error | within 2σ |\n|---|---|---|---|---|---|---|\n";
  for (const auto& i : ev.intruders) {
    s << "| " << i.id << " | " << i.range.frames << " | "
      << opt_fmt("%.0f %%", percent(i.range.median_rel_error)) << " | "
      << opt_fmt("%.2f", i.range.within_two_sigma) << " | " << i.ttc.frames << " | "
      << opt_fmt("%.0f %%", percent(i.ttc.median_rel_error)) << " | "
      << opt_fmt("%.2f", i.ttc.within_two_sigma) << " |\n";
  }
  s << "\n| false tracks | of which flares | AFDR | HFAR [/h] | EDR | MOTA | MOTP [mrad] | ID "
       "switches |\n|---|---|---|---|---|---|---|---|\n";
  s << "| " << ev.false_tracks.size() << " | " << ev.flare_false_tracks << " | "
    << opt_fmt("%.3f", ev.aot.afdr) << " | " << fmt("%.1f", ev.aot.hfar) << " | "
    << opt_fmt("%.2f", ev.aot.edr) << " (" << ev.aot.detected_encounters << "/"
    << ev.aot.valid_encounters << ") | " << opt_fmt("%.3f", ev.mot.mota) << " | "
    << opt_fmt("%.2f", ev.mot.motp_mrad) << " | " << ev.mot.id_switches << " |\n";
  if (!ev.rejections.empty()) {
    s << "\nRejected track ids by reason:";
    for (const auto& [r, n] : ev.rejections) s << " " << r << " " << n << ";";
    s << "\n";
  }
  for (const auto& n : ev.notes) s << "\nNote: " << n << "\n";
  return s.str();
}

}  // namespace aotrack::eval
