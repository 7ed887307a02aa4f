// The one exception of the bag library: a one-line reason naming the bag, the file and, where it
// is known, the topic ("run1: run1_0.db3: 12345 bytes, not a whole number of 4096-byte pages: the
// file is truncated").
#pragma once

#include <stdexcept>

namespace uwb::bag {

class BagError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace uwb::bag
