#include "config/net_address.h"

#include <arpa/inet.h>

#include <algorithm>
#include <cctype>

namespace aotrack::config {

std::string check_ip_literal(const std::string& text) {
  unsigned char buf[16];
  if (::inet_pton(AF_INET, text.c_str(), buf) == 1) return {};
  if (::inet_pton(AF_INET6, text.c_str(), buf) == 1) return {};
  return "'" + text + "' is not an IPv4 or IPv6 address";
}

std::string check_ipv4_literal(const std::string& text) {
  unsigned char buf[4];
  if (::inet_pton(AF_INET, text.c_str(), buf) == 1) return {};
  return "'" + text + "' is not an IPv4 address";
}

core::Result<HostPort> parse_host_port(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    return core::Error{"expected host:port, got '" + text + "'"};
  }
  HostPort hp;
  hp.host = text.substr(0, colon);
  const std::string port = text.substr(colon + 1);
  if (port.size() > 5 || !std::all_of(port.begin(), port.end(),
                                      [](unsigned char c) { return std::isdigit(c) != 0; })) {
    return core::Error{"port '" + port + "' in '" + text + "' is not a number in 1..65535"};
  }
  hp.port = std::stoi(port);
  if (hp.port < 1 || hp.port > 65535) {
    return core::Error{"port " + port + " in '" + text + "' outside 1..65535"};
  }
  if (hp.host.front() == '[') {
    if (hp.host.back() != ']' || hp.host.size() < 3) {
      return core::Error{"unbalanced brackets in '" + text + "'"};
    }
    hp.host = hp.host.substr(1, hp.host.size() - 2);
    unsigned char buf[16];
    if (::inet_pton(AF_INET6, hp.host.c_str(), buf) != 1) {
      return core::Error{"'" + hp.host + "' in '" + text + "' is not an IPv6 address"};
    }
    return hp;
  }
  if (hp.host.find(':') != std::string::npos) {
    return core::Error{"an IPv6 host needs brackets: '[" + hp.host + "]:" + port + "'"};
  }
  const bool name_chars = std::all_of(hp.host.begin(), hp.host.end(), [](unsigned char c) {
    return std::isalnum(c) != 0 || c == '-' || c == '.';
  });
  if (!name_chars) return core::Error{"'" + hp.host + "' in '" + text + "' is not a host name"};
  const bool numeric = std::all_of(hp.host.begin(), hp.host.end(), [](unsigned char c) {
    return std::isdigit(c) != 0 || c == '.';
  });
  if (numeric && !check_ip_literal(hp.host).empty()) {
    return core::Error{"'" + hp.host + "' in '" + text + "' is not an IPv4 address"};
  }
  return hp;
}

}  // namespace aotrack::config
