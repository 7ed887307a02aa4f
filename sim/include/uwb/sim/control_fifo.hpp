// The emulator's run-time control: a named pipe that takes one fault command per line, e.g.
//   echo "vanish /tmp/uwb-demo/tag1 3" > /tmp/uwb-demo/control
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace uwb::sim {

class ControlFifo {
 public:
  // Creates the FIFO (replacing a stale FIFO, refusing any other file) and opens it without
  // blocking. Throws std::runtime_error.
  explicit ControlFifo(std::filesystem::path path);
  ~ControlFifo();  // closes and removes it
  ControlFifo(const ControlFifo&) = delete;
  ControlFifo& operator=(const ControlFifo&) = delete;

  int fd() const { return read_fd_; }
  const std::filesystem::path& path() const { return path_; }
  // Complete lines written so far (without '\n'); partial lines wait for the rest.
  std::vector<std::string> read_lines();

 private:
  std::filesystem::path path_;
  int read_fd_ = -1;
  int keep_open_fd_ = -1;  // our own writer, so the pipe never reports end-of-file
  std::string partial_;
};

}  // namespace uwb::sim
