#pragma once
// A reader of PX4 ULog files (.ulg), written from PX4's published "ULog File Format" spec
// (docs.px4.io/main/en/dev_log/ulog_file_format): the 16-byte header, the definitions (flag
// bits 'B', formats 'F', info 'I'/'M', parameters 'P'/'Q') and the data section (subscriptions
// 'A', removals 'R', data 'D', log strings 'L'/'C', sync 'S', dropouts 'O'). Little endian.
//
// Untrusted input: every length is checked against the buffer; nesting of formats is bounded
// (kMaxNesting); a message cut short at the end of the file is dropped with a warning; a region
// that does not parse as messages is skipped to the next sync marker and counted. Unknown
// message types are skipped by their size, as the spec asks. Thread-safe (no shared state).

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostic.h"
#include "core/result.h"

namespace aotrack::capture {

constexpr int kUlogMaxNesting = 8;

// One field of a format, e.g. "float[4] q".
struct UlogField {
  std::string type;  // base type without the array suffix ("float", or a nested format name)
  std::string name;
  int count = 1;           // array length; 1 for a scalar
  std::size_t offset = 0;  // byte offset in a record (computed)
  std::size_t size = 0;    // total bytes (computed)
};

struct UlogFormat {
  std::string name;
  std::vector<UlogField> fields;
  std::size_t size = 0;  // bytes of one record (computed); 0 when a nested type is undefined
  bool resolved = false;
};

struct UlogSubscription {
  std::uint16_t msg_id = 0;
  std::uint8_t multi_id = 0;
  std::string message_name;
  // Byte ranges of this subscription's data payloads (after the msg_id), in file order.
  std::vector<std::pair<std::size_t, std::size_t>> records;  // (offset, size) into bytes
};

struct UlogLogString {
  std::uint8_t level = 0;
  std::uint64_t timestamp_us = 0;
  std::string text;
};

struct UlogFile {
  std::string name;
  std::string bytes;  // the whole file
  int version = 0;
  std::uint64_t start_timestamp_us = 0;  // from the header, since boot
  std::map<std::string, UlogFormat> formats;
  std::map<std::uint16_t, UlogSubscription> subscriptions;  // by msg_id
  std::map<std::string, std::string> info;                  // key name -> raw value bytes
  std::map<std::string, std::string> info_types;  // key name -> type ("char[3]", "int32_t")
  std::vector<UlogLogString> log_strings;
  std::int64_t parameter_count = 0;
  std::int64_t dropouts = 0;
  std::int64_t dropout_ms = 0;
  std::int64_t corrupt_regions = 0;
  std::int64_t unknown_msg_id_records = 0;
  core::Diagnostics warnings;

  // Info value as text (char[N]) or integer (intN_t/uintN_t); nullopt if absent or other type.
  std::optional<std::string> info_string(const std::string& key) const;
  std::optional<std::int64_t> info_int(const std::string& key) const;
  // The subscription of a topic and instance; nullptr if not logged.
  const UlogSubscription* find(const std::string& message_name, int multi_id = 0) const;
};

core::Result<UlogFile> parse_ulog(std::string bytes, std::string name);
core::Result<UlogFile> read_ulog(const std::filesystem::path& file);

// Typed access to one topic's records by field name.
class UlogTopic {
 public:
  // Error when the topic is not logged, its format is missing or does not resolve.
  static core::Result<UlogTopic> open(const UlogFile& file, const std::string& message_name,
                                      int multi_id = 0);
  std::size_t size() const { return sub_->records.size(); }
  const UlogFormat& format() const { return *format_; }
  bool has_field(const std::string& field) const;
  // A numeric field (element `index` of an array) of record i, converted to double; nullopt
  // when the field is absent, not numeric, or beyond the record's logged bytes.
  std::optional<double> number(std::size_t i, const std::string& field, int index = 0) const;
  // uint64/int64 fields exactly (timestamps).
  std::optional<std::uint64_t> u64(std::size_t i, const std::string& field) const;

 private:
  UlogTopic(const UlogFile* f, const UlogSubscription* s, const UlogFormat* fmt)
      : file_(f), sub_(s), format_(fmt) {}
  const UlogField* field_of(const std::string& name) const;
  const UlogFile* file_;
  const UlogSubscription* sub_;
  const UlogFormat* format_;
};

}  // namespace aotrack::capture
