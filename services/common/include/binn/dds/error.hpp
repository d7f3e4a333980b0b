#pragma once
#include <stdexcept>
#include <string>

namespace binn::dds {

/// A DDS entity could not be created or used; the message says which and why.
class DdsError : public std::runtime_error {
 public:
  explicit DdsError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace binn::dds
