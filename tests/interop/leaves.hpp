// A message flattened to its leaves: one (path, typed value) per primitive field, array element
// and sequence length, e.g. "anchors[1].covariance[4]" = "float64 0.375". Both DDS stacks' C and
// C++ types flatten to the same list when they carry the same data, so a comparison names the
// exact field that did not make it across.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace uwb::interop {

struct Leaf {
  std::string path;
  std::string value;  // type name and value, exact ("uint16 513", "float32 1.25", "string \"net0\"")
  bool is_default;    // the value a default-constructed message has there
};

class Leaves {
 public:
  void add(const std::string& path, bool v);
  void add(const std::string& path, uint8_t v);
  void add(const std::string& path, uint16_t v);
  void add(const std::string& path, uint32_t v);
  void add(const std::string& path, int32_t v);
  void add(const std::string& path, float v);
  // `default_value`: what the IDL's @default gives (geometry_msgs/Quaternion.w is 1).
  void add(const std::string& path, double v, double default_value = 0.0);
  void add(const std::string& path, const std::string& v);
  // A sequence's length. It counts as default with fewer than two elements: one element could
  // not show an element mixed up with another.
  void add_length(const std::string& path, std::size_t n);

  const std::vector<Leaf>& items() const { return items_; }

 private:
  std::vector<Leaf> items_;
};

// Every leaf of `received` equals the same leaf of `sent`; the failure lists every difference.
::testing::AssertionResult same_leaves(const Leaves& sent, const Leaves& received);
// No leaf has its default value (so a field that silently fell back to its default is caught).
::testing::AssertionResult no_default_leaf(const Leaves& sample);

}  // namespace uwb::interop
