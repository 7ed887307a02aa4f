#include "leaves.hpp"

#include <algorithm>
#include <cstdio>

namespace uwb::interop {
namespace {

// %.9g and %.17g print every float and double so that it reads back exactly.
std::string real(const char* type, const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return std::string(type) + " " + buf;
}

}  // namespace

void Leaves::add(const std::string& path, bool v) {
  items_.push_back({path, v ? "bool true" : "bool false", !v});
}
void Leaves::add(const std::string& path, uint8_t v) {
  items_.push_back({path, "uint8 " + std::to_string(v), v == 0});
}
void Leaves::add(const std::string& path, uint16_t v) {
  items_.push_back({path, "uint16 " + std::to_string(v), v == 0});
}
void Leaves::add(const std::string& path, uint32_t v) {
  items_.push_back({path, "uint32 " + std::to_string(v), v == 0});
}
void Leaves::add(const std::string& path, int32_t v) {
  items_.push_back({path, "int32 " + std::to_string(v), v == 0});
}
void Leaves::add(const std::string& path, float v) {
  items_.push_back({path, real("float32", "%.9g", v), v == 0.0f});
}
void Leaves::add(const std::string& path, double v, double default_value) {
  items_.push_back({path, real("float64", "%.17g", v), v == default_value});
}
void Leaves::add(const std::string& path, const std::string& v) {
  items_.push_back({path, "string \"" + v + "\"", v.empty()});
}
void Leaves::add_length(const std::string& path, std::size_t n) {
  items_.push_back({path + ".size()", "length " + std::to_string(n), n < 2});
}

::testing::AssertionResult same_leaves(const Leaves& sent, const Leaves& received) {
  const auto& a = sent.items();
  const auto& b = received.items();
  std::string differences;
  int count = 0;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const std::string path = i < a.size() ? a[i].path : b[i].path;
    const std::string want = i < a.size() ? a[i].value : "(missing)";
    const std::string got = i < b.size() ? b[i].value : "(missing)";
    const bool same_path = i < a.size() && i < b.size() && a[i].path == b[i].path;
    if (same_path && want == got) continue;
    ++count;
    differences += "\n  " + path + ": sent " + want + ", received " +
                   (same_path || i >= b.size() ? got : b[i].path + " = " + got);
  }
  if (count == 0) return ::testing::AssertionSuccess() << a.size() << " fields equal";
  return ::testing::AssertionFailure() << count << " of " << a.size()
                                       << " fields differ:" << differences;
}

::testing::AssertionResult no_default_leaf(const Leaves& sample) {
  std::string defaults;
  for (const Leaf& leaf : sample.items())
    if (leaf.is_default) defaults += "\n  " + leaf.path + " = " + leaf.value;
  if (defaults.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "the test sample leaves fields at their default:" << defaults;
}

}  // namespace uwb::interop
