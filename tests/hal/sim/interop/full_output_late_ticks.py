#!/usr/bin/env python3
"""Late ticks of `cgrasp ur sim` while one client takes the guide's full output set at 500 Hz.

Every output of the guide's e-Series table (324 names, in the guide client's recipes of at most
2048 bytes) for 10 s, then the simulator's own counters. A measurement, not a test: run it on an
idle machine (docs/benchmarks.md).
Usage: full_output_late_ticks.py CGRASP_TOOL [--realtime-priority P]
"""

import json
import subprocess
import sys
import time

import rtde_guide_client as guide

rtde = guide.rtde


def main():
    tool, extra = sys.argv[1], sys.argv[2:]
    sim = subprocess.Popen([tool, "ur", "sim", "--port", "0", "--script-port", "0", "--duration", "14", "--json"] + extra,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    port = None
    for line in sim.stderr:  # the simulator logs its ephemeral ports
        if "RTDE" in line and "script" in line:
            port = int(line.split("RTDE ")[1].split(",")[0])
            break
    c = guide.connect(port)
    names = [n for n in guide.OUTPUTS if n != "timestamp"]
    names += [f"output_int_register_{i}" for i in range(48)] + [f"output_double_register_{i}" for i in range(48)]
    names += [f"output_bit_register_{i}" for i in range(64, 128)]
    names += [f"input_int_register_{i}" for i in range(48)] + [f"input_double_register_{i}" for i in range(48)]
    recipes = [guide.setup_outputs(c, group)[0] for group in guide.recipes_of(names, prefix=["timestamp"])]
    c.send(rtde.pack(rtde.START))
    assert c.receive_type(rtde.START) == b"\x01", "START refused"
    packages, end = 0, time.monotonic() + 10.0
    while time.monotonic() < end:
        c.receive_type(rtde.DATA_PACKAGE, timeout_s=2.0)
        packages += 1
    c.close()
    counters = json.loads(sim.communicate(timeout=20)[0])
    print(f"{len(names) + 1} outputs in recipes {recipes}: {packages} data packages in 10 s; simulator over "
          f"{counters['robot_time_s']:.1f} s: late ticks {counters['late_ticks']}, SCHED_FIFO {counters['realtime']}")


if __name__ == "__main__":
    main()
