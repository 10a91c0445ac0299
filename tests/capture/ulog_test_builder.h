#pragma once
// Builds small ULog files in memory for tests and fuzz seeds, following the published format:
// 16-byte header, then messages {uint16 size, uint8 type, payload}.

#include <cstdint>
#include <cstring>
#include <string>

namespace aotrack::test {

class UlogBuilder {
 public:
  explicit UlogBuilder(std::uint64_t start_us = 1000) {
    bytes_ = std::string("ULog\x01\x12\x35", 7);
    bytes_.push_back('\x01');
    put(start_us);
    std::string flags(40, '\0');
    message('B', flags);
  }
  template <typename T>
  static std::string le(T v) {
    std::string s(sizeof(T), '\0');
    std::memcpy(s.data(), &v, sizeof(T));
    return s;
  }
  UlogBuilder& message(char type, const std::string& payload) {
    put(static_cast<std::uint16_t>(payload.size()));
    bytes_.push_back(type);
    bytes_ += payload;
    return *this;
  }
  UlogBuilder& format(const std::string& text) { return message('F', text); }
  UlogBuilder& info(const std::string& key, const std::string& value) {
    return message('I', std::string(1, static_cast<char>(key.size())) + key + value);
  }
  UlogBuilder& subscribe(std::uint16_t msg_id, const std::string& name, std::uint8_t multi = 0) {
    return message('A', std::string(1, static_cast<char>(multi)) + le(msg_id) + name);
  }
  UlogBuilder& data(std::uint16_t msg_id, const std::string& payload) {
    return message('D', le(msg_id) + payload);
  }
  UlogBuilder& raw(const std::string& b) {
    bytes_ += b;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  template <typename T>
  void put(T v) {
    bytes_ += le(v);
  }
  std::string bytes_;
};

// A vehicle_attitude record: timestamp, q[4], delta_q_reset[4], reset counter (padding omitted,
// as PX4 leaves trailing padding out of the data).
inline std::string attitude_record(std::uint64_t t_us, float w, float x, float y, float z) {
  std::string r = UlogBuilder::le(t_us);
  for (float v : {w, x, y, z, 1.0f, 0.0f, 0.0f, 0.0f}) r += UlogBuilder::le(v);
  r.push_back('\0');
  return r;
}

inline const char* kAttitudeFormat =
    "vehicle_attitude:uint64_t timestamp;float[4] q;float[4] delta_q_reset;"
    "uint8_t quat_reset_counter;uint8_t[7] _padding0;";
inline const char* kGpsFormat =
    "vehicle_gps_position:uint64_t timestamp;uint64_t time_utc_usec;int32_t lat;int32_t lon;"
    "int32_t alt;int32_t alt_ellipsoid;float vel_n_m_s;float vel_e_m_s;float vel_d_m_s;"
    "uint8_t fix_type;bool vel_ned_valid;uint8_t[2] _padding0;";

inline std::string gps_record(std::uint64_t t_us, std::uint64_t utc_us, double lat, double lon,
                              double alt_ell_m, std::uint8_t fix) {
  std::string r = UlogBuilder::le(t_us) + UlogBuilder::le(utc_us);
  r += UlogBuilder::le(static_cast<std::int32_t>(lat * 1e7));
  r += UlogBuilder::le(static_cast<std::int32_t>(lon * 1e7));
  r += UlogBuilder::le(static_cast<std::int32_t>((alt_ell_m - 50.0) * 1e3));
  r += UlogBuilder::le(static_cast<std::int32_t>(alt_ell_m * 1e3));
  for (float v : {1.0f, 2.0f, -0.5f}) r += UlogBuilder::le(v);
  r.push_back(static_cast<char>(fix));
  r.push_back('\1');
  r += std::string(2, '\0');
  return r;
}

}  // namespace aotrack::test
