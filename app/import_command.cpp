// `aotrack import g1000 LOG.csv --out DIR` and `aotrack import ulog FILE.ulg --out DIR`: a real
// flight log -> a meta-only sequence (nav.csv, attitude.csv, sequence.yaml).
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/command.h"
#include "capture/log_import.h"
#include "core/angles.h"

namespace aotrack::app {

namespace {

struct ImportOptions {
  std::string input;
  std::string out;
  std::string name;
  bool overwrite = false;
};

void add_common(CLI::App& sub, ImportOptions& o, const char* what) {
  sub.add_option("input", o.input, what)->required()->check(CLI::ExistingFile);
  sub.add_option("--out", o.out, "Output sequence directory (created; must be empty)")->required();
  sub.add_option("--name", o.name, "Sequence name in sequence.yaml; default: the input's stem");
  sub.add_flag("--overwrite", o.overwrite, "Replace files in a non-empty --out directory");
}

int finish(const std::string& cmd, const ImportOptions& o,
           core::Result<capture::ImportedMeta> meta) {
  if (!meta) {
    std::cerr << "aotrack " << cmd << ": " << meta.error().message << '\n';
    return kExitFailure;
  }
  for (const auto& w : meta->warnings) std::cerr << w.to_string() << '\n';
  const std::string name = o.name.empty() ? std::filesystem::path(o.input).stem().string() : o.name;
  auto s = capture::write_meta_sequence(*meta, o.out, name, o.overwrite);
  if (!s) {
    std::cerr << "aotrack " << cmd << ": " << s.error().message << '\n';
    return kExitFailure;
  }
  std::cout << "imported " << meta->source << " -> " << o.out << ": " << meta->nav.size()
            << " nav samples, " << meta->attitude.size() << " attitude samples";
  if (!meta->nav.empty()) {
    std::cout << ", " << core::format_utc(meta->nav.front().utc_ns) << " .. "
              << core::format_utc(meta->nav.back().utc_ns);
  }
  std::cout << ", best fix " << meta->best_fix << '\n';
  if (meta->rows_without_position > 0 || meta->rows_without_attitude > 0 ||
      meta->rows_rejected > 0 || meta->gps_without_fix > 0) {
    std::cout << "skipped: " << meta->rows_without_position << " rows without position, "
              << meta->rows_without_attitude << " without attitude, " << meta->gps_without_fix
              << " GPS records without fix, " << meta->rows_rejected << " unusable\n";
  }
  return kExitOk;
}

}  // namespace

CommandAction add_import_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "import", "Import a real flight log (Garmin G1000 CSV, PX4 ULog) as a meta-only sequence");
  cmd->require_subcommand(1);
  auto g = std::make_shared<ImportOptions>();
  auto u = std::make_shared<ImportOptions>();
  auto* g1000 = cmd->add_subcommand(
      "g1000",
      "Garmin G1000 CSV log: local time + UTCOfst -> UTC, HDG + MagVar -> true heading, "
      "AltGPS (ellipsoid) or AltMSL in ft -> m; rows without position are skipped");
  add_common(*g1000, *g, "G1000 CSV log file");
  auto* ulog = cmd->add_subcommand(
      "ulog", "PX4 ULog: vehicle_attitude and vehicle_gps_position, put on UTC by the GPS time");
  add_common(*ulog, *u, "PX4 .ulg file");
  return [g1000, ulog, g, u]() {
    if (g1000->parsed()) return finish("import g1000", *g, capture::import_g1000_csv(g->input));
    if (ulog->parsed()) return finish("import ulog", *u, capture::import_ulog(u->input));
    return usage_error("import", "expected a subcommand: g1000 or ulog");
  };
}

}  // namespace aotrack::app
