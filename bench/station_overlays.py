#!/usr/bin/env python3
"""The size of the station's overlays, one monosl against another: each runs
`monosl serve --demo`, measures each module three times and fetches the
overlays; prints the median size per module and the ratio.

    python3 bench/station_overlays.py BEFORE/monosl AFTER/monosl
"""
import json
import re
import shutil
import subprocess
import sys
import tempfile
import urllib.request


def overlay_sizes(monosl):
    folder = tempfile.mkdtemp(prefix="monosl-overlays-")
    server = subprocess.Popen([monosl, "serve", "--demo", "--port", "0", "--data", folder + "/data"], stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True)
    url = None
    for line in server.stdout:
        found = re.search(r"open (http://\S+?)/?$", line.strip())
        if found:
            url = found.group(1)
            break
    sizes = {}
    for module in ["door", "panel", "gripper"]:
        each = []
        for _ in range(3):
            request = urllib.request.Request(f"{url}/api/modules/{module}/measure", data=b"", method="POST")
            result = json.loads(urllib.request.urlopen(request, timeout=300).read())
            each.append(len(urllib.request.urlopen(url + result["overlay"], timeout=60).read()))
        sizes[module] = sorted(each)[1]
    server.terminate()
    server.wait()
    shutil.rmtree(folder, ignore_errors=True)
    return sizes


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    before, after = overlay_sizes(sys.argv[1]), overlay_sizes(sys.argv[2])
    for module in before:
        print(f"{module:8s} overlay median of 3: before {before[module] / 1e3:8.1f} kB   after {after[module] / 1e3:6.1f} kB   "
              f"ratio {before[module] / after[module]:5.1f}x")


if __name__ == "__main__":
    main()
