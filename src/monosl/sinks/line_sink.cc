#include "monosl/sinks/line_sink.h"

#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>

#include "monosl/core/error.h"
#include "monosl/core/number_parsing.h"

namespace monosl::sinks {
namespace {

class UdpSink : public LineSink {
 public:
  UdpSink(int socket, const sockaddr_storage& to, socklen_t length, std::string address)
      : socket_(socket), to_(to), length_(length), address_(std::move(address)) {}
  ~UdpSink() override { ::close(socket_); }
  bool Send(const std::string& line) override {
    const std::string datagram = line + "\n";
    if (::sendto(socket_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to_), length_) < 0) {
      error_ = std::strerror(errno);
      return false;
    }
    return true;
  }
  std::string error() const override { return error_; }
  std::string description() const override { return "udp " + address_; }

 private:
  int socket_;
  sockaddr_storage to_;
  socklen_t length_;
  std::string address_, error_;
};

class SerialSink : public LineSink {
 public:
  SerialSink(int fd, std::string device) : fd_(fd), device_(std::move(device)) {}
  ~SerialSink() override { ::close(fd_); }
  bool Send(const std::string& line) override {
    const std::string text = line + "\n";
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error_ = n < 0 ? std::strerror(errno) : "the device accepted no data";
        return false;
      }
      done += static_cast<size_t>(n);
    }
    return true;
  }
  std::string error() const override { return error_; }
  std::string description() const override { return "serial " + device_; }

 private:
  int fd_;
  std::string device_, error_;
};

speed_t BaudConstant(int baud) {
  static const std::map<int, speed_t> rates = {{1200, B1200},     {2400, B2400},     {4800, B4800},   {9600, B9600},
                                               {19200, B19200},   {38400, B38400},   {57600, B57600}, {115200, B115200},
                                               {230400, B230400}, {460800, B460800}, {921600, B921600}};
  const auto found = rates.find(baud);
  if (found == rates.end()) {
    throw Error("serial: " + std::to_string(baud) + " is not a standard baud rate (9600, 19200, 38400, 57600, 115200, 230400, …)");
  }
  return found->second;
}

}  // namespace

std::unique_ptr<LineSink> OpenUdpSink(const std::string& address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == address.size()) {
    throw Error("udp: '" + address + "' is not host:port (e.g. 192.168.0.10:5005)");
  }
  std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  const bool digits = !port.empty() && port.size() <= 5 && port.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(port) < 1 || std::stoi(port) > 65535) {
    throw Error("udp: the port in '" + address + "' must be 1…65535");
  }
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  addrinfo hints{};
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int status = ::getaddrinfo(host.c_str(), port.c_str(), &hints, &found);
  if (status != 0) throw Error("udp: cannot resolve '" + address + "': " + ::gai_strerror(status));
  const int s = ::socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  if (s < 0) {
    ::freeaddrinfo(found);
    throw Error(std::string("udp: cannot open a socket: ") + std::strerror(errno));
  }
  sockaddr_storage to{};
  std::memcpy(&to, found->ai_addr, found->ai_addrlen);
  const socklen_t length = found->ai_addrlen;
  ::freeaddrinfo(found);
  return std::make_unique<UdpSink>(s, to, length, address);
}

std::unique_ptr<LineSink> OpenSerialSink(const std::string& device_and_baud) {
  std::string device = device_and_baud;
  int baud = 115200;
  const size_t colon = device_and_baud.rfind(':');
  if (colon != std::string::npos) {
    device = device_and_baud.substr(0, colon);
    try {
      baud = ParseInteger(device_and_baud.substr(colon + 1), "serial baud rate");
    } catch (const Error&) {
      throw Error("serial: '" + device_and_baud + "' is not device[:baud] (e.g. /dev/ttyUSB0:115200)");
    }
  }
  const speed_t speed = BaudConstant(baud);
  // A FIFO or a file would block or fill up; only a terminal device is a serial port.
  struct stat info {};
  if (::stat(device.c_str(), &info) != 0) throw Error("serial: cannot open " + device + ": " + std::strerror(errno));
  if (!S_ISCHR(info.st_mode)) throw Error("serial: " + device + " is not a serial device (give one such as /dev/ttyUSB0)");
  // O_NONBLOCK: opening a port whose modem lines are down would otherwise wait for carrier.
  const int fd = ::open(device.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) {
    throw Error("serial: cannot open " + device + ": " + std::strerror(errno) +
                (errno == EACCES ? " (add yourself to the 'dialout' group)" : ""));
  }
  termios tty{};
  if (::tcgetattr(fd, &tty) != 0 || ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
    ::close(fd);
    throw Error("serial: " + device + " is not a serial device");
  }
  ::cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL;
  ::cfsetospeed(&tty, speed);
  ::cfsetispeed(&tty, speed);
  if (::tcsetattr(fd, TCSANOW, &tty) != 0) {
    ::close(fd);
    throw Error("serial: cannot configure " + device + ": " + std::strerror(errno));
  }
  return std::make_unique<SerialSink>(fd, device + " at " + std::to_string(baud) + " baud");
}

}  // namespace monosl::sinks
