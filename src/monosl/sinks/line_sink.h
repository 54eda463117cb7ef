#pragma once

#include <memory>
#include <string>

namespace monosl::sinks {

// Where measurement lines go besides stdout: the link to a gripper or PLC
// controller (thesis 4.3: the slip signal sent over a serial port).
class LineSink {
 public:
  virtual ~LineSink() = default;
  // Sends one line (a newline is added). False when it could not be sent;
  // `error()` then says why.
  virtual bool Send(const std::string& line) = 0;
  virtual std::string error() const = 0;
  virtual std::string description() const = 0;
};

// "host:port" (IPv4, IPv6 in brackets, or a name): one datagram per line.
// Throws monosl::Error when the address does not resolve.
std::unique_ptr<LineSink> OpenUdpSink(const std::string& address);

// "device[:baud]", e.g. /dev/ttyUSB0:115200 (default 115200, 8N1, raw).
// Throws monosl::Error when the device cannot be opened or the baud rate is not a standard one.
std::unique_ptr<LineSink> OpenSerialSink(const std::string& device_and_baud);

}  // namespace monosl::sinks
