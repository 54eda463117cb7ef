# The measurement station run by monosl-serve.service (monosl serve --config
# this file). Every key is described in docs/station.md and monosl-serve(1);
# a key not known there is refused. As shipped, one simulated gap & flush
# module, so that the service starts and its page shows measurements: replace
# its sensor and source with your sensor file and camera, then
#   systemctl restart monosl-serve
station: station1
listen: 127.0.0.1            # beyond localhost a token file is required (token_file)
port: 8080
data: /var/lib/monosl        # the SQLite store, overlays and kept frames
# db: postgresql://gauge@db.plant/results
# mqtt: broker.plant:1883
# token_file: /etc/monosl/token.txt
keep_overlays: 500
modules:
  - name: joint
    measure: gapflush
    sensor: thesis            # a sensor file (/etc/monosl/sensors/….yaml) or a built-in sensor
    source: sim:gapflush?gap=4.1&flush=0.3&frames=40&sweep=8   # e.g. aravis:CAMERA-ID (monosl camera list)
    trigger: request
    tolerances:
      gap_mm: {nominal: 4.0, tolerance: 0.2}
      flush_mm: {nominal: 0.3, tolerance: 0.15}
