#!/usr/bin/env python3
"""The landmark coffee-bean experiment's measurements (coffee-beans.sh; docs/experiments/landmarks.md).

Per run, from the final local particles (every bean is generated in one pose, so the local frame is
the cohort's common frame; the mean shape is the mean of the local particle configurations):
  * mean shape vs the mean generating shape: the bean whose two slots have the cohort's mean
    position and width (the generator's implicit function, body minus two ellipsoidal cutters);
    distance of each mean particle to its surface, |f| / |grad f| (voxels);
  * the same over the slots: the mean particles within a slot width of a slot's centre line, down
    to its floor;
  * slots present: per mean slot, the largest distance from a point of its floor (x = -18 .. 18,
    step 6) to the nearest mean particle, and the number of mean particles deep in it (more than
    half the slot depth below the body's top, within the slot's width);
  * unseen points: on every bean, 8 slot-floor points (x = -18, -6, 6, 18 on each slot) and 2 ridge
    points (x = -12, 12), none of them a landmark; each is mapped to its nearest particle index
    and the spread is the RMS distance of those particles' mean-shape positions about their centroid
    over the beans (voxels; 0 = every bean maps it to the same correspondence). The same for the 7
    landmarks themselves.
With --check (the slow test): the geodesic run's mean shape has both slots (particles deep in each,
every floor point within 3 voxels of a mean particle), and its landmarks and unseen points spread
less than with positions only.
Usage: table.py OUT RUN [RUN ...] [--pictures DIR] [--check]"""
import csv
import math
import os
import re
import struct
import sys
import zlib


def tags(path):
    text = open(path).read() if os.path.exists(path) else ""
    get = lambda k, d: [float(v) for v in re.search(rf"<{k}>([^<]*)</{k}>", text).group(1).split()] \
        if re.search(rf"<{k}>", text) else d
    return {"axes": get("bean_axes", [40, 25, 18]), "L": get("slot_half_length", [24])[0],
            "Dp": get("slot_depth", [6])[0]}


def read_points(path):
    return [tuple(float(v) for v in line.split()) for line in open(path) if line.strip()]


class Bean:
    def __init__(self, g, slots):
        self.A, self.B, self.C = g["axes"]
        self.L, self.Dp = g["L"], g["Dp"]
        self.slots = slots  # [(y, width)]

    def slot_center(self, y):
        return (0.0, y, self.C * math.sqrt(max(0.0, 1 - y * y / (self.B * self.B))))

    def f(self, p):
        q = math.sqrt((p[0] / self.A) ** 2 + (p[1] / self.B) ** 2 + (p[2] / self.C) ** 2)
        v = (q - 1) * min(self.A, self.B, self.C)
        for y, w in self.slots:
            c = self.slot_center(y)
            r = (self.L, 0.5 * w, self.Dp)
            qs = math.sqrt(sum(((p[k] - c[k]) / r[k]) ** 2 for k in range(3)))
            v = max(v, -(qs - 1) * min(r))
        return v

    def distance(self, p):
        h = 1e-4
        g = [(self.f(tuple(p[j] + (h if j == k else 0) for j in range(3))) -
              self.f(tuple(p[j] - (h if j == k else 0) for j in range(3)))) / (2 * h) for k in range(3)]
        n = math.sqrt(sum(x * x for x in g))
        return abs(self.f(p)) / n if n > 0 else abs(self.f(p))

    def floor(self, s, x):
        y, w = self.slots[s]
        c = self.slot_center(y)
        return (x, y, c[2] - self.Dp * math.sqrt(max(0.0, 1 - x * x / (self.L * self.L))))

    def top(self, x, y):
        return self.C * math.sqrt(max(0.0, 1 - (x / self.A) ** 2 - (y / self.B) ** 2))

    def ridge(self, x):
        (y1, w1), (y2, w2) = self.slots
        y = 0.5 * ((y1 + 0.5 * w1) + (y2 - 0.5 * w2))
        return (x, y, self.top(x, y))

    def unseen(self):
        return [self.floor(s, x) for s in range(2) for x in (-18.0, -6.0, 6.0, 18.0)] + [self.ridge(-12.0), self.ridge(12.0)]


def dist(a, b):
    return math.sqrt(sum((a[k] - b[k]) ** 2 for k in range(3)))


def nearest(points, q):
    best, bi = float("inf"), -1
    for i, p in enumerate(points):
        d = (p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2
        if d < best:
            best, bi = d, i
    return bi, math.sqrt(best)


def spread(mean, indices):
    pts = [mean[j] for j in indices]
    c = tuple(sum(p[k] for p in pts) / len(pts) for k in range(3))
    return math.sqrt(sum(dist(p, c) ** 2 for p in pts) / len(pts))


def png(path, mean, bean):
    """Front profile: the mean particles of the slab |x| < 6 in the y-z plane (black), 8 px per
    voxel, and the mean generating shape's profile at x = 0 (red)."""
    W, H, s = 440, 330, 8.0
    img = bytearray([255] * (W * H * 3))

    def put(x, y, rgb, r):
        for dx in range(-r, r + 1):
            for dy in range(-r, r + 1):
                if 0 <= x + dx < W and 0 <= y + dy < H:
                    img[3 * ((y + dy) * W + x + dx):3 * ((y + dy) * W + x + dx) + 3] = bytes(rgb)

    for col in range(W):  # the generating profile: the topmost surface crossing at x = 0
        y = (col - W / 2) / s
        z_prev, inside_prev = 21.0, bean.f((0.0, y, 21.0)) < 0
        for k in range(1, 420):
            z = 21.0 - 0.1 * k
            inside = bean.f((0.0, y, z)) < 0
            if inside != inside_prev:
                put(col, int(H / 2 - s * 0.5 * (z + z_prev)), (220, 30, 30), 0)
            z_prev, inside_prev = z, inside
    for p in mean:
        if abs(p[0]) < 6:
            put(int(W / 2 + s * p[1]), int(H / 2 - s * p[2]), (0, 0, 0), 1)
    raw = b"".join(b"\x00" + bytes(img[3 * W * r:3 * W * (r + 1)]) for r in range(H))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)) +
                chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def measure(out, run, pictures=None):
    g = tags(os.path.join(out, "generate.xml"))
    with open(os.path.join(out, "cohort", "cohort.csv")) as f:
        cohort = list(csv.DictReader(f))
    beans = [Bean(g, [(float(r["slot_y_1"]), float(r["slot_width_1"])), (float(r["slot_y_2"]), float(r["slot_width_2"]))])
             for r in cohort]
    mean_bean = Bean(g, [(sum(b.slots[s][0] for b in beans) / len(beans), sum(b.slots[s][1] for b in beans) / len(beans))
                         for s in range(2)])
    d = os.path.join(out, run, "particles")
    local = [read_points(os.path.join(d, r["name"] + "_DT_local.particles")) for r in cohort]
    n = len(local[0])
    mean = [tuple(sum(P[j][k] for P in local) / len(local) for k in range(3)) for j in range(n)]
    dists = sorted(mean_bean.distance(p) for p in mean)
    # over the slots: the mean particles within a slot width of a slot's centre line, above its floor
    near_slot = [mean_bean.distance(p) for p in mean
                 if any(abs(p[1] - y) < w and p[2] > mean_bean.top(p[0], p[1]) - mean_bean.Dp - 2 and
                        abs(p[0]) < mean_bean.L for y, w in mean_bean.slots)]
    floor_gap, deep = [], []
    for s in range(2):
        floor_gap.append(max(nearest(mean, mean_bean.floor(s, x))[1] for x in range(-18, 19, 6)))
        y, w = mean_bean.slots[s]
        deep.append(sum(1 for p in mean if abs(p[1] - y) < 0.5 * w and abs(p[0]) < 0.9 * mean_bean.L and
                        p[2] < mean_bean.top(p[0], p[1]) - 0.5 * mean_bean.Dp))
    unseen_idx, unseen_off = [[] for _ in range(10)], []
    for b, P in zip(beans, local):
        for u, q in enumerate(b.unseen()):
            j, off = nearest(P, q)
            unseen_idx[u].append(j)
            unseen_off.append(off)
    lm_idx = [[] for _ in range(7)]
    for r, P in zip(cohort, local):
        for k, q in enumerate(read_points(os.path.join(out, "cohort", r["landmarks"]))):
            lm_idx[k].append(nearest(P, q)[0])
    unseen = [spread(mean, ix) for ix in unseen_idx]
    seen = [spread(mean, ix) for ix in lm_idx]
    t = open(os.path.join(out, run, "time.txt")).read().split() if os.path.exists(os.path.join(out, run, "time.txt")) else ["0", "0", "0"]
    setup = 0.0
    log = os.path.join(out, run, "log.txt")
    if os.path.exists(log):
        for m in re.finditer(r"surface features: .*?, ([0-9.eE+-]+) s", open(log).read()):
            setup += float(m.group(1))
    if pictures:
        os.makedirs(pictures, exist_ok=True)
        png(os.path.join(pictures, run + "_mean_profile.png"), mean, mean_bean)
    return {"run": run, "mean_d": sum(dists) / len(dists), "p95_d": dists[int(0.95 * (len(dists) - 1))],
            "max_d": dists[-1], "slot_d": sum(near_slot) / max(1, len(near_slot)), "slot_n": len(near_slot), "floor": floor_gap, "deep": deep, "unseen": sum(unseen) / len(unseen),
            "unseen_max": max(unseen), "seen": sum(seen) / len(seen), "offset": sum(unseen_off) / len(unseen_off),
            "wall": float(t[0]), "cpu": float(t[1]), "setup": setup}


def main():
    args = sys.argv[1:]
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    pictures = None
    if "--pictures" in args:
        i = args.index("--pictures")
        pictures = args[i + 1]
        del args[i:i + 2]
    out, runs = args[0], args[1:]
    rows = [measure(out, r, pictures) for r in runs]
    print("| run | mean shape to mean generating shape: mean / 95% / max (vox) | the same over the slots (particles) | slot floors to nearest mean "
          "particle, slot 1 / 2 (vox) | mean particles deep in slot 1 / 2 | unseen points' spread: mean / max "
          "(vox) | landmarks' spread (vox) | wall s | CPU s | feature set-up s (all shapes) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['run']} | {r['mean_d']:.2f} / {r['p95_d']:.2f} / {r['max_d']:.2f} | {r['slot_d']:.2f} ({r['slot_n']}) | "
              f"{r['floor'][0]:.2f} / "
              f"{r['floor'][1]:.2f} | {r['deep'][0]} / {r['deep'][1]} | {r['unseen']:.2f} / {r['unseen_max']:.2f} | "
              f"{r['seen']:.2f} | {r['wall']:.0f} | {r['cpu']:.0f} | {r['setup']:.2f} |")
    print(f"(unseen points lie on average {sum(r['offset'] for r in rows) / len(rows):.2f} vox from their nearest particle)")
    if check:
        by = {r["run"]: r for r in rows}
        p, g = by["positions"], by["geodesic"]
        failures = []
        if not (min(g["deep"]) > 0 and max(g["floor"]) < 3.0):
            failures.append(f"geodesic mean shape lacks a slot (deep {g['deep']}, floor gaps {g['floor']})")
        if not g["unseen"] < p["unseen"]:
            failures.append(f"unseen spread {g['unseen']:.2f} (geodesic) is not below {p['unseen']:.2f} (positions)")
        if not g["seen"] < p["seen"]:
            failures.append(f"landmark spread {g['seen']:.2f} (geodesic) is not below {p['seen']:.2f} (positions)")
        for f in failures:
            print("FAILED: " + f)
        sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
