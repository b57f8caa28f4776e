// Deserialising a message from a bag without trusting its array lengths. ROS's own IStream sizes
// a vector by the length the bytes claim before reading any element, so a damaged message
// claiming 2^28 doubles allocates 2 GB before the stream overruns (found by
// fuzz/targets/rosbag.cpp). This stream refuses a length beyond the bytes left: the exact size for
// arrays of fixed-size elements, one byte an element for the others (every element of the
// messages we read takes at least that); everything else is IStream's.
#pragma once

#include <ros/serialization.h>

#include <cstdint>
#include <cstring>
#include <vector>

namespace pipeline::rosbridge {

class BoundedIStream : public ros::serialization::IStream {
 public:
  using IStream::IStream;

  // Generated serialisers call stream.next(field) for each field, so nested messages and their
  // vectors come back here.
  template <class T>
  void next(T& t) {
    ros::serialization::deserialize(*this, t);
  }

  template <class T, class A>
  void next(std::vector<T, A>& v) {
    uint32_t length = 0;
    next(length);
    if constexpr (ros::message_traits::IsSimple<T>::value) {  // IStream's memcpy, with the size checked first
      const uint64_t bytes = uint64_t{length} * sizeof(T);
      if (bytes > getLength()) overrun();
      v.resize(length);
      if (length > 0) std::memcpy(v.data(), advance(static_cast<uint32_t>(bytes)), bytes);
    } else {
      if (length > getLength()) overrun();
      v.resize(length);
      for (auto& element : v) next(element);
    }
  }

 private:
  [[noreturn]] static void overrun() {
    throw ros::serialization::StreamOverrunException("an array claims more elements than the message has bytes");
  }
};

}  // namespace pipeline::rosbridge
