// A message as the bytes rmw_fastrtps_cpp puts on the wire and rosbag2 stores: CDR with its 4-byte
// encapsulation header, from the fastddsgen PubSubTypes (serialize() writes the encapsulation).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <vector>

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace uwb::dds {

template <typename PubSubType>
std::vector<uint8_t> to_cdr(const typename PubSubType::type& message) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&message);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) throw std::runtime_error(std::string("cannot serialize a ") + type.getName());
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

// False when the bytes are not a whole message of this type (cut short, a bad encapsulation).
template <typename PubSubType>
bool from_cdr(const uint8_t* bytes, std::size_t size, typename PubSubType::type& message) {
  if (size < 4 || size > 0xFFFFFFF0u) return false;
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  std::memcpy(payload.data, bytes, size);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type.deserialize(&payload, &message);
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;  // e.g. BadParamException: an encapsulation that is not CDR
  } catch (const std::exception&) {
    return false;  // e.g. std::bad_alloc or std::length_error from a corrupt length
  }
}

template <typename PubSubType>
bool from_cdr(const std::vector<uint8_t>& bytes, typename PubSubType::type& message) {
  return from_cdr<PubSubType>(bytes.data(), bytes.size(), message);
}

}  // namespace uwb::dds
