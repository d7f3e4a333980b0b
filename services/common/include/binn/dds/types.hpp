#pragma once
/// The IDL types (generated from idl/binn.idl) and their type support, in one place.

#include <binn.h>
#include <binnPubSubTypes.h>

#include <string>

#include "binn/dds/error.hpp"
#include "binn/dds/topics.hpp"

namespace binn::dds {

template <class T>
struct PubSubTypeOf;

#define BINN_DDS_TYPE(T)                              \
  template <>                                         \
  struct PubSubTypeOf<binn::msg::T> {                 \
    using type = binn::msg::T##PubSubType;            \
    static constexpr const char* name = "binn::msg::" #T; \
  };
BINN_DDS_TYPE(WorldMap)
BINN_DDS_TYPE(Obstacle)
BINN_DDS_TYPE(Target)
BINN_DDS_TYPE(ClockTick)
BINN_DDS_TYPE(RobotPose)
BINN_DDS_TYPE(Command)
BINN_DDS_TYPE(RobotState)
BINN_DDS_TYPE(CollisionEvent)
BINN_DDS_TYPE(RunSummary)
BINN_DDS_TYPE(LandscapeSlice)
BINN_DDS_TYPE(Intent)
BINN_DDS_TYPE(IntentSet)
#undef BINN_DDS_TYPE

/// @throws DdsError when T is not the topic's type.
template <class T>
void check_type(const TopicSpec& spec) {
  if (std::string(PubSubTypeOf<T>::name) != spec.type)
    throw DdsError(std::string("topic ") + spec.name + " carries " + spec.type + ", not " + PubSubTypeOf<T>::name);
}

}  // namespace binn::dds
