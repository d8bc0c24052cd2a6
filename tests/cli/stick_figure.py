#!/usr/bin/env python3
"""Stick figures of separate closed parts (OBJ, z up, units of 1): stick_figure.py KIND OUT.obj

scarecrow: a pole, a crossbar off to one side (the box centre lies beside the pole), a head and
a hat, each a closed part through the next; stickman: a torso, two legs, two arms and a head."""
import math, sys

def cyl(a, b, r, n=12):
    ax = [b[i]-a[i] for i in range(3)]
    L = math.sqrt(sum(x*x for x in ax)); ax = [x/L for x in ax]
    t = [1,0,0] if abs(ax[0]) < 0.9 else [0,1,0]
    u = [ax[1]*t[2]-ax[2]*t[1], ax[2]*t[0]-ax[0]*t[2], ax[0]*t[1]-ax[1]*t[0]]
    l = math.sqrt(sum(x*x for x in u)); u = [x/l for x in u]
    w = [ax[1]*u[2]-ax[2]*u[1], ax[2]*u[0]-ax[0]*u[2], ax[0]*u[1]-ax[1]*u[0]]
    V = []; F = []
    for p in (a, b):
        for k in range(n):
            c, s = math.cos(2*math.pi*k/n), math.sin(2*math.pi*k/n)
            V.append([p[i] + r*(c*u[i] + s*w[i]) for i in range(3)])
    V.append(list(a)); V.append(list(b))
    ca, cb = 2*n, 2*n+1
    for k in range(n):
        k1 = (k+1) % n
        F += [(k, k1, n+k1), (k, n+k1, n+k)]
        F += [(ca, k1, k), (cb, n+k, n+k1)]
    return V, F

def sphere(c, r, n=10, m=16):
    V = [[c[0], c[1], c[2]-r], [c[0], c[1], c[2]+r]]; F = []
    for i in range(1, n):
        th = math.pi*i/n - math.pi/2
        for j in range(m):
            ph = 2*math.pi*j/m
            V.append([c[0]+r*math.cos(th)*math.cos(ph), c[1]+r*math.cos(th)*math.sin(ph), c[2]+r*math.sin(th)])
    idx = lambda i, j: 2 + (i-1)*m + (j % m)
    for j in range(m):
        F.append((0, idx(1, j+1), idx(1, j)))
        F.append((1, idx(n-1, j), idx(n-1, j+1)))
    for i in range(1, n-1):
        for j in range(m):
            F += [(idx(i, j), idx(i, j+1), idx(i+1, j+1)), (idx(i, j), idx(i+1, j+1), idx(i+1, j))]
    return V, F

def cone(base, top, r, n=12):
    V, F = [], []
    ax = [top[i]-base[i] for i in range(3)]
    for k in range(n):
        c, s = math.cos(2*math.pi*k/n), math.sin(2*math.pi*k/n)
        V.append([base[0]+r*c, base[1]+r*s, base[2]])
    V.append(list(base)); V.append(list(top))
    for k in range(n):
        k1 = (k+1) % n
        F += [(n, k1, k), (n+1, k, k1)]
    return V, F

def write(parts, out):
    with open(out, 'w') as f:
        o = 1
        for g, (V, F) in enumerate(parts):
            f.write(f"o part{g}\n")
            for v in V: f.write("v %.5f %.5f %.5f\n" % tuple(v))
            for t in F: f.write("f %d %d %d\n" % (t[0]+o, t[1]+o, t[2]+o))
            o += len(V)

kind = sys.argv[1]
# a scarecrow: pole, crossbar (off to one side: the box centre lies beside the pole), head, hat
if kind == 'scarecrow':
    parts = [cyl((0,0,0), (0,0,1.0), 0.035), cyl((-0.25,0,0.7), (0.55,0,0.7), 0.03),
             sphere((0,0,1.05), 0.09), cone((0,0,1.10), (0,0,1.28), 0.14)]
elif kind == 'stickman':   # torso, two legs, two arms, head: a figure in 6 parts
    parts = [cyl((0,0,0.5), (0,0,0.9), 0.06), cyl((-0.05,0,0), (-0.05,0,0.55), 0.035),
             cyl((0.05,0,0), (0.12,0,0.55), 0.035), cyl((0,0,0.85), (0.4,0,0.6), 0.03),
             cyl((0,0,0.85), (-0.35,0,1.0), 0.03), sphere((0,0,1.0), 0.09)]
write(parts, sys.argv[2])
