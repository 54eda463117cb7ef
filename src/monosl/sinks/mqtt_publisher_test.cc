#include "monosl/sinks/mqtt_publisher.h"

#include <gtest/gtest.h>

#include <string>

#include "monosl/core/build_parts.h"
#include "monosl/core/error.h"

namespace monosl::sinks {
namespace {

TEST(MqttPublisher, IsRefusedInOneLineWithoutMqtt) {
  if (MONOSL_WITH_MQTT) GTEST_SKIP() << "this monosl has MQTT (the station's tests publish to a broker)";
  std::string message;
  try {
    MqttPublisher publisher("broker.plant:1883", "station1", "monosl/station1/status", "offline");
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message.rfind("monosl was built without MQTT (MONOSL_WITH_MQTT", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace
}  // namespace monosl::sinks
