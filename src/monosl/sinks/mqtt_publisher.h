#pragma once

#include <deque>
#include <memory>
#include <mutex>
#include <string>

struct mosquitto;

namespace monosl::sinks {

// Publishes to an MQTT broker (libmosquitto) with QoS 1. Connects in the
// background and reconnects when the broker goes away; messages published
// while it is away wait (up to `max_waiting`) and go when it is back.
class MqttPublisher {
 public:
  // `broker` is host:port. `will_topic` gets `will_payload`, retained, if
  // the connection is lost without a goodbye. Throws monosl::Error for a
  // malformed address.
  MqttPublisher(const std::string& broker, const std::string& client_id, const std::string& will_topic,
                const std::string& will_payload, size_t max_waiting = 10000);
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  void Publish(const std::string& topic, const std::string& payload, bool retain = false);
  bool connected() const;
  size_t waiting() const;
  const std::string& broker() const { return broker_; }

 private:
  struct Message {
    std::string topic, payload;
    bool retain;
  };
  static void OnConnect(struct mosquitto*, void* self, int rc);
  static void OnDisconnect(struct mosquitto*, void* self, int rc);
  bool Send(const Message& m);  // false when not connected
  void SendWaiting();

  std::string broker_;
  struct mosquitto* client_ = nullptr;
  mutable std::mutex mutex_;
  std::deque<Message> waiting_;
  size_t max_waiting_;
  bool connected_ = false;
};

}  // namespace monosl::sinks
