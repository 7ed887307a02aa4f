// The one-line error a deployment text gives, for the loader's tests.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "uwb/config/deployment.hpp"

namespace uwb::config::testing {

// The error of parsing `text` as file `name` (paths relative to /etc/uwb), or "" if it loaded.
// Fails the test when the error is more than one line.
inline std::string load_error(const std::string& text, const std::string& name) {
  try {
    parse_deployment(text, name, "/etc/uwb");
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "error must be one line: " << what;
    return what;
  }
  return "";
}

}  // namespace uwb::config::testing
