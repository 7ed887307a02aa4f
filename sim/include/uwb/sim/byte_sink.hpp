// Where an emulated device's UART output goes (a pseudo-terminal, or a buffer in tests).
#pragma once

#include <string_view>

namespace uwb::sim {

class ByteSink {
 public:
  virtual ~ByteSink() = default;
  // Raw bytes: echo, prompts.
  virtual void write(std::string_view bytes) = 0;
  // One record: a text line (terminator "\r\n") or a binary TLV frame (empty terminator).
  // Fault injection may cut the body short; the terminator is kept.
  virtual void write_record(std::string_view body, std::string_view terminator) = 0;
};

}  // namespace uwb::sim
