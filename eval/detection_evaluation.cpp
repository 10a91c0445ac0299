#include "eval/detection_evaluation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "eval/sequence_truth.h"
#include "pipeline/frame_chain.h"
#include "sequence/sequence_loader.h"

namespace aotrack::eval {

std::vector<std::string> DetectionEvalOptions::validate() const {
  std::vector<std::string> e;
  if (range_edges_m.size() < 2) e.emplace_back("range_edges_m: at least two edges");
  for (std::size_t i = 1; i < range_edges_m.size(); ++i) {
    if (!(range_edges_m[i] > range_edges_m[i - 1])) {
      e.emplace_back("range_edges_m: must increase");
      break;
    }
  }
  if (!(match_px >= 0.0 && match_px <= 100.0)) e.emplace_back("match_px: must be in [0, 100]");
  return e;
}

namespace {

bool near(const core::Detection& d, const Eigen::Vector2d& p, double radius) {
  return (d.centroid_px - p).norm() <= radius;
}

// Scores one camera frame's detections against its truth rows and ghosts.
void score_camera_frame(const std::vector<core::Detection>& morph,
                        const std::vector<core::Detection>& diff,
                        const std::vector<const sequence::VisibilityTruthRow*>& truth,
                        const std::vector<const sequence::FlareGhostTruthRow*>& ghosts,
                        const DetectionEvalOptions& opt, DetectionEvalReport& rep) {
  std::vector<const sequence::VisibilityTruthRow*> visible;
  for (const auto* v : truth) {
    if (v->in_view && !v->occluded.value_or(false)) visible.push_back(v);
  }
  auto match_radius = [&](const sequence::VisibilityTruthRow& v) {
    return opt.match_px + 0.5 * v.wingspan_px.value_or(0.0);
  };
  auto matches_any = [&](const core::Detection& d) {
    return std::any_of(visible.begin(), visible.end(),
                       [&](const auto* v) { return near(d, v->pixel, match_radius(*v)); });
  };
  for (const auto* v : visible) {
    const auto& edges = opt.range_edges_m;
    const auto it = std::upper_bound(edges.begin(), edges.end(), v->range_m);
    if (it == edges.begin() || it == edges.end()) continue;  // outside the binned ranges
    RangeBinCounts& bin = rep.bins[static_cast<std::size_t>(it - edges.begin() - 1)];
    const double r = match_radius(*v);
    const bool m = std::any_of(morph.begin(), morph.end(),
                               [&](const auto& d) { return near(d, v->pixel, r); });
    const bool f =
        std::any_of(diff.begin(), diff.end(), [&](const auto& d) { return near(d, v->pixel, r); });
    ++bin.visible;
    bin.morph += m ? 1 : 0;
    bin.diff += f ? 1 : 0;
    bin.either += (m || f) ? 1 : 0;
  }
  auto count_false = [&](const std::vector<core::Detection>& dets, FalseDetections& out) {
    for (const auto& d : dets) {
      if (matches_any(d)) continue;
      ++out.total;
      const bool on_flare = std::any_of(ghosts.begin(), ghosts.end(), [&](const auto* g) {
        return near(d, g->centre_px, g->radius_px + opt.match_px);
      });
      out.on_flare += on_flare ? 1 : 0;
    }
  };
  count_false(morph, rep.false_morph);
  count_false(diff, rep.false_diff);
  rep.ghosts_in_view += static_cast<std::int64_t>(ghosts.size());
}

}  // namespace

core::Result<DetectionEvalReport> evaluate_detections(const std::filesystem::path& dir,
                                                      const DetectionEvalOptions& opt,
                                                      const pipeline::PipelineProgress& progress) {
  if (const auto e = opt.validate(); !e.empty())
    return core::Error{"detection evaluation: " + e[0]};
  auto truth = SequenceTruth::load(dir);
  if (!truth) return truth.error();
  if (!truth->has_visibility()) {
    return core::Error{(dir / "truth").string() +
                       ": no visibility truth (visibility.csv): cannot score detections"};
  }
  auto seq = sequence::load_sequence(dir);
  if (!seq) return seq.error();
  auto chain_r = pipeline::FrameChain::create(*seq, opt.pipeline);
  if (!chain_r) return chain_r.error();
  pipeline::FrameChain& chain = **chain_r;
  const core::MetaFeed feed = seq->make_meta_feed();

  DetectionEvalReport rep;
  rep.sequence = seq->description.name;
  rep.lens_flare_filter = opt.pipeline.lens_flare_filter;
  rep.differencing = opt.pipeline.differencing;
  for (std::size_t i = 0; i + 1 < opt.range_edges_m.size(); ++i) {
    rep.bins.push_back({opt.range_edges_m[i], opt.range_edges_m[i + 1]});
  }
  const std::size_t total = chain.size();  // honours pipeline::PipelineOptions::max_frames
  for (std::size_t row = 0; row < total; ++row) {
    pipeline::FrameSet set = chain.make_set(row);
    if (auto s = chain.run_detection(set, feed.at(set.utc_ns)); !s) return s.error();
    for (std::size_t c = 0; c < set.cameras.size(); ++c) {
      const pipeline::CameraFrame& cf = set.cameras[c];
      if (!cf.present) continue;
      const std::string& cam = seq->description.cameras[c].id;
      ++rep.camera_frames;
      score_camera_frame(cf.morph, cf.diff, truth->visibility(set.frame_index, cam),
                         truth->ghosts(set.frame_index, cam), opt, rep);
    }
    if (progress) progress(static_cast<std::int64_t>(row + 1), static_cast<std::int64_t>(total));
  }
  rep.terrain = chain.terrain_description();
  return rep;
}

nlohmann::json detection_report_json(const DetectionEvalReport& r) {
  nlohmann::json bins = nlohmann::json::array();
  for (const auto& b : r.bins) {
    bins.push_back({{"range_lo_m", b.lo_m},
                    {"range_hi_m", b.hi_m},
                    {"visible", b.visible},
                    {"morphological", b.morph},
                    {"differencing", b.diff},
                    {"either", b.either}});
  }
  const double n = static_cast<double>(std::max<std::int64_t>(1, r.camera_frames));
  auto fj = [&](const FalseDetections& f) {
    return nlohmann::json{{"total", f.total},
                          {"on_flare", f.on_flare},
                          {"per_frame", static_cast<double>(f.total) / n}};
  };
  return {{"sequence", r.sequence},
          {"lens_flare_filter", r.lens_flare_filter},
          {"differencing", r.differencing},
          {"camera_frames", r.camera_frames},
          {"ghosts_in_view", r.ghosts_in_view},
          {"terrain", r.terrain},
          {"range_bins", bins},
          {"false_detections",
           {{"morphological", fj(r.false_morph)}, {"differencing", fj(r.false_diff)}}}};
}

namespace {

std::string rate(std::int64_t hit, std::int64_t of) {
  if (of == 0) return "–";
  std::ostringstream s;
  s << std::fixed << std::setprecision(0)
    << 100.0 * static_cast<double>(hit) / static_cast<double>(of) << " %";
  return s.str();
}

std::string per_frame(std::int64_t n, std::int64_t frames) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2)
    << static_cast<double>(n) / static_cast<double>(std::max<std::int64_t>(1, frames));
  return s.str();
}

std::string run_label(const DetectionEvalReport& r) {
  return std::string("LFF ") + (r.lens_flare_filter ? "on" : "off");
}

}  // namespace

std::string detection_report_markdown(const std::vector<DetectionEvalReport>& runs) {
  std::ostringstream md;
  if (runs.empty()) return "";
  md << "Detections in `" << runs.front().sequence << "` (" << runs.front().camera_frames
     << " camera frames; sky region: " << runs.front().terrain << ")\n\n";
  md << "| range [m] | visible |";
  for (const auto& r : runs) {
    md << " morph (" << run_label(r) << ") | diff (" << run_label(r) << ") | either ("
       << run_label(r) << ") |";
  }
  md << "\n|---|---|";
  for (std::size_t i = 0; i < runs.size(); ++i) md << "---|---|---|";
  md << '\n';
  for (std::size_t b = 0; b < runs.front().bins.size(); ++b) {
    const auto& bin = runs.front().bins[b];
    if (bin.visible == 0) continue;
    md << "| " << bin.lo_m << "–" << bin.hi_m << " | " << bin.visible << " |";
    for (const auto& r : runs) {
      const auto& x = r.bins[b];
      md << ' ' << rate(x.morph, x.visible) << " | " << rate(x.diff, x.visible) << " | "
         << rate(x.either, x.visible) << " |";
    }
    md << '\n';
  }
  md << "\n| false detections per frame | morph | of which on a flare | diff | of which on a flare "
        "|\n"
        "|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    md << "| " << run_label(r) << " | " << per_frame(r.false_morph.total, r.camera_frames) << " | "
       << per_frame(r.false_morph.on_flare, r.camera_frames) << " | "
       << per_frame(r.false_diff.total, r.camera_frames) << " | "
       << per_frame(r.false_diff.on_flare, r.camera_frames) << " |\n";
  }
  return md.str();
}

}  // namespace aotrack::eval
