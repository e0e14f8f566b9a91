#!/usr/bin/env python3
"""Generate Data/Scenes/lca.scene.json: a synthetic left coronary artery tree.

Provenance, frozen: this script made the committed lca.scene.json and the
lca-*.views.json files, and through them the regression baselines in
Data/Baseline. It is kept beside the data it made, unchanged in what it writes,
so that anyone can see where the fixture came from; new trees come from
vdrr-generate. Two tests hold it to that (Testing/Formats): its output is the
committed scene byte for byte, and its own copy of the C-arm convention
(carm_geometry below, used by --check and --explicit-views) renders the same
image as the library's C-arm views.

The tree is one object, the union of 20 centreline cylinders whose points carry
their radius ([x, y, z, r], mm). Epicardial vessels follow smooth curves on an
ellipsoidal heart (semi-axes 60 mm along the long axis, 45 mm across); septal
perforators dive into the septum. Every daughter's first point is one of its
parent's centreline points, so the daughter starts inside the parent and the
junction is an overlapping union: each junction exercises the exactly-once rule
of Documentation/Method.md section 6.

Radii follow Murray's law at every branch point: the parent's radius just
downstream is (r_up^3 - r_daughter^3)^(1/3); between branch points r^3 falls
linearly (flow lost to branches too small to model) to the vessel's stated
distal radius.

Coordinates are LPS patient coordinates (x to the patient's left, y to the
back, z to the head) in mm with the isocentre at the origin; the tree's
bounding box is centred on the isocentre.

Usage:
  python3 Data/Scenes/make_lca_scene.py > Data/Scenes/lca.scene.json
  python3 Data/Scenes/make_lca_scene.py -o Data/Scenes/lca.scene.json \\
      --views-dir Data/Views --check
  python3 Data/Scenes/make_lca_scene.py -o /dev/null \\
      --explicit-views lca-small-explicit.views.json

--views-dir also writes the three LCA views files; --check prints, to stderr,
each vessel's length and radii and the pixel bounding box of the projected tree
in every view (the toolkit's C-arm convention, as ProjectionGeometry's C-arm
views); --explicit-views writes the lca-small views as explicit source and
detector vectors made by this script's copy of that convention.

Deterministic: no randomness. Standard library only.
"""

import argparse
import json
import math
import os
import sys

# ---------------------------------------------------------------------------
# Small vector helpers (tuples of three floats).


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(k, a):
    return (k * a[0], k * a[1], k * a[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def norm(a):
    return math.sqrt(dot(a, a))


def unit(a):
    return scale(1.0 / norm(a), a)


def combo(*terms):
    """Sum of k_i * v_i for pairs (k_i, v_i)."""
    out = (0.0, 0.0, 0.0)
    for k, v in terms:
        out = add(out, scale(k, v))
    return out


# ---------------------------------------------------------------------------
# The heart: an ellipsoid whose long axis runs from the base (posterior,
# superior, right) to the apex (anterior, inferior, left).

LONG_SEMI_AXIS = 60.0  # mm: 120 mm long axis
SHORT_SEMI_AXIS = 45.0  # mm: 90 mm short axes
AV_GROOVE_THETA = 115.0  # deg from the apex: the atrioventricular groove

APEX_DIR = unit((0.5, -0.5, -0.7))  # LPS: left, anterior, inferior
# The interventricular septum contains the long axis and is seen edge-on in a
# LAO 45 view (the view that separates the ventricles), so its plane holds the
# LAO 45 beam direction too. phi = 0 is the anterior interventricular groove,
# where that plane meets the anterior surface; phi = 90 deg faces the free wall
# of the left ventricle (left and posterior), phi = -90 deg the right ventricle.
_lao45_beam = unit((1.0, -1.0, 0.0))  # source (right, back) to detector (left, front)
ANTERIOR_GROOVE_DIR = unit(sub(_lao45_beam, scale(dot(_lao45_beam, APEX_DIR), APEX_DIR)))
LV_WALL_DIR = unit(cross(APEX_DIR, ANTERIOR_GROOVE_DIR))
if LV_WALL_DIR[0] + LV_WALL_DIR[1] < 0.0:
    LV_WALL_DIR = scale(-1.0, LV_WALL_DIR)
assert LV_WALL_DIR[0] > 0.0, "the left ventricle lies to the patient's left"


def radial_dir(phi_deg):
    p = math.radians(phi_deg)
    return add(scale(math.cos(p), ANTERIOR_GROOVE_DIR), scale(math.sin(p), LV_WALL_DIR))


def surface_point(theta_deg, phi_deg):
    """Point of the epicardial ellipsoid (centred at the origin before the
    final shift) at polar angle theta from the apex (0 at the apex, 180 at
    the base; negative values continue over the apex onto the far side, so a
    path across the apex stays smooth) and azimuth phi."""
    t = math.radians(theta_deg)
    return add(scale(LONG_SEMI_AXIS * math.cos(t), APEX_DIR),
               scale(SHORT_SEMI_AXIS * math.sin(t), radial_dir(phi_deg)))


def surface_coordinates(point):
    """Inverse of surface_point (theta >= 0) for a point near the ellipsoid."""
    along = dot(point, APEX_DIR)
    radial = sub(point, scale(along, APEX_DIR))
    theta = math.degrees(math.atan2(norm(radial) / SHORT_SEMI_AXIS, along / LONG_SEMI_AXIS))
    phi = math.degrees(math.atan2(dot(radial, LV_WALL_DIR), dot(radial, ANTERIOR_GROOVE_DIR)))
    return theta, phi


# ---------------------------------------------------------------------------
# Curves: dense polylines, arc length, resampling.


def hermite_basis(u):
    """Cubic Hermite basis h00, h10, h01, h11 (Documentation/Method.md section 1)."""
    return (2 * u**3 - 3 * u**2 + 1, u**3 - 2 * u**2 + u, -2 * u**3 + 3 * u**2, u**3 - u**2)


def hermite_curve(p0, p1, t0, t1, samples=40):
    """Dense samples of the Hermite curve with end points p0, p1 and end
    tangents t0, t1 (tuples of any dimension)."""
    out = []
    for k in range(samples + 1):
        h = hermite_basis(k / samples)
        out.append(tuple(h[0] * a + h[1] * b + h[2] * c + h[3] * d
                         for a, b, c, d in zip(p0, t0, p1, t1)))
    return out


def catmull_rom(waypoints, samples_per_span=40):
    """Uniform Catmull-Rom through waypoints (tuples of any dimension), with
    the end tangents from the end chords. Returns a dense list of tuples."""
    n = len(waypoints)
    if n == 2:
        a, b = waypoints
        return [
            tuple(a[d] + (b[d] - a[d]) * k / samples_per_span for d in range(len(a)))
            for k in range(samples_per_span + 1)
        ]
    dim = len(waypoints[0])
    tangents = []
    for i in range(n):
        lo = waypoints[max(0, i - 1)]
        hi = waypoints[min(n - 1, i + 1)]
        f = 0.5 if 0 < i < n - 1 else 1.0
        tangents.append(tuple(f * (hi[d] - lo[d]) for d in range(dim)))
    out = [waypoints[0]]
    for i in range(n - 1):
        span = hermite_curve(waypoints[i], waypoints[i + 1], tangents[i], tangents[i + 1],
                             samples_per_span)
        out.extend(span[1:])
    return out


def cumulative_length(points):
    z = [0.0]
    for a, b in zip(points, points[1:]):
        z.append(z[-1] + norm(sub(b, a)))
    return z


def point_at_length(points, z, target):
    """Linear interpolation on a dense polyline at arc length target."""
    if target <= 0.0:
        return points[0]
    for i in range(1, len(points)):
        if z[i] >= target:
            t = (target - z[i - 1]) / (z[i] - z[i - 1])
            return add(points[i - 1], scale(t, sub(points[i], points[i - 1])))
    return points[-1]


def resample(points, spacing, length=None):
    """Points at equal arc-length steps close to `spacing`, both ends kept;
    `length` truncates the curve."""
    z = cumulative_length(points)
    total = z[-1] if length is None else min(length, z[-1])
    count = max(1, round(total / spacing))
    return [point_at_length(points, z, total * k / count) for k in range(count + 1)], total


def surface_curve(waypoints):
    """Dense 3-D polyline on the heart through (theta, phi) waypoints (deg),
    interpolated smoothly in (theta, phi)."""
    return [surface_point(theta, phi) for theta, phi in catmull_rom(waypoints)]


# ---------------------------------------------------------------------------
# Vessels.


class Vessel:
    def __init__(self, name, points, r_proximal, r_distal, parent=None):
        self.name = name
        self.points = points  # 3-D centreline, first point on the parent
        self.r_proximal = r_proximal
        self.r_distal = r_distal
        self.parent = parent
        self.branches = []  # (index in self.points, daughter)
        self.radii = None
        self.ends_in_bifurcation = False
        self.leak_rate = 0.0

    def length(self):
        return cumulative_length(self.points)[-1]


def murray_profile(vessel):
    """Radius per point. Murray's law holds at every branch point: the cube of
    the radius drops by the daughter's cube. Between branch points the cube
    decreases linearly along the vessel (flow lost to branches too small to
    model), at the rate that reaches r_distal at the last point. A vessel that
    ends in its own bifurcation (the LM) hands all its flow on there, so it
    only tapers."""
    z = cumulative_length(vessel.points)
    cubes_at = {}
    if not vessel.ends_in_bifurcation:
        for index, daughter in vessel.branches:
            cubes_at[index] = cubes_at.get(index, 0.0) + daughter.r_proximal**3
    budget = vessel.r_proximal**3 - sum(cubes_at.values()) - vessel.r_distal**3
    if budget < 0.0:
        raise ValueError("%s: its branches leave less than the distal radius" % vessel.name)
    vessel.leak_rate = budget / z[-1]  # mm^3 of r^3 per mm
    radii = []
    cube = vessel.r_proximal**3
    for i in range(len(vessel.points)):
        if i > 0:
            cube -= vessel.leak_rate * (z[i] - z[i - 1])
            # The step sits just downstream of the branch point: the point the
            # daughter starts at still has the upstream radius.
            cube -= cubes_at.get(i - 1, 0.0)
        if cube <= 0.0:
            raise ValueError("%s: radius vanishes at point %d" % (vessel.name, i))
        radii.append(cube ** (1.0 / 3.0))
    vessel.radii = radii


def index_at_length(vessel, target):
    z = cumulative_length(vessel.points)
    return min(range(len(z)), key=lambda i: abs(z[i] - target))


SPACING_MAIN = 3.5  # mm between centreline points of LM, LAD, LCx
SPACING_SIDE = 3.0  # mm for side branches


def branch_on_surface(parent, at_length, name, offsets, length, r_proximal, r_distal):
    """A daughter that starts on the parent's centreline point nearest
    at_length and runs on the heart surface through waypoints given as
    (dtheta, dphi) offsets (deg) from the branch point."""
    k = index_at_length(parent, at_length)
    start = parent.points[k]
    theta0, phi0 = surface_coordinates(start)
    dense = surface_curve([(theta0, phi0)] + [(theta0 + dt, phi0 + dp) for dt, dp in offsets])
    return attach(parent, k, name, dense, length, r_proximal, r_distal)


def branch_into_septum(parent, at_length, name, length, r_proximal, r_distal):
    """A septal perforator: from the LAD into the septum, leaving about 60 deg
    from the LAD toward the long axis and bending gently downstream."""
    k = index_at_length(parent, at_length)
    start = parent.points[k]
    _, phi0 = surface_coordinates(start)
    along = unit(sub(parent.points[k + 1], parent.points[k - 1]))
    inward = scale(-1.0, radial_dir(phi0))
    inward = unit(sub(inward, scale(dot(inward, along), along)))
    first = unit(combo((0.9, inward), (0.5, along)))
    later = unit(combo((0.7, inward), (0.7, along)))
    middle = add(start, scale(0.45 * length, first))
    dense = catmull_rom([start, middle, add(middle, scale(0.6 * length, later))])
    return attach(parent, k, name, dense, length, r_proximal, r_distal)


def smooth_start(start, start_dir, dense, lead=6.0):
    """Replace the beginning of a dense curve by a Hermite lead-in from
    `start` (inside the parent, heading along start_dir) that meets the curve
    tangentially about `lead` mm from start."""
    j = next(i for i, p in enumerate(dense) if norm(sub(p, start)) >= lead)
    end = dense[j]
    chord = norm(sub(end, start))
    t0 = scale(chord, unit(start_dir))
    t1 = scale(chord, unit(sub(dense[min(j + 1, len(dense) - 1)], dense[max(j - 1, 0)])))
    lead_in = hermite_curve(start, end, t0, t1)
    return lead_in[:-1] + dense[j:]


def attach(parent, k, name, dense, length, r_proximal, r_distal):
    # The dense curve starts exactly on parent.points[k]; keep that point
    # bit-identical so the daughter begins on the parent's centreline.
    points, _ = resample(dense, SPACING_SIDE, length)
    points[0] = parent.points[k]
    daughter = Vessel(name, points, r_proximal, r_distal, parent)
    parent.branches.append((k, daughter))
    return daughter


def build_tree():
    # Left main: from the left aortic sinus, leftward behind the pulmonary
    # trunk to the bifurcation at the top of the anterior interventricular
    # groove: it runs toward the left ventricle (+phi), outward and apexward.
    bif_theta, bif_phi = AV_GROOVE_THETA, 10.0
    bif = surface_point(bif_theta, bif_phi)
    e_phi = unit(sub(surface_point(bif_theta, bif_phi + 1.0),
                     surface_point(bif_theta, bif_phi - 1.0)))
    e_rho = radial_dir(bif_phi)
    travel = unit(combo((0.65, e_phi), (0.3, e_rho), (0.5, APEX_DIR)))
    lm_length = 10.0
    ostium = sub(bif, scale(lm_length, travel))
    lm_points, _ = resample([ostium, bif], lm_length / 3.0)
    lm = Vessel("LM", lm_points, 2.25, 2.24)
    lm.ends_in_bifurcation = True

    # LAD and LCx both start on the LM point one step (3.3 mm) before its end,
    # so both overlap the distal LM and each other.
    k_bif = len(lm.points) - 2
    start = lm.points[k_bif]

    # LAD: down the anterior interventricular groove, round the apex.
    lad_surface = surface_curve([(110, 5), (103, 1), (87, -2), (63, 0), (37, 4), (15, 6),
                                 (0, 6), (-14, 6)])
    lad_dense = smooth_start(start, add(travel, unit(sub(lad_surface[0], start))), lad_surface)
    lad_points, _ = resample(lad_dense, SPACING_MAIN, 122.0)
    lad_points[0] = start
    lad = Vessel("LAD", lad_points, 1.85, 0.5, lm)
    lm.branches.append((k_bif, lad))

    # LCx: round the left atrioventricular groove toward the crux.
    lcx_surface = surface_curve([(114, 20), (115, 50), (116.5, 85), (115, 115), (110, 140)])
    lcx_dense = smooth_start(start, add(travel, unit(sub(lcx_surface[0], start))), lcx_surface)
    lcx_points, _ = resample(lcx_dense, SPACING_MAIN, 82.0)
    lcx_points[0] = start
    lcx = Vessel("LCx", lcx_points, 1.70, 0.85, lm)
    lm.branches.append((k_bif, lcx))

    # LAD: diagonals toward the lateral wall, right-ventricular branches over
    # the right ventricle, septal perforators into the septum.
    d1 = branch_on_surface(lad, 18.0, "D1", [(-12, 18), (-27, 32), (-42, 40)], 58.0, 1.25, 0.5)
    s1 = branch_into_septum(lad, 12.0, "S1", 28.0, 0.75, 0.35)
    rv1 = branch_on_surface(lad, 25.0, "RV1", [(-5, -20), (-12, -40)], 30.0, 0.6, 0.35)
    s2 = branch_into_septum(lad, 34.0, "S2", 24.0, 0.65, 0.35)
    d2 = branch_on_surface(lad, 45.0, "D2", [(-11, 20), (-23, 32), (-33, 38)], 46.0, 1.0, 0.45)
    s3 = branch_into_septum(lad, 52.0, "S3", 22.0, 0.6, 0.3)
    rv2 = branch_on_surface(lad, 59.0, "RV2", [(-6, -18), (-13, -32)], 24.0, 0.5, 0.3)
    s4 = branch_into_septum(lad, 66.0, "S4", 18.0, 0.5, 0.3)
    d3 = branch_on_surface(lad, 73.0, "D3", [(-9, 18), (-18, 28), (-26, 34)], 34.0, 0.8, 0.4)
    s5 = branch_into_septum(lad, 84.0, "S5", 15.0, 0.45, 0.3)

    # LCx: an atrial branch toward the base, obtuse marginals down the lateral
    # wall, a posterolateral branch at its end.
    la = branch_on_surface(lcx, 12.0, "LA", [(5, 10), (10, 25)], 22.0, 0.55, 0.3)
    om1 = branch_on_surface(lcx, 26.0, "OM1", [(-17, 6), (-38, 12), (-55, 22)], 62.0, 1.1, 0.5)
    om2 = branch_on_surface(lcx, 48.0, "OM2", [(-17, 4), (-35, 8), (-50, 14)], 56.0, 1.0, 0.45)
    om3 = branch_on_surface(lcx, 66.0, "OM3", [(-17, 2), (-32, 4), (-44, 8)], 46.0, 0.85, 0.4)
    pl = branch_on_surface(lcx, 78.0, "PL", [(-14, 6), (-29, 12)], 36.0, 0.75, 0.35)

    # Second-order branches.
    d1a = branch_on_surface(d1, 22.0, "D1a", [(-6, 18), (-14, 34)], 28.0, 0.7, 0.35)
    om1a = branch_on_surface(om1, 24.0, "OM1a", [(-9, 14), (-18, 26)], 28.0, 0.65, 0.35)

    order = [lm, lad, lcx, d1, d2, d3, s1, s2, s3, s4, s5, rv1, rv2, d1a,
             la, om1, om2, om3, pl, om1a]
    for v in order:
        murray_profile(v)
    return order


def centre_on_isocentre(vessels):
    lo = [min(p[d] for v in vessels for p in v.points) for d in range(3)]
    hi = [max(p[d] for v in vessels for p in v.points) for d in range(3)]
    shift = tuple(-0.5 * (lo[d] + hi[d]) for d in range(3))
    for v in vessels:
        v.points = [add(p, shift) for p in v.points]
    return shift


# ---------------------------------------------------------------------------
# Output.

MU_IODINATED_BLOOD = 0.0975  # mm^-1, derivation in Data/README.md


def tidy(x, digits):
    # + 0.0 turns a rounded -0.0 into 0.0
    return round(x, digits) + 0.0


def scene_json(vessels):
    cylinders = []
    for v in vessels:
        points = [[tidy(p[0], 2), tidy(p[1], 2), tidy(p[2], 2), tidy(r, 3)]
                  for p, r in zip(v.points, v.radii)]
        cylinders.append({"name": v.name, "trajectory": {"type": "centreline", "points": points}})
    return {
        "format": "vesseldrr-scene/1",
        "units": "mm",
        "objects": [{"name": "LCA", "mu": MU_IODINATED_BLOOD, "cylinders": cylinders}],
    }


def carm_view(name, primary, secondary, sid=1200, sod=800):
    return {"name": name, "carm": {"primary_deg": primary, "secondary_deg": secondary,
                                   "sid": sid, "sod": sod}}


def views_files():
    biplane = [carm_view("RAO30_CAU25", -30, -25), carm_view("LAO50_CRA20", 50, 20)]
    rotational = []
    for primary in range(-60, 81, 20):
        label = "PA" if primary == 0 else ("RAO%d" % -primary if primary < 0 else "LAO%d" % primary)
        rotational.append(carm_view(label, primary, 0))
    big = {"size": [1024, 1024], "spacing": [0.2, 0.2]}
    small = {"size": [128, 128], "spacing": [1.6, 1.6]}
    return {
        "lca-biplane.views.json": {"format": "vesseldrr-views/1", "detector": big,
                                   "views": biplane},
        "lca-rotational-8.views.json": {"format": "vesseldrr-views/1", "detector": big,
                                        "views": rotational},
        "lca-small.views.json": {"format": "vesseldrr-views/1", "detector": small,
                                 "views": [dict(v) for v in biplane]},
    }


# ---------------------------------------------------------------------------
# Fit check with the toolkit's C-arm convention (patient LPS, isocentre at the
# origin, R = Rz(primary) * Rx(-secondary); Data/README.md "Regenerating").


def rot_z(deg, v):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return (c * v[0] - s * v[1], s * v[0] + c * v[1], v[2])


def rot_x(deg, v):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return (v[0], c * v[1] - s * v[2], s * v[1] + c * v[2])


def carm_geometry(primary, secondary, sid, sod):
    """Source, detector centre and unit image axes: the PA vectors rotated by
    Rz(primary) * Rx(-secondary)."""

    def rotate(v):
        return rot_z(primary, rot_x(-secondary, v))

    return (rotate((0.0, sod, 0.0)), rotate((0.0, sod - sid, 0.0)),
            rotate((1.0, 0.0, 0.0)), rotate((0.0, 0.0, -1.0)))


def pixel_bbox(scene, views):
    """Per view: (name, umin, umax, vmin, vmax) in pixel indices of the
    projected centreline points widened by their projected radius."""
    points = []
    for obj in scene["objects"]:
        for cyl in obj["cylinders"]:
            points.extend(cyl["trajectory"]["points"])
    out = []
    for view in views["views"]:
        det = view.get("detector", views["detector"])
        (nu, nv), (du, dv) = det["size"], det["spacing"]
        c = view["carm"]
        source, centre, u_axis, v_axis = carm_geometry(c["primary_deg"], c["secondary_deg"],
                                                       c["sid"], c["sod"])
        w = unit(sub(centre, source))
        # detector_origin is the centre of pixel (0, 0)
        origin = combo((1.0, centre), (-0.5 * (nu - 1) * du, u_axis),
                       (-0.5 * (nv - 1) * dv, v_axis))
        box = [math.inf, -math.inf, math.inf, -math.inf]
        for x, y, z, r in points:
            ray = sub((x, y, z), source)
            t = c["sid"] / dot(ray, w)  # also the magnification at this point
            hit = sub(add(source, scale(t, ray)), origin)
            i, j = dot(hit, u_axis) / du, dot(hit, v_axis) / dv
            ri, rj = r * t / du, r * t / dv
            box = [min(box[0], i - ri), max(box[1], i + ri),
                   min(box[2], j - rj), max(box[3], j + rj)]
        out.append((view["name"], nu, nv, box))
    return out


def explicit_views(views):
    """The same views as explicit source, detector origin and axes vectors
    (detector_origin is the centre of pixel (0, 0)), made by carm_geometry."""
    det = views["detector"]
    (nu, nv), (du, dv) = det["size"], det["spacing"]
    out = []
    for view in views["views"]:
        c = view["carm"]
        source, centre, u_axis, v_axis = carm_geometry(c["primary_deg"], c["secondary_deg"],
                                                       c["sid"], c["sod"])
        origin = combo((1.0, centre), (-0.5 * (nu - 1) * du, u_axis),
                       (-0.5 * (nv - 1) * dv, v_axis))
        out.append({"name": view["name"], "source": list(source), "detector_origin": list(origin),
                    "u_axis": list(u_axis), "v_axis": list(v_axis)})
    return {"format": "vesseldrr-views/1", "detector": det, "views": out}


def report(vessels, scene, views_by_file, shift, out):
    print("heart centre (ellipsoid centre) at %.2f %.2f %.2f mm" % shift, file=out)
    for v in vessels:
        parent = v.parent.name if v.parent else "-"
        print("%-5s parent %-4s %3d points  length %6.1f mm  r %.3f -> %.3f mm"
              % (v.name, parent, len(v.points), v.length(), v.radii[0], v.radii[-1]), file=out)
    for v in vessels:
        z = cumulative_length(v.points)
        for k, d in v.branches:
            if v.ends_in_bifurcation:
                continue
            r_up, r_down = v.radii[k], v.radii[k + 1]
            leak = v.leak_rate * (z[k + 1] - z[k])
            print("  Murray %s[%d] -> %-4s r_up %.3f r_down %.3f r_daughter %.3f:"
                  " r_up^3 %.3f = r_down^3 + r_daughter^3 + leak %.3f"
                  % (v.name, k, d.name, r_up, r_down, d.radii[0], r_up**3,
                     r_down**3 + d.radii[0] ** 3 + leak), file=out)
    for v in vessels:
        if v.ends_in_bifurcation:
            d = [b for _, b in v.branches]
            print("  Murray %s r %.3f: r^3 %.3f vs %s %.3f"
                  % (v.name, v.radii[0], v.radii[0] ** 3,
                     " + ".join("%s^3" % b.name for b in d), sum(b.radii[0] ** 3 for b in d)),
                  file=out)
    pts = [p for v in vessels for p in v.points]
    for d, axis in enumerate("xyz"):
        print("%s range %.1f .. %.1f mm" % (axis, min(p[d] for p in pts), max(p[d] for p in pts)),
              file=out)
    print("max distance from isocentre %.1f mm" % max(norm(p) for p in pts), file=out)
    print("%d cylinders" % len(vessels), file=out)
    for fname, views in views_by_file.items():
        for name, nu, nv, (u0, u1, v0, v1) in pixel_bbox(scene, views):
            inside = u0 >= -0.5 and v0 >= -0.5 and u1 <= nu - 0.5 and v1 <= nv - 0.5
            print("%-28s %-12s u %7.1f .. %7.1f  v %7.1f .. %7.1f  of %dx%d  %s"
                  % (fname, name, u0, u1, v0, v1, nu, nv, "inside" if inside else "OUTSIDE"),
                  file=out)


def to_json(value, indent=0):
    """JSON text with every list of numbers on one line, so that a
    centreline reads one point per line."""
    pad = "  " * (indent + 1)
    if isinstance(value, dict):
        items = ["%s%s: %s" % (pad, json.dumps(k), to_json(v, indent + 1))
                 for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * indent + "}"
    if isinstance(value, list):
        if all(isinstance(x, (int, float)) for x in value):
            return "[" + ", ".join(json.dumps(x) for x in value) + "]"
        items = [pad + to_json(x, indent + 1) for x in value]
        return "[\n" + ",\n".join(items) + "\n" + "  " * indent + "]"
    return json.dumps(value)


def write_json(path, data):
    text = to_json(data) + "\n"
    if path is None or path == "-":
        sys.stdout.write(text)
        return
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("-o", "--output", help="scene file to write (default: stdout)")
    parser.add_argument("--views-dir", help="also write the LCA views files into this folder")
    parser.add_argument("--explicit-views", metavar="FILE",
                        help="also write the lca-small views as explicit vectors (this script's C-arm copy)")
    parser.add_argument("--check", action="store_true",
                        help="print lengths, radii and per-view pixel bounding boxes to stderr")
    args = parser.parse_args()

    vessels = build_tree()
    shift = centre_on_isocentre(vessels)
    scene = scene_json(vessels)
    views = views_files()
    write_json(args.output, scene)
    if args.views_dir:
        for fname, data in views.items():
            write_json(os.path.join(args.views_dir, fname), data)
    if args.explicit_views:
        write_json(args.explicit_views, explicit_views(views["lca-small.views.json"]))
    if args.check:
        report(vessels, scene, views, shift, sys.stderr)


if __name__ == "__main__":
    main()
