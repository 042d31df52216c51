#!/usr/bin/env python3
"""Writes the scan2edge seed inputs (fuzz_scan2edge.cpp gives the layout):
a robot driving past a row of trunks at 1.5 m on its left (2D), and the same
in 3D with a ground plane. Run from the repository root:
    python3 fuzz/seed_scan2edge.py"""
import math
import struct


def seed(path, is_3d, scans=20):
    out = bytearray([1 if is_3d else 0, 77])  # flags, |y_d| = 0.3 + 77/64 = 1.5 m
    mz = 1.1 if is_3d else 0.6
    out += struct.pack('<6h', int(0.9 * 8192), 0, int(mz * 8192), 0, 0, 0)
    e = 5  # scale 2^5 / 4096 = 7.8 mm
    scale = 2 ** e / 4096.0
    for k in range(scans):
        x = 0.04 * k
        out += struct.pack('<b', 2)  # dt = 0.04 s
        out += struct.pack('<6h', int(x * 256), 0, 0, 0, 0, 0)
        pts = []
        for t in range(0, 6):
            tx = 2.5 * t - 2.0
            for a in range(-2, 3):
                ang = -math.pi / 2 + 0.4 * a
                px, py = tx + 0.08 * math.cos(ang), 1.5 + 0.08 * math.sin(ang)
                pts.append((px - x - 0.9, py, 0.0 if not is_3d else 0.3 - mz))
        if is_3d:
            for gx in range(-4, 12, 2):
                for gy in range(-2, 3):
                    pts.append((gx - x - 0.9, float(gy), -mz))
        pts = pts[:255]
        out += struct.pack('<BB', len(pts), e)
        for p in pts:
            out += struct.pack('<3h', round(p[0] / scale), round(p[1] / scale),
                               round(p[2] / (scale / 16.0)))
    open(path, 'wb').write(out)


seed('fuzz/corpus/scan2edge/seed-row-2d.bin', False)
seed('fuzz/corpus/scan2edge/seed-row-3d.bin', True)
