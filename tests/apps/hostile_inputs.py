#!/usr/bin/env python3
"""Hostile inputs against the cgrasp tool: every kind of outside input of issue 16, malformed.

Usage: hostile_inputs.py [EMULATOR...] CGRASP_TOOL

The script writes its own corpus into a temporary folder (PCD clouds, world / grasp / gripper /
robot / cell YAML with huge, NaN, negative and duplicated values, /dev/zero and folders where a
file belongs, URDFs, MotionBenchMaker folders, OMPL benchmark logs with ../ and absolute
experiment names, command-line numbers such as -1, nan, 1e999, 1e13, unknown subcommands) and a
few well-formed inputs of the same kinds, then runs the tool on each under a timeout (20 s,
100 s under the sanitizers). A case
passes when the tool
  - ends by itself within the timeout (no hang) and not by a signal (no crash),
  - prints no sanitizer report (the ASan build runs the same cases),
  - exits with the code README.md documents for the input's error kind (0 ok, 2 usage error,
    3 and up one per error kind: apps/cgrasp/cli_output.cpp),
  - names the input (file, key or option) and the cause on stderr,
  - writes nothing outside the output folder it was given.
It ends with "N passed, N failed" and exits 1 when a case failed.
"""
import os
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time

# A case that runs longer has hung. The sanitizer build (the asan preset sets ASAN_OPTIONS) runs
# the tool 10-30 times slower, a million-node alias walk a few seconds: five times the time.
TIMEOUT_S = 20.0 * (5 if os.environ.get("ASAN_OPTIONS") else 1)
# README.md, "The tool": exit codes per error kind (apps/cgrasp/cli_output.cpp).
OK, USAGE, INVALID, OUT_OF_RANGE, CAPACITY, TIMEOUT, NOT_FOUND, IO, PARSE = 0, 2, 3, 4, 5, 6, 7, 8, 9
SANITIZER_MARKS = ("ERROR: AddressSanitizer", "ERROR: LeakSanitizer", "runtime error:", "UndefinedBehaviorSanitizer")

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GRIPPER = os.path.join(SOURCE_DIR, "grasp", "grippers", "robotiq_2f85.yaml")
GRASP_CONFIG = os.path.join(SOURCE_DIR, "grasp", "config", "grasp_default.yaml")
ROBOT = os.path.join(SOURCE_DIR, "motion", "robots", "ur5.yaml")


def pcd(points, header_points=None, data="ascii", fields="x y z", size="4 4 4", type_="F F F", count="1 1 1"):
    n = len(points) if header_points is None else header_points
    body = "".join(" ".join(str(v) for v in p) + "\n" for p in points) if data == "ascii" else points
    return (f"# .PCD v0.7\nVERSION 0.7\nFIELDS {fields}\nSIZE {size}\nTYPE {type_}\nCOUNT {count}\n"
            f"WIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n{body}")


def replaced(path, old, new):
    with open(path) as f:
        text = f.read()
    assert old in text, (path, old)
    return text.replace(old, new, 1)


def ur5_urdf(lower="-6.28", upper="6.28", velocity="3.15", wrist_2_parent="wrist_1_link", joint_type="revolute"):
    """A UR5 chain from the published DH parameters (base_link to tool0)."""
    joints = [("shoulder_pan_joint", "base_link", "shoulder_link", "0 0 0.089159", "0 0 0", "0 0 1"),
              ("shoulder_lift_joint", "shoulder_link", "upper_arm_link", "0 0.13585 0", "0 1.570796 0", "0 1 0"),
              ("elbow_joint", "upper_arm_link", "forearm_link", "0 -0.1197 0.425", "0 0 0", "0 1 0"),
              ("wrist_1_joint", "forearm_link", "wrist_1_link", "0 0 0.39225", "0 1.570796 0", "0 1 0"),
              ("wrist_2_joint", wrist_2_parent, "wrist_2_link", "0 0.093 0", "0 0 0", "0 0 1"),
              ("wrist_3_joint", "wrist_2_link", "wrist_3_link", "0 0 0.09465", "0 0 0", "0 1 0")]
    links = ["world", "base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
             "wrist_2_link", "wrist_3_link", "tool0"]
    x = '<robot name="ur5">\n' + "".join(f'<link name="{l}"/>\n' for l in links)
    x += ('<joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/>'
          '<origin xyz="0 0 0.9" rpy="0 0 0"/></joint>\n')
    for i, (name, parent, child, xyz, rpy, axis) in enumerate(joints):
        kind = joint_type if i == 2 else "revolute"
        x += (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
              f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>'
              f'<limit lower="{lower}" upper="{upper}" effort="150" velocity="{velocity}"/></joint>\n')
    x += ('<joint name="tool0_joint" type="fixed"><parent link="wrist_3_link"/><child link="tool0"/>'
          '<origin xyz="0 0.0823 0" rpy="-1.570796 0 0"/></joint>\n</robot>\n')
    return x


def mbm_scene(dimensions="[0.3, 0.3, 0.05]", position="[1.5, 0, 0.5]", world=None, frame_translation="[0, 0, 0]"):
    if world is None:
        world = ("\n  collision_objects:\n    - id: box\n      primitives:\n        - type: box\n"
                 f"          dimensions: {dimensions}\n      primitive_poses:\n"
                 f"        - position: {position}\n          orientation: [0, 0, 0, 1]\n")
    return ("fixed_frame_transforms:\n  - transform:\n      rotation: [0, 0, 0, 1]\n"
            f"      translation: {frame_translation}\n    child_frame_id: world\nworld:{world}")


ARM = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]


def mbm_request(start="[0, -1.2, 1.2, -1.5, -1.57, 0]", goal_first="0.3", joints=ARM):
    goals = "".join(f"      - {{joint_name: {j}, position: {goal_first if i == 0 else 0.1}}}\n"
                    for i, j in enumerate(joints))
    return (f"start_state:\n  joint_state:\n    name: [{', '.join(ARM)}]\n    position: {start}\n"
            f"goal_constraints:\n  - joint_constraints:\n{goals}")


def ompl_log(experiment="narrow", runs_line="2 runs", rows=("1; 4.5; 0.02; ", "0; ; 3.0; ")):
    return ("OMPL version 1.5.2\n" f"Experiment {experiment}\n" "1 planners\ngeometric_BiTRRT\n0 common properties\n"
            "3 properties for each run\nsolved BOOLEAN\nsolution length REAL\ntime REAL\n"
            f"{runs_line}\n" + "".join(r + "\n" for r in rows) + ".\n")


class Case:
    def __init__(self, name, args, code, names=(), causes=(), files=None, stays_in=None, memory_limit=None):
        self.name, self.args, self.code = name, args, code
        self.names, self.causes = list(names), list(causes)
        self.files = files or {}
        self.stays_in = stays_in  # (folder that may be written, folder around it that must not)
        # Address-space limit in bytes (RLIMIT_AS): a header that makes the tool allocate far
        # beyond its file fails there as it would on a controller with little memory. Not under
        # the sanitizers, whose shadow memory alone is larger.
        self.memory_limit = memory_limit


def cases(d):
    """Every case, with its inputs under folder d (written by write_inputs)."""
    p = lambda *parts: os.path.join(d, *parts)
    c = []
    # PCD clouds.
    line = [(0.001 * i, 0.01, 0.8) for i in range(50)]
    c += [
        Case("pcd_valid_info", ["camera", "info", p("line.pcd")], OK, files={"line.pcd": pcd(line)}),
        Case("pcd_valid_integrate", ["world", "integrate", p("line.pcd")], OK),
        Case("pcd_missing", ["grasp", p("absent.pcd")], NOT_FOUND, [p("absent.pcd")], ["no such file"]),
        Case("pcd_folder", ["camera", "info", d], IO, [d], ["not a regular file"]),
        Case("pcd_dev_zero", ["world", "integrate", "/dev/zero"], IO, ["/dev/zero"], ["not a regular file"]),
        Case("pcd_not_a_pcd", ["camera", "info", p("hello.pcd")], PARSE, ["hello.pcd"], ["no PCD header"],
             files={"hello.pcd": "hello\n"}),
        Case("pcd_truncated_binary", ["camera", "info", p("trunc.pcd")], PARSE, ["trunc.pcd"], [],
             files={"trunc.pcd": pcd("\x01\x02\x03", header_points=100, data="binary")}),
        Case("pcd_points_2e12", ["camera", "info", p("huge.pcd")], None, ["huge.pcd", "WIDTH"], ["count below 2^28"],
             files={"huge.pcd": pcd(line, header_points=2_000_000_000_000)}),
        Case("pcd_points_negative", ["camera", "info", p("neg.pcd")], PARSE, ["neg.pcd"], [],
             files={"neg.pcd": pcd(line, header_points=-5)}),
        Case("pcd_count_1e9", ["camera", "info", p("count.pcd")], None, ["count.pcd"], [],
             files={"count.pcd": pcd(line, count="1000000000 1 1")}),
        Case("pcd_size_3", ["camera", "info", p("size3.pcd")], PARSE, ["size3.pcd"], [],
             files={"size3.pcd": pcd(line, size="3 4 4")}),
        Case("pcd_unknown_type", ["camera", "info", p("typeq.pcd")], PARSE, ["typeq.pcd"], [],
             files={"typeq.pcd": pcd(line, type_="Q F F")}),
        Case("pcd_all_nan", ["grasp", p("nan.pcd")], INVALID, [], ["no finite point"],
             files={"nan.pcd": pcd([("nan", "nan", "nan")] * 3)}),
        Case("pcd_infinite_points_pass", ["world", "integrate", p("inf.pcd")], OK,
             files={"inf.pcd": pcd([(0, 0, 1), ("inf", 0, 1), (0, "-inf", 1)])}),
        Case("pcd_viewpoint_1e300", ["grasp", p("far_vp.pcd")], PARSE, ["far_vp.pcd", "(VIEWPOINT)"],
             ["beyond 1000 m of the cloud's origin"],
             files={"far_vp.pcd": pcd([(0, 0, 0.8)]).replace("VIEWPOINT 0 0 0", "VIEWPOINT 1e300 0 0")}),
        Case("pcd_binary_page_past_the_points", ["camera", "info", p("tail.pcd")], PARSE, ["tail.pcd"],
             ["4096 bytes after the 1 points declared"], files={"tail.pcd": pcd("\0" * (12 + 4096), 1, data="binary")}),
        Case("pcd_1e30_coordinates", ["pick", "--cloud", p("far.pcd")], INVALID, ["far.pcd"], ["beyond 100 m"],
             files={"far.pcd": pcd([(1e30, 1e30, 1e30), (1e30, 1e30, 1.1e30)])}),
        Case("pcd_ascii_short_line", ["camera", "info", p("short.pcd")], PARSE, ["short.pcd", "data line 12 (point 0)"],
             ["has 2 values, FIELDS and COUNT declare 3"], files={"short.pcd": pcd([(1, 2), (3, 4), (5, 6)], 2)}),
        Case("pcd_ascii_extra_values", ["camera", "info", p("long.pcd")], PARSE, ["long.pcd", "data line 12"],
             ["has 5 values"], files={"long.pcd": pcd([(1, 2, 3, 4, 5), (6, 7, 8, 9, 10)])}),
        Case("pcd_ascii_more_lines_than_points", ["camera", "info", p("more.pcd")], PARSE, ["more.pcd", "data line 14"],
             ["more data than the 2 points declared"], files={"more.pcd": pcd(line[:3], 2)}),
        Case("pcd_ascii_2e28_points_in_6_bytes", ["camera", "info", p("tiny.pcd")], PARSE, ["tiny.pcd"],
             ["268435455 points declared"], memory_limit=3 << 30,
             files={"tiny.pcd": pcd([(1, 2, 3, 4)], 268435455, fields="x y z rgb", size="4 4 4 4", type_="F F F U",
                                    count="1 1 1 1")}),
        Case("pcd_label_negative", ["camera", "info", p("label.pcd")], PARSE, ["label.pcd", "field label (U4)"],
             ["bad value '-5'"], files={"label.pcd": pcd([(1, 2, 3, -5)], fields="x y z label", size="4 4 4 4",
                                                          type_="F F F U", count="1 1 1 1")}),
        Case("pcd_viewpoint_not_unit", ["camera", "info", p("vp.pcd")], PARSE, ["vp.pcd", "VIEWPOINT"],
             ["not of unit norm"], files={"vp.pcd": pcd(line).replace("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 1e-8 0 0 0")}),
        Case("pcd_no_points_grasp", ["grasp", p("none.pcd")], INVALID, ["none.pcd"], ["no points"],
             files={"none.pcd": pcd([])}),
        Case("pcd_no_points_pick", ["pick", "--cloud", p("none_pick.pcd")], INVALID, ["none_pick.pcd"],
             ["empty cloud"], files={"none_pick.pcd": pcd([])}),
    ]
    # World configs (world integrate --config).
    w = lambda name, text, code, names, causes, arg=None: Case(
        name, ["world", "integrate", p("line.pcd"), "--config", arg or p(name + ".yaml")], code, names, causes,
        files={} if arg else {name + ".yaml": text})
    c += [
        w("world_max_points_2e64", "max_points_per_frame: 18446744073709551615\n", PARSE,
          ["world_max_points_2e64.yaml:1:", "max_points_per_frame"], ["is outside [1, 4194304]"]),
        w("world_max_shapes_2e64", "max_robot_shapes: 18446744073709551614\n", PARSE, ["max_robot_shapes"], ["is outside"]),
        w("world_resolution_nan", "resolution_m: .nan\n", PARSE, ["resolution_m"], ["expected a number, got '.nan'"]),
        w("world_resolution_negative", "resolution_m: -1\n", PARSE, ["resolution_m"], ["-1 is outside [0.001, 1]"]),
        w("world_resolution_1e999", "resolution_m: 1e999\n", PARSE, ["resolution_m"], ["out of a double's range"]),
        w("world_duplicate_key", "resolution_m: 0.02\nresolution_m: 0.05\n", PARSE, ["resolution_m"], ["given twice"]),
        w("world_unknown_key", "resolutoin_m: 0.02\n", PARSE, ["resolutoin_m"], ["unknown key"]),
        w("world_not_a_map", "- 1\n- 2\n", PARSE, ["world_not_a_map.yaml"], ["expected a map"]),
        w("world_workspace_inverted", "workspace_min_W: [1, 1, 1]\nworkspace_max_W: [0, 0, 0]\n", INVALID,
          ["workspace_min_W"], ["below workspace_max_W"]),
        w("world_alias_bomb", "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
            f"{chr(98 + i)}: &{chr(98 + i)} [" + ", ".join(["*" + chr(97 + i)] * 10) + "]\n" for i in range(7)),
          CAPACITY, ["world_alias_bomb.yaml"], ["more than 1000000 YAML nodes"]),
        w("world_config_dev_zero", "", IO, ["/dev/zero"], ["not a regular file"], arg="/dev/zero"),
        w("world_config_folder", "", IO, [d], ["not a regular file"], arg=d),
        Case("world_config_over_cap", ["world", "integrate", p("line.pcd"), "--config", p("big.yaml")], CAPACITY,
             ["big.yaml"], ["exceed"], files={"big.yaml": "# " + "x" * (2 << 20) + "\n"}),
        w("yaml_alias_inside_its_anchor", "a: &a [*a]\n", PARSE, ["yaml_alias_inside_its_anchor.yaml:1:"],
          ["nested deeper than 64 levels"]),
        w("yaml_list_as_key", "? [a, b]\n: 1\n", PARSE, ["yaml_list_as_key.yaml:1:3"], ["a list as a map key"]),
        w("yaml_key_without_value", "resolution_m:\n", PARSE, ["yaml_key_without_value.yaml:", "resolution_m"],
          ["no value (null)"]),
        w("yaml_key_tilde", "max_range_m: ~\n", PARSE, ["max_range_m"], ["no value (null)"]),
        w("yaml_two_documents", "resolution_m: 0.02\n---\nresolution_m: 0.05\n", PARSE, ["yaml_two_documents.yaml"],
          ["a second YAML document starts here"]),
        w("yaml_nested_100000_deep", "a: " + "[" * 100000 + "]" * 100000 + "\n", PARSE,
          ["yaml_nested_100000_deep.yaml:1:"], ["nested too deeply for the YAML parser"]),
        w("yaml_stray_comma", ",resolution_m: 0.02\n", PARSE, ["yaml_stray_comma.yaml:1:1"],
          ["',' outside a flow collection"]),
        w("yaml_40000_keys_repeated", "".join(f"k{i}: {i}\n" for i in range(40000)) + "k17: 0\n", PARSE,
          ["yaml_40000_keys_repeated.yaml:40001:1", "'k17'"], ["given twice (lines 18 and 40001)"]),
    ]
    # Grippers and grasp configs (grasp --gripper / --config).
    g = lambda name, text, code, names, causes, flag="--gripper": Case(
        name, ["grasp", p("line.pcd"), flag, p(name + ".yaml")], code, names, causes, files={name + ".yaml": text})
    c += [
        g("gripper_r1_2e19", replaced(GRIPPER, "r1_m: ", "r1_m: 2e19 #"), PARSE, ["c_shape.r1_m"], ["2e19 is outside"]),
        g("gripper_r1_negative", replaced(GRIPPER, "r1_m: ", "r1_m: -0.05 #"), PARSE, ["c_shape.r1_m"], ["is outside"]),
        g("gripper_duplicate_key", "name: a\nsource: b\nname: c\n", PARSE, ["gripper_duplicate_key.yaml:3:1", "'name'"],
          ["given twice"]),
        Case("gripper_dev_zero", ["grasp", p("line.pcd"), "--gripper", "/dev/zero"], IO, ["/dev/zero"],
             ["not a regular file"]),
        g("grasp_voxel_1e-9", replaced(GRASP_CONFIG, "gripper_file: ../grippers/lacquey_fetch.yaml",
                                       "gripper_file: " + GRIPPER).replace("voxel_m: 0.004", "voxel_m: 1e-9"),
          PARSE, ["object_cloud.voxel_m"], ["1e-9 is outside"], flag="--config"),
        g("grasp_capacity_2e64", replaced(GRASP_CONFIG, "gripper_file: ../grippers/lacquey_fetch.yaml",
                                          "gripper_file: " + GRIPPER) + "capacity:\n  max_input_points: 18446744073709551615\n",
          PARSE, ["capacity.max_input_points"], ["is outside"], flag="--config"),
        g("grasp_gripper_file_dev_zero", replaced(GRASP_CONFIG, "gripper_file: ../grippers/lacquey_fetch.yaml",
                                                  "gripper_file: /dev/zero"), IO, ["/dev/zero"], ["not a regular file"],
          flag="--config"),
        g("grasp_normals_k_negative", replaced(GRASP_CONFIG, "k: 12", "k: -3").replace(
            "gripper_file: ../grippers/lacquey_fetch.yaml", "gripper_file: " + GRIPPER),
          PARSE, ["normals.k"], ["-3 is outside"], flag="--config"),
    ]
    # Pick cells (pick --config) and the robot description they name.
    cell = lambda extra="", robot=ROBOT, home="[0, -1.5708, 1.5708, -1.5708, -1.5708, 0]", world="{}": (
        f"robot_file: {robot}\ngrasp_config_file: {GRASP_CONFIG}\ngripper_file: {GRIPPER}\n"
        f"home_q_rad: {home}\nworld: {world}\npick: {{}}\n{extra}")
    k = lambda name, text, code, names, causes: Case(name, ["pick", "--config", p(name + ".yaml")], code, names, causes,
                                                    files={name + ".yaml": text})
    c += [
        k("cell_home_q_1e300", cell(home="[1e300, 0, 0, 0, 0, 0]"), PARSE, ["home_q_rad"], ["1e300 is outside"]),
        k("cell_robot_file_dev_zero", cell(robot="/dev/zero"), IO, ["/dev/zero"], ["not a regular file"]),
        k("cell_world_max_points_2e64", cell(world="{max_points_per_frame: 18446744073709551615}"), PARSE,
          ["world.max_points_per_frame"], ["is outside"]),
        k("cell_control_rate_nan", cell("control_rate_hz: .nan\n"), PARSE, ["control_rate_hz"], ["expected a number"]),
        k("cell_control_rate_1000", cell("control_rate_hz: 1000\n"), PARSE, ["control_rate_hz"], ["125 or 500"]),
        k("cell_planner_null", cell("planner: ~\n"), PARSE, ["cell_planner_null.yaml:", "'planner'"], ["no value (null)"]),
        k("cell_budget_negative", cell().replace("pick: {}", "pick: {budgets_ms: {grasp: -5}}"), PARSE,
          ["budgets_ms.grasp"], ["-5 is outside"]),
        k("cell_robot_velocity_negative", cell(robot=p("robot_velocity.yaml")), PARSE,
          ["robot_velocity.yaml", "velocity_max_rad_s"], ["is outside"]),
    ]
    c[-1].files["robot_velocity.yaml"] = replaced(ROBOT, "velocity_max_rad_s: [3.14159,", "velocity_max_rad_s: [-1,")
    # URDFs (plan mbm DIR --urdf F) on a well-formed family.
    fam = p("family")
    u = lambda name, text, code, names, causes: Case(name, ["plan", "mbm", fam, "--urdf", p(name + ".urdf"),
                                                            "--time-limit", "0.2"], code, names, causes,
                                                     files={name + ".urdf": text})
    c += [
        u("urdf_limits_1e300", ur5_urdf("-1e300", "1e300"), INVALID, ["urdf_limits_1e300.urdf", "joint 0"],
          ["position range", "outside"]),
        u("urdf_velocity_nan", ur5_urdf(velocity="nan"), PARSE, ["urdf_velocity_nan.urdf"], ["not a valid URDF"]),
        u("urdf_velocity_negative", ur5_urdf(velocity="-3"), INVALID, ["urdf_velocity_negative.urdf"], ["velocity"]),
        u("urdf_loop", ur5_urdf(wrist_2_parent="wrist_2_link"), INVALID, ["urdf_loop.urdf"], ["loop"]),
        u("urdf_prismatic", ur5_urdf(joint_type="prismatic"), INVALID, ["urdf_prismatic.urdf", "elbow_joint"],
          ["revolute"]),
        u("urdf_not_xml", "<robot name='x'><link name=", PARSE, ["urdf_not_xml.urdf"], ["not a valid URDF"]),
        u("urdf_no_tool0", ur5_urdf().replace("tool0", "tool9"), NOT_FOUND, ["urdf_no_tool0.urdf", "tool0"], ["missing"]),
        Case("urdf_dev_zero", ["plan", "mbm", fam, "--urdf", "/dev/zero"], IO, ["/dev/zero"], ["not a regular file"]),
        u("urdf_nested_100000_deep", "<robot name='x'>" + "<a>" * 100000 + "</a>" * 100000 + "</robot>", PARSE,
          ["urdf_nested_100000_deep.urdf"], ["nested deeper than 64 elements"]),
        u("urdf_mimic_joint", ur5_urdf().replace('velocity="3.15"/></joint>\n<joint name="wrist_1_joint"',
                                                 'velocity="3.15"/><mimic joint="shoulder_lift_joint"/></joint>\n'
                                                 '<joint name="wrist_1_joint"'), INVALID,
          ["urdf_mimic_joint.urdf", "'elbow_joint'"], ["mimics 'shoulder_lift_joint'"]),
    ]
    # MotionBenchMaker folders.
    good_urdf = p("ur5.urdf")
    m = lambda name, files, code, names, causes: Case(
        name, ["plan", "mbm", p(name), "--urdf", good_urdf, "--time-limit", "0.2"], code, names, causes,
        files={os.path.join(name, f): t for f, t in files.items()})
    c += [
        Case("mbm_family_passes", ["plan", "mbm", fam, "--urdf", good_urdf, "--time-limit", "0.5"], OK,
             files={"ur5.urdf": ur5_urdf(), "family/scene0001.yaml": mbm_scene(),
                    "family/request0001.yaml": mbm_request()}),
        m("mbm_empty", {".keep": ""}, NOT_FOUND, ["mbm_empty"], ["no sceneNNNN.yaml"]),
        m("mbm_no_request", {"scene0001.yaml": mbm_scene()}, NOT_FOUND, ["scene0001.yaml"], ["no request0001.yaml"]),
        m("mbm_world_scalar", {"scene0001.yaml": mbm_scene(world=" 3\n"), "request0001.yaml": mbm_request()}, PARSE,
          ["scene0001.yaml", "'world'"], ["expected a map"]),
        m("mbm_dimensions_1e300", {"scene0001.yaml": mbm_scene("[1e300, 1, 1]"), "request0001.yaml": mbm_request()},
          PARSE, ["scene0001.yaml", "dimensions"], ["(0, 100] m"]),
        m("mbm_dimensions_negative", {"scene0001.yaml": mbm_scene("[-1, 1, 1]"), "request0001.yaml": mbm_request()},
          PARSE, ["scene0001.yaml", "dimensions"], ["(0, 100] m"]),
        m("mbm_position_1e9", {"scene0001.yaml": mbm_scene(position="[1e9, 0, 0]"), "request0001.yaml": mbm_request()},
          PARSE, ["scene0001.yaml", "position"], ["beyond 1000 m"]),
        m("mbm_moved_fixed_frame", {"scene0001.yaml": mbm_scene(frame_translation="[0.5, 0, 0]"),
                                    "request0001.yaml": mbm_request()}, PARSE,
          ["scene0001.yaml", "fixed_frame_transforms[0]"], ["not the identity"]),
        m("mbm_request_nan", {"scene0001.yaml": mbm_scene(), "request0001.yaml": mbm_request(goal_first=".nan")},
          PARSE, ["request0001.yaml", "position"], ["not a finite number"]),
        m("mbm_request_start_1e300", {"scene0001.yaml": mbm_scene(),
                                      "request0001.yaml": mbm_request(start="[1e300, 0, 0, 0, 0, 0]")},
          PARSE, ["request0001.yaml", "start_state.joint_state.position[0]"], ["is outside"]),
        m("mbm_request_missing_joint", {"scene0001.yaml": mbm_scene(), "request0001.yaml": mbm_request(joints=ARM[:5])},
          INVALID, ["request0001.yaml", "wrist_3_joint"], ["no constraint"]),
        m("mbm_scene_two_documents", {"scene0001.yaml": mbm_scene() + "---\nworld: {}\n",
                                      "request0001.yaml": mbm_request()}, PARSE, ["scene0001.yaml"],
          ["a second YAML document starts here"]),
        m("mbm_scene_stray_comma", {"scene0001.yaml": ",\n" + mbm_scene(), "request0001.yaml": mbm_request()},
          PARSE, ["scene0001.yaml:1:1"], ["',' outside a flow collection"]),
        m("mbm_duplicate_key", {"scene0001.yaml": mbm_scene() + "world: {}\n", "request0001.yaml": mbm_request()},
          PARSE, ["scene0001.yaml", "'world'"], ["given twice"]),
    ]
    # OMPL benchmark logs (plan plot LOG --out DIR): derived file names stay inside DIR.
    out = p("plots", "out")
    o = lambda name, text, code, names, causes: Case(name, ["plan", "plot", p(name + ".log"), "--out", out], code,
                                                     names, causes, files={name + ".log": text},
                                                     stays_in=(out, d))
    c += [
        o("log_passes", ompl_log(), OK, [], []),
        o("log_dotdot_experiment", ompl_log("../../escape"), OK, [], []),
        o("log_absolute_experiment", ompl_log(p("plots", "abs")), OK, [], []),
        o("log_truncated", ompl_log()[:-40], PARSE, ["log_truncated.log:"], ["truncated"]),
        o("log_time_nan", ompl_log(rows=("1; 4.5; nan; ",)), PARSE, ["log_time_nan.log:11:", "run 1"],
          ["time 'nan' is not a duration"]),
        o("log_runs_1e9", ompl_log(runs_line="999999999 runs"), PARSE, ["log_runs_1e9.log:"], ["run"]),
        o("log_runs_negative", ompl_log(runs_line="-2 runs"), PARSE, ["log_runs_negative.log:"], ["N runs"]),
        o("log_value_not_a_number", ompl_log(rows=("1; wide; 0.02; ", "0; ; 3.0; ")), PARSE,
          ["log_value_not_a_number.log:"], ["'wide' is not a REAL"]),
        Case("log_dev_zero", ["plan", "plot", "/dev/zero", "--out", out], IO, ["/dev/zero"], ["not a regular file"]),
    ]
    # Command-line numbers and subcommands.
    cli = lambda name, args, code, names, causes: Case(name, args, code, names, causes)
    c += [
        cli("cli_resolution_negative", ["world", "integrate", p("line.pcd"), "--resolution", "-1"], USAGE,
            ["--resolution"], ["is outside"]),
        cli("cli_resolution_nan", ["world", "integrate", p("line.pcd"), "--resolution", "nan"], USAGE,
            ["--resolution"], ["not a finite number"]),
        cli("cli_resolution_1e999", ["world", "integrate", p("line.pcd"), "--resolution", "1e999"], USAGE,
            ["--resolution"], ["double's range"]),
        cli("cli_budget_1e13", ["grasp", p("line.pcd"), "--budget-ms", "1e13"], USAGE, ["--budget-ms"], ["is outside"]),
        cli("cli_object_width_negative", ["gripper", "close", "--bus", "virtual", "--object-width", "-1"], USAGE,
            ["--object-width"], ["is outside"]),
        cli("cli_timeout_nan", ["gripper", "close", "--bus", "virtual", "--timeout-s", "nan"], USAGE,
            ["--timeout-s"], ["not a finite number"]),
        cli("cli_duration_negative", ["ur", "sim", "--duration", "-1"], USAGE, ["--duration"], ["is outside"]),
        cli("cli_from_1e999", ["plan", "--from", "1e999,0,0,0,0,0", "--to", "0,0,0,0,0,0"], INVALID, ["--from"],
            ["double's range"]),
        cli("cli_from_trailing_comma", ["plan", "--from", "0,0,0,0,0,0,", "--to", "0,0,0,0,0,0"], INVALID, ["--from"],
            ["'' is not a number"]),
        cli("cli_from_1e-320_passes", ["plan", "--from", "1e-320,0,0,0,0,0", "--to", "0,0,0,0,0,0"], OK, [], []),
        cli("cli_from_five_values", ["plan", "--from", "0,0,0,0,0", "--to", "0,0,0,0,0,0"], INVALID, ["--from"], []),
        cli("cli_searches_1e13", ["plan", "--from", "0,0,0,0,0,0", "--to", "0,0,0,0,0,0", "--searches", "1e13"], USAGE,
            ["--searches"], []),
        cli("cli_runs_zero", ["plan", "bench", "--runs", "0"], USAGE, ["--runs"], []),
        cli("cli_unknown_subcommand", ["grap"], USAGE, ["'grap'"], ["unknown subcommand"]),
        cli("cli_unknown_nested_subcommand", ["world", "integrat", "x.pcd"], USAGE, ["'integrat'"],
            ["unknown subcommand"]),
        cli("cli_unknown_option", ["grasp", "--no-such-option"], USAGE, ["--no-such-option"], []),
        cli("cli_version_passes", ["--version"], OK, [], []),
        cli("cli_elevation_empty", ["camera", "render", "--elevation-deg", ""], USAGE, ["--elevation-deg"],
            ["'' is not a number"]),
        cli("cli_distance_hex", ["camera", "render", "--distance", "0x10"], USAGE, ["--distance"], ["not a number"]),
        cli("cli_seed_negative", ["camera", "render", "--seed", "-1"], USAGE, ["--seed"], ["is outside [0, "]),
        cli("cli_pick_seed_2e22", ["pick", "--seed", "9999999999999999999999"], USAGE, ["--seed"],
            ["64-bit integer's range"]),
        cli("cli_grasp_camera_space", ["grasp", p("line.pcd"), "--camera", " 1", "0", "0"], USAGE, ["--camera"],
            ["' 1' is not a number"]),
        cli("cli_camera_pose_1e300", ["world", "integrate", p("line.pcd"), "--camera-pose", "1e300", "0", "0", "0", "0",
                                      "0", "1"], USAGE, ["--camera-pose"], ["is outside"]),
        cli("cli_camera_pose_not_unit", ["world", "integrate", p("line.pcd"), "--camera-pose", "0", "0", "0", "0", "0",
                                         "0", "2"], INVALID, ["--camera-pose"], ["quaternion norm 2"]),
        cli("cli_workspace_inverted", ["world", "integrate", p("line.pcd"), "--workspace", "1", "0", "0", "0", "1", "1"],
            INVALID, ["--workspace"], ["x min 1 is not below x max 0"]),
        cli("cli_bench_runs_empty", ["world", "bench", "--runs", ""], USAGE, ["--runs"], ["not an integer"]),
        cli("cli_node_id_hex", ["gripper", "status", "--bus", "virtual", "--node-id", "0x10"], USAGE, ["--node-id"],
            ["'0x10' is not an integer"]),
        cli("cli_fetch_id_7", ["gripper", "close", "--bus", "vcan0", "--fetch", "float", "--fetch-id", "7"], USAGE,
            ["--fetch-id"], ["'7' is outside [64, 65]"]),
        cli("cli_port_hex", ["ur", "sim", "--port", "0x10", "--duration", "0.1"], USAGE, ["--port"], ["not an integer"]),
        cli("cli_rate_space", ["ur", "sim", "--rate", " 1", "--duration", "0.1"], USAGE, ["--rate"], ["not a number"]),
        cli("cli_frames_zero", ["camera", "grab", "--frames", "0"], USAGE, ["--frames"], ["'0' is outside [1, 100000]"]),
        cli("bt_out_disk_full", ["world", "integrate", p("line.pcd"), "--out", "/dev/full"], IO, ["/dev/full"],
            ["writing the .bt file failed"]),
    ]
    return c


def write_inputs(d, all_cases):
    for case in all_cases:
        for rel, text in case.files.items():
            path = os.path.join(d, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="latin-1") as f:
                f.write(text)


def snapshot(folder):
    found = set()
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            found.add(os.path.join(root, name))
    return found


def run_case(tool, case):
    """Runs the case; returns (reasons it failed, seconds, exit code, stderr)."""
    before = snapshot(case.stays_in[1]) if case.stays_in else set()
    start = time.monotonic()
    limit = case.memory_limit if not os.environ.get("ASAN_OPTIONS") else None
    preexec = (lambda: resource.setrlimit(resource.RLIMIT_AS, (limit, limit))) if limit else None
    proc = subprocess.Popen(tool + case.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                            start_new_session=True, preexec_fn=preexec)
    try:
        out, err = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return [f"hang: no exit within {TIMEOUT_S:g} s"], time.monotonic() - start, None, ""
    seconds = time.monotonic() - start
    err = err.decode("utf-8", "replace")
    reasons = []
    if proc.returncode < 0:
        reasons.append(f"crash: killed by signal {-proc.returncode} ({signal.Signals(-proc.returncode).name})")
    for mark in SANITIZER_MARKS:
        if mark in err:
            reasons.append(f"sanitizer report: '{mark}'")
    if case.code is None:
        if proc.returncode in (OK, 1) or proc.returncode >= 15:
            reasons.append(f"exit {proc.returncode}: expected a documented error code (2..14)")
    elif proc.returncode != case.code:
        reasons.append(f"exit {proc.returncode}, README documents {case.code} for this input")
    if case.code != OK:
        for needle in case.names:
            if needle not in err:
                reasons.append(f"stderr does not name the input '{needle}'")
        for needle in case.causes:
            if needle not in err:
                reasons.append(f"stderr does not give the cause '{needle}'")
    if case.stays_in:
        allowed = os.path.abspath(case.stays_in[0]) + os.sep
        for path in sorted(snapshot(case.stays_in[1]) - before):
            inside_or_above = (path + os.sep).startswith(allowed) or allowed.startswith(path + os.sep)
            if not inside_or_above:
                reasons.append(f"wrote {path} outside --out {case.stays_in[0]}")
    return reasons, seconds, proc.returncode, err


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    tool = argv[1:]
    d = tempfile.mkdtemp(prefix="cgrasp_hostile_")
    try:
        all_cases = cases(d)
        names = [c.name for c in all_cases]
        assert len(names) == len(set(names)), "case names repeat"
        write_inputs(d, all_cases)
        passed = failed = 0
        total_s = 0.0
        for case in all_cases:
            reasons, seconds, code, err = run_case(tool, case)
            total_s += seconds
            status = "ok  " if not reasons else "FAIL"
            print(f"{status} {case.name:34s} exit {code!s:>4}  {seconds:5.2f} s")
            if reasons:
                failed += 1
                for r in reasons:
                    print(f"     - {r}")
                last = err.strip().splitlines()[-3:] if err.strip() else ["(empty stderr)"]
                for l in last:
                    print(f"       stderr: {l[:300]}")
            else:
                passed += 1
        print(f"hostile inputs: {len(all_cases)} cases in {total_s:.1f} s of tool time")
        print(f"{passed} passed, {failed} failed")
        return 1 if failed else 0
    finally:
        shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
