// `aotrack sim`: render a scenario (config/scenarios/*.yaml) into a sequence directory with
// frames, measured meta and ground truth.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>

#include "app/command.h"
#include "core/time.h"
#include "sim/scenario_yaml.h"
#include "sim/simulation.h"

namespace aotrack::app {
namespace {

struct SimArgs {
  std::string scenario;
  std::string out;
  std::string size;
  double duration_s = 0.0;
  std::uint64_t seed = 0;
  std::string camera;
  std::string log;
  bool overwrite = false;
  bool quiet = false;
};

void print_progress(std::int64_t done, std::int64_t total, double elapsed_s) {
  const int width = 30;
  const int filled = static_cast<int>(width * done / std::max<std::int64_t>(1, total));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(width, '.');
  const double eta =
      done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\r[%s] %lld/%lld frames, %.1f s elapsed, ~%.0f s left ", bar.c_str(),
               static_cast<long long>(done), static_cast<long long>(total), elapsed_s, eta);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace

CommandAction add_sim_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sim", "Render a scenario into a sequence (frames, nav/attitude with sensor errors, truth)");
  auto a = std::make_shared<SimArgs>();
  cmd->add_option("scenario", a->scenario, "Scenario YAML (see config/scenarios/README.md)")
      ->required();
  cmd->add_option("--out", a->out, "Output sequence directory (created; must be empty)")
      ->required();
  auto* size = cmd->add_option("--size", a->size,
                               "Render size WxH, e.g. 1024x768 (intrinsics scaled, FOV kept)");
  auto* dur = cmd->add_option("--duration", a->duration_s, "Duration [s], overrides the scenario")
                  ->check(CLI::Range(0.001, 36000.0));
  auto* seed = cmd->add_option("--seed", a->seed, "Random seed, overrides the scenario");
  auto* cam = cmd->add_option("--camera", a->camera, "Render only this camera id");
  auto* log = cmd->add_option(
      "--log", a->log, "Imported sequence (aotrack import) replacing the scenario's ownship.log");
  cmd->add_flag("--overwrite", a->overwrite, "Write into a non-empty output directory");
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  return [cmd, a, size, dur, seed, cam, log]() {
    sim::SimOptions o;
    if (size->count() > 0) {
      static const std::regex re("^([0-9]{1,5})x([0-9]{1,5})$");
      std::smatch m;
      if (!std::regex_match(a->size, m, re)) {
        return usage_error(cmd->get_name(),
                           "--size: expected WxH, e.g. 1024x768, got '" + a->size + "'");
      }
      const int w = std::stoi(m[1]);
      const int h = std::stoi(m[2]);
      if (w < 16 || h < 16 || w > 20000 || h > 20000) {
        return usage_error(cmd->get_name(), "--size: width and height must be in 16..20000");
      }
      o.width = w;
      o.height = h;
    }
    if (dur->count() > 0) o.duration_s = a->duration_s;
    if (seed->count() > 0) o.seed = a->seed;
    if (cam->count() > 0) o.camera = a->camera;
    if (log->count() > 0) o.log = a->log;
    o.overwrite = a->overwrite;
    auto sc = sim::load_scenario_yaml(a->scenario);
    if (!sc) return usage_error(cmd->get_name(), sc.error().message);
    const auto t0 = std::chrono::steady_clock::now();
    auto elapsed = [t0] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    if (!a->quiet) {
      std::cerr << "aotrack sim: scenario '" << sc->name << "' (" << a->scenario << "), seed "
                << o.seed.value_or(sc->seed) << ", " << o.duration_s.value_or(sc->duration_s)
                << " s at " << sc->frame_rate_hz << " Hz, " << sc->intruders.size()
                << " intruder(s), cameras:";
      for (const auto& c : sc->cameras) {
        if (o.camera && c.id != *o.camera) continue;
        std::cerr << ' ' << c.id << ' ' << o.width.value_or(c.intrinsics.width) << 'x'
                  << o.height.value_or(c.intrinsics.height);
      }
      std::cerr << '\n';
    }
    sim::SimProgress progress;
    if (!a->quiet) {
      progress = [&](std::int64_t d, std::int64_t n) { print_progress(d, n, elapsed()); };
    }
    auto r = sim::run_simulation(*sc, a->out, o, progress);
    if (!r) {
      std::cerr << "aotrack sim: " << r.error().message << '\n';
      return kExitFailure;
    }
    if (!a->quiet) {
      std::cerr << "aotrack sim: " << r->frames << " frames x " << r->cameras << " camera(s) in "
                << elapsed() << " s; terrain: " << r->terrain << '\n';
      for (const auto& n : r->notes) std::cerr << "aotrack sim: note: " << n << '\n';
    }
    std::cout << a->out << '\n';
    return kExitOk;
  };
}

}  // namespace aotrack::app
