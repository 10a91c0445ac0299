#pragma once
// A GigE Vision / USB3 Vision camera through libaravis 0.8, as a FrameSource.
//
// Frames: Mono8 is copied as is; Mono16 (little-endian, as GigE Vision and USB3 Vision send it)
// is reduced to 8 bits by keeping the high byte (value >> 8). Other pixel formats are rejected
// at open.
//
// Timestamps: CapturedFrame::utc_ns is arv_buffer_get_system_timestamp(): the host's
// CLOCK_REALTIME (g_get_real_time(), microsecond resolution) taken by Aravis' stream thread when
// the frame's first packet (GigE leader / USB3 leader) arrived. It is therefore the arrival
// time of the frame's start, later than the start of exposure by exposure + readout + transport
// time; the camera's own tick counter (arv_buffer_get_timestamp) is not used because it is not
// on UTC unless the camera is PTP-synchronised.
//
// Loss: a buffer whose status is not SUCCESS (missing packets, timeout, size mismatch, ...) is
// counted in stats().lost and not delivered; so are frame-id gaps (frames Aravis never handed
// over, e.g. for want of a free buffer). A frame id lower than the previous one (wrap-around of
// GigE Vision's 16-bit block id, or a camera restart) re-synchronises without counting.
//
// Reconnect: the device is declared lost on ArvDevice's "control-lost" signal (GigE heartbeat
// failure) or when no buffer at all arrived for `silence_timeout_ms` while acquiring. It is then
// torn down, next() returns ok(nullopt) with stats().connected == false, and a re-open is tried
// at most every `reconnect_interval_ms`. One attempt enumerates the devices
// (arv_update_device_list), which takes about 1 s for GigE discovery: next() may then return
// up to that much later than its timeout.
//
// Threading: as FrameSource (next() from one thread; stats()/describe() from any). The
// "control-lost" signal arrives on Aravis' heartbeat thread and only sets an atomic flag.
// Aravis' device registry (and arv_enable_interface) is process-wide Aravis state.

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "capture/frame_source.h"
#include "core/result.h"

// Aravis' opaque types (GObject instances), declared as <arv.h> does.
typedef struct _ArvCamera ArvCamera;
typedef struct _ArvStream ArvStream;

namespace aotrack::capture {

struct AravisRoi {
  int x = 0;       // px, offset from the sensor's left edge, >= 0
  int y = 0;       // px, offset from the sensor's top edge, >= 0
  int width = 0;   // px; 0 = the rest of the sensor right of x
  int height = 0;  // px; 0 = the rest of the sensor below y
};

struct AravisConfig {
  // Device id (e.g. "Aravis-Fake-TEST01", "Fake_1"), serial number or model name, matched in
  // that order against the devices Aravis finds; empty = the first device found.
  std::string camera;
  AravisRoi roi;
  double exposure_us = 0.0;  // 0 = leave the camera's setting; else 1 .. 1e7 us
  // Gain as the camera's "Gain" feature takes it (dB on SFNC cameras); NaN = leave. Cameras that
  // only have "GainRaw" (the Aravis fake cameras) get the value in their raw units.
  double gain_db = std::numeric_limits<double>::quiet_NaN();
  double frame_rate_hz = 0.0;         // 0 = leave; else 0.1 .. 1000 Hz
  // "Mono8", "Mono16" (reduced to 8 bits by >> 8), or "auto": Mono16 if the camera is set to
  // it, else Mono8.
  std::string pixel_format = "Mono8";
  int buffer_count = 8;                // stream buffers, 2 .. 256
  int packet_size_bytes = 1400;        // GigE only: 576 .. 9000, 0 = negotiate automatically
  int reconnect_interval_ms = 1000;    // minimum time between re-open attempts, 10 .. 600000
  // No buffer for this long while acquiring means the camera is gone; 0 = rely only on the
  // control-lost signal. 100 .. 600000 ms otherwise (keep it above the frame period).
  int silence_timeout_ms = 3000;
  // Enables Aravis' in-process "Fake" interface so that "Fake_1" is found (tests, demos).
  bool enable_fake_interface = false;

  // Empty when valid; otherwise "; "-separated messages naming each field and its allowed range.
  std::string validate() const;
};

// Optional callbacks for tests and diagnostics. on_camera_opened runs on the thread that opens
// the camera (open(), or next() when reconnecting), after arv_camera_new and before the ROI,
// format and stream are set up; e.g. a test reaches the in-process fake camera through
// arv_camera_get_device() to set its sensor size and fill pattern. It must not keep the pointer.
struct AravisHooks {
  std::function<void(ArvCamera*)> on_camera_opened;
};

class AravisSource final : public FrameSource {
 public:
  // Finds, opens, configures and starts the camera. Errors name the camera and the cause (the
  // Aravis message, the cameras found, the invalid field and its allowed range).
  static core::Result<std::unique_ptr<AravisSource>> open(const AravisConfig& config,
                                                          AravisHooks hooks = {});
  ~AravisSource() override;
  AravisSource(const AravisSource&) = delete;
  AravisSource& operator=(const AravisSource&) = delete;

  std::string describe() const override;
  core::Result<std::optional<CapturedFrame>> next(std::chrono::milliseconds timeout) override;
  SourceStats stats() const override;

  // The open camera, or nullptr while disconnected. For tests and diagnostics on the capture
  // thread only; invalidated by the next call to next().
  ArvCamera* arv_camera() const { return camera_; }

 private:
  AravisSource(AravisConfig config, AravisHooks hooks);
  core::Result<bool> connect();  // opens and starts; on error everything is released
  void disconnect(bool device_gone);
  core::Result<std::optional<CapturedFrame>> pop(std::chrono::milliseconds timeout);
  // Counts the frames missing between the last frame id and `id` as lost, then moves on to `id`.
  void account_frame_id(std::uint64_t id);

  AravisConfig cfg_;
  AravisHooks hooks_;
  ArvCamera* camera_ = nullptr;
  ArvStream* stream_ = nullptr;
  unsigned long control_lost_handler_ = 0;  // g_signal handler id on the camera's device
  std::atomic<bool> control_lost_{false};   // set by Aravis' heartbeat thread
  std::chrono::steady_clock::time_point last_attempt_{};
  std::chrono::steady_clock::time_point last_buffer_{};
  bool ever_connected_ = false;
  bool acquiring_ = false;
  std::size_t payload_bytes_ = 0;  // size of each stream buffer
  // Frame-id bookkeeping (capture thread only).
  std::optional<std::uint64_t> last_frame_id_;
  std::uint64_t failed_without_id_ = 0;

  mutable std::mutex describe_mutex_;
  std::string description_;  // guarded by describe_mutex_
  std::string last_error_;   // why the camera is away or the last re-open failed; guarded too

  std::atomic<std::uint64_t> frames_{0};
  std::atomic<std::uint64_t> lost_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> reconnects_{0};
  std::atomic<bool> connected_{false};
};

}  // namespace aotrack::capture
