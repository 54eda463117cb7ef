// MqttPublisher in a build without MQTT (MONOSL_WITH_MQTT off): a station
// asked to publish says in one line that this monosl cannot.
#include "monosl/core/build_parts.h"
#include "monosl/sinks/mqtt_publisher.h"

namespace monosl::sinks {

MqttPublisher::MqttPublisher(const std::string& broker, const std::string&, const std::string&, const std::string&,
                             size_t max_waiting)
    : broker_(broker), max_waiting_(max_waiting) {
  build::RequirePart("mqtt");
}

MqttPublisher::~MqttPublisher() = default;
void MqttPublisher::Publish(const std::string&, const std::string&, bool) {}
bool MqttPublisher::connected() const { return false; }
size_t MqttPublisher::waiting() const { return 0; }

}  // namespace monosl::sinks
