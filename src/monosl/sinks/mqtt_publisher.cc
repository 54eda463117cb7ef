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

constexpr int kKeepAliveS = 30;
constexpr std::chrono::milliseconds kFirstRetry{500}, kLongestRetry{10000};

}  // namespace

MqttPublisher::MqttPublisher(const std::string& broker, const std::string& client_id, const std::string& will_topic,
                             const std::string& will_payload, size_t max_waiting)
    : broker_(broker), will_topic_(will_topic), will_payload_(will_payload), max_waiting_(max_waiting) {
  const size_t colon = broker.rfind(':');
  if (colon == std::string::npos || colon == 0) throw Error("--mqtt must be host:port, got '" + broker + "'");
  host_ = broker.substr(0, colon);
  const double port = ParseNumber(broker.substr(colon + 1), "the MQTT broker's port");
  if (!(port >= 1 && port <= 65535) || port != static_cast<int>(port)) throw Error("the MQTT broker's port must be 1…65535, got '" + broker.substr(colon + 1) + "'");
  port_ = static_cast<int>(port);
  InitialiseLibrary();
  client_ = mosquitto_new(client_id.c_str(), true, this);
  if (!client_) throw Error("cannot make an MQTT client for " + broker);
  mosquitto_threaded_set(client_, true);  // Publish comes from other threads than the loop's
  mosquitto_connect_callback_set(client_, &MqttPublisher::OnConnect);
  mosquitto_disconnect_callback_set(client_, &MqttPublisher::OnDisconnect);
  mosquitto_publish_callback_set(client_, &MqttPublisher::OnPublish);
  mosquitto_will_set(client_, will_topic.c_str(), static_cast<int>(will_payload.size()), will_payload.data(), 1, true);
  thread_ = std::thread(&MqttPublisher::Run, this);
}

MqttPublisher::~MqttPublisher() {
  Close(will_payload_, std::chrono::seconds(2));
  thread_.join();
  mosquitto_destroy(client_);
}

// libmosquitto's own loop thread does not retry a first connection that
// failed, so the loop is ours: connect, run, and after any failure wait
// (0.5 s, doubling up to 10 s) and connect again.
void MqttPublisher::Run() {
  bool have_socket = false, ever = false;
  std::chrono::milliseconds retry = kFirstRetry;
  while (!stopping_) {
    if (!have_socket) {
      // Asynchronous: a broker that does not answer is waited for in the loop, which stops when asked.
      const int rc = ever ? mosquitto_reconnect_async(client_) : mosquitto_connect_async(client_, host_.c_str(), port_, kKeepAliveS);
      if (rc != MOSQ_ERR_SUCCESS) {
        Pause(retry);
        retry = std::min(retry * 2, kLongestRetry);
        continue;
      }
      have_socket = ever = true;
    }
    const int rc = mosquitto_loop(client_, 100, 1);
    bool resend = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      std::swap(resend, just_connected_);
      if (connected_) retry = kFirstRetry;
    }
    if (resend) SendAfterConnecting();
    if (rc != MOSQ_ERR_SUCCESS) {
      have_socket = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        connected_ = false;
      }
      Pause(retry);
      retry = std::min(retry * 2, kLongestRetry);
    }
  }
  // A goodbye: the broker forgets the will. The loop writes the packet out.
  if (have_socket && mosquitto_disconnect(client_) == MOSQ_ERR_SUCCESS) {
    for (int i = 0; i < 20 && mosquitto_loop(client_, 50, 1) == MOSQ_ERR_SUCCESS; ++i) {
    }
  }
}

void MqttPublisher::Pause(std::chrono::milliseconds how_long) {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait_for(lock, how_long, [this] { return stopping_.load(); });
}

void MqttPublisher::OnConnect(struct mosquitto*, void* self, int rc) {
  auto* publisher = static_cast<MqttPublisher*>(self);
  std::lock_guard<std::mutex> lock(publisher->mutex_);
  publisher->connected_ = rc == 0;
  publisher->just_connected_ = rc == 0;
}

void MqttPublisher::OnDisconnect(struct mosquitto*, void* self, int) {
  auto* publisher = static_cast<MqttPublisher*>(self);
  std::lock_guard<std::mutex> lock(publisher->mutex_);
  publisher->connected_ = false;
}

void MqttPublisher::OnPublish(struct mosquitto*, void* self, int) { ++static_cast<MqttPublisher*>(self)->acknowledged_; }

bool MqttPublisher::Send(const Message& m) {
  const int rc = mosquitto_publish(client_, nullptr, m.topic.c_str(), static_cast<int>(m.payload.size()), m.payload.data(), 1, m.retain);
  if (rc == MOSQ_ERR_SUCCESS) ++sent_;
  return rc == MOSQ_ERR_SUCCESS;
}

void MqttPublisher::SendAfterConnecting() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [topic, payload] : retained_) {
    if (!Send({topic, payload, true})) return;
  }
  while (!waiting_.empty() && connected_ && Send(waiting_.front())) waiting_.pop_front();
}

void MqttPublisher::Publish(const std::string& topic, const std::string& payload, bool retain) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) return;
  Message m{topic, payload, retain};
  if (retain) {
    retained_[topic] = payload;  // sent again on every connection
    if (connected_) Send(m);
    return;
  }
  if (waiting_.empty() && connected_ && Send(m)) return;
  waiting_.push_back(std::move(m));
  if (waiting_.size() > max_waiting_) waiting_.pop_front();
}

void MqttPublisher::Close(const std::string& goodbye, std::chrono::milliseconds patience) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return;
    closed_ = true;
    retained_[will_topic_] = goodbye;
    if (connected_) {
      while (!waiting_.empty() && Send(waiting_.front())) waiting_.pop_front();
      Send({will_topic_, goodbye, true});
    }
  }
  const auto deadline = std::chrono::steady_clock::now() + patience;
  while (std::chrono::steady_clock::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!connected_ || acknowledged_ >= sent_) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  stopping_ = true;  // the loop disconnects with a goodbye: the will is not sent
  wake_.notify_all();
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
