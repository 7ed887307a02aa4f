#include "method.hpp"

#include <cstdio>

namespace uwb::study {

const char* to_string(Method m) {
  switch (m) {
    case Method::Paper: return "paper";
    case Method::Robust: return "robust";
    case Method::None: return "none";
    case Method::Odometry: return "robust+odometry";
  }
  return "?";
}

std::string MethodSpec::label() const {
  if (method != Method::Odometry) return std::string(to_string(method)) + (retry_on_refusal ? ", retry" : "");
  char buf[64];
  std::snprintf(buf, sizeof buf, "robust+odometry (sigma > %.2f m)", trigger_sigma_m);
  return buf;
}

}  // namespace uwb::study
