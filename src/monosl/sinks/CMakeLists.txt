# Where results go live, line by line, as they are measured: UDP, a serial
# port, an MQTT broker. (The results' forms are io/; this only carries them.)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
monosl_module(sinks
  SOURCES line_sink.cc mqtt_publisher.cc
  DEPS monosl_core PkgConfig::MOSQUITTO)
