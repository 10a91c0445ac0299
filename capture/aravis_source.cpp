#include "capture/aravis_source.h"

#include <arv.h>

#include <algorithm>
#include <cstring>
#include <sstream>
#include <thread>
#include <utility>

namespace aotrack::capture {
namespace {

// Owns a GError for one call; converts it to a message.
class GErrorSlot {
 public:
  GErrorSlot() = default;
  GErrorSlot(const GErrorSlot&) = delete;
  GErrorSlot& operator=(const GErrorSlot&) = delete;
  ~GErrorSlot() { g_clear_error(&e_); }
  GError** out() {
    g_clear_error(&e_);
    return &e_;
  }
  bool failed() const { return e_ != nullptr; }
  std::string message() const { return e_ != nullptr && e_->message ? e_->message : "unknown"; }

 private:
  GError* e_ = nullptr;
};

std::string str_or_empty(const char* s) { return s != nullptr ? s : ""; }

struct DeviceInfo {
  std::string id, serial, model, address, protocol;
};

std::vector<DeviceInfo> list_devices() {
  arv_update_device_list();
  std::vector<DeviceInfo> out;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    out.push_back({str_or_empty(arv_get_device_id(i)), str_or_empty(arv_get_device_serial_nbr(i)),
                   str_or_empty(arv_get_device_model(i)), str_or_empty(arv_get_device_address(i)),
                   str_or_empty(arv_get_device_protocol(i))});
  }
  return out;
}

std::string list_text(const std::vector<DeviceInfo>& devices) {
  if (devices.empty()) return "none";
  std::ostringstream o;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const auto& d = devices[i];
    if (i > 0) o << ", ";
    o << "'" << d.id << "' (serial '" << d.serial << "', model '" << d.model << "', "
      << d.protocol << (d.address.empty() ? "" : " " + d.address) << ")";
  }
  return o.str();
}

// Device id of the camera the config names: id, then serial, then model; empty = the first.
core::Result<std::string> find_device(const std::string& wanted) {
  const auto devices = list_devices();
  if (devices.empty()) {
    return core::Error{"aravis: no camera found" +
                       (wanted.empty() ? std::string() : " (looking for '" + wanted + "')")};
  }
  if (wanted.empty()) return devices.front().id;
  for (auto field : {&DeviceInfo::id, &DeviceInfo::serial, &DeviceInfo::model}) {
    for (const auto& d : devices) {
      if (d.*field == wanted) return d.id;
    }
  }
  return core::Error{"aravis: camera '" + wanted +
                     "' not found (matched against device id, serial and model); cameras found: " +
                     list_text(devices)};
}

void on_control_lost(ArvDevice* /*device*/, gpointer flag) {
  static_cast<std::atomic<bool>*>(flag)->store(true, std::memory_order_release);
}

constexpr int kMaxRoiPx = 1 << 16;

}  // namespace

std::string AravisConfig::validate() const {
  std::ostringstream e;
  auto range = [&](const char* name, double v, double lo, double hi, const char* zero_means) {
    if (zero_means != nullptr && v == 0.0) return;
    if (!(v >= lo && v <= hi)) {
      e << name << " " << v << " outside " << lo << " .. " << hi;
      if (zero_means != nullptr) e << " (or 0 = " << zero_means << ")";
      e << "; ";
    }
  };
  range("roi.x", roi.x, 0, kMaxRoiPx, nullptr);
  range("roi.y", roi.y, 0, kMaxRoiPx, nullptr);
  range("roi.width", roi.width, 1, kMaxRoiPx, "the rest of the sensor");
  range("roi.height", roi.height, 1, kMaxRoiPx, "the rest of the sensor");
  range("exposure_us", exposure_us, 1.0, 1e7, "leave the camera's setting");
  if (!std::isnan(gain_db) && !(gain_db >= -100.0 && gain_db <= 100.0)) {
    e << "gain_db " << gain_db << " outside -100 .. 100 (or unset = leave); ";
  }
  range("frame_rate_hz", frame_rate_hz, 0.1, 1000.0, "leave the camera's setting");
  if (pixel_format != "auto" && pixel_format != "Mono8" && pixel_format != "Mono16") {
    e << "pixel_format '" << pixel_format << "' not one of auto, Mono8, Mono16; ";
  }
  range("buffer_count", buffer_count, 2, 256, nullptr);
  range("packet_size_bytes", packet_size_bytes, 576, 9000, "negotiate automatically");
  range("reconnect_interval_ms", reconnect_interval_ms, 10, 600000, nullptr);
  range("silence_timeout_ms", silence_timeout_ms, 100, 600000, "rely on control-lost only");
  std::string s = e.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

AravisSource::AravisSource(AravisConfig config, AravisHooks hooks)
    : cfg_(std::move(config)), hooks_(std::move(hooks)) {}

AravisSource::~AravisSource() { disconnect(false); }

core::Result<std::unique_ptr<AravisSource>> AravisSource::open(const AravisConfig& config,
                                                               AravisHooks hooks) {
  if (const std::string e = config.validate(); !e.empty()) {
    return core::Error{"aravis camera '" + config.camera + "': " + e};
  }
  if (config.enable_fake_interface) arv_enable_interface("Fake");
  std::unique_ptr<AravisSource> src(new AravisSource(config, std::move(hooks)));
  src->last_attempt_ = std::chrono::steady_clock::now();
  if (auto r = src->connect(); !r) return r.error();
  return src;
}

core::Result<bool> AravisSource::connect() {
  auto id = find_device(cfg_.camera);
  if (!id) return id.error();
  const std::string name = "aravis camera '" + *id + "'";
  GErrorSlot err;
  auto fail = [&](const std::string& what) -> core::Error {
    std::string msg = name + ": " + what;
    if (err.failed()) msg += ": " + err.message();
    disconnect(false);
    return core::Error{msg};
  };

  camera_ = arv_camera_new(id->c_str(), err.out());
  if (camera_ == nullptr || err.failed()) return fail("cannot open");
  if (hooks_.on_camera_opened) hooks_.on_camera_opened(camera_);
  control_lost_.store(false, std::memory_order_release);
  control_lost_handler_ = g_signal_connect(arv_camera_get_device(camera_), "control-lost",
                                           G_CALLBACK(on_control_lost), &control_lost_);

  ArvPixelFormat format =
      cfg_.pixel_format == "Mono16" ? ARV_PIXEL_FORMAT_MONO_16 : ARV_PIXEL_FORMAT_MONO_8;
  if (cfg_.pixel_format == "auto") {
    const ArvPixelFormat current = arv_camera_get_pixel_format(camera_, err.out());
    if (err.failed()) return fail("cannot read the pixel format");
    if (current == ARV_PIXEL_FORMAT_MONO_16) format = current;
  }
  arv_camera_set_pixel_format(camera_, format, err.out());
  if (err.failed()) {
    return fail("cannot set pixel_format " +
                std::string(format == ARV_PIXEL_FORMAT_MONO_16 ? "Mono16" : "Mono8"));
  }
  const char* format_name = format == ARV_PIXEL_FORMAT_MONO_16 ? "Mono16" : "Mono8";

  gint sensor_w = 0, sensor_h = 0;
  arv_camera_get_sensor_size(camera_, &sensor_w, &sensor_h, err.out());
  if (err.failed()) return fail("cannot read the sensor size");
  const auto& r = cfg_.roi;
  if (r.x >= sensor_w) {
    return fail("roi.x " + std::to_string(r.x) + " outside 0 .. " + std::to_string(sensor_w - 1) +
                " (sensor width " + std::to_string(sensor_w) + ")");
  }
  if (r.y >= sensor_h) {
    return fail("roi.y " + std::to_string(r.y) + " outside 0 .. " + std::to_string(sensor_h - 1) +
                " (sensor height " + std::to_string(sensor_h) + ")");
  }
  const int w = r.width > 0 ? r.width : sensor_w - r.x;
  const int h = r.height > 0 ? r.height : sensor_h - r.y;
  if (r.x + w > sensor_w) {
    return fail("roi.width " + std::to_string(w) + " outside 1 .. " +
                std::to_string(sensor_w - r.x) + " (sensor width " + std::to_string(sensor_w) +
                " minus roi.x " + std::to_string(r.x) + ")");
  }
  if (r.y + h > sensor_h) {
    return fail("roi.height " + std::to_string(h) + " outside 1 .. " +
                std::to_string(sensor_h - r.y) + " (sensor height " + std::to_string(sensor_h) +
                " minus roi.y " + std::to_string(r.y) + ")");
  }
  arv_camera_set_region(camera_, r.x, r.y, w, h, err.out());
  if (err.failed()) return fail("cannot set the ROI");
  gint gx = 0, gy = 0, gw = 0, gh = 0;
  arv_camera_get_region(camera_, &gx, &gy, &gw, &gh, err.out());
  if (err.failed()) return fail("cannot read the ROI back");
  if (gx != r.x || gy != r.y || gw != w || gh != h) {
    std::ostringstream o;
    o << "roi " << w << "x" << h << "+" << r.x << "+" << r.y << " not accepted as is (camera has "
      << gw << "x" << gh << "+" << gx << "+" << gy << "; width increment "
      << arv_camera_get_width_increment(camera_, nullptr) << ", height increment "
      << arv_camera_get_height_increment(camera_, nullptr) << ")";
    return fail(o.str());
  }

  if (cfg_.exposure_us > 0.0) {
    arv_camera_set_exposure_time(camera_, cfg_.exposure_us, err.out());
    if (err.failed()) return fail("cannot set exposure_us " + std::to_string(cfg_.exposure_us));
  }
  if (!std::isnan(cfg_.gain_db)) {
    arv_camera_set_gain(camera_, cfg_.gain_db, err.out());
    if (err.failed()) return fail("cannot set gain_db " + std::to_string(cfg_.gain_db));
  }
  if (cfg_.frame_rate_hz > 0.0) {
    arv_camera_set_frame_rate(camera_, cfg_.frame_rate_hz, err.out());
    if (err.failed()) return fail("cannot set frame_rate_hz " + std::to_string(cfg_.frame_rate_hz));
  }
  arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, err.out());
  if (err.failed()) return fail("cannot set continuous acquisition");

  const bool gv = arv_camera_is_gv_device(camera_) != FALSE;
  if (gv) {
    if (cfg_.packet_size_bytes == 0) {
      arv_camera_gv_auto_packet_size(camera_, err.out());
      if (err.failed()) return fail("cannot negotiate the packet size");
    } else {
      arv_camera_gv_set_packet_size(camera_, cfg_.packet_size_bytes, err.out());
      if (err.failed()) {
        return fail("cannot set packet_size_bytes " + std::to_string(cfg_.packet_size_bytes));
      }
    }
    // As root, Aravis would open a packet socket, which receives nothing on some interfaces
    // (loopback): use the ordinary UDP socket.
    arv_camera_gv_set_stream_options(camera_, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  }

  const guint payload = arv_camera_get_payload(camera_, err.out());
  if (err.failed() || payload == 0) return fail("cannot read the payload size");
  stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, err.out());
  if (stream_ == nullptr || err.failed()) return fail("cannot create the stream");
  if (gv) g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, nullptr);
  for (int i = 0; i < cfg_.buffer_count; ++i) {
    arv_stream_push_buffer(stream_, arv_buffer_new_allocate(payload));
  }
  payload_bytes_ = payload;
  arv_camera_start_acquisition(camera_, err.out());
  if (err.failed()) return fail("cannot start the acquisition");
  acquiring_ = true;

  {
    std::ostringstream o;
    o << "aravis:" << *id << " " << w << "x" << h << " " << format_name;
    std::lock_guard lock(describe_mutex_);
    description_ = o.str();
    last_error_.clear();
  }
  last_buffer_ = std::chrono::steady_clock::now();
  last_frame_id_.reset();
  failed_without_id_ = 0;
  connected_.store(true, std::memory_order_release);
  if (ever_connected_) reconnects_.fetch_add(1, std::memory_order_relaxed);
  ever_connected_ = true;
  return true;
}

void AravisSource::disconnect(bool device_gone) {
  connected_.store(false, std::memory_order_release);
  if (camera_ != nullptr && acquiring_ && !device_gone) {
    // Best effort: a camera that is still there stops sending. Its error is of no use here.
    GErrorSlot err;
    arv_camera_stop_acquisition(camera_, err.out());
  }
  acquiring_ = false;
  g_clear_object(&stream_);  // stops the stream thread and frees its buffers
  if (camera_ != nullptr) {
    if (control_lost_handler_ != 0) {
      g_signal_handler_disconnect(arv_camera_get_device(camera_), control_lost_handler_);
      control_lost_handler_ = 0;
    }
    g_clear_object(&camera_);
  }
}

std::string AravisSource::describe() const {
  std::lock_guard lock(describe_mutex_);
  std::string s = description_.empty() ? "aravis:" + cfg_.camera : description_;
  if (!connected_.load(std::memory_order_acquire)) {
    s += " [disconnected" + (last_error_.empty() ? std::string() : ": " + last_error_) + "]";
  }
  return s;
}

SourceStats AravisSource::stats() const {
  SourceStats s;
  s.frames = frames_.load(std::memory_order_relaxed);
  s.lost = lost_.load(std::memory_order_relaxed);
  s.errors = errors_.load(std::memory_order_relaxed);
  s.reconnects = reconnects_.load(std::memory_order_relaxed);
  s.connected = connected_.load(std::memory_order_acquire);
  return s;
}

core::Result<std::optional<CapturedFrame>> AravisSource::next(std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  if (camera_ != nullptr && control_lost_.load(std::memory_order_acquire)) {
    {
      std::lock_guard lock(describe_mutex_);
      last_error_ = "control lost";
    }
    disconnect(true);
    last_attempt_ = Clock::now();
    return std::optional<CapturedFrame>{};
  }
  if (camera_ == nullptr) {
    const auto due = last_attempt_ + std::chrono::milliseconds(cfg_.reconnect_interval_ms);
    auto now = Clock::now();
    if (now < due) {
      std::this_thread::sleep_for(std::min<Clock::duration>(timeout, due - now));
      now = Clock::now();
      if (now < due) return std::optional<CapturedFrame>{};
    }
    last_attempt_ = now;
    if (auto r = connect(); !r) {
      std::lock_guard lock(describe_mutex_);
      last_error_ = r.error().message;
      return std::optional<CapturedFrame>{};
    }
  }
  return pop(timeout);
}

void AravisSource::account_frame_id(std::uint64_t id) {
  if (last_frame_id_ && id > *last_frame_id_ + 1) {
    const std::uint64_t gap = id - *last_frame_id_ - 1;
    const std::uint64_t known = std::min(gap, failed_without_id_);  // already counted by status
    lost_.fetch_add(gap - known, std::memory_order_relaxed);
  }
  failed_without_id_ = 0;
  last_frame_id_ = id;
}

core::Result<std::optional<CapturedFrame>> AravisSource::pop(std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const auto timeout_us = static_cast<guint64>(std::max<std::int64_t>(
      0, std::chrono::duration_cast<std::chrono::microseconds>(timeout).count()));
  ArvBuffer* buf = arv_stream_timeout_pop_buffer(stream_, timeout_us);
  const auto now = Clock::now();
  if (buf == nullptr) {
    if (cfg_.silence_timeout_ms > 0 &&
        now - last_buffer_ > std::chrono::milliseconds(cfg_.silence_timeout_ms)) {
      {
        std::lock_guard lock(describe_mutex_);
        last_error_ = "no buffer for " + std::to_string(cfg_.silence_timeout_ms) + " ms";
      }
      disconnect(true);
      last_attempt_ = now;
    }
    return std::optional<CapturedFrame>{};
  }
  last_buffer_ = now;
  const std::uint64_t id = arv_buffer_get_frame_id(buf);

  if (arv_buffer_get_status(buf) != ARV_BUFFER_STATUS_SUCCESS) {
    lost_.fetch_add(1, std::memory_order_relaxed);
    if (id != 0 && (!last_frame_id_ || id > *last_frame_id_)) {
      account_frame_id(id);
    } else {
      ++failed_without_id_;  // counted above; keeps the next gap from counting it again
    }
    arv_stream_push_buffer(stream_, buf);
    return std::optional<CapturedFrame>{};
  }

  const ArvBufferPayloadType type = arv_buffer_get_payload_type(buf);
  const ArvPixelFormat format = type == ARV_BUFFER_PAYLOAD_TYPE_IMAGE
                                    ? arv_buffer_get_image_pixel_format(buf)
                                    : ArvPixelFormat{0};
  const int bpp = format == ARV_PIXEL_FORMAT_MONO_8 ? 1 : format == ARV_PIXEL_FORMAT_MONO_16 ? 2 : 0;
  const int w = bpp > 0 ? arv_buffer_get_image_width(buf) : 0;
  const int h = bpp > 0 ? arv_buffer_get_image_height(buf) : 0;
  gint x_pad = 0, y_pad = 0;
  if (bpp > 0) arv_buffer_get_image_padding(buf, &x_pad, &y_pad);
  const std::size_t stride = static_cast<std::size_t>(w) * static_cast<std::size_t>(bpp) +
                             static_cast<std::size_t>(std::max(0, x_pad));
  const std::size_t needed = h > 0 ? stride * static_cast<std::size_t>(h - 1) +
                                         static_cast<std::size_t>(w) * static_cast<std::size_t>(bpp)
                                   : 0;
  size_t reported = 0;
  const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_data(buf, &reported));
  // The in-process Fake camera with a custom fill pattern reports size 0 although the data are
  // valid: then the allocated payload bounds the copy.
  const std::size_t available = reported != 0 ? reported : payload_bytes_;
  if (bpp == 0 || w <= 0 || h <= 0 || data == nullptr || needed > available) {
    errors_.fetch_add(1, std::memory_order_relaxed);
    arv_stream_push_buffer(stream_, buf);
    return std::optional<CapturedFrame>{};
  }

  CapturedFrame f;
  f.image.create(h, w, CV_8UC1);
  for (int row = 0; row < h; ++row) {
    const std::uint8_t* src = data + stride * static_cast<std::size_t>(row);
    std::uint8_t* dst = f.image.ptr<std::uint8_t>(row);
    if (bpp == 1) {
      std::memcpy(dst, src, static_cast<std::size_t>(w));
    } else {
      for (int c = 0; c < w; ++c) dst[c] = src[2 * c + 1];  // little-endian high byte = v >> 8
    }
  }
  f.utc_ns = static_cast<core::UtcNs>(arv_buffer_get_system_timestamp(buf));
  f.sequence = id;
  arv_stream_push_buffer(stream_, buf);

  account_frame_id(id);
  frames_.fetch_add(1, std::memory_order_relaxed);
  return std::optional<CapturedFrame>{std::move(f)};
}

}  // namespace aotrack::capture
