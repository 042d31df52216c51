#!/usr/bin/env python3
"""Writes tests/data/synthetic/foreign-wall-2d: a dataset in the public format
made WITHOUT edgetrack's writer (no PCL, no yaml-cpp), the way another team's
tool would write it: ascii PCD with an extra 'intensity' field, a meta.yaml
with comments and another key order, CRLF-free CSV with 6 decimals.

World: a straight wall (its near surface on the line y = -1.8 m, x in [-5, 40])
on the robot's right, two round posts on the left (distractors). The robot
drives along +x at 1 m/s with a slow yaw wobble; a 2D scanner (270 deg, 0.5 deg,
range noise 1 cm) sits 0.5 m ahead of the reference point, 0.4 m up.
Ground truth is exact: y = 1.8 + ... (robot on the left of the wall: y > 0).
Deterministic (seeded). Run: python3 tests/data/make_foreign_dataset.py
"""
import math
import os
import random

OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "synthetic", "foreign-wall-2d")
WALL_Y = -1.8
WALL_X = (-5.0, 40.0)
POSTS = [(6.0, 2.5, 0.1), (14.0, 2.8, 0.15)]  # x, y, radius
SENSOR = (0.5, 0.0, 0.4)
N, RATE, SPEED = 40, 5.0, 1.0


def ray_hit(ox, oy, a):
    dx, dy = math.cos(a), math.sin(a)
    best = 30.0 + 1.0  # beyond max range: no return
    if dy < -1e-9:
        t = (WALL_Y - oy) / dy
        if WALL_X[0] <= ox + t * dx <= WALL_X[1]:
            best = min(best, t)
    for (cx, cy, r) in POSTS:
        fx, fy = ox - cx, oy - cy
        b = fx * dx + fy * dy
        c = fx * fx + fy * fy - r * r
        disc = b * b - c
        if disc >= 0.0:
            t = -b - math.sqrt(disc)
            if t > 0.0:
                best = min(best, t)
    return best


def main():
    rng = random.Random(7)
    os.makedirs(os.path.join(OUT, "scans"), exist_ok=True)
    with open(os.path.join(OUT, "meta.yaml"), "w") as f:
        f.write("# written by tests/data/make_foreign_dataset.py, not by edgetrack\n"
                "format: edgetrack-dataset-1\n"
                "description: foreign writer, straight wall on the right\n"
                "odometry: true\n"
                "y_d: 1.5\n"
                "side: right\n"
                "sensor: 2d\n"
                "sensor_pose: {yaw: 0, pitch: 0, roll: 0, z: 0.4, y: 0, x: 0.5}\n")
    poses = open(os.path.join(OUT, "poses.csv"), "w")
    gt = open(os.path.join(OUT, "groundtruth.csv"), "w")
    poses.write("stamp,x,y,z,roll,pitch,yaw\n")
    gt.write("stamp,s,y,theta,curvature\n")
    for i in range(N):
        t = 100.0 + i / RATE  # stamps need not start at 0
        x = SPEED * i / RATE
        y = 0.1 * math.sin(0.3 * x)
        yaw = 0.03 * math.cos(0.3 * x)
        poses.write("%.6f,%.6f,%.6f,0,0,0,%.6f\n" % (t, x, y, yaw))
        gt.write("%.6f,%.6f,%.6f,%.6f,0\n" % (t, x, y - WALL_Y, yaw))
        sx = x + SENSOR[0] * math.cos(yaw)
        sy = y + SENSOR[0] * math.sin(yaw)
        pts = []
        for k in range(541):
            b = math.radians(-135.0 + 0.5 * k)
            r = ray_hit(sx, sy, yaw + b)
            if r > 30.0:
                continue
            r += rng.gauss(0.0, 0.01)
            pts.append((r * math.cos(b), r * math.sin(b), 0.0, rng.randint(20, 200)))
        with open(os.path.join(OUT, "scans", "%06d.pcd" % i), "w") as f:
            f.write("# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS x y z intensity\n"
                    "SIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH %d\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA ascii\n" % (len(pts), len(pts)))
            for p in pts:
                f.write("%.4f %.4f %.4f %d\n" % p)
    poses.close()
    gt.close()


if __name__ == "__main__":
    main()
