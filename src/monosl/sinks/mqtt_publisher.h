#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

struct mosquitto;

namespace monosl::sinks {

// Publishes to an MQTT broker (libmosquitto) with QoS 1. Its own thread
// connects and reconnects whenever the broker is not there, from the first
// attempt on (a broker that boots after the station is found when it comes).
// Messages published while it is away wait (up to `max_waiting`) and go when
// it is back. Retained messages are the publisher's state: the newest per
// topic is published again on every connection, since a broker that
// restarted may have forgotten them.
class MqttPublisher {
 public:
  // `broker` is host:port. `will_topic` gets `will_payload`, retained, if
  // the connection is lost without a goodbye. Throws monosl::Error for a
  // malformed address.
  MqttPublisher(const std::string& broker, const std::string& client_id, const std::string& will_topic,
                const std::string& will_payload, size_t max_waiting = 10000);
  // Closes with the will's payload as the goodbye, if Close was not called.
  ~MqttPublisher();
  MqttPublisher(const MqttPublisher&) = delete;
  MqttPublisher& operator=(const MqttPublisher&) = delete;

  void Publish(const std::string& topic, const std::string& payload, bool retain = false);
  // Publishes `goodbye` retained on the will's topic after everything that
  // waits, gives the broker up to `patience` to acknowledge it all, and
  // disconnects. Nothing is published after it.
  void Close(const std::string& goodbye, std::chrono::milliseconds patience);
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
  static void OnPublish(struct mosquitto*, void* self, int mid);
  void Run();
  bool Send(const Message& m);   // false when libmosquitto refuses it (not connected)
  void SendAfterConnecting();    // the retained state, then what waits
  void Pause(std::chrono::milliseconds how_long);  // returns early when stopping

  std::string broker_, host_, will_topic_, will_payload_;
  int port_ = 0;
  struct mosquitto* client_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Message> waiting_;
  std::map<std::string, std::string> retained_;  // topic → newest payload
  size_t max_waiting_;
  bool connected_ = false;       // the broker accepted the connection (CONNACK)
  bool just_connected_ = false;  // the state is to be sent again
  bool closed_ = false;
  std::atomic<bool> stopping_{false};
  std::atomic<uint64_t> sent_{0}, acknowledged_{0};
  std::thread thread_;
};

}  // namespace monosl::sinks
