# Where results go live, line by line, as they are measured: UDP, a serial
# port, an MQTT broker. (The results' forms are io/; this only carries them.)
# Without libmosquitto (MONOSL_WITH_MQTT), a publisher says that this monosl has no MQTT.
if(MONOSL_HAS_MQTT)
  set(mqtt_source mqtt_publisher.cc)
else()
  set(mqtt_source mqtt_not_built.cc)
endif()
monosl_module(sinks
  SOURCES line_sink.cc ${mqtt_source}
  HEADERS line_sink.h mqtt_publisher.h
  DEPS monosl_core)
if(MONOSL_HAS_MQTT)
  target_link_libraries(monosl_sinks PRIVATE PkgConfig::MOSQUITTO)
endif()
