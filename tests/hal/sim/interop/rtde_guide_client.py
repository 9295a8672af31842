#!/usr/bin/env python3
"""`cgrasp ur sim` against clients written from UR's RTDE guide (rtde_spec.py, Python only).

1. Every output of the guide's e-Series table, subscribed at 500 Hz in recipes of at most 2048
   bytes of names, 1000 samples of each: the guide's types, finite values, timestamps one
   period apart; a name the guide does not list is NOT_FOUND.
2. Every input written and read back through the outputs that report it.
3. Four hostile clients (idle, flooding, oversized setup, garbage) beside a well-behaved one,
   whose samples must all arrive (no robot-time gap) and arrive in time.
4. Protocol version 1, and the CB3 profile (`--cb3`).
Usage: rtde_guide_client.py [LAUNCHER...] CGRASP_TOOL
"""

import math
import multiprocessing
import os
import random
import re
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "ur", "interop"))
import rtde_spec as rtde  # noqa: E402
from checks import check, exit_code  # noqa: E402

# The guide's e-Series output table (PolyScope 5.x), registers apart.
OUTPUTS = {
    "timestamp": "DOUBLE", "target_q": "VECTOR6D", "target_qd": "VECTOR6D", "target_qdd": "VECTOR6D",
    "target_current": "VECTOR6D", "target_moment": "VECTOR6D", "actual_q": "VECTOR6D", "actual_qd": "VECTOR6D",
    "actual_current": "VECTOR6D", "joint_control_output": "VECTOR6D", "actual_TCP_pose": "VECTOR6D",
    "actual_TCP_speed": "VECTOR6D", "actual_TCP_force": "VECTOR6D", "target_TCP_pose": "VECTOR6D",
    "target_TCP_speed": "VECTOR6D", "actual_digital_input_bits": "UINT64", "joint_temperatures": "VECTOR6D",
    "actual_execution_time": "DOUBLE", "robot_mode": "INT32", "joint_mode": "VECTOR6INT32",
    "safety_mode": "INT32", "safety_status": "INT32", "actual_tool_accelerometer": "VECTOR3D",
    "speed_scaling": "DOUBLE", "target_speed_fraction": "DOUBLE", "actual_momentum": "DOUBLE",
    "actual_main_voltage": "DOUBLE", "actual_robot_voltage": "DOUBLE", "actual_robot_current": "DOUBLE",
    "actual_joint_voltage": "VECTOR6D", "actual_digital_output_bits": "UINT64", "runtime_state": "UINT32",
    "elbow_position": "VECTOR3D", "elbow_velocity": "VECTOR3D", "robot_status_bits": "UINT32",
    "safety_status_bits": "UINT32", "analog_io_types": "UINT32", "standard_analog_input0": "DOUBLE",
    "standard_analog_input1": "DOUBLE", "standard_analog_output0": "DOUBLE", "standard_analog_output1": "DOUBLE",
    "io_current": "DOUBLE", "euromap67_input_bits": "UINT32", "euromap67_output_bits": "UINT32",
    "euromap67_24V_voltage": "DOUBLE", "euromap67_24V_current": "DOUBLE", "tool_mode": "UINT32",
    "tool_analog_input_types": "UINT32", "tool_analog_input0": "DOUBLE", "tool_analog_input1": "DOUBLE",
    "tool_output_voltage": "INT32", "tool_output_current": "DOUBLE", "tool_temperature": "DOUBLE",
    "tcp_force_scalar": "DOUBLE", "output_bit_registers0_to_31": "UINT32",
    "output_bit_registers32_to_63": "UINT32", "input_bit_registers0_to_31": "UINT32",
    "input_bit_registers32_to_63": "UINT32", "tool_output_mode": "UINT8", "tool_digital_output0_mode": "UINT8",
    "tool_digital_output1_mode": "UINT8", "payload": "DOUBLE", "payload_cog": "VECTOR3D",
    "payload_inertia": "VECTOR6D", "script_control_line": "UINT32", "ft_raw_wrench": "VECTOR6D",
    "joint_position_deviation_ratio": "DOUBLE", "collision_detection_ratio": "DOUBLE",
}
E_SERIES_ONLY = ["tool_output_mode", "ft_raw_wrench", "payload", "joint_position_deviation_ratio"]
RATE_HZ = 500.0
PERIOD_S = 1.0 / RATE_HZ


def start_sim(command, extra=()):
    sim = subprocess.Popen(command + ["ur", "sim", "--port", "0", "--script-port", "0", "--duration", "120",
                                      *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = sim.stdout.readline()
    match = re.search(r"RTDE [0-9.]+:(\d+)", line)
    if not match:
        sim.kill()
        raise SystemExit(f"cgrasp ur sim did not say its port: {line!r} {sim.stderr.read()}")
    # Drain its log so a full pipe never blocks it.
    threading.Thread(target=sim.stderr.read, daemon=True).start()
    return sim, int(match.group(1))


def stop_sim(sim):
    sim.send_signal(signal.SIGTERM)
    try:
        sim.communicate(timeout=20)
    except subprocess.TimeoutExpired:
        sim.kill()
        sim.communicate()
        check(False, "cgrasp ur sim stops on SIGTERM")
    check(sim.returncode == 0, f"cgrasp ur sim exits 0 (exit {sim.returncode})")


def connect(port, version=2):
    c = rtde.Connection.connect("127.0.0.1", port, timeout_s=10.0)
    c.send(rtde.pack(rtde.REQUEST_PROTOCOL_VERSION, struct.pack(">H", version)))
    check(c.receive_type(rtde.REQUEST_PROTOCOL_VERSION) == b"\x01", f"protocol version {version} accepted")
    return c


def setup_outputs(c, names, frequency_hz=RATE_HZ):
    c.send(rtde.pack(rtde.SETUP_OUTPUTS, struct.pack(">d", frequency_hz) + ",".join(names).encode()))
    return rtde.parse_setup_reply(c.receive_type(rtde.SETUP_OUTPUTS))


def recipes_of(names, prefix=(), limit_bytes=2048):
    """Names in groups, each after the prefix, whose comma-joined text stays within the guide's limit."""
    groups, group = [], list(prefix)
    for n in names:
        if len(group) > len(prefix) and len(",".join(group + [n])) > limit_bytes:
            groups.append(group)
            group = list(prefix)
        group.append(n)
    return groups + [group]


def every_output(port):
    c = connect(port)
    names = [n for n in OUTPUTS if n != "timestamp"]
    names += [f"output_int_register_{i}" for i in range(48)] + [f"output_double_register_{i}" for i in range(48)]
    names += [f"output_bit_register_{i}" for i in range(64, 128)]
    names += [f"input_int_register_{i}" for i in range(48)] + [f"input_double_register_{i}" for i in range(48)]
    expected = {**OUTPUTS}
    for n in names:
        expected.setdefault(n, rtde.register_type(n, "output") or rtde.register_type(n, "input"))
    recipes = {}
    expected["timestamp"] = "DOUBLE"
    for group in recipes_of(names, prefix=["timestamp"]):
        recipe_id, types = setup_outputs(c, group)
        ok = recipe_id != 0 and types == [expected[n] for n in group]
        check(ok, f"recipe {recipe_id} of {len(group)} outputs ({len(','.join(group))} bytes of names) has the guide's types")
        if ok:
            recipes[recipe_id] = (group, types, rtde.data_format(types))
    check(sum(len(g) - 1 for g, _, _ in recipes.values()) == len(names),
          f"all {len(names) + 1} outputs subscribed in {len(recipes)} recipes, each with the timestamp")
    recipe_id, types = setup_outputs(c, ["timestamp", "actual_tcp_pose", "no_such_field"])
    check(recipe_id == 0 and types == ["DOUBLE", "NOT_FOUND", "NOT_FOUND"], f"names not in the guide: {types}")

    c.send(rtde.pack(rtde.START))
    check(c.receive_type(rtde.START) == b"\x01", "start accepted")
    rows = {rid: [] for rid in recipes}
    deadline = time.monotonic() + 30.0
    while min(len(r) for r in rows.values()) < 1000 and time.monotonic() < deadline:
        payload = c.receive_type(rtde.DATA_PACKAGE)
        group, types, fmt = recipes[payload[0]]
        if len(payload) - 1 != struct.calcsize(fmt):
            check(False, f"data package of recipe {payload[0]}: {len(payload) - 1} bytes, want {struct.calcsize(fmt)}")
            break
        rows[payload[0]].append(rtde.unflatten(types, struct.unpack(fmt, payload[1:])))
    c.send(rtde.pack(rtde.PAUSE))
    c.receive_type(rtde.PAUSE, timeout_s=5.0)
    c.close()
    for rid, samples in rows.items():
        group, types, _ = recipes[rid]
        check(len(samples) >= 1000, f"recipe {rid}: {len(samples)} samples at {RATE_HZ:g} Hz")
        steps = [b[0] - a[0] for a, b in zip(samples, samples[1:])]
        check(steps and all(abs(s - PERIOD_S) < 1e-9 for s in steps),
              f"recipe {rid}: every timestamp step one period (max {max(steps) * 1e3:.3f} ms)")
        flat = [x for row in samples for v in row for x in (v if isinstance(v, list) else [v])]
        check(all(math.isfinite(x) for x in flat), f"recipe {rid}: every value finite")
    first = rows[min(rows)][-1]
    values = dict(zip(recipes[min(rows)][0], first))
    pose = values["actual_TCP_pose"]
    check(0.1 < math.dist(pose[:3], [0, 0, 0]) < 0.95 and math.dist(pose[3:], [0, 0, 0]) <= math.pi + 1e-9,
          f"actual_TCP_pose within reach, rotation vector angle <= pi: {[round(x, 4) for x in pose]}")
    check(values["joint_mode"] == [253] * 6 and values["safety_status"] == 1 and values["robot_mode"] == 7,
          "joint modes RUNNING, safety status NORMAL, robot RUNNING")
    check(abs(math.dist(values["actual_tool_accelerometer"], [0, 0, 0]) - 9.81) < 1e-6, "tool accelerometer: gravity")


def every_input(port):
    writer, reader = connect(port), connect(port)
    inputs = {"speed_slider_mask": ("UINT32", 1), "speed_slider_fraction": ("DOUBLE", 0.75),
              "standard_digital_output_mask": ("UINT8", 0xFF), "standard_digital_output": ("UINT8", 0xA5),
              "configurable_digital_output_mask": ("UINT8", 0x0F), "configurable_digital_output": ("UINT8", 0x03),
              "standard_analog_output_mask": ("UINT8", 3), "standard_analog_output_type": ("UINT8", 2),
              "standard_analog_output_0": ("DOUBLE", 0.5), "standard_analog_output_1": ("DOUBLE", 0.1),
              "input_bit_registers0_to_31": ("UINT32", 0xDEADBEEF), "input_bit_registers32_to_63": ("UINT32", 7),
              "external_force_torque": ("VECTOR6D", [1.0, 2.0, 2.0, 0.1, 0.2, 0.3])}
    registers = {**{f"input_int_register_{i}": ("INT32", 1000 - i) for i in range(48)},
                 **{f"input_double_register_{i}": ("DOUBLE", i / 8) for i in range(48)},
                 **{f"input_bit_register_{i}": ("BOOL", i % 3 == 0) for i in range(64, 128)}}
    groups = []
    for group in recipes_of(list(inputs) + list(registers)):
        writer.send(rtde.pack(rtde.SETUP_INPUTS, ",".join(group).encode()))
        rid, types = rtde.parse_setup_reply(writer.receive_type(rtde.SETUP_INPUTS))
        want = [{**inputs, **registers}[n][0] for n in group]
        check(rid != 0 and types == want, f"input recipe {rid} of {len(group)} inputs has the guide's types")
        groups.append((rid, group, types))
    writer.send(rtde.pack(rtde.START))
    check(writer.receive_type(rtde.START) == b"\x01", "writer started")
    for rid, group, types in groups:
        values = [{**inputs, **registers}[n][1] for n in group]
        writer.send(rtde.pack(rtde.DATA_PACKAGE, struct.pack(">B", rid) +
                              struct.pack(rtde.data_format(types), *rtde.flatten(values))))
    reads = ["actual_digital_output_bits", "target_speed_fraction", "speed_scaling", "standard_analog_output0",
             "standard_analog_output1", "analog_io_types", "input_bit_registers0_to_31", "input_bit_registers32_to_63",
             "actual_TCP_force", "tcp_force_scalar"]
    reg_names = list(registers)
    read_groups = [["timestamp"] + reads] + recipes_of(reg_names, prefix=["timestamp"])
    read_recipes = {}
    for group in read_groups:
        rid, types = setup_outputs(reader, group, 125.0)
        read_recipes[rid] = (group, types)
    reader.send(rtde.pack(rtde.START))
    reader.receive_type(rtde.START)
    # Read until every written value shows (TCP may hold a small package back a while).
    latest = {}
    deadline = time.monotonic() + 5.0
    while time.monotonic() < deadline:
        payload = reader.receive_type(rtde.DATA_PACKAGE)
        group, types = read_recipes[payload[0]]
        latest.update(zip(group, rtde.unflatten(types, struct.unpack(rtde.data_format(types), payload[1:]))))
        if all(latest.get(n) == registers[n][1] for n in reg_names) and latest.get("tcp_force_scalar") == 3.0:
            break
    check(latest.get("actual_digital_output_bits") == 0xA5 | (0x03 << 8),
          f"digital outputs: standard 0xA5, configurable 0x03 -> {latest.get('actual_digital_output_bits', 0):#x}")
    check(latest.get("target_speed_fraction") == 0.75 and latest.get("speed_scaling") == 0.75, "speed slider 0.75")
    check(abs(latest.get("standard_analog_output0", -1) - (0.004 + 0.016 * 0.5)) < 1e-12 and
          abs(latest.get("standard_analog_output1", -1) - 1.0) < 1e-12 and latest.get("analog_io_types") == 2 << 2,
          "analog output 0 current 12 mA, output 1 voltage 1 V")
    check(latest.get("input_bit_registers0_to_31") == 0xDEADBEEF and latest.get("input_bit_registers32_to_63") == 7,
          "bit register words read back")
    check(latest.get("actual_TCP_force") == [1.0, 2.0, 2.0, 0.1, 0.2, 0.3] and latest.get("tcp_force_scalar") == 3.0,
          "external force/torque in actual_TCP_force")
    wrong = [n for n in reg_names if latest.get(n) != registers[n][1]]
    check(not wrong, f"all {len(reg_names)} input registers read back ({len(wrong)} differ: "
          f"{[(n, latest.get(n), registers[n][1]) for n in wrong[:3]]}, read recipes {list(read_recipes)})")
    writer.close()
    reader.close()


def hostile_clients(port, stop):
    """The four hostile clients, run in a child process until stop is set."""
    hostile = []
    idle = socket.create_connection(("127.0.0.1", port))
    hostile.append(idle)

    def flood():
        s = socket.create_connection(("127.0.0.1", port))
        hostile.append(s)
        burst = rtde.pack(rtde.GET_URCONTROL_VERSION) * 4096
        try:
            while not stop.is_set():
                s.sendall(burst)
        except OSError:
            pass

    def oversized():
        s = socket.create_connection(("127.0.0.1", port))
        hostile.append(s)
        s.sendall(rtde.pack(rtde.REQUEST_PROTOCOL_VERSION, struct.pack(">H", 2)))
        names = ",".join(["actual_q"] * 7000).encode()[:65000]
        try:
            while not stop.is_set():
                s.sendall(rtde.pack(rtde.SETUP_OUTPUTS, struct.pack(">d", 500.0) + names))
                time.sleep(0.01)
        except OSError:
            pass

    def garbage():
        rng = random.Random(15)
        try:
            while not stop.is_set():
                s = socket.create_connection(("127.0.0.1", port))
                s.sendall(bytes(rng.randrange(256) for _ in range(4096)))
                time.sleep(0.02)
                s.close()
        except OSError:
            pass

    for f in (flood, oversized, garbage):
        threading.Thread(target=f, daemon=True).start()
    stop.wait()
    for s in hostile:
        s.close()


def hostile_neighbours(port):
    # The hostile clients get their own process: in this one their threads would hold the
    # interpreter lock (handed over every 5 ms) while the well-behaved client's reader waits.
    ctx = multiprocessing.get_context("fork")
    stop = ctx.Event()
    attackers = ctx.Process(target=hostile_clients, args=(port, stop), daemon=True)
    attackers.start()
    time.sleep(0.3)
    good = connect(port)
    rid, types = setup_outputs(good, ["timestamp", "actual_q"])
    good.send(rtde.pack(rtde.START))
    check(good.receive_type(rtde.START) == b"\x01", "the well-behaved client starts beside four hostile ones")
    stamps, arrivals = [], []
    while len(stamps) < 2500:
        payload = good.receive_type(rtde.DATA_PACKAGE, timeout_s=2.0)
        arrivals.append(time.monotonic())
        stamps.append(struct.unpack(">d", payload[1:9])[0])
    stop.set()
    attackers.join(5.0)
    if attackers.is_alive():
        attackers.kill()
    good.close()
    steps = [b - a for a, b in zip(stamps, stamps[1:])]
    check(all(abs(s - PERIOD_S) < 1e-9 for s in steps),
          f"2500 samples at {RATE_HZ:g} Hz, none skipped in robot time (max step {max(steps) * 1e3:.3f} ms)")
    # Lateness against the best fit of arrival = t0 + robot time (the clocks may differ in rate).
    offsets = sorted(a - s for a, s in zip(arrivals, stamps))
    base = offsets[len(offsets) // 20]  # 5th percentile: the unloaded path
    late = [a - s - base for a, s in zip(arrivals, stamps)]
    over = sum(1 for x in late if x > 2 * PERIOD_S)
    print(f"     arrival lateness vs robot time: median {sorted(late)[len(late) // 2] * 1e3:.2f} ms, "
          f"p99 {sorted(late)[int(len(late) * 0.99)] * 1e3:.2f} ms, max {max(late) * 1e3:.2f} ms, "
          f"{over} of {len(late)} over 2 periods")
    # The 2-period target is for an idle machine (docs/ur-rtde.md); here only a stall fails:
    # the controller waiting on a hostile client (its idle timeouts are 5 and 10 s), not the
    # few hundred ms a loaded test run can hold this reader up.
    check(max(late) < 1.0, f"no sample later than 1 s (max {max(late) * 1e3:.1f} ms)")


def version_1(port):
    c = connect(port, version=1)
    c.send(rtde.pack(rtde.SETUP_OUTPUTS, b"timestamp,actual_q"))
    reply = c.receive_type(rtde.SETUP_OUTPUTS)
    check(reply == b"DOUBLE,VECTOR6D", f"v1 setup reply is the types only: {reply!r}")
    c.send(rtde.pack(rtde.START))
    check(c.receive_type(rtde.START) == b"\x01", "v1 start accepted")
    first = c.receive_type(rtde.DATA_PACKAGE)
    second = c.receive_type(rtde.DATA_PACKAGE)
    check(len(first) == 56, f"v1 data package without recipe id: {len(first)} bytes")
    check(abs(struct.unpack(">d", second[:8])[0] - struct.unpack(">d", first[:8])[0] - 0.008) < 1e-9,
          "v1 outputs at 125 Hz")
    c.send(rtde.pack(rtde.PAUSE))
    c.receive_type(rtde.PAUSE)
    c.send(rtde.pack(rtde.SETUP_OUTPUTS, b"no_such_field"))
    skipped = []
    c.receive_type(rtde.SETUP_OUTPUTS, skipped=skipped)
    messages = [p for t, p in skipped if t == rtde.TEXT_MESSAGE]
    check(messages and messages[0][0] == 1 and b"no_such_field" in messages[0][1:],
          f"v1 text message: level byte then text: {messages[:1]}")
    c.close()


def cb3(command):
    sim, port = start_sim(command, ["--cb3"])
    try:
        c = connect(port)
        c.send(rtde.pack(rtde.GET_URCONTROL_VERSION))
        major = struct.unpack(">IIII", c.receive_type(rtde.GET_URCONTROL_VERSION))[0]
        check(major == 3, f"--cb3 reports a 3.x controller ({major})")
        rid, types = setup_outputs(c, ["timestamp", "actual_TCP_pose"] + E_SERIES_ONLY, 125.0)
        check(types == ["DOUBLE", "VECTOR6D"] + ["NOT_FOUND"] * len(E_SERIES_ONLY),
              f"CB3: e-Series-only fields NOT_FOUND: {types}")
        rid, types = setup_outputs(c, ["timestamp"], 500.0)
        check(rid == 0, "CB3: 500 Hz refused")
        c.close()
    finally:
        stop_sim(sim)


def main():
    command = sys.argv[1:]
    if not command:
        raise SystemExit(__doc__)
    sim, port = start_sim(command)
    try:
        every_output(port)
        every_input(port)
        hostile_neighbours(port)
        version_1(port)
    finally:
        stop_sim(sim)
    cb3(command)
    return exit_code()


if __name__ == "__main__":
    sys.exit(main())
