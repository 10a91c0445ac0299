#include "capture/ulog.h"

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace aotrack::capture {

using core::Error;
using core::Result;

namespace {

constexpr unsigned char kMagic[7] = {0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35};
constexpr unsigned char kSyncMagic[8] = {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12};
constexpr std::size_t kHeaderSize = 16;
constexpr std::size_t kMsgHeaderSize = 3;
constexpr std::int64_t kMaxCorruptWarnings = 20;

template <typename T>
T load_le(const std::string& b, std::size_t off) {
  // Precondition: off + sizeof(T) <= b.size(). The host is little endian (x86-64, aarch64);
  // memcpy avoids unaligned access.
  T v;
  std::memcpy(&v, b.data() + off, sizeof(T));
  return v;
}

std::size_t base_type_size(const std::string& t) {
  if (t == "int8_t" || t == "uint8_t" || t == "bool" || t == "char") return 1;
  if (t == "int16_t" || t == "uint16_t") return 2;
  if (t == "int32_t" || t == "uint32_t" || t == "float") return 4;
  if (t == "int64_t" || t == "uint64_t" || t == "double") return 8;
  return 0;
}

// "float[4]" -> ("float", 4); "uint64_t" -> ("uint64_t", 1). nullopt when malformed.
std::optional<std::pair<std::string, int>> split_array(const std::string& t) {
  const auto lb = t.find('[');
  if (lb == std::string::npos) return std::make_pair(t, 1);
  if (t.back() != ']' || lb == 0) return std::nullopt;
  const std::string n = t.substr(lb + 1, t.size() - lb - 2);
  if (n.empty() || n.size() > 5) return std::nullopt;
  int count = 0;
  for (char c : n) {
    if (c < '0' || c > '9') return std::nullopt;
    count = count * 10 + (c - '0');
  }
  if (count <= 0 || count > 65535) return std::nullopt;
  return std::make_pair(t.substr(0, lb), count);
}

// "name:type field;type field;" -> format. nullopt when malformed.
std::optional<UlogFormat> parse_format(const std::string& s) {
  const auto colon = s.find(':');
  if (colon == std::string::npos || colon == 0) return std::nullopt;
  UlogFormat f;
  f.name = s.substr(0, colon);
  std::size_t p = colon + 1;
  while (p < s.size()) {
    auto semi = s.find(';', p);
    if (semi == std::string::npos) semi = s.size();
    const std::string item = s.substr(p, semi - p);
    p = semi + 1;
    if (item.empty()) continue;
    const auto sp = item.find(' ');
    if (sp == std::string::npos || sp == 0 || sp + 1 >= item.size()) return std::nullopt;
    auto ta = split_array(item.substr(0, sp));
    if (!ta) return std::nullopt;
    UlogField fld;
    fld.type = ta->first;
    fld.count = ta->second;
    fld.name = item.substr(sp + 1);
    f.fields.push_back(std::move(fld));
  }
  return f;
}

// Computes sizes and offsets, resolving nested formats. Returns the record size or 0.
std::size_t resolve(std::map<std::string, UlogFormat>& formats, const std::string& name, int depth,
                    std::set<std::string>& visiting) {
  auto it = formats.find(name);
  if (it == formats.end()) return 0;
  UlogFormat& f = it->second;
  if (f.resolved) return f.size;
  if (depth > kUlogMaxNesting || visiting.count(name)) return 0;
  visiting.insert(name);
  std::size_t off = 0;
  bool ok = true;
  for (auto& fld : f.fields) {
    std::size_t elem = base_type_size(fld.type);
    if (elem == 0) elem = resolve(formats, fld.type, depth + 1, visiting);
    if (elem == 0) {
      ok = false;
      break;
    }
    fld.offset = off;
    fld.size = elem * static_cast<std::size_t>(fld.count);
    off += fld.size;
    if (off > (1u << 20)) {  // no real message is a megabyte
      ok = false;
      break;
    }
  }
  visiting.erase(name);
  f.resolved = ok;
  f.size = ok ? off : 0;
  return f.size;
}

// "int32_t time_ref_utc" -> (type, name).
std::optional<std::pair<std::string, std::string>> split_key(const std::string& key) {
  const auto sp = key.find(' ');
  if (sp == std::string::npos || sp == 0 || sp + 1 >= key.size()) return std::nullopt;
  return std::make_pair(key.substr(0, sp), key.substr(sp + 1));
}

}  // namespace

Result<UlogFile> parse_ulog(std::string bytes, std::string name) {
  UlogFile u;
  u.name = std::move(name);
  u.bytes = std::move(bytes);
  const std::string& b = u.bytes;
  auto warn = [&u](std::size_t off, const std::string& msg) {
    u.warnings.push_back(
        {core::Severity::kWarning, u.name, 0, "byte " + std::to_string(off) + ": " + msg});
  };
  if (b.size() < kHeaderSize || std::memcmp(b.data(), kMagic, sizeof(kMagic)) != 0) {
    return Error{u.name + ": not a ULog file (bad magic)"};
  }
  u.version = static_cast<unsigned char>(b[7]);
  u.start_timestamp_us = load_le<std::uint64_t>(b, 8);

  std::size_t p = kHeaderSize;
  std::size_t appended_at = 0;  // file offset of appended data, 0 = none
  bool first = true;
  while (p < b.size()) {
    if (appended_at != 0 && p > appended_at) {
      // Should not happen: messages crossing the appended offset. Resume there.
      p = appended_at;
      appended_at = 0;
    }
    if (p + kMsgHeaderSize > b.size()) {
      warn(p, "file ends inside a message header (" + std::to_string(b.size() - p) +
                  " bytes), ignored");
      break;
    }
    const std::size_t size = load_le<std::uint16_t>(b, p);
    const char type = b[p + 2];
    const std::size_t body = p + kMsgHeaderSize;
    if (!(type >= 'A' && type <= 'Z')) {
      // Not a message (every type, known or future, is an upper-case letter): corruption. Skip
      // to the next sync marker, always forward.
      ++u.corrupt_regions;
      const std::string_view sv(b);
      const std::size_t s = sv.find(
          std::string_view(reinterpret_cast<const char*>(kSyncMagic), sizeof(kSyncMagic)), p + 1);
      if (u.corrupt_regions <= kMaxCorruptWarnings) {
        warn(p, "unparseable bytes, skipped to the next sync marker");
      }
      if (s == std::string::npos) break;
      // Resume at the sync message's header, which precedes its magic, or past the magic when
      // that would not move forward.
      p = s >= p + 1 + kMsgHeaderSize ? s - kMsgHeaderSize : s + sizeof(kSyncMagic);
      continue;
    }
    if (body + size > b.size()) {
      warn(p, std::string("message '") + type + "' cut short at the end of the file, ignored");
      break;
    }
    const std::size_t next = body + size;
    switch (type) {
      case 'B': {
        if (!first) {
          warn(p, "flag bits message not first, ignored");
          break;
        }
        if (size < 40) return Error{u.name + ": flag bits message too short"};
        const auto incompat0 = static_cast<unsigned char>(b[body + 8]);
        for (int i = 1; i < 8; ++i) {
          if (b[body + 8 + static_cast<std::size_t>(i)] != 0) {
            return Error{u.name + ": unknown incompatible flag bits; cannot read this log"};
          }
        }
        if (incompat0 & ~1u) {
          return Error{u.name + ": unknown incompatible flag bits; cannot read this log"};
        }
        if (incompat0 & 1u) {
          const auto off = load_le<std::uint64_t>(b, body + 16);
          if (off != 0 && off < b.size() && off > next) appended_at = static_cast<std::size_t>(off);
        }
        break;
      }
      case 'F': {
        auto f = parse_format(b.substr(body, size));
        if (!f) {
          warn(p, "malformed format definition, ignored");
        } else {
          u.formats[f->name] = std::move(*f);
        }
        break;
      }
      case 'I':
      case 'M': {
        const std::size_t hdr = type == 'M' ? 2 : 1;
        if (size < hdr) {
          warn(p, "info message too short, ignored");
          break;
        }
        const std::size_t key_len = static_cast<unsigned char>(b[body + hdr - 1]);
        if (hdr + key_len > size) {
          warn(p, "info message key longer than the message, ignored");
          break;
        }
        auto key = split_key(b.substr(body + hdr, key_len));
        if (!key) {
          warn(p, "malformed info key, ignored");
          break;
        }
        std::string value = b.substr(body + hdr + key_len, size - hdr - key_len);
        const bool continued = type == 'M' && b[body] != 0;
        if (continued && u.info.count(key->second)) {
          u.info[key->second] += value;
        } else {
          u.info[key->second] = std::move(value);
          u.info_types[key->second] = key->first;
        }
        break;
      }
      case 'P':
      case 'Q':
        ++u.parameter_count;
        break;
      case 'A': {
        if (size < 3) {
          warn(p, "subscription message too short, ignored");
          break;
        }
        UlogSubscription s;
        s.multi_id = static_cast<std::uint8_t>(b[body]);
        s.msg_id = load_le<std::uint16_t>(b, body + 1);
        s.message_name = b.substr(body + 3, size - 3);
        u.subscriptions[s.msg_id] = std::move(s);
        break;
      }
      case 'R':
        // Unsubscribe: keep the records already read; a later 'A' with the same id replaces.
        break;
      case 'D': {
        if (size < 2) {
          warn(p, "data message too short, ignored");
          break;
        }
        const auto id = load_le<std::uint16_t>(b, body);
        auto it = u.subscriptions.find(id);
        if (it == u.subscriptions.end()) {
          ++u.unknown_msg_id_records;
        } else {
          it->second.records.emplace_back(body + 2, size - 2);
        }
        break;
      }
      case 'L':
      case 'C': {
        const std::size_t hdr = type == 'L' ? 9 : 11;
        if (size < hdr) break;
        UlogLogString l;
        l.level = static_cast<std::uint8_t>(b[body]);
        l.timestamp_us = load_le<std::uint64_t>(b, body + hdr - 8);
        l.text = b.substr(body + hdr, size - hdr);
        if (u.log_strings.size() < 10000) u.log_strings.push_back(std::move(l));
        break;
      }
      case 'O':
        ++u.dropouts;
        if (size >= 2) u.dropout_ms += load_le<std::uint16_t>(b, body);
        break;
      default:
        break;  // 'S' sync and types newer than this reader: skipped by size
    }
    first = false;
    p = next;
    if (appended_at != 0 && p == appended_at) appended_at = 0;
  }

  if (u.corrupt_regions > kMaxCorruptWarnings) {
    warn(0, std::to_string(u.corrupt_regions) + " unparseable regions in all");
  }
  std::set<std::string> visiting;
  for (auto& [n, f] : u.formats) resolve(u.formats, n, 0, visiting);
  if (u.unknown_msg_id_records > 0) {
    warn(0, std::to_string(u.unknown_msg_id_records) +
                " data messages for an unknown subscription, ignored");
  }
  if (u.dropouts > 0) {
    warn(0, std::to_string(u.dropouts) + " logging dropouts (" + std::to_string(u.dropout_ms) +
                " ms lost)");
  }
  return u;
}

Result<UlogFile> read_ulog(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string() + ": cannot open for reading"};
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error{file.string() + ": read error"};
  return parse_ulog(ss.str(), file.string());
}

std::optional<std::string> UlogFile::info_string(const std::string& key) const {
  auto it = info.find(key);
  if (it == info.end()) return std::nullopt;
  const std::string& t = info_types.at(key);
  if (t.rfind("char[", 0) != 0) return std::nullopt;
  return it->second;
}

std::optional<std::int64_t> UlogFile::info_int(const std::string& key) const {
  auto it = info.find(key);
  if (it == info.end()) return std::nullopt;
  const std::string& t = info_types.at(key);
  const std::string& v = it->second;
  if (t == "int32_t" && v.size() == 4) return load_le<std::int32_t>(v, 0);
  if (t == "uint32_t" && v.size() == 4) return load_le<std::uint32_t>(v, 0);
  if (t == "int64_t" && v.size() == 8) return load_le<std::int64_t>(v, 0);
  if (t == "uint64_t" && v.size() == 8) {
    return static_cast<std::int64_t>(load_le<std::uint64_t>(v, 0));
  }
  if (t == "int8_t" && v.size() == 1) return static_cast<std::int8_t>(v[0]);
  if (t == "uint8_t" && v.size() == 1) return static_cast<unsigned char>(v[0]);
  return std::nullopt;
}

const UlogSubscription* UlogFile::find(const std::string& message_name, int multi_id) const {
  for (const auto& [id, s] : subscriptions) {
    if (s.message_name == message_name && s.multi_id == multi_id) return &s;
  }
  return nullptr;
}

Result<UlogTopic> UlogTopic::open(const UlogFile& file, const std::string& message_name,
                                  int multi_id) {
  const UlogSubscription* s = file.find(message_name, multi_id);
  if (!s) {
    return Error{file.name + ": topic '" + message_name + "' instance " + std::to_string(multi_id) +
                 " is not in the log"};
  }
  auto it = file.formats.find(message_name);
  if (it == file.formats.end()) {
    return Error{file.name + ": topic '" + message_name + "' has no format definition"};
  }
  if (!it->second.resolved) {
    return Error{file.name + ": format of '" + message_name + "' does not resolve"};
  }
  return UlogTopic(&file, s, &it->second);
}

const UlogField* UlogTopic::field_of(const std::string& name) const {
  for (const auto& f : format_->fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

bool UlogTopic::has_field(const std::string& field) const { return field_of(field) != nullptr; }

std::optional<double> UlogTopic::number(std::size_t i, const std::string& field, int index) const {
  if (i >= sub_->records.size()) return std::nullopt;
  const UlogField* f = field_of(field);
  if (!f || index < 0 || index >= f->count) return std::nullopt;
  const std::size_t elem = base_type_size(f->type);
  if (elem == 0) return std::nullopt;
  const auto [rec_off, rec_size] = sub_->records[i];
  const std::size_t off = f->offset + elem * static_cast<std::size_t>(index);
  if (off + elem > rec_size) return std::nullopt;
  const std::string& b = file_->bytes;
  const std::size_t at = rec_off + off;
  const std::string& t = f->type;
  if (t == "float") return static_cast<double>(load_le<float>(b, at));
  if (t == "double") return load_le<double>(b, at);
  if (t == "int8_t") return static_cast<double>(load_le<std::int8_t>(b, at));
  if (t == "uint8_t" || t == "bool") return static_cast<double>(load_le<std::uint8_t>(b, at));
  if (t == "int16_t") return static_cast<double>(load_le<std::int16_t>(b, at));
  if (t == "uint16_t") return static_cast<double>(load_le<std::uint16_t>(b, at));
  if (t == "int32_t") return static_cast<double>(load_le<std::int32_t>(b, at));
  if (t == "uint32_t") return static_cast<double>(load_le<std::uint32_t>(b, at));
  if (t == "int64_t") return static_cast<double>(load_le<std::int64_t>(b, at));
  if (t == "uint64_t") return static_cast<double>(load_le<std::uint64_t>(b, at));
  return std::nullopt;  // char
}

std::optional<std::uint64_t> UlogTopic::u64(std::size_t i, const std::string& field) const {
  if (i >= sub_->records.size()) return std::nullopt;
  const UlogField* f = field_of(field);
  if (!f || (f->type != "uint64_t" && f->type != "int64_t")) return std::nullopt;
  const auto [rec_off, rec_size] = sub_->records[i];
  if (f->offset + 8 > rec_size) return std::nullopt;
  return load_le<std::uint64_t>(file_->bytes, rec_off + f->offset);
}

}  // namespace aotrack::capture
