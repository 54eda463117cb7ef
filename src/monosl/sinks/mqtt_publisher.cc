#include "monosl/sinks/mqtt_publisher.h"

#include <mosquitto.h>

#include "monosl/core/error.h"
#include "monosl/core/number_parsing.h"

namespace monosl::sinks {
namespace {

// mosquitto_lib_init once per process, before the first client.
void InitialiseLibrary() {
  static const int once = mosquitto_lib_init();
  (void)once;
}

}  // namespace

MqttPublisher::MqttPublisher(const std::string& broker, const std::string& client_id, const std::string& will_topic,
                             const std::string& will_payload, size_t max_waiting)
    : broker_(broker), max_waiting_(max_waiting) {
  const size_t colon = broker.rfind(':');
  if (colon == std::string::npos || colon == 0) throw Error("--mqtt must be host:port, got '" + broker + "'");
  const std::string host = broker.substr(0, colon);
  const double port = ParseNumber(broker.substr(colon + 1), "the MQTT broker's port");
  if (!(port >= 1 && port <= 65535) || port != static_cast<int>(port)) throw Error("the MQTT broker's port must be 1…65535, got '" + broker.substr(colon + 1) + "'");
  InitialiseLibrary();
  client_ = mosquitto_new(client_id.c_str(), true, this);
  if (!client_) throw Error("cannot make an MQTT client for " + broker);
  mosquitto_connect_callback_set(client_, &MqttPublisher::OnConnect);
  mosquitto_disconnect_callback_set(client_, &MqttPublisher::OnDisconnect);
  mosquitto_will_set(client_, will_topic.c_str(), static_cast<int>(will_payload.size()), will_payload.data(), 1, true);
  mosquitto_reconnect_delay_set(client_, 1, 10, true);
  // Asynchronous: a broker that is not up yet is tried again, and the station starts anyway.
  const int rc = mosquitto_connect_async(client_, host.c_str(), static_cast<int>(port), 30);
  if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_ERRNO) {
    mosquitto_destroy(client_);
    throw Error("cannot connect to the MQTT broker at " + broker + ": " + mosquitto_strerror(rc));
  }
  mosquitto_loop_start(client_);
}

MqttPublisher::~MqttPublisher() {
  mosquitto_disconnect(client_);
  mosquitto_loop_stop(client_, false);
  mosquitto_destroy(client_);
}

void MqttPublisher::OnConnect(struct mosquitto*, void* self, int rc) {
  auto* publisher = static_cast<MqttPublisher*>(self);
  {
    std::lock_guard<std::mutex> lock(publisher->mutex_);
    publisher->connected_ = rc == 0;
  }
  if (rc == 0) publisher->SendWaiting();
}

void MqttPublisher::OnDisconnect(struct mosquitto*, void* self, int) {
  auto* publisher = static_cast<MqttPublisher*>(self);
  std::lock_guard<std::mutex> lock(publisher->mutex_);
  publisher->connected_ = false;
}

bool MqttPublisher::Send(const Message& m) {
  const int rc = mosquitto_publish(client_, nullptr, m.topic.c_str(), static_cast<int>(m.payload.size()), m.payload.data(), 1, m.retain);
  return rc == MOSQ_ERR_SUCCESS;
}

void MqttPublisher::SendWaiting() {
  std::lock_guard<std::mutex> lock(mutex_);
  while (!waiting_.empty() && connected_ && Send(waiting_.front())) waiting_.pop_front();
}

void MqttPublisher::Publish(const std::string& topic, const std::string& payload, bool retain) {
  std::lock_guard<std::mutex> lock(mutex_);
  Message m{topic, payload, retain};
  if (waiting_.empty() && connected_ && Send(m)) return;
  waiting_.push_back(std::move(m));
  if (waiting_.size() > max_waiting_) waiting_.pop_front();
}

bool MqttPublisher::connected() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return connected_;
}

size_t MqttPublisher::waiting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return waiting_.size();
}

}  // namespace monosl::sinks
