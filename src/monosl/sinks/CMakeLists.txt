# Where results go live, line by line, as they are measured: UDP, a serial port.
# (The results' forms are io/; this only carries lines.)
monosl_module(sinks
  SOURCES line_sink.cc
  DEPS monosl_core)
