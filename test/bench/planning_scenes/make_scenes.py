#!/usr/bin/env python3
"""Writes the benchmark's obstacle scenes (scene_NN.xml) and problems.txt: seeded random start
and goal configurations of the P-Rob 3, a post (and in every other scene a second box) where the
tool passes on the straight joint-space segment between them, kept only when star-kinematics says
both ends are clear, the straight segment collides, and a 5 s search finds a way (solvable 1);
then two goals enclosed in a cup around the gripper (solvable 0). Run from the repository with
build/ built: python3 test/bench/planning_scenes/make_scenes.py [BUILD]."""
import json
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))
ENV = dict(os.environ, STAR_PLUGIN_PATH=os.path.join(BUILD, "lib"),
           STAR_CFG_PATH=os.path.join(ROOT, "cfg") + ":" + os.path.join(ROOT, "urdf"))
TOOL = os.path.join(BUILD, "bin", "star-kinematics")
SOLVABLE, ENCLOSED = 22, 2


def ask(*args):
    out = subprocess.run([TOOL, *args], env=ENV, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def q_text(q):
    return [f"{v:.4f}" for v in q]


def scene_xml(boxes):
    lines = ['<?xml version="1.0"?>', "<!-- Written by make_scenes.py: a planning benchmark scene. -->",
             "<scene>", '  <halfspace name="table" normal="0 0 1" offset="0"/>']
    for name, size, xyz in boxes:
        lines.append(f'  <box name="{name}" size="{size[0]:.3f} {size[1]:.3f} {size[2]:.3f}" '
                     f'xyz="{xyz[0]:.3f} {xyz[1]:.3f} {xyz[2]:.3f}"/>')
    return "\n".join(lines + ["</scene>", ""])


def random_q(rng):
    return [rng.uniform(-2.2, 2.2), rng.uniform(-0.3, 0.8), rng.uniform(0.6, 1.8),
            rng.uniform(-1.0, 1.0), rng.uniform(0.4, 1.8), rng.uniform(-1.0, 1.0)]


def post_at(rng, name, q):
    x, y, z = ask("fk", *q_text(q))["position"]
    side = rng.uniform(0.06, 0.14)
    top = z + rng.uniform(0.02, 0.08)
    return (name, (side, side, top), (x, y, top / 2))


def candidate(rng, index, path):
    a, b = random_q(rng), random_q(rng)
    if abs(a[0] - b[0]) < 1.0:
        return None
    mid = [(x + y) / 2 for x, y in zip(a, b)]
    boxes = [post_at(rng, "post", mid)]
    if index % 2:
        third = [x + (y - x) / 3 for x, y in zip(a, b)]
        boxes.append(post_at(rng, "block", third))
    with open(path, "w") as f:
        f.write(scene_xml(boxes))
    for q in (a, b):
        if ask("--scene", path, "check", *q_text(q)).get("colliding", True):
            return None
    if ask("--scene", path, "joint", "--from", *q_text(a), "--to", *q_text(b)).get("ok"):
        return None
    cfg = os.path.join(BUILD, "planning_scenes_5s.xml")
    with open(cfg, "w") as f:
        f.write('<functionality plugin="ompl_planning">'
                '<property name="PlanningTime">5</property></functionality>\n')
    answer = ask("--scene", path, "plan", "--planner-cfg", cfg, "--from", *q_text(a),
                 "--to-joints", *q_text(b))
    return (a, b) if answer.get("ok") else None


def cup(index, path):
    # The gripper at the ready pose in four walls and a floor 3 mm (5 mm in the second scene)
    # beyond its padded box (x 0.365..0.425, y -0.08..0.08, z 0.204..0.355), the arm coming from
    # either side.
    goal = [0.0, 0.3, 1.3, 0.0, 1.5415927, 0.0]
    start = [[1.5, -1.5][index], 0.3, 1.3, 0.0, 1.5415927, 0.0]
    g, t = [0.003, 0.005][index], 0.02
    x0, x1, y, z0, z1 = 0.365 - g, 0.425 + g, 0.08 + g, 0.17, 0.28
    zc, h = (z0 + z1) / 2, z1 - z0
    boxes = [("cup_front", (t, 2 * y + 2 * t, h), (x1 + t / 2, 0, zc)),
             ("cup_back", (t, 2 * y + 2 * t, h), (x0 - t / 2, 0, zc)),
             ("cup_left", (x1 - x0, t, h), ((x0 + x1) / 2, y + t / 2, zc)),
             ("cup_right", (x1 - x0, t, h), ((x0 + x1) / 2, -y - t / 2, zc)),
             ("cup_floor", (x1 - x0, 2 * y, 0.204 - g - z0), ((x0 + x1) / 2, 0, (z0 + 0.204 - g) / 2))]
    with open(path, "w") as f:
        f.write(scene_xml(boxes))
    ok = not ask("--scene", path, "check", *q_text(goal)).get("colliding", True)
    return (start, goal) if ok else None


def main():
    rng = random.Random(27)
    problems = []
    index = 0
    while len(problems) < SOLVABLE:
        path = os.path.join(HERE, f"scene_{len(problems) + 1:02d}.xml")
        found = candidate(rng, index, path)
        index += 1
        if found:
            problems.append((os.path.basename(path), found[0], found[1], 1))
    for k in range(ENCLOSED):
        path = os.path.join(HERE, f"scene_{len(problems) + 1:02d}.xml")
        found = cup(k, path)
        if not found:
            sys.exit(f"{path}: the enclosed goal collides")
        problems.append((os.path.basename(path), found[0], found[1], 0))
    with open(os.path.join(HERE, "problems.txt"), "w") as f:
        f.write("# scene, start joints (6), goal joints (6), solvable: written by make_scenes.py\n")
        for name, a, b, solvable in problems:
            f.write(" ".join([name, *q_text(a), *q_text(b), str(solvable)]) + "\n")


if __name__ == "__main__":
    main()
