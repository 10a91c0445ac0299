#pragma once
// Network addresses as the daemon config writes them: IP literals for the addresses it binds,
// "host:port" (IPv6 in brackets, "[::1]:9000") for the addresses it sends to. Checked when the
// config is loaded so that a typo is an error naming the key, not a socket call's surprise.

#include <string>

#include "core/result.h"

namespace aotrack::config {

// Empty when `text` is an IPv4 (dotted quad) or IPv6 literal; else what is wrong.
std::string check_ip_literal(const std::string& text);
// Empty when `text` is an IPv4 literal (the live meta inputs bind IPv4 only).
std::string check_ipv4_literal(const std::string& text);

struct HostPort {
  std::string host;  // without brackets
  int port = 0;      // 1..65535
};
// "host:port" with a decimal port in 1..65535 and a host that is an IP literal or a DNS name
// (letters, digits, '-', '.'; all-numeric names must be valid IPv4).
core::Result<HostPort> parse_host_port(const std::string& text);

}  // namespace aotrack::config
