// libFuzzer target: the live meta parsers, which read datagrams from the network (untrusted):
// NMEA 0183 sentences and the JSON attitude datagram, both directly and through the UDP input's
// datagram handler on each kind of socket, with the samples going into a meta feed. Beyond
// "no crash, no sanitizer report", it checks that every datagram is accounted for: a datagram
// that gives no sample and is not ignored must be counted as a parse error.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "capture/attitude_datagram.h"
#include "capture/nmea.h"
#include "capture/udp_meta_input.h"
#include "core/clock.h"
#include "core/meta_feed.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace aotrack;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  (void)capture::parse_nmea(text);
  (void)capture::parse_attitude_datagram(text);

  core::MetaFeed feed;
  std::uint64_t samples = 0;
  capture::UdpMetaInput::Sink sink;
  sink.nav = [&](const core::NavSample& s) {
    feed.push_nav(s);
    ++samples;
  };
  sink.attitude = [&](const core::AttitudeSample& s) {
    feed.push_attitude(s);
    ++samples;
  };
  core::ManualClock clock(1'661'438'700'000'000'000);
  capture::UdpMetaInputConfig cfg;
  capture::UdpMetaInput input(cfg, sink, clock);  // never started: no sockets, no threads
  for (bool nmea_socket : {true, false}) {
    const auto& c = input.counters();
    const std::uint64_t errors0 = c.parse_errors, ignored0 = c.ignored_sentences;
    const std::uint64_t samples0 = samples;
    input.handle_datagram(text, nmea_socket, clock.now());
    const bool accounted =
        samples > samples0 || c.parse_errors > errors0 || c.ignored_sentences > ignored0;
    if (!accounted) std::abort();  // a datagram lost without a count
  }
  (void)feed.at(clock.now());
  return 0;
}
