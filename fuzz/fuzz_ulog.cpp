// libFuzzer target: the ULog parser, typed topic access and the PX4 importer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "capture/log_import.h"
#include "capture/ulog.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aotrack;
  auto log = capture::parse_ulog(std::string(reinterpret_cast<const char*>(data), size), "f.ulg");
  if (!log) return 0;
  (void)log->info_string("sys_name");
  (void)log->info_int("time_ref_utc");
  for (const auto& [id, sub] : log->subscriptions) {
    auto topic = capture::UlogTopic::open(*log, sub.message_name, sub.multi_id);
    if (!topic) continue;
    for (std::size_t i = 0; i < topic->size() && i < 64; ++i) {
      for (const auto& f : topic->format().fields) {
        (void)topic->number(i, f.name, 0);
        (void)topic->number(i, f.name, f.count - 1);
        (void)topic->u64(i, f.name);
      }
    }
  }
  (void)capture::import_ulog(*log);
  return 0;
}
