// A ByteSink that keeps everything, for driving emulated devices without a pty.
#pragma once

#include <string>
#include <vector>

#include "uwb/sim/byte_sink.hpp"

namespace uwb::sim::testing {

struct RecordingSink : ByteSink {
  std::string bytes;

  void write(std::string_view b) override { bytes.append(b.data(), b.size()); }
  void write_record(std::string_view body, std::string_view terminator) override {
    bytes.append(body.data(), body.size());
    bytes.append(terminator.data(), terminator.size());
  }
  std::string take() {
    std::string out;
    out.swap(bytes);
    return out;
  }
};

// Splits text on "\r\n", dropping empty pieces.
inline std::vector<std::string> crlf_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = s.find("\r\n", start);
    const std::string piece = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!piece.empty()) out.push_back(piece);
    if (end == std::string::npos) break;
    start = end + 2;
  }
  return out;
}

}  // namespace uwb::sim::testing
