#!/usr/bin/env python3
"""Writes a unit UV sphere as OBJ: sphere.py N OUT gives N + 1 rings of N vertices and
2 N (N - 1) triangles (none degenerate at the poles). The benchmarks' big models."""
import math
import sys

n = int(sys.argv[1])
with open(sys.argv[2], "w") as f:
    for i in range(n + 1):
        th = math.pi * i / n
        for j in range(n):
            ph = 2 * math.pi * j / n
            f.write(f"v {math.sin(th)*math.cos(ph):.6f} {math.cos(th):.6f} {math.sin(th)*math.sin(ph):.6f}\n")
    for i in range(n):
        for j in range(n):
            a, b = i * n + j + 1, i * n + (j + 1) % n + 1
            c, d = a + n, b + n
            if i > 0:
                f.write(f"f {a} {c} {b}\n")
            if i < n - 1:
                f.write(f"f {b} {c} {d}\n")
