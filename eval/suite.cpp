#include "eval/suite.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "eval/eval_report.h"
#include "eval/paper_table1.h"
#include "eval/sequence_truth.h"
#include "eval/suite_plots.h"
#include "sim/scenario_yaml.h"
#include "sim/simulation.h"
#include "tracking/track_json.h"

namespace aotrack::eval {
namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::optional<std::string> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

bool write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  out.close();
  return static_cast<bool>(out);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
std::string opt_fmt(const char* f, const std::optional<double>& v, const char* none = "–") {
  return v ? fmt(f, *v) : std::string(none);
}

const char* geometry_name(sim::Intruder::Geometry g) {
  switch (g) {
    case sim::Intruder::Geometry::kHeadOn:
      return "Head-on";
    case sim::Intruder::Geometry::kCrossing:
      return "Crossing";
    case sim::Intruder::Geometry::kOvertaking:
      return "Overtaking";
    case sim::Intruder::Geometry::kBearing:
      return "Bearing";
  }
  return "?";
}

std::string background_of(const std::string& stem) {
  if (stem.find("terrain") != std::string::npos) return "Terrain";
  if (stem.find("sky") != std::string::npos) return "Sky";
  return "–";
}

// Simulates into dir unless a sequence made from the same scenario text and size is there.
core::Result<bool> simulate_cached(const sim::Scenario& scenario, const std::string& text,
                                   const SuiteOptions& opt, const fs::path& dir) {
  // The first line names the simulator's output revision; a sequence cached by an older one is
  // simulated again (v2: sequence.yaml carries flat_ground_height_m).
  const std::string key = "aotrack-sim-cache v2\nscenario " + std::to_string(fnv1a(text)) +
                          "\nsize " + (opt.size.empty() ? "scenario" : opt.size) + "\n";
  const fs::path key_file = dir / ".aotrack-sim-key";
  if (fs::exists(dir / "sequence.yaml") && read_file(key_file) == key) return true;
  sim::SimOptions so;
  so.overwrite = true;
  if (!opt.size.empty()) {
    std::smatch m;
    static const std::regex re(R"((\d+)x(\d+))");
    if (!std::regex_match(opt.size, m, re)) {
      return core::Error{"size '" + opt.size + "' is not WxH (e.g. 1648x1236)"};
    }
    so.width = std::stoi(m[1]);
    so.height = std::stoi(m[2]);
  }
  std::error_code ec;
  fs::remove(key_file, ec);
  fs::create_directories(dir, ec);
  const auto t0 = std::chrono::steady_clock::now();
  sim::SimProgress progress;
  if (!opt.quiet) {
    progress = [&](std::int64_t done, std::int64_t total) {
      if (done % 25 == 0 || done == total) {
        std::fprintf(stderr, "\r  simulating %s: %lld/%lld frames", scenario.name.c_str(),
                     static_cast<long long>(done), static_cast<long long>(total));
        if (done == total) std::fprintf(stderr, "\n");
      }
    };
  }
  auto r = sim::run_simulation(scenario, dir, so, progress);
  if (!r) return r.error();
  if (!opt.quiet) {
    std::fprintf(stderr, "  simulated in %.0f s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (!write_file(key_file, key)) return core::Error{key_file.string() + ": cannot write"};
  return false;
}

RunFigures run_one(const fs::path& seq, const SequenceTruth& truth, bool lff,
                   const SuiteOptions& opt, const fs::path& run_dir) {
  RunFigures f;
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  pipeline::PipelineOptions po = opt.pipeline;
  po.lens_flare_filter = lff;
  const fs::path tracks = run_dir / "tracks.jsonl";
  const auto t0 = std::chrono::steady_clock::now();
  pipeline::PipelineProgress progress;
  if (!opt.quiet) {
    progress = [&](std::int64_t done, std::int64_t total) {
      if (done % 25 == 0 || done == total) {
        std::fprintf(stderr, "\r  pipeline (LFF %s): %lld/%lld frames", lff ? "on" : "off",
                     static_cast<long long>(done), static_cast<long long>(total));
        if (done == total) std::fprintf(stderr, "\n");
      }
    };
  }
  auto st = pipeline::run_pipeline(seq, po, tracks, progress);
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!st) {
    f.error = st.error().message;
    return f;
  }
  f.ms_per_frame = st->frames ? 1e3 * f.seconds / static_cast<double>(st->frames) : 0.0;
  auto reports = tracking::read_tracks_jsonl(tracks);
  if (!reports) {
    f.error = reports.error().message;
    return f;
  }
  const TrackEvaluation ev = evaluate_tracks(truth, *reports, opt.evaluation);
  auto j = evaluation_to_json(ev, opt.evaluation);
  j["pipeline"] = {{"lens_flare_filter", lff},
                   {"frames", st->frames},
                   {"cameras", st->cameras},
                   {"terrain", st->terrain},
                   {"morph_detections", st->morph_detections},
                   {"diff_detections", st->diff_detections},
                   {"measurements", st->measurements},
                   {"masked_measurements", st->masked_measurements},
                   {"frames_with_flares", st->frames_with_flares},
                   {"frames_without_meta", st->frames_without_meta},
                   {"frames_image_sky", st->frames_image_sky},
                   {"frames_image_attitude", st->frames_image_attitude},
                   {"frames_attitude_aided", st->frames_attitude_aided},
                   {"frames_attitude_gate_failed", st->frames_attitude_gate_failed},
                   {"attitude_sigma_mean_deg",
                    st->frames_attitude_valid ? st->attitude_sigma_sum_deg /
                                                    static_cast<double>(st->frames_attitude_valid)
                                              : 0.0},
                   {"wall_s", f.seconds}};
  for (const auto& [name, t] : st->stages) j["pipeline"]["stage_mean_ms"][name] = t.mean_ms();
  write_file(run_dir / "eval.json", j.dump(2) + "\n");
  write_file(run_dir / "eval.md", evaluation_to_markdown(ev));
  f.ok = true;
  if (!ev.intruders.empty() && ev.intruders[0].first) {
    f.distance_m = ev.intruders[0].first->distance_m;
    f.ttc_s = ev.intruders[0].first->ttc_s;
  }
  f.false_tracks = static_cast<int>(ev.false_tracks.size());
  f.flare_false_tracks = ev.flare_false_tracks;
  f.mota = ev.mot.mota;
  return f;
}

std::optional<double> mean(const std::vector<std::optional<double>>& v) {
  double s = 0;
  int n = 0;
  for (const auto& x : v) {
    if (x) {
      s += *x;
      ++n;
    }
  }
  return n ? std::optional<double>(s / n) : std::nullopt;
}

std::string render_markdown(const std::vector<SuiteRow>& rows, const SuiteOptions& opt) {
  std::ostringstream s;
  s << "# Table I: first valid track and false tracks, lens flare filter off vs on\n\n";
  s << "Distance and TTC: of the first valid track of the intruder (true slant range, time to "
       "the CPA). False tracks: valid tracks no intruder explains (in parentheses: those on lens "
       "flare ghosts). Paper: Nussberger et al., Table I.\n\n";
  s << "| | type | background | flares | LFF off: distance | TTC | false (flare) | LFF on: "
       "distance | TTC | false (flare) | paper off: distance / TTC / false | paper on |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const SuiteRow& r : rows) {
    s << "| " << r.scenario << " | " << r.type << " | " << r.background << " | "
      << (r.flares ? "yes" : "no") << " | ";
    if (!r.error.empty()) {
      s << "failed: " << r.error << " | | | | | | | |\n";
      continue;
    }
    for (const RunFigures* f : {&r.off, &r.on}) {
      if (!f->ok) {
        s << "failed: " << f->error << " | | | ";
        continue;
      }
      s << opt_fmt("%.0f m", f->distance_m, "not tracked") << " | " << opt_fmt("%.1f s", f->ttc_s)
        << " | " << f->false_tracks << " (" << f->flare_false_tracks << ") | ";
    }
    const auto p = paper_row(r.letter);
    if (p) {
      s << fmt("%.0f m", p->distance_off_m) << " / " << fmt("%.1f s", p->ttc_off_s) << " / "
        << p->false_off << " | " << fmt("%.0f m", p->distance_on_m) << " / "
        << fmt("%.1f s", p->ttc_on_s) << " / " << p->false_on << " |\n";
    } else {
      s << "– | – |\n";
    }
  }
  std::vector<std::optional<double>> d_off, d_on, t_off, t_on;
  int ft_off = 0, ft_on = 0, n_ok = 0;
  for (const SuiteRow& r : rows) {
    if (!r.error.empty() || !r.off.ok || !r.on.ok) continue;
    ++n_ok;
    d_off.push_back(r.off.distance_m);
    d_on.push_back(r.on.distance_m);
    t_off.push_back(r.off.ttc_s);
    t_on.push_back(r.on.ttc_s);
    ft_off += r.off.false_tracks;
    ft_on += r.on.false_tracks;
  }
  s << "| mean | | | | " << opt_fmt("%.0f m", mean(d_off)) << " | "
    << opt_fmt("%.1f s", mean(t_off)) << " | "
    << (n_ok ? fmt("%.1f", static_cast<double>(ft_off) / n_ok) : "–") << " | "
    << opt_fmt("%.0f m", mean(d_on)) << " | " << opt_fmt("%.1f s", mean(t_on)) << " | "
    << (n_ok ? fmt("%.1f", static_cast<double>(ft_on) / n_ok) : "–") << " | "
    << fmt("%.0f m", kPaperMeanDistanceOffM) << " | " << fmt("%.0f m", kPaperMeanDistanceOnM)
    << " |\n\n";
  s << "Means are over the scenarios whose runs both succeeded, of the intruders that were "
       "tracked.\n\n## Targets\n\n";
  // Zero flare false tracks with the filter in every flare scenario.
  int flare_scenarios = 0, flare_clean = 0;
  std::string dirty;
  for (const SuiteRow& r : rows) {
    if (!r.flares || !r.on.ok) continue;
    ++flare_scenarios;
    if (r.on.flare_false_tracks == 0) {
      ++flare_clean;
    } else {
      dirty += " " + r.scenario + " (" + std::to_string(r.on.flare_false_tracks) + ")";
    }
  }
  s << "- Zero flare false tracks with the LFF in every flare scenario: " << flare_clean << " of "
    << flare_scenarios << (flare_clean == flare_scenarios ? " — met" : " — NOT met:" + dirty)
    << "\n";
  int worse = 0, compared = 0;
  std::string which;
  for (const SuiteRow& r : rows) {
    if (!r.off.ok || !r.on.ok) continue;
    ++compared;
    const bool d_worse =
        r.off.distance_m && (!r.on.distance_m || *r.on.distance_m < *r.off.distance_m);
    const bool t_worse = r.off.ttc_s && (!r.on.ttc_s || *r.on.ttc_s < *r.off.ttc_s);
    if (d_worse || t_worse) {
      ++worse;
      which += " " + r.scenario;
    }
  }
  s << "- First-track distance and TTC with the LFF no worse than without: " << compared - worse
    << " of " << compared << " scenarios" << (worse == 0 ? " — met" : " — NOT met:" + which)
    << "\n";
  const auto m_on = mean(d_on);
  s << "- Mean first-track distance (LFF on) " << opt_fmt("%.0f m", m_on) << " vs the paper's "
    << fmt("%.0f m", kPaperMeanDistanceOnM)
    << (m_on ? (*m_on >= kPaperMeanDistanceOnM ? " — met" : " — NOT met") : " — no data") << "\n";
  if (!opt.size.empty()) {
    s << "\nRendered at " << opt.size
      << " instead of the scenarios' own size: distances are not comparable with the paper's "
         "8 MP figures.\n";
  }
  return s.str();
}

std::string render_csv(const std::vector<SuiteRow>& rows) {
  std::ostringstream s;
  s << "scenario,type,background,flares,error,off_distance_m,off_ttc_s,off_false_tracks,"
       "off_flare_false_tracks,off_mota,on_distance_m,on_ttc_s,on_false_tracks,"
       "on_flare_false_tracks,on_mota,paper_off_distance_m,paper_off_ttc_s,paper_off_false,"
       "paper_on_distance_m,paper_on_ttc_s,paper_on_false\n";
  auto o = [](const std::optional<double>& v) { return v ? fmt("%.3f", *v) : std::string(); };
  for (const SuiteRow& r : rows) {
    std::string err = r.error.empty() ? (!r.off.ok ? r.off.error : r.on.error) : r.error;
    std::replace(err.begin(), err.end(), ',', ';');
    std::replace(err.begin(), err.end(), '\n', ' ');
    s << r.scenario << ',' << r.type << ',' << r.background << ',' << (r.flares ? 1 : 0) << ",\""
      << err << "\"";
    for (const RunFigures* f : {&r.off, &r.on}) {
      s << ',' << o(f->distance_m) << ',' << o(f->ttc_s) << ','
        << (f->ok ? std::to_string(f->false_tracks) : "") << ','
        << (f->ok ? std::to_string(f->flare_false_tracks) : "") << ',' << o(f->mota);
    }
    const auto p = paper_row(r.letter);
    if (p) {
      s << ',' << p->distance_off_m << ',' << p->ttc_off_s << ',' << p->false_off << ','
        << p->distance_on_m << ',' << p->ttc_on_s << ',' << p->false_on << '\n';
    } else {
      s << ",,,,,,\n";
    }
  }
  return s.str();
}

void write_plots(const std::vector<SuiteRow>& rows, const fs::path& out) {
  std::vector<std::string> labels;
  BarSeries d_off{"LFF off", {}, {180, 130, 70}}, d_on{"LFF on", {}, {60, 160, 60}};
  BarSeries t_off = d_off, t_on = d_on, f_off = d_off, f_on = d_on;
  std::vector<std::optional<double>> pd, pt, pf;
  for (const SuiteRow& r : rows) {
    labels.push_back(r.letter != '?' ? std::string(1, r.letter) : r.scenario.substr(0, 3));
    d_off.values.push_back(r.off.distance_m);
    d_on.values.push_back(r.on.distance_m);
    t_off.values.push_back(r.off.ttc_s);
    t_on.values.push_back(r.on.ttc_s);
    f_off.values.push_back(r.off.ok ? std::optional<double>(r.off.false_tracks) : std::nullopt);
    f_on.values.push_back(r.on.ok ? std::optional<double>(r.on.false_tracks) : std::nullopt);
    const auto p = paper_row(r.letter);
    pd.push_back(p ? std::optional<double>(p->distance_on_m) : std::nullopt);
    pt.push_back(p ? std::optional<double>(p->ttc_on_s) : std::nullopt);
    pf.push_back(p ? std::optional<double>(p->false_on) : std::nullopt);
  }
  cv::imwrite(
      (out / "distance.png").string(),
      bar_chart("First valid track: distance", "[m]", labels, {d_off, d_on}, pd, "paper (LFF on)"));
  cv::imwrite((out / "ttc.png").string(), bar_chart("First valid track: time to CPA", "[s]", labels,
                                                    {t_off, t_on}, pt, "paper (LFF on)"));
  cv::imwrite((out / "false_tracks.png").string(),
              bar_chart("False tracks", "tracks", labels, {f_off, f_on}, pf, "paper (LFF on)"));
}

}  // namespace

core::Result<SuiteResult> run_suite(const SuiteOptions& opt) {
  if (auto e = opt.evaluation.validate(); !e.empty()) return core::Error{"evaluation: " + e[0]};
  std::error_code ec;
  fs::create_directories(opt.out_dir, ec);
  if (ec) return core::Error{opt.out_dir.string() + ": " + ec.message()};
  const fs::path cache = opt.cache_dir.empty() ? opt.out_dir / "sequences" : opt.cache_dir;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(opt.scenarios_dir, ec)) {
    const fs::path& p = e.path();
    if (p.extension() != ".yaml") continue;
    if (!opt.only.empty() && p.filename().string().find(opt.only) == std::string::npos) continue;
    files.push_back(p);
  }
  if (ec) return core::Error{opt.scenarios_dir.string() + ": " + ec.message()};
  std::sort(files.begin(), files.end());
  if (files.empty())
    return core::Error{opt.scenarios_dir.string() + ": no scenario (*.yaml) to run"};

  SuiteResult result;
  for (const fs::path& file : files) {
    SuiteRow row;
    row.scenario = file.stem().string();
    row.letter = row.scenario.size() >= 2 && row.scenario[1] == '_' ? row.scenario[0] : '?';
    row.background = background_of(row.scenario);
    if (!opt.quiet) std::fprintf(stderr, "%s\n", row.scenario.c_str());
    const auto text = read_file(file);
    auto scenario = sim::load_scenario_yaml(file);
    if (!text || !scenario) {
      row.error = text ? scenario.error().message : file.string() + ": cannot read";
      result.rows.push_back(row);
      continue;
    }
    if (!scenario->intruders.empty()) {
      row.type = geometry_name(scenario->intruders[0].geometry);
      row.intruder = scenario->intruders[0].id;
    }
    const fs::path seq = cache / row.scenario;
    auto cached = simulate_cached(*scenario, *text, opt, seq);
    if (!cached) {
      row.error = cached.error().message;
      result.rows.push_back(row);
      continue;
    }
    row.cached = *cached;
    if (opt.simulate_only) {
      result.rows.push_back(row);
      continue;
    }
    auto truth = SequenceTruth::load(seq);
    if (!truth) {
      row.error = truth.error().message;
      result.rows.push_back(row);
      continue;
    }
    row.flares = truth->has_flare_truth();
    const fs::path runs = opt.out_dir / "runs" / row.scenario;
    row.off = run_one(seq, *truth, false, opt, runs / "lff_off");
    row.on = run_one(seq, *truth, true, opt, runs / "lff_on");
    result.rows.push_back(row);
    // Rewrite the table after every scenario, so a long suite shows its progress.
    write_file(opt.out_dir / "table.md", render_markdown(result.rows, opt));
    write_file(opt.out_dir / "table.csv", render_csv(result.rows));
  }
  if (opt.simulate_only) return result;
  result.markdown = render_markdown(result.rows, opt);
  if (!write_file(opt.out_dir / "table.md", result.markdown) ||
      !write_file(opt.out_dir / "table.csv", render_csv(result.rows))) {
    return core::Error{opt.out_dir.string() + ": cannot write the table"};
  }
  write_plots(result.rows, opt.out_dir);
  return result;
}

}  // namespace aotrack::eval
