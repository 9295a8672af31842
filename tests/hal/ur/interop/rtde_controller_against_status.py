#!/usr/bin/env python3
"""`cgrasp ur status` (the backend's RTDE client) against a UR controller played by rtde_spec.py.

The controller here behaves as real ones may and as our simulated controller does not: it
sends unsolicited text messages (before the version reply and between data packages), gives
recipe ids other than 1, and writes every package to TCP in two pieces split at an odd byte,
some glued to the next package. Scenarios:
  normal           the client reports the served version, joints and modes exactly;
  in_use           the input registers are owned by another client (IN_USE): the client
                   refuses to configure and names the register;
  nan              joint 0 is NaN: status exits non-zero;
  protective_stop  safety_mode 3: status exits non-zero;
  tcp_offset       actual_TCP_pose 20 mm off the forward kinematics of actual_q (a TCP the
                   client was not told of): status exits non-zero naming actual_TCP_pose.
In every scenario actual_TCP_pose is this script's own UR5 forward kinematics (the published
DH table, written here apart from the C++ one), so the client's check of the two sides' agreement
meets an independent implementation.
Usage: rtde_controller_against_status.py [LAUNCHER...] CGRASP_TOOL
"""

import json
import math
import random
import select
import socket
import struct
import subprocess
import sys
import threading
import time

import rtde_spec as rtde
from checks import check, exit_code

VERSION = (5, 11, 1, 108318)
CONTROL_RATE_HZ = 500.0
Q_RAD = [0.1, -1.2, 1.3, -0.4, 0.5, 0.6]
ROBOT_MODE_RUNNING = 7
SAFETY_MODE_NORMAL = 1
SAFETY_MODE_PROTECTIVE_STOP = 3
RUNTIME_STATE_STOPPED = 1
OUTPUT_RECIPE_ID = 5
INPUT_RECIPE_ID = 9

# Universal Robots' published UR5 DH table: d, a, alpha per joint (m, rad).
UR5_DH = [(0.089159, 0.0, math.pi / 2), (0.0, -0.425, 0.0), (0.0, -0.39225, 0.0),
          (0.10915, 0.0, math.pi / 2), (0.09465, 0.0, -math.pi / 2), (0.0823, 0.0, 0.0)]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def ur5_tcp_pose(q):
    """The flange pose as UR reports it: position, then the rotation vector (axis * angle)."""
    t = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    for theta, (d, a, alpha) in zip(q, UR5_DH):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        t = matmul(t, [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0.0, sa, ca, d],
                       [0.0, 0.0, 0.0, 1.0]])
    r = [row[:3] for row in t[:3]]
    angle = math.acos(max(-1.0, min(1.0, (r[0][0] + r[1][1] + r[2][2] - 1.0) / 2.0)))
    axis = [r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1]]
    norm = math.sqrt(sum(c * c for c in axis))
    rotation = [0.0, 0.0, 0.0] if norm < 1e-12 else [c / norm * angle for c in axis]
    return [t[0][3], t[1][3], t[2][3]] + rotation


class Controller:
    def __init__(self, scenario):
        self.scenario = scenario
        self.listener = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.listener.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.port = self.listener.getsockname()[1]
        self.seen = []          # package types received, in order
        self.errors = []
        self.random = random.Random(7)
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def send_split(self, conn, data):
        """One package in two TCP writes, cut at an odd byte."""
        cut = self.random.randrange(1, len(data), 2) if len(data) > 2 else 1
        conn.sendall(data[:cut])
        time.sleep(0.0005)
        conn.sendall(data[cut:])

    def serve(self):
        self.listener.settimeout(60)
        try:
            conn, _ = self.listener.accept()
        except OSError as e:
            self.errors.append(f"no client connected: {e}")
            return
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        stream = rtde.Connection(conn)
        outputs = None  # (recipe types, period s, names)
        started = False
        next_due = 0.0
        robot_time_s = 1234.5
        sent = 0
        try:
            while True:
                timeout = max(next_due - time.monotonic(), 0.0) if started else 1.0
                readable, _, _ = select.select([conn], [], [], timeout)
                if readable or len(stream.buffer) >= 3:
                    try:
                        package_type, payload = stream.receive(timeout_s=1.0)
                    except ConnectionError:
                        return
                    self.seen.append(chr(package_type))
                    reply = self.handle(package_type, payload)
                    if package_type == rtde.GET_URCONTROL_VERSION:
                        self.send_split(conn, rtde.pack_text_message("Program halted", "Controller", 1))
                    if package_type == rtde.SETUP_OUTPUTS and reply[3] != 0:
                        outputs = self.output_recipe
                    if package_type == rtde.START:
                        started = reply[3] == 1
                        next_due = time.monotonic()
                    if package_type == rtde.PAUSE:
                        started = False
                    if reply:
                        self.send_split(conn, reply)
                if started and outputs and time.monotonic() >= next_due:
                    types, period_s, names = outputs
                    values = [self.value(n, robot_time_s) for n in names]
                    package = rtde.pack(rtde.DATA_PACKAGE, struct.pack(">B", OUTPUT_RECIPE_ID) +
                                        struct.pack(rtde.data_format(types), *rtde.flatten(values)))
                    if sent % 5 == 4:  # a text message glued to the data package
                        package += rtde.pack_text_message("servo tick", "interop", 0)
                    self.send_split(conn, package)
                    sent += 1
                    robot_time_s += period_s
                    next_due += period_s
        except OSError:
            return  # the client closed while we wrote
        finally:
            conn.close()

    def value(self, name, robot_time_s):
        q = [float("nan")] + Q_RAD[1:] if self.scenario == "nan" else Q_RAD
        safety = SAFETY_MODE_PROTECTIVE_STOP if self.scenario == "protective_stop" else SAFETY_MODE_NORMAL
        tcp = ur5_tcp_pose(Q_RAD)
        if self.scenario == "tcp_offset":
            tcp[2] += 0.02
        return {"timestamp": robot_time_s, "actual_q": q, "target_q": q, "actual_qd": [0.0] * 6,
                "robot_mode": ROBOT_MODE_RUNNING, "safety_mode": safety,
                "runtime_state": RUNTIME_STATE_STOPPED, "actual_TCP_pose": tcp}.get(name, 0)

    def handle(self, package_type, payload):
        if package_type == rtde.REQUEST_PROTOCOL_VERSION:
            version = struct.unpack(">H", payload)[0]
            return rtde.pack(package_type, struct.pack(">B", 1 if version in (1, 2) else 0))
        if package_type == rtde.GET_URCONTROL_VERSION:
            return rtde.pack(package_type, struct.pack(">IIII", *VERSION))
        if package_type == rtde.SETUP_OUTPUTS:
            frequency_hz = struct.unpack(">d", payload[:8])[0]
            names = payload[8:].decode().split(",")
            types = [rtde.OUTPUT_TYPES.get(n) or rtde.register_type(n, "output") or "NOT_FOUND" for n in names]
            ok = "NOT_FOUND" not in types and 0 < frequency_hz <= CONTROL_RATE_HZ
            self.output_recipe = (types, 1.0 / frequency_hz, names)
            return rtde.pack(package_type, struct.pack(">B", OUTPUT_RECIPE_ID if ok else 0) + ",".join(types).encode())
        if package_type == rtde.SETUP_INPUTS:
            names = payload.decode().split(",")
            types = [rtde.register_type(n, "input") or "NOT_FOUND" for n in names]
            if self.scenario == "in_use":
                types = ["IN_USE" if t == "DOUBLE" else t for t in types]
            ok = all(t not in ("NOT_FOUND", "IN_USE") for t in types)
            return rtde.pack(package_type, struct.pack(">B", INPUT_RECIPE_ID if ok else 0) + ",".join(types).encode())
        if package_type in (rtde.START, rtde.PAUSE):
            return rtde.pack(package_type, b"\x01")
        if package_type in (rtde.DATA_PACKAGE, rtde.TEXT_MESSAGE):
            return b""  # inputs and client messages need no reply
        self.errors.append(f"unexpected package type {package_type}")
        return b""


def run_status(command, port):
    run = subprocess.run(command + ["ur", "status", "--host", "127.0.0.1", "--port", str(port), "--frequency",
                                    "125", "--json"], capture_output=True, text=True, timeout=120)
    try:
        doc = json.loads(run.stdout)
    except json.JSONDecodeError:
        doc = {}
    return run, doc


def main():
    command = sys.argv[1:]
    if not command:
        raise SystemExit(__doc__)

    controller = Controller("normal")
    run, doc = run_status(command, controller.port)
    controller.thread.join(timeout=10)
    print(f"normal: exit {run.returncode}, stdout {run.stdout.strip()}, client sent {''.join(controller.seen)}")
    check(run.returncode == 0 and doc.get("status") == "ok", "status succeeds")
    check(doc.get("controller_version") == ".".join(map(str, VERSION)), f"version {doc.get('controller_version')}")
    check(doc.get("q_rad") == Q_RAD, f"joints exactly as served: {doc.get('q_rad')}")
    check(doc.get("robot_mode") == ROBOT_MODE_RUNNING and doc.get("safety_mode") == SAFETY_MODE_NORMAL and
          doc.get("runtime_state") == RUNTIME_STATE_STOPPED, "robot mode, safety mode, runtime state as served")
    check(isinstance(doc.get("robot_time_s"), float) and doc["robot_time_s"] >= 1234.5,
          f"robot time from the served timestamps: {doc.get('robot_time_s')}")
    check("".join(controller.seen).startswith("VvOIS"), "negotiation in the guide's order: V v O I S")
    check(controller.seen[-1] == "P", "the client pauses before it closes")
    check(not controller.errors, f"controller side errors: {controller.errors}")
    check(isinstance(doc.get("tcp_disagreement_m"), float) and doc["tcp_disagreement_m"] < 1e-3,
          f"the client's forward kinematics agree with this script's within 1 mm: {doc.get('tcp_disagreement_m')}")

    controller = Controller("tcp_offset")
    run, doc = run_status(command, controller.port)
    controller.thread.join(timeout=10)
    message = json.dumps(doc) + run.stderr
    print(f"tcp_offset: exit {run.returncode}, stdout {run.stdout.strip()}")
    check(run.returncode != 0 and "actual_TCP_pose" in message, "a TCP 20 mm off the kinematics is refused by name")

    controller = Controller("in_use")
    run, doc = run_status(command, controller.port)
    controller.thread.join(timeout=10)
    message = json.dumps(doc) + run.stderr
    print(f"in_use: exit {run.returncode}, stdout {run.stdout.strip()}")
    check(run.returncode != 0 and doc.get("status") not in (None, "ok"), "status refuses to configure")
    check("IN_USE" in message and "input_double_register_" in message, "the error names IN_USE and the register")
    check("S" not in controller.seen, "no synchronisation started with an input recipe refused")

    for scenario, what in (("nan", "non-finite joints"), ("protective_stop", "a protective stop")):
        controller = Controller(scenario)
        run, doc = run_status(command, controller.port)
        controller.thread.join(timeout=10)
        print(f"{scenario}: exit {run.returncode}, stdout {run.stdout.strip()}")
        check(run.returncode != 0 and doc.get("status") not in (None, "ok"), f"status exits non-zero on {what}")

    return exit_code()


if __name__ == "__main__":
    sys.exit(main())
