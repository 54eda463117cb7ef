#include "monosl/sinks/line_sink.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>

#include "monosl/core/error.h"

namespace monosl::sinks {
namespace {

// Reads what arrives on `fd` within a second.
std::string ReadAvailable(int fd) {
  std::string text;
  pollfd p{fd, POLLIN, 0};
  while (::poll(&p, 1, 1000) > 0) {
    char buffer[512];
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n <= 0) break;
    text.append(buffer, static_cast<size_t>(n));
    if (!text.empty() && text.back() == '\n' && text.find("second") != std::string::npos) break;
  }
  return text;
}

TEST(LineSink, UdpDatagramsArriveOneLineEach) {
  const int receiver = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(receiver, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(receiver, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  socklen_t length = sizeof address;
  ASSERT_EQ(::getsockname(receiver, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const std::string target = "127.0.0.1:" + std::to_string(ntohs(address.sin_port));

  auto sink = OpenUdpSink(target);
  EXPECT_EQ(sink->description(), "udp " + target);
  ASSERT_TRUE(sink->Send(R"({"frame":0,"event":false})")) << sink->error();
  ASSERT_TRUE(sink->Send("second")) << sink->error();
  char buffer[256];
  ssize_t n = ::recv(receiver, buffer, sizeof buffer, 0);
  EXPECT_EQ(std::string(buffer, n), "{\"frame\":0,\"event\":false}\n");
  n = ::recv(receiver, buffer, sizeof buffer, 0);
  EXPECT_EQ(std::string(buffer, n), "second\n");
  ::close(receiver);
}

TEST(LineSink, SerialLinesReachTheOtherEndOfAPseudoTerminal) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string device = ::ptsname(master);
  auto sink = OpenSerialSink(device + ":9600");
  ASSERT_TRUE(sink->Send("first")) << sink->error();
  ASSERT_TRUE(sink->Send("second")) << sink->error();
  EXPECT_EQ(ReadAvailable(master), "first\nsecond\n");
  ::close(master);
}

TEST(LineSink, BadAddressesAndDevicesAreClearErrors) {
  EXPECT_THROW(OpenUdpSink("no-port-here"), Error);
  EXPECT_THROW(OpenUdpSink(":5005"), Error);
  EXPECT_THROW(OpenUdpSink("host.invalid:5005"), Error);
  EXPECT_THROW(OpenSerialSink("/nonexistent/ttyUSB9"), Error);
  EXPECT_THROW(OpenSerialSink("/dev/null:12345"), Error);  // not a standard baud rate
  EXPECT_THROW(OpenSerialSink("/dev/null:fast"), Error);
  EXPECT_THROW(OpenSerialSink("/dev/null"), Error);        // not a terminal
  try {
    OpenSerialSink("/nonexistent/ttyUSB9");
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ttyUSB9"), std::string::npos);
  }
}

}  // namespace
}  // namespace monosl::sinks
