#!/usr/bin/env python3
"""Manual (visual) reference annotation of anthropometric face landmarks.

This is NOT a landmark detector.  It is a small toolkit used by a human/visual
annotator to produce ground-truth landmark positions on the face meshes in
/work/shared/data/faces/, against which an automatic detector can be scored:

  * load a mesh (binary/ASCII PLY incl. `tristrips` and extra elements, OBJ);
  * put it in a hand-chosen "frontal frame" (per-mesh rotation, see MESHES):
        X = subject's left (viewer's right in a frontal view), Y = up,
        Z = out of the face (towards a frontal viewer), units mm;
  * render orthographic shaded images (two-light Lambert + optional mean-
    curvature tint) of any view (yaw/pitch of the camera in the frontal
    frame) with a labelled mm grid in the view-plane coordinates (u, v);
  * map a picked (view, u, v) back to 3-D by casting the view ray onto the
    mesh (first hit), optionally refined to the extreme surface point along a
    direction inside a neighbourhood (profile-defined points: prn, pg, n ...);
  * render the chosen points back onto zoomed images for checking;
  * write the reference JSON files (positions in the ORIGINAL file frame).

The annotator's picks and per-mesh frame overrides are recorded in
annotate_landmarks_picks.json (next to this script; one entry per mesh/landmark), so
the JSON files can be regenerated with
    venv/bin/python scripts/annotate_landmarks.py build <mesh-stem>

Other commands:
    render <stem> <out.png> [--view yaw,pitch] [--center x,y,z] [--size mm]
           [--res mm_per_px] [--curv] [--grid mm] [--marks] [--extra landmarks.json]
        (center is given in the FRONTAL frame; --marks overlays PICKS results, --extra the
        landmarks of another file, e.g. `trimetric landmarks` output, in white capitals)
    pick <stem> <view yaw,pitch> <u> <v>     (print the first ray hit, frontal frame)

View convention: camera direction w (from the scene towards the camera) is
Ry(yaw) Rx(pitch) (0,0,1); yaw = +90 looks from the subject's left side,
yaw = -90 from the subject's right side, pitch > 0 looks from above, pitch < 0
from below.  Image axes: u = horizontal (right), v = vertical (up); for the
frontal view u = X, v = Y; for yaw=-90 (right profile) u = +Z, v = Y.
Grid labels in the images are (u, v) in mm, centred on the view centre's
projection, i.e. u,v are absolute frontal-frame coordinates projected on the
view axes.

Dependencies: numpy, scipy, pillow, plyfile (no project code is used).
"""
import json
import math
import os
import sys

import numpy as np
from PIL import Image, ImageDraw, ImageFont

FACES = "/work/shared/data/faces"
OUT_DIR = "/work/main/crates/core/tests/data/landmarks"

# --------------------------------------------------------------------------
# loading
# --------------------------------------------------------------------------


def load_mesh(path):
    """Return (V float64 (n,3) all vertices incl. unreferenced, F int (m,3))."""
    if path.endswith(".obj"):
        V, F = [], []
        with open(path) as fh:
            for line in fh:
                if line.startswith("v "):
                    V.append([float(t) for t in line.split()[1:4]])
                elif line.startswith("f "):
                    idx = []
                    for t in line.split()[1:]:
                        k = int(t.split("/")[0])
                        idx.append(k - 1 if k > 0 else len(V) + k)
                    for j in range(1, len(idx) - 1):  # fan split
                        F.append([idx[0], idx[j], idx[j + 1]])
        return np.array(V, float), np.array(F, np.int64)
    from plyfile import PlyData

    ply = PlyData.read(path)
    vx = ply["vertex"]
    V = np.stack([vx["x"], vx["y"], vx["z"]], 1).astype(float)
    names = [e.name for e in ply.elements]
    F = []
    if "face" in names:
        fe = ply["face"]
        key = [p.name for p in fe.properties if p.name.startswith("vertex_ind")][0]
        for poly in fe[key]:
            poly = list(poly)
            for j in range(1, len(poly) - 1):
                F.append([poly[0], poly[j], poly[j + 1]])
    if "tristrips" in names:
        for strip in ply["tristrips"]["vertex_indices"]:
            cur = []
            for s in list(strip) + [-1]:
                if s < 0:
                    for k in range(len(cur) - 2):
                        a, b, c = cur[k], cur[k + 1], cur[k + 2]
                        if k % 2 == 1:
                            a, b = b, a
                        if a != b and b != c and a != c:
                            F.append([a, b, c])
                    cur = []
                else:
                    cur.append(int(s))
    return V, np.array(F, np.int64)


def rot(axis, deg):
    a = math.radians(deg)
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# --------------------------------------------------------------------------
# per-mesh frontal frame.  frontal = scale * R @ (p - origin)
#   base: axis permutation (rows = frontal X, Y, Z in file axes)
#   then corrections yaw (about Y), pitch (about X), roll (about Z), applied
#   as R = Rz(roll) Rx(pitch) Ry(yaw) base.
#   scale converts file units to mm for rendering (1000 for metres).
# --------------------------------------------------------------------------

MESHES = {
    "facefuns_f26": dict(file="facefuns_f26.ply", units="mm", scale=1.0,
                          base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "facefuns_m46": dict(file="facefuns_m46.ply", units="mm", scale=1.0,
                          base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "stfaces_neutral": dict(file="stfaces_neutral.ply", units="mm", scale=1.0,
                             base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "stfaces_smile": dict(file="stfaces_smile.ply", units="mm", scale=1.0,
                           base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "pymeshlab_face000_rangemap": dict(file="pymeshlab_face000_rangemap.ply", units="mm", scale=1.0,
                                       base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "igea": dict(file="igea.ply", units="m", scale=1000.0,
                 base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "nefertiti-lowres": dict(file="nefertiti-lowres.obj", units="mm", scale=1.0,
                             base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "demosthenes-low-res": dict(file="demosthenes-low-res.obj", units="?", scale=1.0,
                                base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
    "laurana50k": dict(file="laurana50k.ply", units="mm", scale=1.0,
                       base=[[1, 0, 0], [0, 1, 0], [0, 0, 1]], yaw=0, pitch=0, roll=0),
}

CFG_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "annotate_landmarks_picks.json")


def load_cfg():
    """MESHES defaults overridden by the recorded frames/picks file (JSON)."""
    if os.path.exists(CFG_FILE):
        with open(CFG_FILE) as fh:
            return json.load(fh)
    return {}


class Mesh:
    def __init__(self, stem):
        self.stem = stem
        cfg = dict(MESHES[stem])
        cfg.update(load_cfg().get(stem, {}).get("frame", {}))
        self.cfg = cfg
        self.V0, self.F = load_mesh(os.path.join(FACES, cfg["file"]))
        used = np.zeros(len(self.V0), bool)
        used[self.F.ravel()] = True
        self.used = used
        self.scale = cfg["scale"]
        self.R = (rot("z", cfg["roll"]) @ rot("x", cfg["pitch"]) @ rot("y", cfg["yaw"])
                  @ np.array(cfg["base"], float))
        if "origin" in cfg:
            self.origin = np.array(cfg["origin"], float)
        else:
            self.origin = self.V0[used].mean(0)
        self.V = self.to_frontal(self.V0)
        self._vn = None
        self._H = None

    def to_frontal(self, P):
        return self.scale * (np.asarray(P, float) - self.origin) @ self.R.T

    def to_file(self, Q):
        return np.asarray(Q, float) @ self.R / self.scale + self.origin

    @property
    def vnormals(self):
        if self._vn is None:
            V, F = self.V, self.F
            fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
            vn = np.zeros_like(V)
            for k in range(3):
                np.add.at(vn, F[:, k], fn)
            vn /= np.linalg.norm(vn, axis=1, keepdims=True) + 1e-30
            self._vn = vn
        return self._vn

    @property
    def meancurv(self):
        """Signed mean curvature (1/mm), cotangent Laplacian, lumped area."""
        if self._H is None:
            import scipy.sparse as sp
            V, F = self.V, self.F
            n = len(V)
            I, J, W = [], [], []
            area = np.zeros(n)
            for k in range(3):
                i, j, l = F[:, k], F[:, (k + 1) % 3], F[:, (k + 2) % 3]
                e1, e2 = V[i] - V[l], V[j] - V[l]
                cr = np.linalg.norm(np.cross(e1, e2), axis=1)
                cot = (e1 * e2).sum(1) / (cr + 1e-30)
                I += [i, j]; J += [j, i]; W += [0.5 * cot, 0.5 * cot]
                np.add.at(area, F[:, k], cr / 6)
            I, J, W = map(np.concatenate, (I, J, W))
            L = sp.coo_matrix((W, (I, J)), (n, n)).tocsr()
            L = L - sp.diags(np.asarray(L.sum(1)).ravel())
            hn = (L @ V) / (2 * area[:, None] + 1e-30)
            H = (hn * self.vnormals).sum(1)
            self._H = np.clip(H, -1, 1)
        return self._H


# --------------------------------------------------------------------------
# views and rasterisation
# --------------------------------------------------------------------------


def view_axes(yaw, pitch):
    M = rot("y", yaw) @ rot("x", -pitch)
    U, Vv, W = M[:, 0], M[:, 1], M[:, 2]
    return U, Vv, W


def rasterize(P2, depth, F, W_px, H_px):
    """P2: (n,2) pixel coords (x right, y down), depth: larger = closer.
    Returns tri id per pixel (-1 none) and barycentrics (H,W,3)."""
    A, B, C = P2[F[:, 0]], P2[F[:, 1]], P2[F[:, 2]]
    lo = np.floor(np.minimum(np.minimum(A, B), C)).astype(int)
    hi = np.ceil(np.maximum(np.maximum(A, B), C)).astype(int)
    keep = (hi[:, 0] >= 0) & (hi[:, 1] >= 0) & (lo[:, 0] < W_px) & (lo[:, 1] < H_px)
    tid_all = np.nonzero(keep)[0]
    size = np.maximum(hi - lo, 1).max(1)[keep]
    best = np.full(W_px * H_px, -np.inf)
    tri = np.full(W_px * H_px, -1, np.int64)
    bary = np.zeros((W_px * H_px, 3))
    buckets = [1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 4096]
    prev = 0
    for s in buckets:
        sel = tid_all[(size > prev) & (size <= s)]
        prev = s
        if len(sel) == 0:
            continue
        step = max(1, 4_000_000 // (s + 1) ** 2)
        for c0 in range(0, len(sel), step):
            t = sel[c0:c0 + step]
            ox, oy = np.meshgrid(np.arange(s + 1), np.arange(s + 1))
            px = lo[t, 0][:, None] + ox.ravel()[None]
            py = lo[t, 1][:, None] + oy.ravel()[None]
            cx, cy = px + 0.5, py + 0.5
            a, b, c = A[t], B[t], C[t]
            den = (b[:, 1] - c[:, 1]) * (a[:, 0] - c[:, 0]) + (c[:, 0] - b[:, 0]) * (a[:, 1] - c[:, 1])
            den = np.where(np.abs(den) < 1e-12, 1e-12, den)[:, None]
            l0 = ((b[:, 1] - c[:, 1])[:, None] * (cx - c[:, 0][:, None]) +
                  (c[:, 0] - b[:, 0])[:, None] * (cy - c[:, 1][:, None])) / den
            l1 = ((c[:, 1] - a[:, 1])[:, None] * (cx - c[:, 0][:, None]) +
                  (a[:, 0] - c[:, 0])[:, None] * (cy - c[:, 1][:, None])) / den
            l2 = 1 - l0 - l1
            ok = (l0 >= -1e-9) & (l1 >= -1e-9) & (l2 >= -1e-9) & (px >= 0) & (py >= 0) & (px < W_px) & (py < H_px)
            ti, ci = np.nonzero(ok)
            if len(ti) == 0:
                continue
            tt = t[ti]
            b0, b1, b2 = l0[ti, ci], l1[ti, ci], l2[ti, ci]
            d = b0 * depth[F[tt, 0]] + b1 * depth[F[tt, 1]] + b2 * depth[F[tt, 2]]
            pix = py[ti, ci] * W_px + px[ti, ci]
            order = np.lexsort((-d, pix))
            pix, d, tt, b0, b1, b2 = pix[order], d[order], tt[order], b0[order], b1[order], b2[order]
            first = np.ones(len(pix), bool)
            first[1:] = pix[1:] != pix[:-1]
            pix, d, tt, b0, b1, b2 = pix[first], d[first], tt[first], b0[first], b1[first], b2[first]
            upd = d > best[pix]
            pix = pix[upd]
            best[pix] = d[upd]
            tri[pix] = tt[upd]
            bary[pix] = np.stack([b0[upd], b1[upd], b2[upd]], 1)
    return tri.reshape(H_px, W_px), bary.reshape(H_px, W_px, 3)


def render(mesh, yaw=0.0, pitch=0.0, center=(0, 0, 0), size=(240, 240), res=0.5,
           curv=False, grid=None, marks=None, title=None, curv_scale=0.4, rake=False):
    """Orthographic render.  size = (width, height) in mm; center in frontal frame.
    marks: list of (name, xyz_frontal, colour)."""
    U, Vv, W = view_axes(yaw, pitch)
    center = np.asarray(center, float)
    cu, cv = center @ U, center @ Vv
    Wp, Hp = int(round(size[0] / res)), int(round(size[1] / res))
    V = mesh.V
    u, v, d = V @ U, V @ Vv, V @ W
    P2 = np.stack([(u - cu) / res + Wp / 2, -(v - cv) / res + Hp / 2], 1)
    tri, bary = rasterize(P2, d, mesh.F, Wp, Hp)
    hit = tri >= 0
    vn = mesh.vnormals
    N = np.zeros((Hp, Wp, 3))
    Fh = mesh.F[tri[hit]]
    b = bary[hit]
    N[hit] = (vn[Fh] * b[:, :, None]).sum(1)
    N /= np.linalg.norm(N, axis=2, keepdims=True) + 1e-30
    # lights in view space: key from upper-left-front, fill from right, head light
    if rake:   # grazing light from above + weak from the side: lid margins / creases
        L1 = 0.2 * U + 1.0 * Vv + 0.35 * W
        L2 = -0.8 * U - 0.2 * Vv + 0.5 * W
    else:
        L1 = -0.5 * U + 0.6 * Vv + 0.8 * W
        L2 = 0.7 * U + 0.1 * Vv + 0.5 * W
    L1 /= np.linalg.norm(L1); L2 /= np.linalg.norm(L2)
    facing = np.sign((N @ W))[..., None]
    Nf = N * np.where(facing == 0, 1, facing)
    sh = 0.15 + 0.55 * np.clip(Nf @ L1, 0, 1) + 0.3 * np.clip(Nf @ L2, 0, 1)
    img = np.ones((Hp, Wp, 3)) * np.array([0.15, 0.2, 0.35])
    base = np.ones((Hp, Wp, 3)) * np.array([0.92, 0.85, 0.78])
    if curv:
        H = mesh.meancurv
        h = np.zeros((Hp, Wp))
        h[hit] = (H[Fh] * b).sum(1)
        t = np.clip(h / curv_scale, -1, 1)[..., None]
        # convex (H>0 w.r.t. outward normal -> depends on sign convention): red/blue
        base = np.where(t > 0, (1 - t) * base + t * np.array([1.0, 0.35, 0.3]),
                        (1 + t) * base - t * np.array([0.3, 0.5, 1.0]))
    img[hit] = (base * sh[..., None])[hit]
    im = Image.fromarray((np.clip(img, 0, 1) * 255).astype(np.uint8))
    # margins for labels
    M = 40
    canvas = Image.new("RGB", (Wp + 2 * M, Hp + 2 * M), (255, 255, 255))
    canvas.paste(im, (M, M))
    ov = canvas.copy()
    dr = ImageDraw.Draw(ov)
    try:
        font = ImageFont.truetype("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", 11)
    except Exception:
        font = ImageFont.load_default()
    labels = []
    if grid:
        u0, u1 = cu - size[0] / 2, cu + size[0] / 2
        v0, v1 = cv - size[1] / 2, cv + size[1] / 2
        major = grid * 5
        for k in range(int(math.floor(u0 / grid)), int(math.ceil(u1 / grid)) + 1):
            x = (k * grid - cu) / res + Wp / 2 + M
            is_major = abs(k % 5) == 0
            col = (255, 255, 0) if is_major else (120, 200, 120)
            if not is_major and res > grid / 4:
                continue
            dr.line([(x, M), (x, M + Hp)], fill=col, width=1)
            if is_major:
                labels.append(((x - 10, M + Hp + 3), f"{k*grid:g}"))
                labels.append(((x - 10, 3), f"{k*grid:g}"))
        for k in range(int(math.floor(v0 / grid)), int(math.ceil(v1 / grid)) + 1):
            y = -(k * grid - cv) / res + Hp / 2 + M
            is_major = abs(k % 5) == 0
            col = (255, 255, 0) if is_major else (120, 200, 120)
            if not is_major and res > grid / 4:
                continue
            dr.line([(M, y), (M + Wp, y)], fill=col, width=1)
            if is_major:
                labels.append(((2, y - 6), f"{k*grid:g}"))
                labels.append(((M + Wp + 2, y - 6), f"{k*grid:g}"))
    canvas = Image.blend(canvas, ov, 0.45)
    dr = ImageDraw.Draw(canvas)
    for pos, txt in labels:
        dr.text(pos, txt, fill=(0, 0, 0), font=font)
    if marks:
        for name, p, col in marks:
            p = np.asarray(p, float)
            x = (p @ U - cu) / res + Wp / 2 + M
            y = -(p @ Vv - cv) / res + Hp / 2 + M
            r = 4
            dr.line([(x - r, y), (x + r, y)], fill=col, width=1)
            dr.line([(x, y - r), (x, y + r)], fill=col, width=1)
            dr.text((x + 4, y - 13), name, fill=col, font=font)
    ttl = title or f"{mesh.stem} yaw={yaw} pitch={pitch} res={res}mm/px  u={fmt(U)} v={fmt(Vv)}"
    dr.text((M, Hp + M + 18), ttl, fill=(0, 0, 0), font=font)
    return canvas


def fmt(a):
    return "(" + ",".join(f"{x:+.2f}" for x in a) + ")"


# --------------------------------------------------------------------------
# picking
# --------------------------------------------------------------------------


def ray_hit(mesh, origin, direction):
    """First hit of ray origin + t*direction (Moller-Trumbore, all triangles)."""
    V, F = mesh.V, mesh.F
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    e1, e2 = b - a, c - a
    pv = np.cross(direction, e2)
    det = (e1 * pv).sum(1)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1 / np.where(ok, det, 1), 0)
    tv = origin - a
    uu = (tv * pv).sum(1) * inv
    qv = np.cross(tv, e1)
    vv = (qv @ direction) * inv
    t = (qv * e2).sum(1) * inv
    good = ok & (uu >= 0) & (vv >= 0) & (uu + vv <= 1) & (t > 0)
    if not good.any():
        return None, None
    k = np.nonzero(good)[0]
    j = k[np.argmin(t[k])]
    return origin + t[j] * direction, j


def pick(mesh, yaw, pitch, u, v):
    U, Vv, W = view_axes(yaw, pitch)
    o = u * U + v * Vv + 1000.0 * W
    return ray_hit(mesh, o, -W)


def surface_samples(mesh, center, radius, n=12):
    """Dense points on triangles having a vertex within radius of center."""
    V, F = mesh.V, mesh.F
    near = np.linalg.norm(V - center, axis=1) < radius
    tris = F[near[F].any(1)]
    ii, jj = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    m = (ii + jj) <= n
    w = np.stack([ii[m], jj[m], n - ii[m] - jj[m]], 1) / n
    P = np.einsum("kw,twd->tkd", w, V[tris]).reshape(-1, 3)
    return P[np.linalg.norm(P - center, axis=1) < radius]


def extreme(mesh, start, direction, radius, slab=None):
    """Surface point maximising dot(p, direction) within `radius` of start.
    slab=(axis_vector, halfwidth[, ref_point]): additionally keep
    |dot(p - ref, axis)| <= halfwidth (ref defaults to start; e.g. stay on the midline)."""
    P = surface_samples(mesh, start, radius)
    if slab is not None:
        ax, hw = np.asarray(slab[0], float), slab[1]
        ref = start if len(slab) < 3 else np.asarray(slab[2], float)
        P = P[np.abs((P - ref) @ ax) <= hw]
    return P[np.argmax(P @ np.asarray(direction, float))]


def deepest_between(mesh, a, b, xmid, hw=0.7, inward=(0, 0, -1)):
    """Deepest point of the midline profile between points a and b: the surface
    sample with |x - xmid| <= hw, projecting between a and b on the chord, that is
    farthest from the chord a-b on the `inward` side (e.g. subnasale between
    pronasale and labiale superius)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = 0.5 * (a + b)
    P = surface_samples(mesh, c, 0.5 * np.linalg.norm(b - a) + 2.0, n=8)
    P = P[np.abs(P[:, 0] - xmid) <= hw]
    d = (b - a) / np.linalg.norm(b - a)
    t = (P - a) @ d
    P = P[(t > 0.5) & (t < np.linalg.norm(b - a) - 0.5)]
    off = (P - a) - np.outer((P - a) @ d, d)
    return P[np.argmax(off @ np.asarray(inward, float))]


def resolve(mesh, spec, done=None):
    """spec: dict(view=[yaw,pitch], uv=[u,v]) or dict(xyz=[..]) in frontal frame,
    optional extreme=[dx,dy,dz], radius=r, slab=[[ax],hw];
    or dict(deepest=[name_a, name_b], xmid=x, hw=w) (needs already-resolved points)."""
    if "deepest" in spec:
        return deepest_between(mesh, done[spec["deepest"][0]], done[spec["deepest"][1]],
                               spec["xmid"], spec.get("hw", 0.7), spec.get("inward", (0, 0, -1)))
    if "xyz" in spec:
        p = np.array(spec["xyz"], float)
    else:
        p, _ = pick(mesh, spec["view"][0], spec["view"][1], spec["uv"][0], spec["uv"][1])
        if p is None:
            raise RuntimeError(f"ray missed the mesh: {spec}")
    if "extreme" in spec:
        p = extreme(mesh, p, spec["extreme"], spec.get("radius", 3.0),
                    slab=spec.get("slab"))
    if spec.get("project", False):
        # snap to the closest surface sample near the point
        P = surface_samples(mesh, p, 2.0)
        p = P[np.argmin(np.linalg.norm(P - p, axis=1))]
    return p


ORDER = ["prn", "sn", "n", "en_r", "en_l", "ex_r", "ex_l", "al_r", "al_l", "sbal_r", "sbal_l",
         "ch_r", "ch_l", "ls", "li", "sto", "pg", "gn"]


def resolved_marks(mesh):
    picks = load_cfg().get(mesh.stem, {}).get("picks", {})
    out = {}
    for rnd in (0, 1):   # "deepest" specs depend on other landmarks
        for name in ORDER:
            sp = picks.get(name)
            if sp is None or name in out or (("deepest" in sp) != (rnd == 1)):
                continue
            out[name] = resolve(mesh, sp, out)
    return {n: out[n] for n in ORDER if n in out}


def build(stem):
    mesh = Mesh(stem)
    cfg = load_cfg().get(stem, {})
    marks = resolved_marks(mesh)
    used_idx = np.nonzero(mesh.used)[0]
    lm = {}
    for name in ORDER:
        if name not in marks:
            continue
        pf = marks[name]
        p0 = mesh.to_file(pf)
        # nearest referenced vertex (original numbering)
        dd = np.linalg.norm(mesh.V[used_idx] - pf, axis=1)
        vi = int(used_idx[np.argmin(dd)])
        lm[name] = {"position": [float(f"{x:.6g}") for x in p0], "vertex": vi,
                    "confidence": float(cfg.get("confidence", {}).get(name, 1.0))}
    missing = [n for n in ORDER if n not in marks]
    os.makedirs(OUT_DIR, exist_ok=True)
    out = {"units": mesh.cfg["units"], "landmarks": lm, "missing": missing}
    with open(os.path.join(OUT_DIR, stem + ".json"), "w") as fh:
        json.dump(out, fh, indent=1)
    print(f"wrote {stem}.json: {len(lm)} landmarks, missing {missing}")
    return out


def parse_vec(s):
    return [float(x) for x in s.split(",")]


def main(argv):
    cmd = argv[0]
    if cmd == "build":
        for stem in argv[1:]:
            build(stem)
        return
    if cmd == "render":
        stem, out = argv[1], argv[2]
        opts = dict(view="0,0", center=None, size="240,240", res="0.5", grid=None)
        flags = set()
        i = 3
        while i < len(argv):
            a = argv[i]
            if a in ("--curv", "--marks"):
                flags.add(a); i += 1
            else:
                opts[a[2:]] = argv[i + 1]; i += 2
        mesh = Mesh(stem)
        yaw, pitch = parse_vec(opts["view"])
        c = parse_vec(opts["center"]) if opts["center"] else [0, 0, 0]
        sz = parse_vec(opts["size"])
        if len(sz) == 1:
            sz = sz * 2
        marks = None
        if "--marks" in flags:
            cols = [(255, 0, 0), (0, 160, 0), (0, 0, 255), (200, 0, 200), (0, 150, 150), (200, 120, 0)]
            marks = [(n, p, cols[k % len(cols)]) for k, (n, p) in enumerate(resolved_marks(mesh).items())]
        if "extra" in opts:
            # another landmark file (file coordinates; e.g. a detector's output), drawn in
            # white with its names in capitals, next to the references
            with open(opts["extra"]) as fh:
                other = json.load(fh)["landmarks"]
            marks = (marks or []) + [
                (n.upper(), mesh.to_frontal(np.array([l["position"]], float))[0], (255, 255, 255))
                for n, l in other.items()]
        im = render(mesh, yaw, pitch, c, sz, float(opts["res"]), curv="--curv" in flags,
                    grid=float(opts["grid"]) if opts["grid"] else None, marks=marks)
        im.save(out)
        return
    if cmd == "pick":
        mesh = Mesh(argv[1])
        yaw, pitch = parse_vec(argv[2])
        p, _ = pick(mesh, yaw, pitch, float(argv[3]), float(argv[4]))
        print(p)
        return
    raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
