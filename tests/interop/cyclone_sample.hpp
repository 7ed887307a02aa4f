// A Cyclone DDS C sample that owns what it points to (strings, sequence buffers) and frees it
// with the type's descriptor, so the test never leaks or double-frees generated C structs.
#pragma once

#include <dds/dds.h>

#include <cstring>
#include <type_traits>

namespace uwb::interop {

template <typename T>
class CycloneSample {
  static_assert(std::is_trivially_copyable_v<T>, "Cyclone samples are plain C structs");

 public:
  explicit CycloneSample(const dds_topic_descriptor_t& descriptor) : descriptor_(&descriptor) {
    std::memset(&value_, 0, sizeof value_);
  }
  ~CycloneSample() { dds_sample_free(&value_, descriptor_, DDS_FREE_CONTENTS); }
  CycloneSample(CycloneSample&& other) noexcept : descriptor_(other.descriptor_) {
    std::memcpy(&value_, &other.value_, sizeof value_);
    std::memset(&other.value_, 0, sizeof other.value_);
  }
  CycloneSample(const CycloneSample&) = delete;
  CycloneSample& operator=(const CycloneSample&) = delete;
  CycloneSample& operator=(CycloneSample&& other) noexcept {
    if (this != &other) {
      dds_sample_free(&value_, descriptor_, DDS_FREE_CONTENTS);
      descriptor_ = other.descriptor_;
      std::memcpy(&value_, &other.value_, sizeof value_);
      std::memset(&other.value_, 0, sizeof other.value_);
    }
    return *this;
  }

  T& get() { return value_; }
  const T& get() const { return value_; }
  const dds_topic_descriptor_t& descriptor() const { return *descriptor_; }

 private:
  const dds_topic_descriptor_t* descriptor_;
  T value_;
};

}  // namespace uwb::interop
